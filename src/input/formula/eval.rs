//! Evaluating a parsed formula (LAMMPS `Variable::evaluate`): the context of references,
//! vector and per-atom trees, special functions, reductions; in LAMMPS's order of arithmetic.
use crate::error::{LmpError, Result};
use crate::input::env::{Env, GroupFn, Provider, Provides};
use crate::input::formula::atof;
use crate::input::formula::parse_expr;
use crate::input::formula::BinOp;
use crate::input::formula::Expr;
use crate::input::formula::Index;
use crate::input::formula::MathFn;
use crate::input::formula::RefKind;
use crate::input::variable::{Style, Variables};
use crate::{bail, err, err_one};
use std::rc::Rc;

// ------------------------------------------------------------------------------------------
// Evaluation

/// A per-atom tree for atom-style evaluation: leaves resolved once, then evaluated per atom.
#[derive(Debug, Clone)]
enum ATree {
    S(f64),
    V(Rc<Vec<f64>>),
    Neg(Box<ATree>),
    Not(Box<ATree>),
    Chain(Box<ATree>, Vec<(BinOp, ATree)>),
    Math(MathFn, Vec<ATree>),
}

/// Evaluation context: who is evaluating (for "Variable NAME: " prefixes) and what world.
pub struct Ctx<'a> {
    pub vars: &'a Variables,
    pub env: &'a dyn Env,
    pub name: Option<&'a str>,
    /// A vector-style formula: `ATree::V` leaves are global vectors, combined element-wise.
    pub vector: bool,
}

