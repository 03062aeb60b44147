//! `thermo`, `thermo_style`, `thermo_modify`: the per-run table, laid out byte for byte as
//! LAMMPS does (spec formats.md §5.4–5.6).
use crate::arginfo::{self, Kind};
use crate::error::Result;
use crate::fmt::{self, CFormat};
use crate::lammps::Lammps;
use crate::{args, bail, err};
use std::cell::Cell;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    One,
    Multi,
    Yaml,
}

/// One thermo column.
#[derive(Debug, Clone)]
pub enum Item {
    Keyword(String),
    /// `c_ID`, `c_ID[i]`: a slot of `Thermo::slots` (which `thermo_modify temp|press` can
    /// point at another compute) and the vector index.
    Compute(usize, Option<usize>),
    Fix(String, Option<usize>),
    Var(String, Option<usize>),
    /// `f_ID[i][j]`: element of a fix's global array (1-based).
    FixArray(String, usize, usize),
}

/// `f_ID[i][j]` -> (ID, i, j); None for any other word.
pub fn parse_fix_array_ref(word: &str) -> Option<(String, usize, usize)> {
    let rest = word.strip_prefix("f_")?;
    let p = rest.find('[')?;
    let idx = rest[p..].strip_prefix('[')?.strip_suffix(']')?;
    let (i, j) = idx.split_once("][")?;
    let (i, j) = (i.parse().ok()?, j.parse().ok()?);
    (p > 0).then(|| (rest[..p].to_string(), i, j))
}

