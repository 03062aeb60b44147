//! Minimal C `printf` for one double (`%[flags][width].prec[efgEFG]`), used by `$(expr:fmt)`,
//! `${eqvar}` (`%.15g`), `$(expr)` (`%.20g`) and format-style variables.
//!
//! Private stand-in until `src/fmt.rs` (full C printf, written elsewhere) lands; the lead dedupes.
//! Digits come from Rust's `{:.Ne}` / `{:.N}` formatting, which is exactly (correctly) rounded
//! like glibc, so `%.20g` shows the true decimal expansion LAMMPS prints.

/// A parsed conversion: flags, width, precision, conversion letter.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub left: bool,
    pub plus: bool,
    pub space: bool,
    pub zero: bool,
    pub alt: bool,
    pub width: usize,
    pub prec: Option<usize>,
    pub conv: char,
}

impl Spec {
    pub fn g(prec: usize) -> Spec {
        Spec {
            left: false,
            plus: false,
            space: false,
            zero: false,
            alt: false,
            width: 0,
            prec: Some(prec),
            conv: 'g',
        }
    }
}

/// `%.15g` (the crate's C printf, `crate::fmt`).
pub fn g15(x: f64) -> String {
    crate::fmt::fmt_g(x, 15)
}

/// `%.20g`.
pub fn g20(x: f64) -> String {
    crate::fmt::fmt_g(x, 20)
}

fn nonfinite(x: f64, upper: bool) -> String {
    let s = if x.is_nan() {
        if x.is_sign_negative() {
            "-nan"
        } else {
            "nan"
        }
    } else if x < 0.0 {
        "-inf"
    } else {
        "inf"
    };
    if upper {
        s.to_uppercase()
    } else {
        s.to_string()
    }
}

/// `%.{p}e` body without sign handling beyond '-': mantissa digits and C exponent (>= 2 digits).
fn fmt_e(x: f64, p: usize, upper: bool) -> String {
    let s = format!("{:.*e}", p, x);
    let (mant, exp) = s.split_once('e').expect("invariant: {:e} has an exponent");
    let e: i32 = exp.parse().expect("invariant: exponent is an integer");
    let sign = if e < 0 { '-' } else { '+' };
    let ec = if upper { 'E' } else { 'e' };
    format!("{}{}{}{:02}", mant, ec, sign, e.abs())
}

fn strip_zeros(s: &str) -> String {
    if !s.contains('.') {
        return s.to_string();
    }
    let t = s.trim_end_matches('0');
    t.trim_end_matches('.').to_string()
}

fn fmt_g(x: f64, p: usize, upper: bool, alt: bool) -> String {
    let p = if p == 0 { 1 } else { p };
    if x == 0.0 {
        let z = if alt {
            format!("{:.*}", p - 1, 0.0)
        } else {
            "0".to_string()
        };
        return if x.is_sign_negative() {
            format!("-{}", z)
        } else {
            z
        };
    }
    // Exponent after rounding to p significant digits decides the style.
    let es = format!("{:.*e}", p - 1, x);
    let e: i64 = es.split_once('e').unwrap().1.parse().unwrap();
    if e < -4 || e >= p as i64 {
        let s = fmt_e(x, p - 1, upper);
        if alt {
            return s;
        }
        let (m, ex) = s.split_at(s.find(['e', 'E']).unwrap());
        format!("{}{}", strip_zeros(m), ex)
    } else {
        let fp = (p as i64 - 1 - e) as usize;
        let s = format!("{:.*}", fp, x);
        if alt {
            s
        } else {
            strip_zeros(&s)
        }
    }
}

/// Format `x` with one conversion spec, applying sign flags and width padding like C.
pub fn format_one(spec: &Spec, x: f64) -> String {
    let upper = spec.conv.is_ascii_uppercase();
    let p = spec.prec.unwrap_or(6);
    let mut body = if !x.is_finite() {
        nonfinite(x, upper)
    } else {
        match spec.conv.to_ascii_lowercase() {
            'e' => fmt_e(x, p, upper),
            'f' => format!("{:.*}", p, x),
            _ => fmt_g(x, p, upper, spec.alt),
        }
    };
    if !body.starts_with('-') {
        if spec.plus {
            body.insert(0, '+');
        } else if spec.space {
            body.insert(0, ' ');
        }
    }
    let n = body.chars().count();
    if n >= spec.width {
        return body;
    }
    let pad = spec.width - n;
    if spec.left {
        body + &" ".repeat(pad)
    } else if spec.zero && x.is_finite() {
        let signlen = if body.starts_with(['-', '+', ' ']) {
            1
        } else {
            0
        };
        let (s, d) = body.split_at(signlen);
        format!("{}{}{}", s, "0".repeat(pad), d)
    } else {
        " ".repeat(pad) + &body
    }
}