impl Ctx<'_> {
    fn msg(&self, m: &str) -> String {
        match self.name {
            Some(n) => format!("Variable {}: {}", n, m),
            None => m.to_string(),
        }
    }
    /// `error->all` flavour (syntax and lookup errors).
    pub fn fail(&self, m: &str) -> LmpError {
        err!("{}", self.msg(m))
    }
    /// `error->one` flavour (math errors on evaluation).
    pub fn fail_one(&self, m: &str) -> LmpError {
        err_one!("{}", self.msg(m))
    }

    fn index(&self, ix: &Index) -> Result<i64> {
        match ix {
            Index::Num(n) => Ok(*n),
            Index::Var(v) => {
                let x = self.vars.compute_equal(v, self.env)?;
                let n = x as i64;
                if n < 1 {
                    return Err(self.fail("Index between variable brackets must be positive"));
                }
                Ok(n)
            }
        }
    }

    fn provides(&self, kind: RefKind, id: &str) -> Result<(Provider, Provides)> {
        let p = if kind == RefKind::Compute {
            Provider::Compute
        } else {
            Provider::Fix
        };
        match self.env.provides(p, id) {
            Some(x) => Ok((p, x)),
            None => Err(self.fail(&format!(
                "Invalid {} ID '{}' in variable formula",
                p.word(),
                id
            ))),
        }
    }

    fn atom_of(&self, id: i64, vec: &[f64]) -> Result<f64> {
        Ok(match self.env.atom_index(id)? {
            Some(k) => vec.get(k).copied().unwrap_or(0.0),
            None => 0.0,
        })
    }

    /// Equal-style value of a whole formula.
    pub fn eval_equal(&self, e: &Expr) -> Result<f64> {
        match self.resolve(e, false)? {
            ATree::S(x) => Ok(x),
            t => self.eval_at(&t, 0),
        }
    }

    /// Vector-style values: every vector leaf must have the same length, and there must be one.
    pub fn eval_vector(&self, e: &Expr) -> Result<Vec<f64>> {
        let t = self.resolve(e, false)?;
        let n = match vector_len(&t) {
            Some(Some(n)) => n,
            None => return Err(self.fail("Vector-style variable has zero length")),
            Some(None) => return Err(self.fail("Inconsistent lengths in vector-style variable")),
        };
        if n == 0 {
            return Err(self.fail("Vector-style variable has zero length"));
        }
        // element-wise evaluation errors carry no variable name (LAMMPS's eval_tree)
        let plain = Ctx {
            vars: self.vars,
            env: self.env,
            name: None,
            vector: true,
        };
        (0..n).map(|i| plain.eval_at(&t, i)).collect()
    }

    /// Atom-style values for every local atom; atoms where `mask` is false get 0 and are not
    /// evaluated (so a divide by zero there is no error, as in LAMMPS).
    pub fn eval_atom(&self, e: &Expr, mask: Option<&[bool]>) -> Result<Vec<f64>> {
        let t = self.resolve(e, true)?;
        let n = self.env.nlocal();
        let mut out = vec![0.0; n];
        for (i, o) in out.iter_mut().enumerate() {
            if mask.is_none_or(|m| m.get(i).copied().unwrap_or(false)) {
                *o = self.eval_at(&t, i)?;
            }
        }
        Ok(out)
    }

    fn eval_at(&self, t: &ATree, i: usize) -> Result<f64> {
        Ok(match t {
            ATree::S(x) => *x,
            ATree::V(v) => v.get(i).copied().unwrap_or(0.0),
            ATree::Neg(a) => -self.eval_at(a, i)?,
            ATree::Not(a) => not(self.eval_at(a, i)?),
            ATree::Chain(first, ops) => {
                let mut x = self.eval_at(first, i)?;
                for (op, b) in ops {
                    let y = self.eval_at(b, i)?;
                    x = self.binop(*op, x, y)?;
                }
                x
            }
            ATree::Math(f, args) => {
                let v = args
                    .iter()
                    .map(|a| self.eval_at(a, i))
                    .collect::<Result<Vec<_>>>()?;
                self.math(*f, &v, true)?
            }
        })
    }

    /// Resolve leaves; fold scalar subtrees (except random draws in atom style).
    fn resolve(&self, e: &Expr, atom: bool) -> Result<ATree> {
        Ok(match e {
            Expr::Num(x) => ATree::S(*x),
            Expr::Neg(a) => match self.resolve(a, atom)? {
                ATree::S(x) => ATree::S(-x),
                t => ATree::Neg(Box::new(t)),
            },
            Expr::Not(a) => match self.resolve(a, atom)? {
                ATree::S(x) => ATree::S(not(x)),
                t => ATree::Not(Box::new(t)),
            },
            Expr::Chain(first, ops) => {
                // as nested binary nodes would: fold while the left value is a scalar
                let mut acc = self.resolve(first, atom)?;
                let mut rest = Vec::new();
                for (op, b) in ops {
                    let y = self.resolve(b, atom)?;
                    match (&acc, y) {
                        (ATree::S(x), ATree::S(y)) if rest.is_empty() => {
                            acc = ATree::S(self.binop(*op, *x, y)?)
                        }
                        (_, y) => rest.push((*op, y)),
                    }
                }
                if rest.is_empty() {
                    acc
                } else {
                    ATree::Chain(Box::new(acc), rest)
                }
            }
            Expr::Math(f, args) => {
                let ts = args
                    .iter()
                    .map(|a| self.resolve(a, atom))
                    .collect::<Result<Vec<_>>>()?;
                let random = matches!(f, MathFn::Random | MathFn::Normal);
                if ts.iter().all(|t| matches!(t, ATree::S(_))) && !(atom && random) {
                    let v: Vec<f64> = ts
                        .iter()
                        .map(|t| if let ATree::S(x) = t { *x } else { 0.0 })
                        .collect();
                    ATree::S(self.math(*f, &v, atom)?)
                } else {
                    ATree::Math(*f, ts)
                }
            }
            Expr::Group(g, args) => ATree::S(self.group(*g, args)?),
            Expr::Special(name, args) => self.special(name, args, atom)?,
            Expr::Word(w) => {
                if self.env.is_atom_vector(w) && self.vector {
                    // LAMMPS's vector-style evaluation gives a bare atom vector no length
                    // and the value 0
                    ATree::S(0.0)
                } else if self.env.is_atom_vector(w) {
                    if !atom {
                        return Err(self.fail("Atom vector in equal-style variable formula"));
                    }
                    if !self.env.atom_vector_allocated(w) {
                        return Err(err_one!(
                            "Variable uses atom property '{}' that isn't allocated",
                            w
                        ));
                    }
                    ATree::V(Rc::new(self.env.atom_vector(w)?))
                } else {
                    if !self.env.step_info().box_exists {
                        return Err(
                            self.fail("Variable evaluation before simulation box is defined")
                        );
                    }
                    match self.env.thermo_keyword(w) {
                        Some(r) => ATree::S(r?),
                        None => {
                            return Err(self.fail(&format!(
                                "Invalid thermo keyword '{}' in variable formula",
                                w
                            )))
                        }
                    }
                }
            }
            Expr::AtomVal(name, ix) => {
                if !self.env.is_atom_vector(name)
                    && !name.starts_with("i_")
                    && !name.starts_with("d_")
                {
                    return Err(self.fail(&format!(
                        "Invalid atom vector '{}' in variable formula",
                        name
                    )));
                }
                let id = self.index(ix)?;
                self.env.atom_index(id)?;
                if !self.env.atom_vector_allocated(name) {
                    return Err(err_one!("Variable uses atom property that isn't allocated"));
                }
                let vec = self.env.atom_vector(name)?;
                ATree::S(self.atom_of(id, &vec)?)
            }
            Expr::Ref {
                kind: RefKind::Var,
                id,
                idx,
                ..
            } => self.var_ref(id, idx, atom)?,
            Expr::Ref {
                kind,
                upper,
                id,
                idx,
            } => self.provider_ref(*kind, *upper, id, idx, atom)?,
        })
    }

    fn var_ref(&self, name: &str, idx: &[Index], atom: bool) -> Result<ATree> {
        let Some(style) = self.vars.style_of(name) else {
            // LAMMPS names no variable here
            bail!("Invalid variable reference v_{} in variable formula", name);
        };
        match (style, idx.len()) {
            (Style::Internal, 0) => Ok(ATree::S(self.vars.internal_value(name).unwrap_or(0.0))),
            (Style::Atom | Style::AtomFile, 0) => {
                if self.vector {
                    bail!(
                        "Variable {}: Atom-style variable in vector-style variable formula",
                        name
                    );
                }
                if !atom {
                    bail!(
                        "Variable {}: Atom-style variable in equal-style variable formula",
                        name
                    );
                }
                Ok(ATree::V(Rc::new(
                    self.vars.compute_atom(name, self.env, None)?,
                )))
            }
            (Style::Atom | Style::AtomFile, 1) => {
                let id = self.index(&idx[0])?;
                let v = self.vars.compute_atom(name, self.env, None)?;
                Ok(ATree::S(self.atom_of(id, &v)?))
            }
            (Style::Vector, 0) => {
                if self.vector {
                    return Ok(ATree::V(Rc::new(self.vars.compute_vector(name, self.env)?)));
                }
                bail!(
                    "Variable {}: Vector-style variable in {}-style variable formula",
                    name,
                    if atom { "atom" } else { "equal" }
                )
            }
            (Style::Vector, 1) => {
                let i = self.index(&idx[0])? as usize;
                let v = self.vars.compute_vector(name, self.env)?;
                match v.get(i.wrapping_sub(1)) {
                    Some(x) => Ok(ATree::S(*x)),
                    None => bail!(
                        "Variable {}: Invalid index into vector-style variable",
                        name
                    ),
                }
            }
            (_, 0) => {
                // LAMMPS reads the text form back with atof(): the %.15g round trip of §2.4.
                // the text must be a number (utils::is_double), else LAMMPS stops naming the
                // referenced variable; an equal-style inf or nan stops there too
                match self.vars.retrieve(name, self.env)? {
                    Some(s) if crate::args::is_float_syntax(&s) => Ok(ATree::S(atof(&s))),
                    Some(_) => bail!(
                        "Variable {}: Non-numeric variable value in variable formula",
                        name
                    ),
                    None => Err(self.fail("Invalid variable evaluation in variable formula")),
                }
            }
            _ => Err(self.fail("Mismatched variable in variable formula")),
        }
    }

    /// LAMMPS reports an uninitialised compute with the evaluated variable's name.
    fn provider_ref(
        &self,
        kind: RefKind,
        upper: bool,
        id: &str,
        idx: &[Index],
        atom: bool,
    ) -> Result<ATree> {
        self.provider_ref_inner(kind, upper, id, idx, atom)
            .map_err(|e| {
                const NOINIT: &str =
                    "Variable formula compute cannot be invoked before initialization by a run";
                if e.msg == NOINIT {
                    self.fail(NOINIT)
                } else {
                    e
                }
            })
    }

    fn provider_ref_inner(
        &self,
        kind: RefKind,
        upper: bool,
        id: &str,
        idx: &[Index],
        atom: bool,
    ) -> Result<ATree> {
        let (p, pr) = self.provides(kind, id)?;
        let w = p.word();
        let ix: Vec<i64> = idx.iter().map(|i| self.index(i)).collect::<Result<_>>()?;
        if upper {
            // C_ID[I] / C_ID[I][J]: per-atom value of atom I.
            let col = match (pr.peratom, ix.len()) {
                (Some(0), 1) => None,
                (Some(n), 2) if n > 0 => {
                    if ix[1] as usize > n {
                        return Err(self.fail(&format!(
                            "Variable formula {} array is accessed out-of-range",
                            w
                        )));
                    }
                    Some(ix[1] as usize)
                }
                _ => return Err(self.fail(&format!("Mismatched {} in variable formula", w))),
            };
            let v = self.env.peratom(p, id, col)?;
            return Ok(ATree::S(self.atom_of(ix[0], &v)?));
        }
        if self.vector && ix.len() < 2 {
            // vector style: c_ID / f_ID is a global vector, c_ID[j] / f_ID[j] an array column
            let col = match (ix.len(), pr.vector, pr.array) {
                (0, Some(n), _) => {
                    if n == 0 {
                        return Err(
                            self.fail(&format!("Variable formula {} vector is zero length", w))
                        );
                    }
                    None
                }
                (1, _, Some((_, c))) => {
                    if ix[0] as usize > c {
                        return Err(self.fail(&format!(
                            "Variable formula {} array is accessed out-of-range",
                            w
                        )));
                    }
                    Some(ix[0] as usize)
                }
                _ => return Err(self.fail(&format!("Mismatched {} in variable formula", w))),
            };
            return Ok(ATree::V(Rc::new(self.env.global_vector(p, id, col)?)));
        }
        match ix.len() {
            0 => {
                if pr.scalar {
                    Ok(ATree::S(self.env.scalar(p, id)?))
                } else if pr.peratom == Some(0) {
                    if !atom {
                        return Err(
                            self.fail(&format!("Per-atom {} in equal-style variable formula", w))
                        );
                    }
                    Ok(ATree::V(Rc::new(self.env.peratom(p, id, None)?)))
                } else {
                    Err(self.fail(&format!("Mismatched {} in variable formula", w)))
                }
            }
            1 => {
                let i = ix[0] as usize;
                if let Some(n) = pr.vector {
                    if i > n {
                        return Err(self.fail(&format!(
                            "Variable formula {} vector is accessed out-of-range",
                            w
                        )));
                    }
                    Ok(ATree::S(self.env.vector_element(p, id, i)?))
                } else if let Some(nc) = pr.peratom.filter(|&n| n > 0) {
                    if !atom {
                        return Err(
                            self.fail(&format!("Per-atom {} in equal-style variable formula", w))
                        );
                    }
                    if i > nc {
                        return Err(self.fail(&format!(
                            "Variable formula {} array is accessed out-of-range",
                            w
                        )));
                    }
                    Ok(ATree::V(Rc::new(self.env.peratom(p, id, Some(i))?)))
                } else {
                    Err(self.fail(&format!("Mismatched {} in variable formula", w)))
                }
            }
            _ => match pr.array {
                Some((r, c)) => {
                    let (i, j) = (ix[0] as usize, ix[1] as usize);
                    if i > r || j > c {
                        return Err(self.fail(&format!(
                            "Variable formula {} array is accessed out-of-range",
                            w
                        )));
                    }
                    // the engine's currency error carries the variable name, as LAMMPS's
                    let v = self.env.array_element(p, id, i, j).map_err(|e| {
                        if e.msg == crate::input::env::FIX_NOT_CURRENT {
                            self.fail(&e.msg)
                        } else {
                            e
                        }
                    })?;
                    Ok(ATree::S(v))
                }
                None => Err(self.fail(&format!("Mismatched {} in variable formula", w))),
            },
        }
    }

    fn group(&self, g: GroupFn, args: &[String]) -> Result<f64> {
        use GroupFn::*;
        let name = format!("{:?}", g).to_lowercase();
        let bad = || self.fail(&format!("Invalid {}() function in variable formula", name));
        if args.is_empty() || args[0].is_empty() {
            return Err(bad());
        }
        let (arg, region) = match g {
            Count | Mass | Charge | Gyration | Ke => match args.len() {
                1 => (None, None),
                2 => (None, Some(args[1].as_str())),
                _ => return Err(bad()),
            },
            _ => {
                let ok: &[&str] = match g {
                    Bound => &["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"],
                    Inertia => &["xx", "yy", "zz", "xy", "yz", "xz"],
                    _ => &["x", "y", "z"],
                };
                if !(2..=3).contains(&args.len()) || !ok.contains(&args[1].as_str()) {
                    return Err(bad());
                }
                (Some(args[1].as_str()), args.get(2).map(|s| s.as_str()))
            }
        };
        self.env.group_function(g, &args[0], arg, region)
    }

    fn special(&self, name: &str, args: &[String], atom: bool) -> Result<ATree> {
        let bad = || err!("Invalid special function in variable formula");
        let narg = |n: usize| if args.len() == n { Ok(()) } else { Err(bad()) };
        let b = |x: bool| ATree::S(if x { 1.0 } else { 0.0 });
        match name {
            "sum" | "min" | "max" | "ave" | "trap" | "slope" => {
                narg(1)?;
                let v = self.global_vector_arg(&args[0])?;
                Ok(ATree::S(reduce(name, &v)))
            }
            "sort" | "rsort" => {
                if !self.vector {
                    return Err(self.fail("Invalid syntax in variable formula"));
                }
                narg(1)?;
                let mut v = self.global_vector_arg(&args[0])?;
                // NaN-free data: a total order as qsort with a < / > comparison gives
                if name == "sort" {
                    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
                } else {
                    v.sort_by(|a, b| b.partial_cmp(a).unwrap_or(std::cmp::Ordering::Equal));
                }
                Ok(ATree::V(Rc::new(v)))
            }
            "gmask" | "rmask" | "grmask" => {
                narg(if name == "grmask" { 2 } else { 1 })?;
                if !atom {
                    let cap = format!("{}{}", name[..1].to_uppercase(), &name[1..]);
                    return Err(
                        self.fail(&format!("{} function in equal-style variable formula", cap))
                    );
                }
                let m = match name {
                    "gmask" => self.env.group_mask(&args[0])?,
                    "rmask" => self.env.region_mask(&args[0])?,
                    _ => {
                        let g = self.env.group_mask(&args[0])?;
                        let r = self.env.region_mask(&args[1])?;
                        g.iter().zip(r.iter()).map(|(a, b)| *a && *b).collect()
                    }
                };
                Ok(ATree::V(Rc::new(
                    m.iter().map(|&x| if x { 1.0 } else { 0.0 }).collect(),
                )))
            }
            "is_defined" => {
                narg(2)?;
                if args[0] == "variable" {
                    Ok(b(self.vars.style_of(&args[1]).is_some()))
                } else {
                    Ok(b(self.env.is_defined(&args[0], &args[1])?))
                }
            }
            "is_active" => {
                narg(2)?;
                Ok(b(self.env.is_active(&args[0], &args[1])?))
            }
            "is_available" => {
                narg(2)?;
                Ok(b(self.env.is_available(&args[0], &args[1])?))
            }
            "is_file" => {
                narg(1)?;
                // LAMMPS: the file opens for reading (fopen, so a directory counts too)
                Ok(b(std::fs::File::open(&args[0]).is_ok()))
            }
            "is_timeout" => Ok(b(false)),
            "extract_setting" => {
                narg(1)?;
                match self.env.extract_setting(&args[0]) {
                    Some(x) => Ok(ATree::S(x)),
                    None => Err(self.fail(&format!(
                        "Unknown setting {} for extract_setting()",
                        args[0]
                    ))),
                }
            }
            "next" => {
                narg(1)?;
                // LAMMPS names the file variable (not the one being evaluated), or none
                match self.vars.next_value(&args[0]) {
                    Ok(Some(x)) => Ok(ATree::S(x)),
                    Ok(None) => Err(err!(
                        "Variable ID '{}' in variable formula does not exist",
                        args[0]
                    )),
                    Err(m) => Err(err!("{}", m)),
                }
            }
            "is_os" => {
                // `is_os()` is one empty pattern, which matches
                if args.len() > 1 {
                    return Err(self.fail("Invalid is_os() function in variable formula"));
                }
                let pat = args.first().map(|s| s.as_str()).unwrap_or("");
                Ok(b(crate::input::strmatch::strmatch(&crate::input::strmatch::os_info(), pat)))
            }
            // lmp-rs has no type labels: LAMMPS's answer without a labelmap
            "label2type" | "is_typelabel" => Err(self.fail(&format!(
                "Cannot use {}() function without a labelmap",
                name
            ))),
            _ => Err(self.fail(&format!(
                "Special function {}() needs vector-style variable formulas, which lmp-rs does not support yet",
                name
            ))),
        }
    }

    /// Argument of sum()/min()/...: c_ID, c_ID[N], f_ID, f_ID[N] or v_name (vector style).
    fn global_vector_arg(&self, a: &str) -> Result<Vec<f64>> {
        let bad = || err!("Invalid special function in variable formula");
        let Ok(Expr::Ref {
            kind,
            upper: false,
            id,
            idx,
        }) = parse_expr(a)
        else {
            return Err(bad());
        };
        if kind == RefKind::Var {
            match self.vars.style_of(&id) {
                None => return Err(bad()),
                Some(Style::Vector) if idx.is_empty() => {}
                Some(_) => bail!(
                    "Variable {}: Mis-matched special function variable in variable formula",
                    id
                ),
            }
            return self.vars.compute_vector(&id, self.env);
        }
        let (p, pr) = self.provides(kind, &id)?;
        match (idx.len(), pr.vector.is_some(), pr.array) {
            (0, true, _) => self.env.global_vector(p, &id, None),
            (1, _, Some((_, c))) => {
                let j = self.index(&idx[0])? as usize;
                if j > c {
                    return Err(self.fail(&format!(
                        "Variable formula {} array is accessed out-of-range",
                        p.word()
                    )));
                }
                self.env.global_vector(p, &id, Some(j))
            }
            _ => Err(self.fail(&format!("Mismatched {} in variable formula", p.word()))),
        }
    }

    fn binop(&self, op: BinOp, x: f64, y: f64) -> Result<f64> {
        use BinOp::*;
        let t = |c: bool| if c { 1.0 } else { 0.0 };
        Ok(match op {
            Add => x + y,
            Sub => x - y,
            Mul => x * y,
            Div => {
                if y == 0.0 {
                    return Err(self.fail_one("Divide by 0 in variable formula"));
                }
                x / y
            }
            Mod => {
                if y == 0.0 {
                    return Err(self.fail_one("Modulo 0 in variable formula"));
                }
                x % y // Rust's % on f64 is C fmod
            }
            Pow => {
                if y == 0.0 {
                    1.0
                } else if x == 0.0 && y < 0.0 {
                    return Err(self.fail_one("Invalid power expression in variable formula"));
                } else {
                    x.powf(y)
                }
            }
            Lt => t(x < y),
            Le => t(x <= y),
            Gt => t(x > y),
            Ge => t(x >= y),
            Eq => t(x == y),
            Ne => t(x != y),
            And => t(x != 0.0 && y != 0.0),
            Or => t(x != 0.0 || y != 0.0),
            Xor => t((x == 0.0) != (y == 0.0)),
        })
    }

    fn math(&self, f: MathFn, v: &[f64], atom: bool) -> Result<f64> {
        use MathFn::*;
        let invalid = || self.fail("Invalid math function in variable formula");
        let si = self.env.step_info();
        let step = si.ntimestep;
        let iv = |k: usize| v[k] as i64;
        Ok(match f {
            Sqrt => {
                if v[0] < 0.0 {
                    return Err(self.fail_one("Sqrt of negative value in variable formula"));
                }
                v[0].sqrt()
            }
            Exp => v[0].exp(),
            Ln | Log => {
                if v[0] <= 0.0 {
                    return Err(self.fail_one("Log of zero/negative value in variable formula"));
                }
                if f == Ln {
                    v[0].ln()
                } else {
                    v[0].log10()
                }
            }
            Abs => v[0].abs(),
            Sin => v[0].sin(),
            Cos => v[0].cos(),
            Tan => v[0].tan(),
            Asin | Acos => {
                if !(-1.0..=1.0).contains(&v[0]) {
                    let w = if f == Asin { "Arcsin" } else { "Arccos" };
                    return Err(
                        self.fail_one(&format!("{} of invalid value in variable formula", w))
                    );
                }
                if f == Asin {
                    v[0].asin()
                } else {
                    v[0].acos()
                }
            }
            Atan => v[0].atan(),
            Atan2 => v[0].atan2(v[1]),
            Random | Normal => {
                if f == Normal && v[1] < 0.0 {
                    return Err(invalid());
                }
                let seed = v[2] as i32;
                let draw = self
                    .vars
                    .random_draw(atom, seed, f == Normal)
                    .ok_or_else(invalid)??;
                if f == Random {
                    draw * (v[1] - v[0]) + v[0]
                } else {
                    v[0] + v[1] * draw
                }
            }
            Ceil => v[0].ceil(),
            Floor => v[0].floor(),
            Round => (v[0] + 0.5).floor(),
            Ternary => {
                if v[0] != 0.0 {
                    v[1]
                } else {
                    v[2]
                }
            }
            Ramp => {
                if !si.run_active {
                    v[0]
                } else {
                    let mut delta = (step - si.beginstep) as f64;
                    if delta != 0.0 && si.beginstep != si.endstep {
                        delta /= (si.endstep - si.beginstep) as f64;
                    }
                    v[0] + delta * (v[1] - v[0])
                }
            }
            Stagger => {
                let (a, b) = (iv(0), iv(1));
                if a <= 0 || b <= 0 || a <= b {
                    return Err(invalid());
                }
                let lower = step / a * a;
                (if step - lower < b {
                    lower + b
                } else {
                    lower + a
                }) as f64
            }
            Logfreq => {
                let (a, b, c) = (iv(0), iv(1), iv(2));
                if a <= 0 || b <= 0 || c <= 0 || b >= c {
                    return Err(invalid());
                }
                if step < a {
                    a as f64
                } else {
                    let mut lower = a;
                    while step >= c * lower {
                        lower *= c;
                    }
                    let multiple = step / lower;
                    (if multiple < b {
                        (multiple + 1) * lower
                    } else {
                        lower * c
                    }) as f64
                }
            }
            Logfreq2 => {
                let (a, b, c) = (iv(0), iv(1), iv(2));
                if a <= 0 || b <= 0 || c <= 0 {
                    return Err(invalid());
                }
                let mut value = a as f64;
                if step >= a {
                    let mut delta = a as f64 * (c as f64 - 1.0) / b as f64;
                    let mut count = 0i64;
                    while step as f64 >= value {
                        value += delta;
                        count += 1;
                        if count % b == 0 {
                            delta *= c as f64;
                        }
                    }
                }
                value.ceil()
            }
            Logfreq3 => {
                let (a, b, c) = (iv(0), iv(1), iv(2));
                if a <= 0 || b <= 1 || c <= 0 || c - a + 1 < b {
                    return Err(invalid());
                }
                let mut value = a as f64;
                if step >= a {
                    let mut logsp = a as f64;
                    let factor = (c as f64 / a as f64).powf(1.0 / (b - 1) as f64);
                    let mut linsp = a;
                    while step as f64 >= value {
                        logsp *= factor;
                        linsp += 1;
                        value = if linsp as f64 > logsp {
                            linsp as f64
                        } else {
                            logsp.ceil() - ((logsp.ceil() as i64 - 1) / c) as f64
                        };
                    }
                }
                if step > c {
                    return Err(err!("Calls to variable exceeded limit"));
                }
                value
            }
            Stride => {
                let (a, b, c) = (iv(0), iv(1), iv(2));
                if a < 0 || b < 0 || c <= 0 || a > b {
                    return Err(err_one!("Invalid math function in variable formula"));
                }
                stride(step, a, b, c) as f64
            }
            Stride2 => {
                let (a, b, c, d, e, g) = (iv(0), iv(1), iv(2), iv(3), iv(4), iv(5));
                if a < 0
                    || b < 0
                    || c <= 0
                    || a > b
                    || d < 0
                    || e < 0
                    || g <= 0
                    || d > e
                    || d < a
                    || e > b
                {
                    return Err(err_one!("Invalid math function in variable formula"));
                }
                let istep = if step < a {
                    a
                } else if step < b {
                    if step < d || step > e {
                        let s = a + (step - a) / c * c + c;
                        if step < d && s > d {
                            d
                        } else {
                            s
                        }
                    } else {
                        let s = d + (step - d) / g * g + g;
                        if s > e {
                            let s2 = a + (e - a) / c * c + c;
                            if s2 > b {
                                MAXBIGINT
                            } else {
                                s2
                            }
                        } else {
                            s
                        }
                    }
                } else {
                    MAXBIGINT
                };
                istep as f64
            }
            Vdisplace => v[0] + v[1] * (step - si.beginstep) as f64 * si.dt,
            Swiggle | Cwiggle => {
                let wn = if f == Swiggle { "swiggle" } else { "cwiggle" };
                if v[2] == 0.0 {
                    return Err(self.fail(&format!(
                        "Invalid {}(x,y,z) function in variable formula: z must be > 0",
                        wn
                    )));
                }
                let omega = 2.0 * std::f64::consts::PI / v[2];
                let arg = omega * (step - si.beginstep) as f64 * si.dt;
                if f == Swiggle {
                    v[0] + v[1] * arg.sin()
                } else {
                    v[0] + v[1] * (1.0 - arg.cos())
                }
            }
        })
    }
}

