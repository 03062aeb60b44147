//! Variables of every style (spec §3): definition and redefinition rules, `next`, retrieval
//! as text for `$` substitution, and numeric evaluation for `v_` references.
//!
//! Owns the variable table, the parsed-formula cache and the equal/atom random generators.
//! Touches the simulation only through [`Env`].
use super::cfmt;
use super::env::Env;
use super::formula::{self, Ctx, Expr, ParseError};
use super::subst;
use crate::error::Result;
use crate::{bail, err};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

/// Variable styles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Index,
    Loop,
    World,
    Universe,
    ULoop,
    String,
    Getenv,
    File,
    AtomFile,
    Format,
    Equal,
    Atom,
    Vector,
    Python,
    Internal,
    Timer,
}

/// Uniform/Gaussian source for `random()`/`normal()`; the engine plugs in RanMars.
pub trait Rng {
    fn uniform(&mut self) -> f64;
    fn gaussian(&mut self) -> f64;
}

/// Builds a generator from a seed (LAMMPS: `new RanMars(lmp, seed)`; atom style uses seed + rank).
pub type RngFactory = fn(i32) -> Box<dyn Rng>;

#[derive(Debug, Clone)]
struct Var {
    name: String,
    style: Style,
    /// index/world/universe/string/getenv/file: the strings; equal/atom/vector: the formula;
    /// format: [vname, fmt].
    data: Vec<String>,
    /// Current position for list styles (a `Cell`: `next(filevar)` advances a file variable
    /// while a formula is being evaluated).
    which: Cell<usize>,
    /// Removed by `next(filevar)` at its end (during evaluation); dropped at the next change.
    gone: Cell<bool>,
    /// loop/uloop: first and last values and zero-pad width (0 = no padding).
    first: i64,
    last: i64,
    pad: usize,
    /// internal/timer value.
    dvalue: f64,
    /// vector style given as a `[a,b,...]` literal: its constant values.
    vec: Option<Vec<f64>>,
}

impl Var {
    fn new(name: &str, style: Style) -> Var {
        Var {
            name: name.to_string(),
            style,
            data: Vec::new(),
            which: Cell::new(0),
            gone: Cell::new(false),
            first: 0,
            last: 0,
            pad: 0,
            dvalue: 0.0,
            vec: None,
        }
    }
    fn count(&self) -> usize {
        match self.style {
            Style::Loop | Style::ULoop => (self.last - self.first + 1) as usize,
            _ => self.data.len(),
        }
    }
    fn current_text(&self) -> String {
        match self.style {
            Style::Loop | Style::ULoop => {
                let v = self.first + self.which.get() as i64;
                format!("{:0width$}", v, width = self.pad)
            }
            _ => self.data.get(self.which.get()).cloned().unwrap_or_default(),
        }
    }
}

enum RngSlot {
    Unset,
    Ready(Box<dyn Rng>),
}

/// All defined variables, in definition order.
pub struct Variables {
    vars: Vec<Var>,
    cache: RefCell<HashMap<String, Rc<std::result::Result<Expr, ParseError>>>>,
    in_progress: RefCell<Vec<String>>,
    /// Vector-style formula values and the timestep they were computed on: LAMMPS evaluates
    /// a vector variable once per timestep (a redefinition keeps the values of that step).
    vec_values: RefCell<HashMap<String, (i64, Vec<f64>)>>,
    rng_factory: Option<RngFactory>,
    rng_equal: RefCell<RngSlot>,
    rng_atom: RefCell<RngSlot>,
    start: std::time::Instant,
    /// Where this instance's world sits in the universe (world/universe/uloop need it).
    place: crate::universe::Place,
    /// `Increment via next` lines of a single world, for the caller to print.
    increments: Vec<String>,
}

impl Default for Variables {
    fn default() -> Self {
        Self::new()
    }
}

fn is_id(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
}

fn inumeric(s: &str) -> Result<i64> {
    let t = s.strip_prefix(['+', '-']).unwrap_or(s);
    if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
        bail!(
            "Expected integer parameter instead of '{}' in input script or data file",
            s
        );
    }
    s.parse().map_err(|_| {
        err!(
            "Expected integer parameter instead of '{}' in input script or data file",
            s
        )
    })
}

