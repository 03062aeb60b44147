//! Equal- and atom-style formulas (spec §5): a nom-based parser to an [`Expr`] tree (cached by
//! text in [`super::variable::Variables`]) and the evaluators.
//!
//! Owns: grammar, precedence (§5.2: unary above `^`, everything left-associative), math,
//! step, group, region and special functions, and LAMMPS's error wording. Reaches the
//! simulation only through [`Env`] and other variables only through `Variables`.
use super::cfmt;
use super::env::{Env, GroupFn, Provider, Provides};
use super::variable::{Style, Variables};
use crate::error::{LmpError, Result};
use crate::{bail, err, err_one};
use nom::branch::alt;
use nom::bytes::complete::take_while;
use nom::character::complete::{char as ch, digit0, digit1, one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::sequence::{pair, tuple};
use nom::IResult;
use std::rc::Rc;

/// Binary operators of §5.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    Pow,
    Mul,
    Div,
    Mod,
    Add,
    Sub,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
    Xor,
}

impl BinOp {
    /// Binding power: higher binds tighter (LAMMPS's precedence table).
    fn prec(self) -> u8 {
        use BinOp::*;
        match self {
            Or | Xor => 1,
            And => 2,
            Eq | Ne => 3,
            Lt | Le | Gt | Ge => 4,
            Add | Sub => 5,
            Mul | Div | Mod => 6,
            Pow => 7,
        }
    }
}

/// Math and step functions whose arguments are formulas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MathFn {
    Sqrt,
    Exp,
    Ln,
    Log,
    Abs,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Random,
    Normal,
    Ceil,
    Floor,
    Round,
    Ternary,
    Ramp,
    Stagger,
    Logfreq,
    Logfreq2,
    Logfreq3,
    Stride,
    Stride2,
    Vdisplace,
    Swiggle,
    Cwiggle,
}

impl MathFn {
    fn from_name(s: &str) -> Option<(MathFn, usize)> {
        use MathFn::*;
        Some(match s {
            "sqrt" => (Sqrt, 1),
            "exp" => (Exp, 1),
            "ln" => (Ln, 1),
            "log" => (Log, 1),
            "abs" => (Abs, 1),
            "sin" => (Sin, 1),
            "cos" => (Cos, 1),
            "tan" => (Tan, 1),
            "asin" => (Asin, 1),
            "acos" => (Acos, 1),
            "atan" => (Atan, 1),
            "atan2" => (Atan2, 2),
            "random" => (Random, 3),
            "normal" => (Normal, 3),
            "ceil" => (Ceil, 1),
            "floor" => (Floor, 1),
            "round" => (Round, 1),
            "ternary" => (Ternary, 3),
            "ramp" => (Ramp, 2),
            "stagger" => (Stagger, 2),
            "logfreq" => (Logfreq, 3),
            "logfreq2" => (Logfreq2, 3),
            "logfreq3" => (Logfreq3, 3),
            "stride" => (Stride, 3),
            "stride2" => (Stride2, 6),
            "vdisplace" => (Vdisplace, 2),
            "swiggle" => (Swiggle, 3),
            "cwiggle" => (Cwiggle, 3),
            _ => return None,
        })
    }
}

/// Index between brackets: an integer literal or `v_name`.
#[derive(Debug, Clone, PartialEq)]
pub enum Index {
    Num(i64),
    Var(String),
}

/// `c_`, `f_`, `v_` (lower case: global/per-atom by context; upper `C_`/`F_`: atom I).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefKind {
    Compute,
    Fix,
    Var,
}

/// Parsed formula.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Num(f64),
    Neg(Box<Expr>),
    Not(Box<Expr>),
    /// `first op1 rhs1 op2 rhs2 ...` applied left to right (`((first op1 rhs1) op2 rhs2)`):
    /// a flat list, so a long sum costs no recursion depth.
    Chain(Box<Expr>, Vec<(BinOp, Expr)>),
    Math(MathFn, Vec<Expr>),
    /// Group function with raw (trimmed) arguments.
    Group(GroupFn, Vec<String>),
    /// Special function (sum, gmask, is_defined, ...) with raw arguments.
    Special(String, Vec<String>),
    /// Bare word: atom vector, thermo keyword (resolved at evaluation).
    Word(String),
    /// `name[I]`: per-atom value of atom ID I.
    AtomVal(String, Index),
    Ref {
        kind: RefKind,
        upper: bool,
        id: String,
        idx: Vec<Index>,
    },
}

