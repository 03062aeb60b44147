//! The C `printf` of one double as LAMMPS uses it for `$(expr:fmt)` and format-style
//! variables (`sprintf(buf, fmt, value)` after a check of the format), plus `${eqvar}`
//! (`%.15g`) and `$(expr)` (`%.20g`).
//!
//! The digits and layout of a conversion are `crate::fmt`'s (the crate's C printf); what
//! stays here is how LAMMPS hands a user format one value: only the first floating
//! conversion (`%[flags][width][.prec][efgEFG]`, no length modifier) receives it, anything else
//! after a `%` (another conversion, `%d`, `%lf`) is printed as written, where C would read a
//! missing argument; `%%` is a literal percent. `crate::fmt::CFormat` instead gives every
//! conversion the value and rejects an unknown one, which is right for dump and thermo
//! formats but not for these.
use crate::fmt::Spec;

/// `%.15g` (the crate's C printf, `crate::fmt`).
pub fn g15(x: f64) -> String {
    crate::fmt::fmt_g(x, 15)
}

/// `%.20g`.
pub fn g20(x: f64) -> String {
    crate::fmt::fmt_g(x, 20)
}

/// Parse a conversion starting right after a `%`; returns the spec and the bytes consumed.
pub fn parse_spec(s: &str) -> Option<(Spec, usize)> {
    let b = s.as_bytes();
    let mut sp = Spec::default();
    let mut i = crate::fmt::read_flags(b, 0, &mut sp);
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
    let c = *b.get(i)?;
    if !b"eEfFgG".contains(&c) {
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

/// `snprintf` into a C buffer of `size` bytes: at most `size - 1` bytes survive (cut at a
/// character boundary).
pub fn snprintf1(size: usize, fmt: &str, x: f64) -> String {
    let mut s = sprintf1(fmt, x);
    if s.len() >= size {
        let mut k = size - 1;
        while !s.is_char_boundary(k) {
            k -= 1;
        }
        s.truncate(k);
    }
    s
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
                crate::fmt::write_spec(&mut out, &sp, x);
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