/// A vector-style definition `[a,b,...]`: the constant values (numbers only, as LAMMPS reads
/// them with `utils::numeric`); `None` for a formula.
fn vector_literal(text: &str) -> Result<Option<Vec<f64>>> {
    let t = text.trim();
    if !t.starts_with('[') {
        return Ok(None);
    }
    let Some(inner) = t.strip_prefix('[').and_then(|t| t.strip_suffix(']')) else {
        bail!(
            "Vector variable formula lacks opening or closing brace: {}",
            text
        );
    };
    inner
        .split(',')
        .map(|w| w.trim())
        .filter(|w| !w.is_empty())
        .map(numeric)
        .collect::<Result<Vec<f64>>>()
        .map(Some)
}

fn numeric(s: &str) -> Result<f64> {
    let ok = formula::atof(s);
    let t = s.trim();
    let valid = !t.is_empty()
        && t.parse::<f64>().is_ok()
        && !t.to_ascii_lowercase().contains("inf")
        && !t.to_ascii_lowercase().contains("nan");
    if !valid {
        bail!(
            "Expected floating point parameter instead of '{}' in input script or data file",
            s
        );
    }
    Ok(ok)
}

impl Variables {
    pub fn new() -> Variables {
        Variables {
            vars: Vec::new(),
            cache: RefCell::new(HashMap::new()),
            in_progress: RefCell::new(Vec::new()),
            vec_values: RefCell::new(HashMap::new()),
            rng_factory: None,
            rng_equal: RefCell::new(RngSlot::Unset),
            rng_atom: RefCell::new(RngSlot::Unset),
            start: std::time::Instant::now(),
            place: crate::universe::Place::default(),
            increments: Vec::new(),
        }
    }

    /// Where this world sits in the universe (set by the partition driver).
    pub fn place(&self) -> &crate::universe::Place {
        &self.place
    }

    pub fn set_place(&mut self, place: crate::universe::Place) {
        self.place = place;
    }

    /// `Increment via next: ...` lines of a single world not yet printed (a partitioned world
    /// writes them to the universe streams itself).
    pub fn take_increments(&mut self) -> Vec<String> {
        std::mem::take(&mut self.increments)
    }

    /// Plug in the RanMars constructor for `random()`/`normal()`.
    pub fn set_rng_factory(&mut self, f: RngFactory) {
        self.rng_factory = Some(f);
    }

    fn find(&self, name: &str) -> Option<usize> {
        self.vars
            .iter()
            .position(|v| v.name == name && !v.gone.get())
    }

    /// Style of a defined variable.
    pub fn style_of(&self, name: &str) -> Option<Style> {
        self.find(name).map(|i| self.vars[i].style)
    }

    pub fn exists(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// `info variables` rows (LAMMPS `Info`): name, style word and the text after `def =`
    /// (internal: the value with no space; loop: the current value; others: each stored
    /// string after a space; equal/atom/vector: the formula).
    pub fn info_rows(&self) -> Vec<(String, &'static str, String)> {
        let mut rows = vec![];
        for v in self.vars.iter().filter(|v| !v.gone.get()) {
            let word = match v.style {
                Style::Index => "index",
                Style::Loop => "loop",
                Style::World => "world",
                Style::Universe => "universe",
                Style::ULoop => "uloop",
                Style::String => "string",
                Style::Getenv => "getenv",
                Style::File => "file",
                Style::AtomFile => "atomfile",
                Style::Format => "format",
                Style::Equal => "equal",
                Style::Atom => "atom",
                Style::Vector => "vector",
                Style::Python => "python",
                Style::Internal => "internal",
                Style::Timer => "timer",
            };
            let def = match v.style {
                Style::Internal => crate::fmt::fmt_g(v.dvalue, 8),
                Style::Loop | Style::ULoop => {
                    let n = v.first + v.which.get() as i64;
                    format!(" {:0width$}", n, width = v.pad)
                }
                _ => v.data.iter().map(|d| format!(" {}", d)).collect(),
            };
            rows.push((v.name.clone(), word, def));
        }
        rows
    }

    /// Names in definition order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.vars
            .iter()
            .filter(|v| !v.gone.get())
            .map(|v| v.name.as_str())
    }

    /// `-var NAME V1 V2 ...`: an index variable created before the script runs.
    pub fn define_index(&mut self, name: &str, values: &[String]) -> Result<()> {
        let mut args = vec![name.to_string(), "index".to_string()];
        args.extend(values.iter().cloned());
        self.command(&args, &super::env::NoSim, &mut |_| {})
    }