/// A parse failure message (wrapped with the variable name by the evaluator).
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError(pub String);

const SYNTAX: &str = "Invalid syntax in variable formula";

fn perr<T>() -> std::result::Result<T, ParseError> {
    Err(ParseError(SYNTAX.into()))
}

fn ws(i: &str) -> &str {
    i.trim_start_matches(super::words::is_space)
}

/// Number as LAMMPS scans it: digits and a dot, then an optional exponent.
fn number(i: &str) -> IResult<&str, &str> {
    recognize(tuple((
        alt((
            recognize(pair(digit1, opt(pair(ch('.'), digit0)))),
            recognize(pair(ch('.'), digit1)),
        )),
        opt(tuple((one_of("eE"), opt(one_of("+-")), digit1))),
    )))(i)
}

fn ident(i: &str) -> IResult<&str, &str> {
    recognize(pair(
        satisfy(|c| c.is_ascii_alphabetic() || c == '_'),
        take_while(|c: char| c.is_ascii_alphanumeric() || c == '_'),
    ))(i)
}

/// Text between balanced `open`/`close` starting at `i[0] == open`; returns (contents, rest).
fn balanced(i: &str, open: char, close: char) -> Option<(&str, &str)> {
    let mut depth = 0usize;
    for (k, c) in i.char_indices() {
        if c == open {
            depth += 1;
        } else if c == close {
            depth -= 1;
            if depth == 0 {
                return Some((&i[1..k], &i[k + 1..]));
            }
        }
    }
    None
}

/// Split function arguments at top-level commas.
pub fn split_args(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    for (k, c) in s.char_indices() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(s[start..k].trim().to_string());
                start = k + 1;
            }
            _ => {}
        }
    }
    out.push(s[start..].trim().to_string());
    out
}

fn parse_index(s: &str) -> std::result::Result<Index, ParseError> {
    let s = s.trim();
    if let Some(v) = s.strip_prefix("v_") {
        return Ok(Index::Var(v.to_string()));
    }
    if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
        return Err(ParseError(
            "Non digit character between brackets in variable".into(),
        ));
    }
    let n: i64 = s
        .parse()
        .map_err(|_| ParseError("Non digit character between brackets in variable".into()))?;
    if n < 1 {
        return Err(ParseError(
            "Index between variable brackets must be positive".into(),
        ));
    }
    Ok(Index::Num(n))
}

/// Deepest nesting of parentheses, function calls and unary operators a formula may have
/// (LAMMPS evaluates 10,000 nested parentheses; deeper input is an ERROR, not a stack
/// overflow). Long flat formulas (a 200,000-term sum) have no limit.
pub const MAX_FORMULA_DEPTH: usize = 10_000;

fn too_deep<T>() -> std::result::Result<T, ParseError> {
    Err(ParseError(format!(
        "Variable formula nested too deeply (more than {} levels)",
        MAX_FORMULA_DEPTH
    )))
}

struct Parser;

impl Parser {
    /// expr := unary (binop unary)*, precedence climbing, all left-associative. The operators
    /// taken at one level form one [`Expr::Chain`]; the recursion for a right operand only
    /// climbs the (seven) precedence levels.
    fn expr(i: &str, min: u8, depth: usize) -> std::result::Result<(Expr, &str), ParseError> {
        let (first, mut rest) = Self::unary(i, depth)?;
        let mut ops = Vec::new();
        let done = |first: Expr, ops: Vec<(BinOp, Expr)>| {
            if ops.is_empty() {
                first
            } else {
                Expr::Chain(Box::new(first), ops)
            }
        };
        loop {
            let r = ws(rest);
            let Some((op, after)) = Self::binop(r)? else {
                return Ok((done(first, ops), r));
            };
            if op.prec() < min {
                return Ok((done(first, ops), r));
            }
            let (rhs, r2) = Self::expr(after, op.prec() + 1, depth)?;
            ops.push((op, rhs));
            rest = r2;
        }
    }

