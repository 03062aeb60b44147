//! The `if` command (spec §4.5): its own small Boolean grammar and the then/elif/else layout.
//!
//! Operands are numbers or bare strings; operators by falling precedence: `!`,
//! `< <= > >=`, `== !=`, `&&`, `|| |^`; parentheses group. Comparisons need two numbers or
//! two strings (strings compare like `strcmp`); logical operators need numbers.
use super::formula::MAX_FORMULA_DEPTH;
use crate::bail;
use crate::error::Result;

#[derive(Debug, Clone, PartialEq)]
enum Val {
    Num(f64),
    Str(String),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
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

impl Op {
    fn prec(self) -> u8 {
        match self {
            Op::Or | Op::Xor => 1,
            Op::And => 2,
            Op::Eq | Op::Ne => 3,
            _ => 4,
        }
    }
}

const SYNTAX: &str = "Invalid Boolean syntax in if command";

fn is_opchar(c: char) -> bool {
    "()<>=!&|".contains(c) || super::words::is_space(c)
}

fn ws(s: &str) -> &str {
    s.trim_start_matches(super::words::is_space)
}

fn op(s: &str) -> Result<Option<(Op, &str)>> {
    const OPS: [(&str, Op); 9] = [
        ("<=", Op::Le),
        (">=", Op::Ge),
        ("==", Op::Eq),
        ("!=", Op::Ne),
        ("&&", Op::And),
        ("||", Op::Or),
        ("|^", Op::Xor),
        ("<", Op::Lt),
        (">", Op::Gt),
    ];
    if s.is_empty() || s.starts_with(')') {
        return Ok(None);
    }
    for (t, o) in OPS {
        if let Some(r) = s.strip_prefix(t) {
            return Ok(Some((o, r)));
        }
    }
    bail!("{}", SYNTAX)
}

fn expr(s: &str, min: u8, depth: usize) -> Result<(Val, &str)> {
    let (mut lhs, mut rest) = unary(s, depth)?;
    loop {
        let r = ws(rest);
        let Some((o, after)) = op(r)? else {
            return Ok((lhs, r));
        };
        if o.prec() < min {
            return Ok((lhs, r));
        }
        let (rhs, r2) = expr(after, o.prec() + 1, depth)?;
        lhs = apply(o, lhs, rhs)?;
        rest = r2;
    }
}

fn unary(s: &str, depth: usize) -> Result<(Val, &str)> {
    let s = ws(s);
    if depth > MAX_FORMULA_DEPTH {
        bail!(
            "If command Boolean nested too deeply (more than {} levels)",
            MAX_FORMULA_DEPTH
        );
    }
    if let Some(r) = s.strip_prefix('!') {
        let (v, r) = unary(r, depth + 1)?;
        return match v {
            Val::Num(x) => Ok((Val::Num(if x == 0.0 { 1.0 } else { 0.0 }), r)),
            Val::Str(_) => bail!("If command requires a number for the ! operator"),
        };
    }
    if let Some(r) = s.strip_prefix('(') {
        let (v, r) = expr(r, 0, depth + 1)?;
        let Some(r) = ws(r).strip_prefix(')') else {
            bail!("{}", SYNTAX)
        };
        return Ok((v, r));
    }
    let end = s.find(is_opchar).unwrap_or(s.len());
    if end == 0 {
        bail!("{}", SYNTAX);
    }
    let tok = &s[..end];
    let first = tok.chars().next().expect("non-empty token");
    if first.is_ascii_alphabetic() {
        return Ok((Val::Str(tok.to_string()), &s[end..]));
    }
    match tok.parse::<f64>() {
        Ok(x) if !tok.contains(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E') => {
            Ok((Val::Num(x), &s[end..]))
        }
        _ => bail!("{}", SYNTAX),
    }
}

fn apply(o: Op, a: Val, b: Val) -> Result<Val> {
    let t = |c: bool| Val::Num(if c { 1.0 } else { 0.0 });
    Ok(match (o, a, b) {
        (Op::And | Op::Or | Op::Xor, Val::Num(x), Val::Num(y)) => match o {
            Op::And => t(x != 0.0 && y != 0.0),
            Op::Or => t(x != 0.0 || y != 0.0),
            _ => t((x == 0.0) != (y == 0.0)),
        },
        (Op::And | Op::Or | Op::Xor, _, _) => {
            bail!("If command requires numbers for logical operators")
        }
        (_, Val::Num(x), Val::Num(y)) => t(cmp(o, x.partial_cmp(&y), x == y)),
        (_, Val::Str(x), Val::Str(y)) => t(cmp(o, Some(x.as_bytes().cmp(y.as_bytes())), x == y)),
        _ => bail!("If command requires both operands of a comparison to be numbers or strings"),
    })
}

fn cmp(o: Op, ord: Option<std::cmp::Ordering>, eq: bool) -> bool {
    use std::cmp::Ordering::*;
    match o {
        Op::Eq => eq,
        Op::Ne => !eq,
        Op::Lt => ord == Some(Less),
        Op::Le => matches!(ord, Some(Less | Equal)),
        Op::Gt => ord == Some(Greater),
        Op::Ge => matches!(ord, Some(Greater | Equal)),
        _ => unreachable!("logical operators handled by apply"),
    }
}

/// Evaluate an (already substituted) `if` Boolean: true when the result is non-zero.
pub fn evaluate_boolean(s: &str) -> Result<bool> {
    let (v, rest) = expr(s, 0, 0)?;
    if !ws(rest).is_empty() {
        bail!("{}", SYNTAX);
    }
    match v {
        Val::Num(x) => Ok(x != 0.0),
        Val::Str(_) => bail!("{}", SYNTAX),
    }
}

/// The `if` command layout: `BOOL then C.. [elif BOOL C..].. [else C..]`. `test` substitutes
/// and evaluates one Boolean (called lazily, in order). Returns the commands to run, in order.
pub fn select_branch(
    args: &[String],
    mut test: impl FnMut(&str) -> Result<bool>,
) -> Result<Vec<String>> {
    if args.len() < 2 {
        bail!("Illegal if command: missing argument(s)");
    }
    if args[1] != "then" {
        bail!(
            "Illegal if command: expected \"then\" but found \"{}\"",
            args[1]
        );
    }
    // Validate the whole layout first, as LAMMPS does before running anything.
    let mut branches: Vec<(Option<&str>, &[String])> = Vec::new();
    let mut i = 2;
    let mut cond = Some(args[0].as_str());
    loop {
        let start = i;
        while i < args.len() && args[i] != "elif" && args[i] != "else" {
            i += 1;
        }
        branches.push((cond, &args[start..i]));
        if i == args.len() {
            break;
        }
        if args[i] == "elif" {
            if i + 2 >= args.len() || args[i + 2] == "elif" || args[i + 2] == "else" {
                bail!("Illegal if elif command: missing argument(s)");
            }
            cond = Some(args[i + 1].as_str());
            i += 2;
        } else {
            if i + 1 >= args.len() {
                bail!("Illegal if else command: missing argument(s)");
            }
            branches.push((None, &args[i + 1..]));
            if args[i + 1..].iter().any(|a| a == "elif" || a == "else") {
                bail!("Illegal if command: else must be last");
            }
            break;
        }
    }
    for (c, cmds) in branches {
        let take = match c {
            Some(b) => test(b)?,
            None => true,
        };
        if take {
            return Ok(cmds.to_vec());
        }
    }
    Ok(Vec::new())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn booleans() {
        assert!(evaluate_boolean("4 > 3 && 4 < 5").unwrap());
        assert!(evaluate_boolean("abc == abc").unwrap());
        assert!(!evaluate_boolean("a == b").unwrap());
        assert!(evaluate_boolean("(4>3)").unwrap());
        assert!(evaluate_boolean("!0").unwrap());
        assert!(evaluate_boolean("1 |^ 0").unwrap());
        assert!(evaluate_boolean("-1 < 0.5e1").unwrap());
        assert!(evaluate_boolean("abc < abd").unwrap());
        assert!(evaluate_boolean("1 == abc").is_err());
        assert!(evaluate_boolean("abc && 1").is_err());
        assert!(evaluate_boolean("1 <").is_err());
    }

    #[test]
    fn branches() {
        let a: Vec<String> = ["x", "then", "c1", "c2", "elif", "y", "c3", "else", "c4"]
            .map(String::from)
            .to_vec();
        assert_eq!(select_branch(&a, |b| Ok(b == "x")).unwrap(), ["c1", "c2"]);
        assert_eq!(select_branch(&a, |b| Ok(b == "y")).unwrap(), ["c3"]);
        assert_eq!(select_branch(&a, |_| Ok(false)).unwrap(), ["c4"]);
        let bad: Vec<String> = ["x", "than", "c"].map(String::from).to_vec();
        assert!(select_branch(&bad, |_| Ok(true)).is_err());
    }
}