    /// Set an internal-style variable (creating it if needed), as commands like
    /// `create_atoms ... var/set` and fix controller do.
    pub fn internal_set(&mut self, name: &str, value: f64) -> Result<()> {
        match self.find(name) {
            Some(i) if self.vars[i].style == Style::Internal => self.vars[i].dvalue = value,
            Some(_) => bail!("Cannot redefine variable as a different style"),
            None => {
                let mut v = Var::new(name, Style::Internal);
                v.dvalue = value;
                self.vars.push(v);
            }
        }
        Ok(())
    }

    /// Value of an internal-style variable.
    pub fn internal_value(&self, name: &str) -> Option<f64> {
        self.find(name)
            .filter(|&i| self.vars[i].style == Style::Internal)
            .map(|i| self.vars[i].dvalue)
    }

    /// The `variable` command. `args` are the words after `variable`; `echo` receives the
    /// substitution progress of the string style (only the caller knows the echo streams).
    pub fn command(
        &mut self,
        args: &[String],
        env: &dyn Env,
        echo: &mut dyn FnMut(&str),
    ) -> Result<()> {
        self.vars.retain(|v| !v.gone.get());
        if args.len() < 2 {
            bail!("Illegal variable command: missing argument(s)");
        }
        let name = args[0].as_str();
        let narg = args.len();
        if args[1] == "delete" {
            if narg != 2 {
                bail!(
                    "Illegal variable delete command: expected 2 arguments but found {}",
                    narg
                );
            }
            if let Some(i) = self.find(name) {
                self.vars.remove(i);
            }
            self.vec_values.borrow_mut().remove(name);
            return Ok(());
        }
        if !is_id(name) {
            bail!(
                "Variable name '{}' must have only letters, numbers, or underscores",
                name
            );
        }
        let existing = self.find(name);
        let style = match args[1].as_str() {
            "index" => Style::Index,
            "loop" => Style::Loop,
            "world" => Style::World,
            "universe" => Style::Universe,
            "uloop" => Style::ULoop,
            "string" => Style::String,
            "getenv" => Style::Getenv,
            "file" => Style::File,
            "atomfile" => Style::AtomFile,
            "format" => Style::Format,
            "equal" => Style::Equal,
            "atom" => Style::Atom,
            "vector" => Style::Vector,
            "python" => Style::Python,
            "internal" => Style::Internal,
            "timer" => Style::Timer,
            other => bail!("Unknown variable style: {}", other),
        };
        let nargs_exact = |n: usize| -> Result<()> {
            if narg != n {
                bail!(
                    "Illegal variable {} command: expected {} arguments but found {}",
                    args[1],
                    n,
                    narg
                );
            }
            Ok(())
        };
        let mut v = Var::new(name, style);
        match style {
            // Styles whose redefinition is silently ignored (§3).
            Style::Index
            | Style::World
            | Style::Universe
            | Style::Loop
            | Style::ULoop
            | Style::File
            | Style::AtomFile
            | Style::Format => {
                if existing.is_some() {
                    return Ok(());
                }
                match style {
                    Style::Index | Style::World | Style::Universe => {
                        if narg < 3 {
                            bail!("Illegal variable {} command: missing argument(s)", args[1]);
                        }
                        v.data = args[2..].to_vec();
                        if style == Style::World {
                            // one string per partition; each world takes its own
                            if v.data.len() != self.place.nworlds {
                                return Err(err!(
                                    "World variable count {} doesn't match # of partitions {}",
                                    v.data.len(),
                                    self.place.nworlds
                                )
                                .at_arg(narg - 1));
                            }
                            v.which.set(self.place.iworld);
                        }
                        if style == Style::Universe {
                            self.universe_start(&v)?;
                        }
                    }
                    Style::ULoop => {
                        if !(3..=4).contains(&narg) {
                            bail!(
                                "Illegal variable command: expected 3 or 4 arguments but found {}",
                                narg
                            );
                        }
                        if narg == 4 && args[3] != "pad" {
                            bail!("Invalid variable uloop argument: {}", args[3]);
                        }
                        let n = inumeric(&args[2])?;
                        v.first = 1;
                        v.last = n;
                        v.pad = if narg == 4 { n.to_string().len() } else { 0 };
                        self.universe_start(&v)?;
                    }
                    Style::Loop => {
                        let rest = &args[2..];
                        let pad = rest.last().is_some_and(|s| s == "pad");
                        let nums = if pad { &rest[..rest.len() - 1] } else { rest };
                        let (first, last) = match nums.len() {
                            1 => (1, inumeric(&nums[0])?),
                            2 => (inumeric(&nums[0])?, inumeric(&nums[1])?),
                            _ => bail!(
                                "Illegal variable {} command: wrong number of arguments",
                                args[1]
                            ),
                        };
                        if last <= 0 || first < 0 || first > last {
                            bail!(
                                "Illegal variable {} command: invalid range {} {}",
                                args[1],
                                first,
                                last
                            );
                        }
                        v.first = first;
                        v.last = last;
                        v.pad = if pad { last.to_string().len() } else { 0 };
                    }
                    Style::File => {
                        nargs_exact(3)?;
                        let text = std::fs::read_to_string(&args[2]).map_err(|e| {
                            err!(
                                "Cannot open file variable file {}: {}",
                                args[2],
                                super::reader::io_reason(&e)
                            )
                        })?;
                        v.data = text
                            .lines()
                            .filter_map(|l| {
                                super::words::strip_comment(l).split_whitespace().next()
                            })
                            .map(|s| s.to_string())
                            .collect();
                        if v.data.is_empty() {
                            bail!("File variable {} could not read value", name);
                        }
                    }
                    Style::AtomFile => {
                        bail!("Variable style atomfile is not supported by lmp-rs yet")
                    }
                    _ => {
                        nargs_exact(4)?;
                        if !cfmt::lammps_float_format_ok(&args[3]) {
                            bail!("Incorrect conversion in format string");
                        }
                        v.data = vec![args[2].clone(), args[3].clone()];
                    }
                }
            }
            // Styles that are replaced on every definition (§3).
            _ => {
                if let Some(i) = existing {
                    if self.vars[i].style != style {
                        bail!("Cannot redefine variable {} with a different style", name);
                    }
                }
                match style {
                    Style::String => {
                        nargs_exact(3)?;
                        v.data = vec![subst::substitute(&args[2], self, env, Some(echo))?];
                    }
                    Style::Equal | Style::Atom | Style::Vector => {
                        // LAMMPS joins the words of a formula given unquoted
                        if narg < 3 {
                            nargs_exact(3)?;
                        }
                        v.data = vec![args[2..].join(" ")];
                        if style == Style::Vector {
                            v.vec = vector_literal(&v.data[0])?;
                        }
                    }
                    Style::Getenv => {
                        nargs_exact(3)?;
                        v.data = vec![args[2].clone()];
                    }
                    Style::Internal => {
                        nargs_exact(3)?;
                        v.dvalue = numeric(&args[2])?;
                    }
                    Style::Timer => {
                        nargs_exact(2)?;
                        v.dvalue = self.start.elapsed().as_secs_f64();
                    }
                    _ => bail!("Python variables are not supported by lmp-rs"),
                }
            }
        }
        if matches!(style, Style::Universe | Style::ULoop) {
            let n = v.count();
            if self
                .vars
                .iter()
                .any(|o| matches!(o.style, Style::Universe | Style::ULoop) && o.count() != n)
            {
                bail!("All universe/uloop variables must have same # of values");
            }
        }
        match existing {
            Some(i) => self.vars[i] = v,
            None => self.vars.push(v),
        }
        Ok(())
    }