/// Parse a conversion starting right after a `%`; returns the spec and the bytes consumed.
pub fn parse_spec(s: &str) -> Option<(Spec, usize)> {
    let b = s.as_bytes();
    let mut i = 0;
    let mut sp = Spec::g(6);
    sp.prec = None;
    while i < b.len() {
        match b[i] {
            b'-' => sp.left = true,
            b'+' => sp.plus = true,
            b' ' => sp.space = true,
            b'0' => sp.zero = true,
            b'#' => sp.alt = true,
            _ => break,
        }
        i += 1;
    }
    let st = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    sp.width = s[st..i].parse().unwrap_or(0);
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let st = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        sp.prec = Some(s[st..i].parse().unwrap_or(0));
    }
    let c = *b.get(i)? as char;
    if !"eEfFgG".contains(c) {
        return None;
    }
    sp.conv = c;
    Some((sp, i + 1))
}

/// Does `fmt` contain a conversion matching LAMMPS's `%[0-9 ]*\.[0-9]+[efgEFG]` (searched anywhere)?
pub fn lammps_float_format_ok(fmt: &str) -> bool {
    let b = fmt.as_bytes();
    (0..b.len()).any(|s| {
        if b[s] != b'%' {
            return false;
        }
        let mut i = s + 1;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b' ') {
            i += 1;
        }
        if i >= b.len() || b[i] != b'.' {
            return false;
        }
        i += 1;
        let d = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i > d && i < b.len() && b"efgEFG".contains(&b[i])
    })
}

/// `sprintf(buf, fmt, x)` for a format with one floating conversion and literal text around it
/// (`%%` is a literal percent). A format without a usable conversion prints literally.
pub fn sprintf1(fmt: &str, x: f64) -> String {
    let mut out = String::new();
    let mut used = false;
    let mut rest = fmt;
    while let Some(pos) = rest.find('%') {
        out.push_str(&rest[..pos]);
        let after = &rest[pos + 1..];
        if let Some(a) = after.strip_prefix('%') {
            out.push('%');
            rest = a;
            continue;
        }
        match parse_spec(after) {
            Some((sp, n)) if !used => {
                out.push_str(&format_one(&sp, x));
                used = true;
                rest = &after[n..];
            }
            _ => {
                out.push('%');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_formats_match_c() {
        assert_eq!(g15(1.0 / 3.0), "0.333333333333333");
        assert_eq!(g15(2e20), "2e+20");
        assert_eq!(g15(1e-7 / 3.0), "3.33333333333333e-08");
        assert_eq!(g15(0.1), "0.1");
        assert_eq!(g20(1.0 / 3.0), "0.33333333333333331483");
        assert_eq!(g20(std::f64::consts::PI), "3.141592653589793116");
        assert_eq!(g20(6.0), "6");
        assert_eq!(g20(0.1 + 0.2), "0.30000000000000004441");
        assert_eq!(
            g20(1e20 * std::f64::consts::PI),
            "3.1415926535897933414e+20"
        );
        assert_eq!(g20(1e-20), "9.9999999999999994515e-21");
        assert_eq!(g20(f64::INFINITY), "inf");
        assert_eq!(g20(-0.0), "-0");
        assert_eq!(g15(100000.0), "100000");
        assert_eq!(g15(1e15), "1e+15");
        assert_eq!(g15(123456789012345.0), "123456789012345");
    }

    #[test]
    fn sprintf_specs() {
        assert_eq!(sprintf1("%.3f", 2.0 / 3.0), "0.667");
        assert_eq!(sprintf1("%.3e", 2e-7), "2.000e-07");
        assert_eq!(sprintf1("%10.3e", 2e-7), " 2.000e-07");
        assert_eq!(sprintf1("%10.4e", std::f64::consts::PI), "3.1416e+00");
        assert_eq!(sprintf1("%.6g", std::f64::consts::PI), "3.14159");
        assert_eq!(sprintf1("%08.2f", -1.23456), "-0001.23");
        assert!(lammps_float_format_ok("%.6g"));
        assert!(lammps_float_format_ok("%10.3e"));
        assert!(!lammps_float_format_ok("%g"));
        assert!(!lammps_float_format_ok("%d"));
    }
}