#[derive(Debug, Clone)]
pub struct Thermo {
    pub every: i64,
    pub style: String,
    pub items: Vec<Item>,
    pub names: Vec<String>,
    /// The thermo_style words of the columns and their default header names, for
    /// `thermo_modify colname`.
    pub words: Vec<String>,
    pub default_names: Vec<String>,
    pub line: LineStyle,
    pub norm: Option<bool>,
    pub lost: Lost,
    /// LAMMPS `lostbefore`: `lost warn` has warned once (reset by thermo_style).
    pub lostbefore: bool,
    pub flush: bool,
    pub format_line: Option<Vec<CFormat>>,
    pub format_int: Option<CFormat>,
    pub format_float: Option<CFormat>,
    pub format_col: Vec<(usize, CFormat)>,
    /// The user modified settings since the last thermo_style (for the LAMMPS warning).
    pub modified: bool,
    /// A `Volume` column added by `init` (LAMMPS `Thermo::init`: styles other than custom
    /// get one while the box can change, e.g. shrink-wrapped).
    pub auto_vol: bool,
    /// The computes of the table, as LAMMPS `Thermo` keeps them: (compute ID, vector?) with
    /// one slot per distinct pair, shared by the keywords and `c_ID` columns that name the
    /// same ID the same way (so `thermo_modify temp X` also redirects a `c_thermo_temp`
    /// column when the style uses the temperature).
    pub slots: Vec<(String, bool)>,
    /// Slots of the temperature (temp, ke, etotal), the pressure scalar (press) and tensor
    /// (pxx...), and the potential energy (pe, evdwl, epair, etotal...).
    pub temp_slot: Option<usize>,
    pub press_slot: Option<usize>,
    pub pressv_slot: Option<usize>,
    pub pe_slot: Option<usize>,
    /// The computes the keywords use, set at each run's init from the slots (LAMMPS
    /// `Thermo::init`; until then thermo keywords in variables are an error).
    pub init_temp: Option<String>,
    pub init_press: Option<String>,
    pub init_pe: Option<String>,
    /// The row being computed is the first of a run (LAMMPS `firstflag`): cpu keywords are 0.
    pub firstflag: Cell<bool>,
    /// State of the `tpcpu`/`spcpu` keywords: simulation time, step and cpu at their last use.
    pub last_time: Cell<f64>,
    pub last_tpcpu: Cell<f64>,
    pub last_step: Cell<i64>,
    pub last_spcpu: Cell<f64>,
    /// Process CPU seconds at the start of the current run (for the `% CPU use` line).
    pub cpu_at_start: Cell<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lost {
    Error,
    Warn,
    Ignore,
}

const INT_KEYWORDS: &[&str] = &[
    "step",
    "elapsed",
    "elaplong",
    "part",
    "atoms",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "nbuild",
    "ndanger",
];

pub fn header_name(kw: &str) -> String {
    let s = match kw {
        "step" => "Step",
        "elapsed" => "Elapsed",
        "elaplong" => "Elaplong",
        "dt" => "Dt",
        "time" => "Time",
        "cpu" => "CPU",
        "tpcpu" => "T/CPU",
        "spcpu" => "S/CPU",
        "cpuremain" => "CPULeft",
        "part" => "Part",
        "timeremain" => "TimeoutLeft",
        "atoms" => "Atoms",
        "temp" => "Temp",
        "press" => "Press",
        "pe" => "PotEng",
        "ke" => "KinEng",
        "etotal" => "TotEng",
        "evdwl" => "E_vdwl",
        "ecoul" => "E_coul",
        "epair" => "E_pair",
        "ebond" => "E_bond",
        "eangle" => "E_angle",
        "edihed" => "E_dihed",
        "eimp" => "E_impro",
        "emol" => "E_mol",
        "elong" => "E_long",
        "etail" => "E_tail",
        "enthalpy" => "Enthalpy",
        "ecouple" => "Ecouple",
        "econserve" => "Econserve",
        "vol" => "Volume",
        "density" => "Density",
        "lx" => "Lx",
        "ly" => "Ly",
        "lz" => "Lz",
        "xlo" => "Xlo",
        "xhi" => "Xhi",
        "ylo" => "Ylo",
        "yhi" => "Yhi",
        "zlo" => "Zlo",
        "zhi" => "Zhi",
        "xy" => "Xy",
        "xz" => "Xz",
        "yz" => "Yz",
        "xlat" => "Xlat",
        "ylat" => "Ylat",
        "zlat" => "Zlat",
        "bonds" => "Bonds",
        "angles" => "Angles",
        "dihedrals" => "Diheds",
        "impropers" => "Impros",
        "pxx" => "Pxx",
        "pyy" => "Pyy",
        "pzz" => "Pzz",
        "pxy" => "Pxy",
        "pxz" => "Pxz",
        "pyz" => "Pyz",
        "fmax" => "Fmax",
        "fnorm" => "Fnorm",
        "nbuild" => "Nbuild",
        "ndanger" => "Ndanger",
        "cella" => "Cella",
        "cellb" => "Cellb",
        "cellc" => "Cellc",
        "cellalpha" => "CellAlpha",
        "cellbeta" => "CellBeta",
        "cellgamma" => "CellGamma",
        _ => return String::new(),
    };
    s.to_string()
}

impl Default for Thermo {
    fn default() -> Self {
        let mut t = Thermo {
            every: 0,
            style: "one".into(),
            items: vec![],
            names: vec![],
            words: vec![],
            default_names: vec![],
            line: LineStyle::One,
            norm: None,
            lost: Lost::Error,
            lostbefore: false,
            flush: false,
            format_line: None,
            format_int: None,
            format_float: None,
            format_col: vec![],
            modified: false,
            auto_vol: false,
            slots: vec![],
            temp_slot: None,
            press_slot: None,
            pressv_slot: None,
            pe_slot: None,
            init_temp: None,
            init_press: None,
            init_pe: None,
            firstflag: Cell::new(false),
            last_time: Cell::new(0.0),
            last_tpcpu: Cell::new(0.0),
            last_step: Cell::new(0),
            last_spcpu: Cell::new(0.0),
            cpu_at_start: Cell::new(0.0),
        };
        t.set_style(&["one".to_string()]).expect("one style exists");
        t
    }
}

impl Thermo {
    pub fn set_style(&mut self, words: &[String]) -> Result<()> {
        let style = words.first().map(|s| s.as_str()).unwrap_or("");
        let kws: Vec<String> = match style {
            "one" => ["step", "temp", "epair", "emol", "etotal", "press"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            "multi" => [
                "etotal", "ke", "temp", "pe", "ebond", "eangle", "edihed", "eimp", "evdwl",
                "ecoul", "elong", "press",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            "yaml" => [
                "step", "temp", "ke", "pe", "ebond", "eangle", "edihed", "eimp", "evdwl", "ecoul",
                "elong", "press",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            "custom" => {
                if words.len() < 2 {
                    bail!("Illegal thermo_style custom command");
                }
                words[1..].to_vec()
            }
            _ => return Err(err!("Illegal thermo style {}", style).at_arg(0)),
        };
        let mut items = vec![];
        let mut names = vec![];
        let mut slots: Vec<(String, bool)> = vec![];
        let mut slot = |id: &str, vector: bool| -> usize {
            match slots.iter().position(|(i, v)| i == id && *v == vector) {
                Some(k) => k,
                None => {
                    slots.push((id.to_string(), vector));
                    slots.len() - 1
                }
            }
        };
        let (mut temp_slot, mut press_slot, mut pressv_slot, mut pe_slot) =
            (None, None, None, None);
        for kw in &kws {
            // the computes each keyword uses (LAMMPS Thermo::parse_fields)
            let kw_str = kw.as_str();
            if matches!(
                kw_str,
                "pe" | "evdwl"
                    | "ecoul"
                    | "epair"
                    | "ebond"
                    | "eangle"
                    | "edihed"
                    | "eimp"
                    | "emol"
                    | "elong"
                    | "etotal"
                    | "enthalpy"
                    | "econserve"
            ) {
                pe_slot = Some(slot("thermo_pe", false));
            }
            if matches!(kw_str, "temp" | "ke" | "etotal" | "enthalpy" | "econserve") {
                temp_slot = Some(slot("thermo_temp", false));
            }
            if matches!(kw_str, "press" | "enthalpy") {
                press_slot = Some(slot("thermo_press", false));
            }
            if matches!(kw_str, "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz") {
                pressv_slot = Some(slot("thermo_press", true));
            }
            if let Some((id, i, j)) = parse_fix_array_ref(kw) {
                items.push(Item::FixArray(id, i, j));
                names.push(kw.clone());
                continue;
            }
            if let Some((k, id, idx)) = arginfo::parse(kw) {
                items.push(match k {
                    Kind::Compute => Item::Compute(slot(&id, idx.is_some()), idx),
                    Kind::Fix => Item::Fix(id, idx),
                    _ => Item::Var(id, idx),
                });
                names.push(kw.clone());
            } else {
                let h = header_name(kw);
                if h.is_empty() {
                    bail!("Unknown keyword '{}' in thermo_style custom command", kw);
                }
                items.push(Item::Keyword(kw.clone()));
                names.push(h);
            }
        }
        self.slots = slots;
        self.temp_slot = temp_slot;
        self.press_slot = press_slot;
        self.pressv_slot = pressv_slot;
        self.pe_slot = pe_slot;
        self.init_temp = None;
        self.init_press = None;
        self.init_pe = None;
        self.style = style.to_string();
        self.auto_vol = false;
        self.items = items;
        self.default_names = names.clone();
        self.names = names;
        self.words = kws.clone();
        self.line = match style {
            "multi" => LineStyle::Multi,
            "yaml" => LineStyle::Yaml,
            _ => LineStyle::One,
        };
        self.format_line = None;
        self.format_int = None;
        self.format_float = None;
        self.format_col.clear();
        self.norm = None;
        self.flush = false;
        // a new Thermo in LAMMPS: lost atoms are an error again
        self.lost = Lost::Error;
        self.lostbefore = false;
        self.modified = false;
        Ok(())
    }

    /// LAMMPS `Thermo::init`: the `Volume` column of non-custom styles follows whether the
    /// box can change during the run.
    pub fn set_auto_vol(&mut self, box_change: bool) {
        let want = box_change && self.style != "custom";
        if want == self.auto_vol {
            return;
        }
        if want {
            self.items.push(Item::Keyword("vol".into()));
            self.names.push(header_name("vol"));
            self.default_names.push(header_name("vol"));
            self.words.push("vol".into());
        } else {
            self.items.pop();
            self.names.pop();
            self.default_names.pop();
            self.words.pop();
        }
        self.auto_vol = want;
    }

    /// `thermo_modify` settings of the table itself; returns the `temp` / `press` (keyword,
    /// compute ID) pairs, in order, which the caller resolves against the computes.
    pub fn modify(&mut self, words: &[String]) -> Result<Vec<(String, String)>> {
        let mut computes = vec![];
        let mut i = 0;
        if words.is_empty() {
            bail!("Illegal thermo_modify command");
        }
        while i < words.len() {
            let need = |k: usize| -> Result<&String> {
                words
                    .get(i + k)
                    .ok_or_else(|| err!("Illegal thermo_modify command: missing argument"))
            };
            match words[i].as_str() {
                "norm" => {
                    self.norm = Some(args::logical(need(1)?)?);
                    i += 2;
                }
                "flush" => {
                    self.flush = args::logical(need(1)?)?;
                    i += 2;
                }
                "lost" => {
                    self.lost = match need(1)?.as_str() {
                        "error" => Lost::Error,
                        "warn" => Lost::Warn,
                        "ignore" => Lost::Ignore,
                        w => {
                            return Err(
                                err!("Unknown thermo_modify lost argument: {}", w).at_arg(i + 1)
                            )
                        }
                    };
                    i += 2;
                }
                "lost/bond" | "warn" => {
                    need(1)?;
                    i += 2;
                }
                "temp" | "press" => {
                    computes.push((words[i].clone(), need(1)?.clone()));
                    i += 2;
                }
                "line" => {
                    self.line = match need(1)?.as_str() {
                        "one" => LineStyle::One,
                        "multi" => LineStyle::Multi,
                        "yaml" => LineStyle::Yaml,
                        w => {
                            return Err(
                                err!("Unknown thermo_modify line argument: {}", w).at_arg(i + 1)
                            )
                        }
                    };
                    i += 2;
                }
                "format" => {
                    let what = need(1)?.clone();
                    if what == "none" {
                        self.format_line = None;
                        self.format_int = None;
                        self.format_float = None;
                        self.format_col.clear();
                        i += 2;
                        continue;
                    }
                    let f = need(2)?.clone();
                    match what.as_str() {
                        "line" => {
                            self.format_line =
                                Some(CFormat::split_line(&f).map_err(|e| err!("{}", e))?)
                        }
                        "int" => {
                            let cf = CFormat::parse(&f).map_err(|e| err!("{}", e))?;
                            if !cf.is_int() {
                                return Err(err!(
                                    "Thermo_modify int format does not contain a d conversion character"
                                )
                                .at_arg(i + 2));
                            }
                            self.format_int = Some(cf)
                        }
                        "float" => {
                            self.format_float = Some(CFormat::parse(&f).map_err(|e| err!("{}", e))?)
                        }
                        n => {
                            let col = args::inumeric(n)?;
                            if col < 1 || col as usize > self.items.len() {
                                return Err(err!("Invalid thermo_modify format argument: {}", n)
                                    .at_arg(i + 1));
                            }
                            let cf = CFormat::parse(&f).map_err(|e| err!("{}", e))?;
                            self.format_col.retain(|(c, _)| *c != col as usize);
                            self.format_col.push((col as usize, cf));
                        }
                    }
                    i += 3;
                }
                "colname" => {
                    // `colname default`, or `colname KEYWORD|N name` (N counts from 1, negative
                    // from the end), as LAMMPS's Thermo::modify_params
                    let what = need(1)?.clone();
                    if what == "default" {
                        self.names = self.default_names.clone();
                        i += 2;
                        continue;
                    }
                    let name = need(2)?.clone();
                    let n = self.words.len() as i64;
                    let col = match what.parse::<i64>() {
                        Ok(k) if k >= 1 && k <= n => Some((k - 1) as usize),
                        Ok(k) if k < 0 && -k <= n => Some((n + k) as usize),
                        Ok(_) => None,
                        Err(_) => self.words.iter().position(|w| *w == what),
                    };
                    let Some(col) = col else {
                        bail!("Invalid thermo_modify colname argument: {}", what);
                    };
                    self.names[col] = name;
                    i += 3;
                }
                w => return Err(err!("Unknown thermo_modify keyword: {}", w).at_arg(i)),
            }
        }
        self.modified = true;
        Ok(computes)
    }

    pub fn is_int_item(&self, k: usize) -> bool {
        matches!(&self.items[k], Item::Keyword(kw) if INT_KEYWORDS.contains(&kw.as_str()))
    }
}

/// A value of one column.
#[derive(Debug, Clone, Copy)]
pub enum Val {
    I(i64),
    F(f64),
}

pub fn header(lmp: &mut Lammps) {
    let t = &lmp.output.thermo;
    let mut s = String::new();
    match t.line {
        LineStyle::One => {
            for (k, name) in t.names.iter().enumerate() {
                if k > 0 {
                    s.push(' ');
                }
                let w = if t.is_int_item(k) { 11 } else { 14 };
                s.push_str(&fmt::center(name, w));
            }
            s.push('\n');
        }
        LineStyle::Multi => return,
        LineStyle::Yaml => {
            s.push_str("---\nkeywords: [");
            for n in &t.names {
                s.push_str(&format!("'{}', ", n));
            }
            s.push_str("]\ndata:\n");
        }
    }
    lmp.console.print(&s);
}

pub fn row(lmp: &mut Lammps, vals: &[Val], cpu: f64) {
    let t = &lmp.output.thermo;
    let mut s = String::new();
    match t.line {
        LineStyle::One => {
            // per column: `format N` > `format int|float` > `format line` > the default
            // (`{:10d} ` for ints, `% -14.8g` for floats); fields joined by one blank
            for (k, v) in vals.iter().enumerate() {
                let col = t
                    .format_col
                    .iter()
                    .find(|(c, _)| *c == k + 1)
                    .map(|(_, f)| f);
                let line = t.format_line.as_ref().and_then(|l| l.get(k));
                let typed = match v {
                    Val::I(_) => t.format_int.as_ref(),
                    Val::F(_) => t.format_float.as_ref(),
                };
                let f = col.or(typed).or(line);
                if k > 0 {
                    s.push(' ');
                }
                match (f, v) {
                    (Some(f), Val::I(n)) => f.write_i64(&mut s, *n),
                    (Some(f), Val::F(x)) => f.write_f64(&mut s, *x),
                    (None, Val::I(n)) => fmt::write_thermo_int(&mut s, *n),
                    (None, Val::F(x)) => fmt::write_thermo_float(&mut s, *x),
                }
            }
            s.push('\n');
        }
        LineStyle::Multi => {
            s.push_str(&format!(
                "------------ Step {:>14} ----- CPU = {} (sec) -------------",
                lmp.update.ntimestep,
                fmt::sprintf("%12.7g", &[fmt::CArg::Float(cpu)]).unwrap_or_default()
            ));
            s.push('\n');
            let n = vals.len();
            for (k, v) in vals.iter().enumerate() {
                s.push_str(&format!("{:<8} = ", t.names[k]));
                match v {
                    Val::I(i) => s.push_str(&fmt::thermo_multi_int(*i)),
                    Val::F(x) => s.push_str(&fmt::thermo_multi_float(*x)),
                }
                if k + 1 == n {
                    s.push('\n');
                } else if (k + 1) % 3 == 0 {
                    s.push_str(" \n");
                } else {
                    s.push(' ');
                }
            }
        }
        LineStyle::Yaml => {
            s.push_str("  - [");
            for v in vals {
                match v {
                    Val::I(i) => s.push_str(&i.to_string()),
                    Val::F(x) => fmt::write_g(&mut s, *x, 15),
                }
                s.push_str(", ");
            }
            s.push_str("]\n");
        }
    }
    lmp.console.print(&s);
    if lmp.output.thermo.flush {
        lmp.console.flush();
    }
}

/// Seconds of the current run so far as the thermo `cpu` keyword reports them (LAMMPS's
/// `Timer::TOTAL`): 0 on the first row of a run.
pub fn elapsed(lmp: &Lammps) -> f64 {
    if lmp.output.thermo.firstflag.get() {
        return 0.0;
    }
    lmp.output
        .run_start
        .map(|t| t.elapsed().as_secs_f64())
        .unwrap_or(0.0)
}

/// The `cpu`, `tpcpu`, `spcpu` and `cpuremain` keywords, with LAMMPS's bookkeeping: rates are
/// taken since the previous evaluation and are 0 on the first row of a run.
pub fn cpu_keyword(lmp: &Lammps, kw: &str) -> f64 {
    let t = &lmp.output.thermo;
    let u = &lmp.update;
    let first = t.firstflag.get();
    let cpu = elapsed(lmp);
    match kw {
        "cpu" => cpu,
        "tpcpu" => {
            let new_time = u.time();
            let v = if first {
                0.0
            } else {
                let dc = cpu - t.last_tpcpu.get();
                let dt = new_time - t.last_time.get();
                if dt > 0.0 && dc > 0.0 {
                    dt / dc
                } else {
                    0.0
                }
            };
            t.last_time.set(new_time);
            t.last_tpcpu.set(cpu);
            v
        }
        "spcpu" => {
            let new_step = u.ntimestep;
            let v = if first {
                0.0
            } else {
                let dc = cpu - t.last_spcpu.get();
                let ds = (new_step - t.last_step.get()) as f64;
                if ds > 0.0 && dc > 0.0 {
                    ds / dc
                } else {
                    0.0
                }
            };
            t.last_step.set(new_step);
            t.last_spcpu.set(cpu);
            v
        }
        "cpuremain" => {
            let done = u.ntimestep - u.firststep;
            if first || done <= 0 {
                0.0
            } else {
                cpu * (u.laststep - u.ntimestep) as f64 / done as f64
            }
        }
        _ => 0.0,
    }
}

/// CPU seconds this process has used (Linux `/proc/self/schedstat`, nanoseconds; else the
/// coarser `/proc/self/stat` ticks). NaN where neither is readable.
pub fn process_cpu_seconds() -> f64 {
    if let Ok(s) = std::fs::read_to_string("/proc/self/schedstat") {
        if let Some(ns) = s
            .split_whitespace()
            .next()
            .and_then(|w| w.parse::<f64>().ok())
        {
            return ns * 1e-9;
        }
    }
    if let Ok(s) = std::fs::read_to_string("/proc/self/stat") {
        // fields after the parenthesised command name; utime and stime are 14th and 15th
        if let Some(p) = s.rfind(')') {
            let f: Vec<&str> = s[p + 1..].split_whitespace().collect();
            if f.len() > 13 {
                let ut: f64 = f[11].parse().unwrap_or(0.0);
                let st: f64 = f[12].parse().unwrap_or(0.0);
                return (ut + st) / 100.0;
            }
        }
    }
    f64::NAN
}

/// `thermo_style custom`: the computes, fixes and variables named by `c_`, `f_`, `v_` columns
/// must exist when the command is given (LAMMPS checks them in the Thermo constructor).
/// `words` are the thermo_style arguments; errors point at the offending one.
pub fn check_refs(lmp: &Lammps, words: &[String]) -> Result<()> {
    if words.first().map(|s| s.as_str()) != Some("custom") {
        return Ok(());
    }
    for (k, w) in words.iter().enumerate().skip(1) {
        if let Some((id, _, _)) = parse_fix_array_ref(w) {
            let Some(f) = lmp.modify.find_fix(&id) else {
                return Err(err!("Could not find thermo custom fix ID: {}", id).at_arg(k));
            };
            let f = lmp.modify.fixes[f].clone();
            let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
            if b.array_size().is_none() {
                return Err(err!("Thermo custom fix {} does not compute an array", id).at_arg(k));
            }
            continue;
        }
        match arginfo::parse(w) {
            Some((Kind::Compute, id, idx)) => {
                let Some(c) = lmp.modify.find_compute(&id) else {
                    return Err(err!("Could not find thermo custom compute ID: {}", id).at_arg(k));
                };
                let c = &lmp.modify.computes[c];
                if idx.is_none() && c.scalar(lmp).is_none() {
                    return Err(
                        err!("Thermo custom compute {} does not compute a scalar", id).at_arg(k),
                    );
                }
                if idx.is_some() && c.vector(lmp).is_none() {
                    return Err(
                        err!("Thermo custom compute {} does not compute a vector", id).at_arg(k),
                    );
                }
            }
            Some((Kind::Fix, id, idx)) => {
                let Some(f) = lmp.modify.find_fix(&id) else {
                    return Err(err!("Could not find thermo custom fix ID: {}", id).at_arg(k));
                };
                let f = lmp.modify.fixes[f].clone();
                let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
                if idx.is_none() && b.scalar(lmp).is_none() {
                    return Err(
                        err!("Thermo custom fix {} does not compute a scalar", id).at_arg(k)
                    );
                }
                if idx.is_some() && b.vector_len() == 0 {
                    return Err(
                        err!("Thermo custom fix {} does not compute a vector", id).at_arg(k)
                    );
                }
            }
            Some((_, name, idx)) => {
                use crate::input::variable::Style as VS;
                let Some(style) = lmp.vars.style_of(&name) else {
                    return Err(
                        err!("Could not find thermo custom variable name: {}", name).at_arg(k)
                    );
                };
                if idx.is_none() && style == VS::Vector {
                    return Err(err!(
                        "Thermo custom variable {} is not an equal-style variable",
                        name
                    )
                    .at_arg(k));
                }
                if idx.is_some() && style != VS::Vector {
                    return Err(err!(
                        "Thermo custom variable {} is not a vector-style variable",
                        name
                    )
                    .at_arg(k));
                }
            }
            None => {
                if header_name(w).is_empty() {
                    return Err(
                        err!("Unknown keyword '{}' in thermo_style custom command", w).at_arg(k),
                    );
                }
            }
        }
    }
    Ok(())
}