    /// A universe/uloop variable `v` is being defined: it needs at least one value per world,
    /// each world starts on its own value (world N on value N+1), and universe rank 0 starts
    /// the shared `next` counter (LAMMPS writes `tmp.lammps.variable` here).
    fn universe_start(&self, v: &Var) -> Result<()> {
        let n = match v.style {
            Style::ULoop => v.last,
            _ => v.data.len() as i64,
        };
        if n < self.place.nworlds as i64 {
            // LAMMPS marks the last word of the definition
            let last = if v.style == Style::ULoop {
                2
            } else {
                v.data.len() + 1
            };
            return Err(err!(
                "Universe/uloop variable count {} < # of partitions {}",
                n,
                self.place.nworlds
            )
            .at_arg(last));
        }
        v.which.set(self.place.iworld);
        crate::universe::counter_start(&self.place)
    }

    /// The `next` command. Returns `true` when a variable ran out (and was deleted), i.e. the
    /// next `jump` must be skipped.
    pub fn next(&mut self, names: &[String]) -> Result<bool> {
        self.vars.retain(|v| !v.gone.get());
        if names.is_empty() {
            bail!("Illegal next command: missing argument(s)");
        }
        let mut idx = Vec::new();
        for n in names {
            match self.find(n) {
                Some(i) => idx.push(i),
                None => bail!("Invalid variable '{}' in next command", n),
            }
        }
        let style = self.vars[idx[0]].style;
        for &i in &idx {
            let s = self.vars[i].style;
            let same = s == style
                || matches!(
                    (s, style),
                    (
                        Style::Universe | Style::ULoop,
                        Style::Universe | Style::ULoop
                    )
                );
            if !same {
                bail!("All variables in next command must have same style");
            }
        }
        match style {
            Style::Index | Style::Loop | Style::File | Style::Universe | Style::ULoop => {}
            _ => bail!("Invalid variable style with next command"),
        }
        if matches!(style, Style::Universe | Style::ULoop) {
            let all = self
                .vars
                .iter()
                .filter(|v| matches!(v.style, Style::Universe | Style::ULoop))
                .count();
            if all != idx.len() {
                return Err(crate::err_one!(
                    "Next command must list all universe and uloop variables"
                ));
            }
        }
        let mut exhausted = false;
        if matches!(style, Style::Universe | Style::ULoop) {
            // every listed variable jumps to the next value no world has taken yet
            let (next, line) =
                crate::universe::counter_next(&self.place, self.vars[idx[0]].which.get())?;
            self.increments.extend(line);
            for &i in &idx {
                let v = &mut self.vars[i];
                v.which.set(next);
                if next >= v.count() {
                    exhausted = true;
                }
            }
        } else {
            for &i in &idx {
                let v = &mut self.vars[i];
                v.which.set(v.which.get() + 1);
                if v.which.get() >= v.count() {
                    exhausted = true;
                }
            }
        }
        if exhausted {
            // Every listed variable is removed once any of them runs out.
            let mut names: Vec<String> = idx.iter().map(|&i| self.vars[i].name.clone()).collect();
            names.dedup();
            self.vars.retain(|v| !names.contains(&v.name));
        }
        Ok(exhausted)
    }

