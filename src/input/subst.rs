//! `$` substitution (spec §2): `$x`, `${name}`, `$(expr)`, `$(expr:fmt)` outside quotes.
//!
//! The parser calls [`substitute`] on every comment-stripped line (with echo); the commands that
//! substitute their own text (print, if, string variables, fix print, run every) call it again
//! on their already unquoted argument — quotes inside that text are honoured the same way.
use super::cfmt;
use super::env::Env;
use super::variable::Variables;
use super::words::Quote;
use crate::error::Result;
use crate::{bail, err_one};

/// Replace every `$` reference outside quotes. After each single substitution `echo` (when
/// given) receives the whole line so far: expanded prefix + the value + the raw rest (§2.5).
/// Substituted values are not rescanned.
pub fn substitute(
    line: &str,
    vars: &Variables,
    env: &dyn Env,
    mut echo: Option<&mut dyn FnMut(&str)>,
) -> Result<String> {
    let mut out = String::with_capacity(line.len());
    let mut q = Quote::None;
    let mut i = 0;
    while i < line.len() {
        let rest = &line[i..];
        let n = q.step(rest);
        if n > 0 {
            out.push_str(&rest[..n]);
            i += n;
            continue;
        }
        let c = rest.chars().next().expect("invariant: i < len");
        if c != '$' || q != Quote::None {
            out.push(c);
            i += c.len_utf8();
            continue;
        }
        let (value, used) = expand_one(&rest[1..], vars, env)?;
        out.push_str(&value);
        i += 1 + used;
        if let Some(e) = echo.as_mut() {
            e(&format!("{}{}", out, &line[i..]));
        }
    }
    Ok(out)
}

/// Expand the reference after a `$`; returns the text and the bytes consumed after the `$`.
fn expand_one(s: &str, vars: &Variables, env: &dyn Env) -> Result<(String, usize)> {
    if let Some(body) = s.strip_prefix('{') {
        let Some(end) = body.find('}') else {
            bail!("Invalid variable name in command: ${{{}", body)
        };
        let name = &body[..end];
        return Ok((lookup(name, vars, env)?, end + 2));
    }
    if s.starts_with('(') {
        let mut depth = 0usize;
        let mut close = None;
        for (k, c) in s.char_indices() {
            if c == '(' {
                depth += 1;
            } else if c == ')' {
                depth -= 1;
                if depth == 0 {
                    close = Some(k);
                    break;
                }
            }
        }
        let Some(end) = close else {
            bail!("Invalid immediate variable")
        };
        let inner = &s[1..end];
        return Ok((immediate(inner, vars, env)?, end + 1));
    }
    let Some(c) = s.chars().next() else {
        return Err(err_one!("Substitution for illegal variable "));
    };
    let name = c.to_string();
    Ok((lookup(&name, vars, env)?, c.len_utf8()))
}

fn lookup(name: &str, vars: &Variables, env: &dyn Env) -> Result<String> {
    match vars.retrieve(name, env)? {
        Some(v) => Ok(v),
        None => Err(err_one!("Substitution for illegal variable {}", name)),
    }
}

/// `$(expr)` / `$(expr:fmt)`: the format is the text after the last `:` when it starts with `%`.
pub fn immediate(inner: &str, vars: &Variables, env: &dyn Env) -> Result<String> {
    let (expr, fmt) = match inner.rfind(':') {
        Some(k) if inner[k + 1..].starts_with('%') => (&inner[..k], Some(&inner[k + 1..])),
        _ => (inner, None),
    };
    let x = vars.evaluate(expr, None, env)?;
    match fmt {
        None => Ok(cfmt::g20(x)),
        Some(f) => {
            if !cfmt::lammps_float_format_ok(f) {
                bail!("Incorrect conversion in format string");
            }
            // LAMMPS formats into a 256-byte buffer: at most 255 characters survive
            Ok(cfmt::snprintf1(256, f, x))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::env::NoSim;

    fn vars(defs: &[&str]) -> Variables {
        let mut v = Variables::new();
        for d in defs {
            let a: Vec<String> = d.split_whitespace().map(String::from).collect();
            v.command(&a, &NoSim, &mut |_| {}).unwrap();
        }
        v
    }

    #[test]
    fn forms_and_echo() {
        let v = vars(&["a equal 2", "name string hello"]);
        let mut seen = Vec::new();
        let mut cb = |s: &str| seen.push(s.to_string());
        let out = substitute("print 3:unquoted_$a_${name}", &v, &NoSim, Some(&mut cb)).unwrap();
        assert_eq!(out, "print 3:unquoted_2_hello");
        assert_eq!(
            seen,
            ["print 3:unquoted_2_${name}", "print 3:unquoted_2_hello"]
        );
        assert_eq!(
            substitute("print '$a' \"$a\" a'$a'", &v, &NoSim, None).unwrap(),
            "print '$a' \"$a\" a'$a'"
        );
        // LAMMPS's 256-byte buffer; precisions past Rust's 65,535 are no panic
        assert_eq!(
            substitute("$(1.5:%.70000f)", &v, &NoSim, None).unwrap(),
            format!("1.5{}", "0".repeat(252))
        );
        assert_eq!(
            substitute("$(1.5:%.300f)", &v, &NoSim, None).unwrap().len(),
            255
        );
        assert_eq!(
            substitute("$(1/3) $(PI:%.3f) $((1+2)*2)", &v, &NoSim, None).unwrap(),
            "0.33333333333333331483 3.142 6"
        );
        let e = substitute("$$a", &v, &NoSim, None).unwrap_err();
        assert_eq!(
            e.msg_line().split(" (").next().unwrap(),
            "ERROR on proc 0: Substitution for illegal variable $"
        );
        assert_eq!(
            substitute("$(1:%g)", &v, &NoSim, None).unwrap_err().msg,
            "Incorrect conversion in format string"
        );
    }

    #[test]
    fn precision_trap() {
        let v = vars(&["x equal 0.1+0.2"]);
        assert_eq!(
            substitute("$(0.1+0.2) $(v_x)", &v, &NoSim, None).unwrap(),
            "0.30000000000000004441 0.2999999999999999889"
        );
        let v = vars(&["x equal 1/3"]);
        assert_eq!(
            substitute("$(v_x*3-1) $(1/3*3-1)", &v, &NoSim, None).unwrap(),
            "-1.1102230246251565404e-15 0"
        );
    }
}