/// LAMMPS's MAXBIGINT_DOUBLE "never" step.
const MAXBIGINT: i64 = 9_223_372_036_854_774_784; // (double)(INT64_MAX - 512) as an integer

fn stride(step: i64, a: i64, b: i64, c: i64) -> i64 {
    if step < a {
        a
    } else if step < b {
        let v = a + (step - a) / c * c + c;
        if v > b {
            MAXBIGINT
        } else {
            v
        }
    } else {
        MAXBIGINT
    }
}

fn not(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        0.0
    }
}

/// Length of the vector leaves of a vector-style tree: `None` without any, `Some(None)` when
/// two differ.
fn vector_len(t: &ATree) -> Option<Option<usize>> {
    let merge = |a: Option<Option<usize>>, b: Option<Option<usize>>| match (a, b) {
        (None, x) | (x, None) => x,
        (Some(Some(x)), Some(Some(y))) if x == y => Some(Some(x)),
        _ => Some(None),
    };
    match t {
        ATree::S(_) => None,
        ATree::V(v) => Some(Some(v.len())),
        ATree::Neg(a) | ATree::Not(a) => vector_len(a),
        ATree::Chain(first, ops) => ops
            .iter()
            .fold(vector_len(first), |acc, (_, b)| merge(acc, vector_len(b))),
        ATree::Math(_, args) => args.iter().fold(None, |acc, a| merge(acc, vector_len(a))),
    }
}

/// Reductions of the special functions over a global vector.
fn reduce(name: &str, v: &[f64]) -> f64 {
    const BIG: f64 = 1.0e20;
    let n = v.len();
    match name {
        "sum" => v.iter().fold(0.0, |a, x| a + x),
        "min" => v.iter().fold(BIG, |a, &x| if x < a { x } else { a }),
        "max" => v.iter().fold(-BIG, |a, &x| if x > a { x } else { a }),
        "ave" => {
            let s = v.iter().fold(0.0, |a, x| a + x);
            if n > 0 {
                s / n as f64
            } else {
                s
            }
        }
        "trap" => v.iter().enumerate().fold(0.0, |a, (i, &x)| {
            if i == 0 || i + 1 == n {
                a + 0.5 * x
            } else {
                a + x
            }
        }),
        _ => {
            // slope: least-squares slope of v against its index 0..n-1
            let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
            for (i, &y) in v.iter().enumerate() {
                let x = i as f64;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
            }
            let nf = n as f64;
            let denom = nf * sxx - sx * sx;
            if denom != 0.0 {
                (nf * sxy - sx * sy) / denom
            } else {
                BIG
            }
        }
    }
}