    /// The special function `next(name)` of a formula: the current value of a file-style
    /// variable as a number, then the variable moves on to its next value; at the end of its
    /// file the variable is deleted (LAMMPS 22 Jul 2025 crashes there; lmp-rs returns the last
    /// value and deletes the variable, as its `next` command does). `Err(msg)` carries
    /// LAMMPS's message; `Ok(None)`: no such variable.
    pub(crate) fn next_value(&self, name: &str) -> std::result::Result<Option<f64>, String> {
        let Some(i) = self.find(name) else {
            return Ok(None);
        };
        let v = &self.vars[i];
        match v.style {
            Style::File => {
                let value = formula::atof(&v.current_text());
                v.which.set(v.which.get() + 1);
                if v.which.get() >= v.count() {
                    v.gone.set(true);
                }
                Ok(Some(value))
            }
            Style::AtomFile => Err("Atomfile variable in equal-style variable formula".into()),
            _ => Err(format!(
                "Variable {}: Invalid variable style in special function next",
                name
            )),
        }
    }

    /// Text of `$name` / `${name}` (§2.3). `Ok(None)`: no such variable, or a style that
    /// cannot be substituted (atom) — the caller reports "Substitution for illegal variable".
    pub fn retrieve(&self, name: &str, env: &dyn Env) -> Result<Option<String>> {
        let Some(i) = self.find(name) else {
            return Ok(None);
        };
        let v = &self.vars[i];
        Ok(Some(match v.style {
            Style::Index
            | Style::Loop
            | Style::World
            | Style::Universe
            | Style::ULoop
            | Style::String
            | Style::File => v.current_text(),
            Style::Getenv => std::env::var(&v.data[0]).unwrap_or_default(),
            Style::Equal | Style::Internal | Style::Timer => {
                cfmt::g15(self.compute_equal(name, env)?)
            }
            Style::Format => {
                let x = self.compute_equal(&v.data[0], env)?;
                // LAMMPS formats into its VALUELENGTH (64-byte) buffer: 63 characters survive
                cfmt::snprintf1(64, &v.data[1], x)
            }
            Style::Vector => {
                // LAMMPS writes each value with {fmt}'s shortest round trip
                let vals = self.compute_vector(name, env)?;
                let parts: Vec<String> = vals.iter().map(|&x| crate::fmt::shortest(x)).collect();
                format!("[{}]", parts.join(","))
            }
            Style::Atom | Style::AtomFile | Style::Python => return Ok(None),
        }))
    }