    fn binop(i: &str) -> std::result::Result<Option<(BinOp, &str)>, ParseError> {
        use BinOp::*;
        const OPS: [(&str, BinOp); 15] = [
            ("<=", Le),
            (">=", Ge),
            ("==", Eq),
            ("!=", Ne),
            ("&&", And),
            ("||", Or),
            ("|^", Xor),
            ("^", Pow),
            ("*", Mul),
            ("/", Div),
            ("%", Mod),
            ("+", Add),
            ("-", Sub),
            ("<", Lt),
            (">", Gt),
        ];
        if i.is_empty() || i.starts_with(')') {
            return Ok(None);
        }
        for (t, op) in OPS {
            if let Some(r) = i.strip_prefix(t) {
                return Ok(Some((op, r)));
            }
        }
        perr()
    }

    fn unary(i: &str, depth: usize) -> std::result::Result<(Expr, &str), ParseError> {
        let i = ws(i);
        if depth > MAX_FORMULA_DEPTH {
            return too_deep();
        }
        if let Some(r) = i.strip_prefix('-') {
            let (e, r) = Self::unary(r, depth + 1)?;
            return Ok((Expr::Neg(Box::new(e)), r));
        }
        if let Some(r) = i.strip_prefix('!') {
            if !r.starts_with('=') {
                let (e, r) = Self::unary(r, depth + 1)?;
                return Ok((Expr::Not(Box::new(e)), r));
            }
        }
        Self::primary(i, depth)
    }

    fn primary(i: &str, depth: usize) -> std::result::Result<(Expr, &str), ParseError> {
        if i.starts_with('(') {
            let Some((inner, rest)) = balanced(i, '(', ')') else {
                return perr();
            };
            return Ok((parse_nested(inner, depth + 1)?, rest));
        }
        if let Ok((rest, num)) = number(i) {
            let v: f64 = num.parse().map_err(|_| ParseError(SYNTAX.into()))?;
            return Ok((Expr::Num(v), rest));
        }
        let Ok((rest, word)) = ident(i) else {
            return perr();
        };
        // References c_ID, C_ID, f_ID, F_ID, v_name with up to two bracket indices.
        let refkind = match word.get(..2) {
            Some("c_") => Some((RefKind::Compute, false)),
            Some("C_") => Some((RefKind::Compute, true)),
            Some("f_") => Some((RefKind::Fix, false)),
            Some("F_") => Some((RefKind::Fix, true)),
            Some("v_") => Some((RefKind::Var, false)),
            _ => None,
        };
        if let Some((kind, upper)) = refkind {
            let mut idx = Vec::new();
            let mut rest = rest;
            while rest.starts_with('[') && idx.len() < 2 {
                let Some((inner, r)) = balanced(rest, '[', ']') else {
                    return perr();
                };
                idx.push(parse_index(inner)?);
                rest = r;
            }
            if upper && idx.is_empty() {
                return perr();
            }
            let id = word[2..].to_string();
            return Ok((
                Expr::Ref {
                    kind,
                    upper,
                    id,
                    idx,
                },
                rest,
            ));
        }
        if rest.starts_with('(') {
            let Some((inner, rest)) = balanced(rest, '(', ')') else {
                return perr();
            };
            let args = split_args(inner);
            if args.len() > 6 {
                return Err(ParseError("Too many args in variable function".into()));
            }
            if let Some((f, n)) = MathFn::from_name(word) {
                if args.len() != n {
                    return Err(ParseError(math_arg_error(f, word)));
                }
                let exprs = args
                    .iter()
                    .map(|a| parse_nested(a, depth + 1))
                    .collect::<std::result::Result<_, _>>()?;
                return Ok((Expr::Math(f, exprs), rest));
            }
            if let Some(g) = GroupFn::from_name(word) {
                return Ok((Expr::Group(g, args), rest));
            }
            if is_special(word) {
                return Ok((Expr::Special(word.to_string(), args), rest));
            }
            return Err(ParseError(format!(
                "Invalid math/group/special/feature function '{}()' in variable formula",
                word
            )));
        }
        if rest.starts_with('[') {
            let Some((inner, rest)) = balanced(rest, '[', ']') else {
                return perr();
            };
            return Ok((Expr::AtomVal(word.to_string(), parse_index(inner)?), rest));
        }
        let v = match word {
            "PI" => Some(std::f64::consts::PI),
            "version" => Some(20250722.0),
            "on" | "true" | "yes" => Some(1.0),
            "off" | "false" | "no" => Some(0.0),
            _ => None,
        };
        Ok((
            v.map(Expr::Num)
                .unwrap_or_else(|| Expr::Word(word.to_string())),
            rest,
        ))
    }
}

