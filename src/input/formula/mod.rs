//! Equal- and atom-style formulas (spec §5): a nom-based parser to an [`Expr`] tree (cached by
//! text in [`super::variable::Variables`]) and the evaluators.
//!
//! Owns: grammar, precedence (§5.2: unary above `^`, everything left-associative), math,
//! step, group, region and special functions, and LAMMPS's error wording. Reaches the
//! simulation only through [`Env`] and other variables only through `Variables`.
mod eval;

pub use eval::Ctx;

use super::cfmt;
use super::env::GroupFn;
use nom::branch::alt;
use nom::bytes::complete::take_while;
use nom::character::complete::{char as ch, digit0, digit1, one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::sequence::{pair, tuple};
use nom::IResult;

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