    fn parsed(&self, text: &str) -> Rc<std::result::Result<Expr, ParseError>> {
        if let Some(e) = self.cache.borrow().get(text) {
            return e.clone();
        }
        let e = Rc::new(formula::parse_expr(text));
        self.cache.borrow_mut().insert(text.to_string(), e.clone());
        e
    }

    fn guarded<T>(&self, name: &str, f: impl FnOnce() -> Result<T>) -> Result<T> {
        if self.in_progress.borrow().iter().any(|n| n == name) {
            bail!("Variable {}: has a circular dependency", name);
        }
        self.in_progress.borrow_mut().push(name.to_string());
        let r = f();
        self.in_progress.borrow_mut().pop();
        r
    }

    /// Evaluate an equal-style formula text; `name` prefixes errors ("Variable NAME: ...").
    pub fn evaluate(&self, text: &str, name: Option<&str>, env: &dyn Env) -> Result<f64> {
        let ctx = Ctx {
            vars: self,
            env,
            name,
            vector: false,
        };
        match &*self.parsed(text) {
            Ok(e) => ctx.eval_equal(e),
            Err(ParseError(m)) => Err(ctx.fail(m)),
        }
    }

    /// Evaluate a vector-style formula text: element-wise over the global vectors it names.
    pub fn evaluate_vector(
        &self,
        text: &str,
        name: Option<&str>,
        env: &dyn Env,
    ) -> Result<Vec<f64>> {
        let ctx = Ctx {
            vars: self,
            env,
            name,
            vector: true,
        };
        match &*self.parsed(text) {
            Ok(e) => ctx.eval_vector(e),
            Err(ParseError(m)) => Err(ctx.fail(m)),
        }
    }

    /// Evaluate an atom-style formula text for all local atoms (0 where `mask` is false).
    pub fn evaluate_atom(
        &self,
        text: &str,
        name: Option<&str>,
        env: &dyn Env,
        mask: Option<&[bool]>,
    ) -> Result<Vec<f64>> {
        let ctx = Ctx {
            vars: self,
            env,
            name,
            vector: false,
        };
        match &*self.parsed(text) {
            Ok(e) => ctx.eval_atom(e, mask),
            Err(ParseError(m)) => Err(ctx.fail(m)),
        }
    }

    /// Numeric value of a variable used where an equal-style value is needed (`v_name` as a
    /// command argument, thermo, `${name}`): equal evaluates its formula, internal/timer give
    /// their value, list/string styles are read with `atof`.
    pub fn compute_equal(&self, name: &str, env: &dyn Env) -> Result<f64> {
        let Some(i) = self.find(name) else {
            bail!("Invalid variable name {}", name)
        };
        let v = &self.vars[i];
        match v.style {
            Style::Equal => self.guarded(name, || self.evaluate(&v.data[0], Some(name), env)),
            Style::Internal | Style::Timer => Ok(v.dvalue),
            Style::Format => self.guarded(name, || self.compute_equal(&v.data[0], env)),
            Style::Atom | Style::AtomFile | Style::Vector | Style::Python => {
                bail!("Variable {}: cannot be evaluated as equal-style", name)
            }
            _ => Ok(formula::atof(&v.current_text())),
        }
    }

    /// Atom-style variable values (per local atom; 0 outside `mask`).
    pub fn compute_atom(
        &self,
        name: &str,
        env: &dyn Env,
        mask: Option<&[bool]>,
    ) -> Result<Vec<f64>> {
        let Some(i) = self.find(name) else {
            bail!("Invalid variable name {}", name)
        };
        let v = &self.vars[i];
        if v.style != Style::Atom {
            bail!("Variable {} is not atom-style", name);
        }
        self.guarded(name, || {
            self.evaluate_atom(&v.data[0], Some(name), env, mask)
        })
    }