fn math_arg_error(f: MathFn, word: &str) -> String {
    match f {
        MathFn::Vdisplace => {
            "Invalid vdisplace function in variable formula: must have 2 arguments".into()
        }
        MathFn::Swiggle | MathFn::Cwiggle => {
            format!(
                "Invalid {} function in variable formula: must have 3 arguments",
                word
            )
        }
        _ => "Invalid math function in variable formula".into(),
    }
}

fn is_special(w: &str) -> bool {
    matches!(
        w,
        "sum"
            | "min"
            | "max"
            | "ave"
            | "trap"
            | "slope"
            | "sort"
            | "rsort"
            | "gmask"
            | "rmask"
            | "grmask"
            | "next"
            | "is_active"
            | "is_defined"
            | "is_available"
            | "is_file"
            | "is_os"
            | "extract_setting"
            | "label2type"
            | "is_typelabel"
            | "is_timeout"
    )
}

/// Parse a whole formula.
pub fn parse_expr(text: &str) -> std::result::Result<Expr, ParseError> {
    // one pass first: the parser finds each parenthesis's partner by scanning, which would
    // cost the square of the length for absurdly deep nesting
    let mut open = 0usize;
    for c in text.bytes() {
        match c {
            b'(' => {
                open += 1;
                if open > MAX_FORMULA_DEPTH {
                    return too_deep();
                }
            }
            b')' => open = open.saturating_sub(1),
            _ => {}
        }
    }
    parse_nested(text, 0)
}

fn parse_nested(text: &str, depth: usize) -> std::result::Result<Expr, ParseError> {
    if depth > MAX_FORMULA_DEPTH {
        return too_deep();
    }
    if ws(text).is_empty() {
        return perr();
    }
    let (e, rest) = Parser::expr(text, 0, depth)?;
    if !ws(rest).is_empty() {
        return perr();
    }
    Ok(e)
}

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
                Ok(b(super::strmatch::strmatch(&super::strmatch::os_info(), pat)))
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

/// C `atof`: the longest numeric prefix (after leading white space), 0 if none.
pub fn atof(s: &str) -> f64 {
    let t = s.trim_start_matches(super::words::is_space);
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let lower = t[i..].to_ascii_lowercase();
    for word in ["infinity", "inf", "nan"] {
        if lower.starts_with(word) {
            let x = if word == "nan" {
                f64::NAN
            } else {
                f64::INFINITY
            };
            return if b.first() == Some(&b'-') { -x } else { x };
        }
    }
    match number(&t[i..]) {
        Ok((_, num)) => {
            let x: f64 = num.parse().unwrap_or(0.0);
            if b.first() == Some(&b'-') {
                -x
            } else {
                x
            }
        }
        Err(_) => 0.0,
    }
}

/// `%.15g` text of an equal-style value (what `${v}` and `v_name` hops see).
pub fn text15(x: f64) -> String {
    cfmt::g15(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_shapes() {
        let e = parse_expr("-2^2").unwrap();
        assert!(
            matches!(e, Expr::Chain(ref a, ref ops) if matches!(**a, Expr::Neg(_)) && ops.len() == 1)
        );
        // left-associative: one chain 2 ^3 ^2
        let e = parse_expr("2^3^2").unwrap();
        assert!(matches!(e, Expr::Chain(_, ref ops)
            if ops.len() == 2 && ops.iter().all(|(o, _)| *o == BinOp::Pow)));
        // 1+2*3: the product is one right operand
        let e = parse_expr("1+2*3").unwrap();
        assert!(matches!(e, Expr::Chain(_, ref ops)
            if ops.len() == 1 && matches!(ops[0].1, Expr::Chain(..))));
        assert!(parse_expr("1+").is_err());
        assert!(parse_expr("${a}*10").is_err());
        assert!(parse_expr("()").is_err());
        assert!(parse_expr("1 = 2").is_err());
        assert!(matches!(parse_expr("c_rtot[2]").unwrap(), Expr::Ref { .. }));
        assert!(matches!(
            parse_expr("x[v_idx]").unwrap(),
            Expr::AtomVal(_, Index::Var(_))
        ));
    }

    #[test]
    fn atof_prefix() {
        assert_eq!(atof("12.5"), 12.5);
        assert_eq!(atof("  -3e2x"), -300.0);
        assert_eq!(atof("abc"), 0.0);
        assert_eq!(atof("inf"), f64::INFINITY);
    }
}