    /// Vector-style variable values: a `[a,b,...]` literal of formulas, or a scalar formula.
    pub fn compute_vector(&self, name: &str, env: &dyn Env) -> Result<Vec<f64>> {
        let Some(i) = self.find(name) else {
            bail!("Invalid variable name {}", name)
        };
        let v = &self.vars[i];
        if v.style != Style::Vector {
            bail!("Variable {} is not vector-style", name);
        }
        if let Some(c) = &v.vec {
            return Ok(c.clone());
        }
        let step = env.step_info().ntimestep;
        if let Some((s, vals)) = self.vec_values.borrow().get(name) {
            if *s == step {
                return Ok(vals.clone());
            }
        }
        let vals = self.guarded(name, || self.evaluate_vector(&v.data[0], Some(name), env))?;
        self.vec_values
            .borrow_mut()
            .insert(name.to_string(), (step, vals.clone()));
        Ok(vals)
    }

    /// One draw for random()/normal(): `None` for an invalid seed, `Some(Err)` when no generator
    /// is plugged in. Equal- and atom-style formulas each have their own generator, seeded once.
    pub(crate) fn random_draw(&self, atom: bool, seed: i32, gaussian: bool) -> Option<Result<f64>> {
        let slot = if atom {
            &self.rng_atom
        } else {
            &self.rng_equal
        };
        let mut s = slot.borrow_mut();
        if let RngSlot::Unset = *s {
            if seed <= 0 {
                return None;
            }
            match self.rng_factory {
                Some(f) => *s = RngSlot::Ready(f(seed)),
                None => {
                    return Some(Err(err!(
                        "random()/normal() in variable formula are not available yet"
                    )))
                }
            }
        }
        let RngSlot::Ready(r) = &mut *s else {
            unreachable!("slot was just filled")
        };
        Some(Ok(if gaussian { r.gaussian() } else { r.uniform() }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::env::NoSim;

    fn def(v: &mut Variables, line: &str) -> Result<()> {
        let args: Vec<String> = line.split_whitespace().map(|s| s.to_string()).collect();
        v.command(&args, &NoSim, &mut |_| {})
    }

    fn get(v: &Variables, n: &str) -> String {
        v.retrieve(n, &NoSim).unwrap().unwrap()
    }

    #[test]
    fn redefinition_rules() {
        let mut v = Variables::new();
        def(&mut v, "s string abc").unwrap();
        def(&mut v, "s string def").unwrap();
        def(&mut v, "eq equal 1+1").unwrap();
        def(&mut v, "eq equal 2+2").unwrap();
        def(&mut v, "ix index first").unwrap();
        def(&mut v, "ix index second").unwrap();
        assert_eq!(
            (get(&v, "s"), get(&v, "eq"), get(&v, "ix")),
            ("def".into(), "4".into(), "first".into())
        );
        assert!(def(&mut v, "s equal 1").is_err());
        def(&mut v, "s delete").unwrap();
        def(&mut v, "s equal 1/3").unwrap();
        assert_eq!(get(&v, "s"), "0.333333333333333");
        assert!(def(&mut v, "a-b index 1").is_err());
    }

    #[test]
    fn loops_and_next() {
        let mut v = Variables::new();
        def(&mut v, "j loop 8 10 pad").unwrap();
        assert_eq!(get(&v, "j"), "08");
        def(&mut v, "k loop 98 100 pad").unwrap();
        assert_eq!(get(&v, "k"), "098");
        def(&mut v, "i loop 2").unwrap();
        assert!(!v.next(&["i".into()]).unwrap());
        assert_eq!(get(&v, "i"), "2");
        assert!(v.next(&["i".into()]).unwrap());
        assert!(!v.exists("i"));
        // universe/uloop (they write the counter file in the working directory): see
        // tests/partition.rs
        def(&mut v, "e equal 1").unwrap();
        assert!(v.next(&["e".into()]).is_err());
        assert!(def(&mut v, "w world a b").is_err());
    }

    #[test]
    fn format_and_internal() {
        let mut v = Variables::new();
        def(&mut v, "x equal PI").unwrap();
        def(&mut v, "f format x %.4e").unwrap();
        assert_eq!(get(&v, "f"), "3.1416e+00");
        def(&mut v, "h format x %.70000f").unwrap();
        assert_eq!(get(&v, "h"), format!("{:.100}", std::f64::consts::PI)[..63]);
        assert_eq!(
            def(&mut v, "g format x %g").unwrap_err().msg,
            "Incorrect conversion in format string"
        );
        v.internal_set("n", 0.1).unwrap();
        assert_eq!(get(&v, "n"), "0.1");
        def(&mut v, "vv vector [1,2,3]").unwrap();
        assert_eq!(get(&v, "vv"), "[1,2,3]");
    }
}
