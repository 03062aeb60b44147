//! C `printf` number formatting, bit-exact with glibc, plus the {fmt} "{}" layout for doubles.
//!
//! Room: this module owns every textual rendering of numbers that must match LAMMPS byte for
//! byte (spec/formats.md §1): dump values (`%g`, `%d`, `%-1.16e`), thermo fields
//! (`% -14.8g`, `%10d `, `%14.4f`), `$(...)`/`${...}` substitution (`%.20g`/`%.15g`), user
//! formats from `dump_modify format` / `thermo_modify format`, and write_data's shortest
//! round-trip numbers. It depends on nothing else in the crate and must stay free of
//! simulation state.
//!
//! Digits always come from Rust's correctly rounded float formatting (`{:.*e}`, `{:.*}`,
//! `{:e}`), which rounds the exact binary value half-to-even exactly as glibc does; this module
//! only lays those digits out the way C (or {fmt}) does.
//!
//! Argument coercion in [`sprintf`] / [`CFormat`] (LAMMPS itself would hand the C library a
//! mismatched type, which is undefined; we pick the useful reading):
//! - an integer given to a float conversion (`%g %e %f`) is converted to `f64`;
//! - a float given to an integer conversion (`%d %i %u`) is truncated toward zero and
//!   saturated to the `i64` range (NaN gives 0), like a C cast `(bigint) x`;
//! - a number given to `%s` is printed with `%g` (the way LAMMPS prints numbers in messages);
//! - a string given to a numeric conversion is an error in [`sprintf`].

use std::fmt::Write as _;

/// One argument for [`sprintf`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CArg<'a> {
    Int(i64),
    Float(f64),
    Str(&'a str),
}

/// Flags and sizes of one `%` conversion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Spec {
    /// `-`: left-align in the field.
    pub left: bool,
    /// `+`: always print a sign.
    pub plus: bool,
    /// ` `: a blank in place of a `+` sign.
    pub space: bool,
    /// `#`: alternate form (keep the point / trailing zeros).
    pub alt: bool,
    /// `0`: pad with zeros after the sign.
    pub zero: bool,
    pub width: usize,
    pub prec: Option<usize>,
    /// One of `d i u e E f F g G s`.
    pub conv: u8,
}

impl Spec {
    fn is_int(&self) -> bool {
        matches!(self.conv, b'd' | b'i' | b'u')
    }
    fn is_float(&self) -> bool {
        matches!(self.conv, b'e' | b'E' | b'f' | b'F' | b'g' | b'G')
    }
}

/// Reads the flags `- + space # 0` of a conversion from `b[i..]` into `sp`; returns the index
/// after them.
pub(crate) fn read_flags(b: &[u8], mut i: usize, sp: &mut Spec) -> usize {
    while i < b.len() {
        match b[i] {
            b'-' => sp.left = true,
            b'+' => sp.plus = true,
            b' ' => sp.space = true,
            b'#' => sp.alt = true,
            b'0' => sp.zero = true,
            _ => break,
        }
        i += 1;
    }
    i
}

/// A piece of a parsed format string.
#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Lit(String),
    Conv(Spec),
}

/// A parsed C format string (`"%12.6e"`, `"%5d %3d %g"`, `"x = %g m"`), ready to render many
/// values without re-parsing. Used by `dump_modify format` and `thermo_modify format`.
#[derive(Clone, Debug, PartialEq)]
pub struct CFormat {
    segs: Vec<Seg>,
    nconv: usize,
}

impl CFormat {
    /// Parses a format string. Unknown conversions, `*` widths and a lone `%` at the end are
    /// errors; `%%` is a literal percent; length modifiers (`l ll h hh z j t L q`) are skipped.
    pub fn parse(s: &str) -> Result<CFormat, String> {
        let b = s.as_bytes();
        let mut segs = Vec::new();
        let mut lit = String::new();
        let mut nconv = 0;
        let mut i = 0;
        while i < b.len() {
            if b[i] != b'%' {
                // Copy a run of literal text (keeps UTF-8 intact).
                let start = i;
                while i < b.len() && b[i] != b'%' {
                    i += 1;
                }
                lit.push_str(&s[start..i]);
                continue;
            }
            i += 1;
            if i < b.len() && b[i] == b'%' {
                lit.push('%');
                i += 1;
                continue;
            }
            let mut sp = Spec::default();
            i = read_flags(b, i, &mut sp);
            let mut w: usize = 0;
            while i < b.len() && b[i].is_ascii_digit() {
                w = w.saturating_mul(10).saturating_add((b[i] - b'0') as usize);
                i += 1;
            }
            if w > 100_000 {
                return Err(format!("Format width too large in '{s}'"));
            }
            sp.width = w;
            if i < b.len() && b[i] == b'.' {
                i += 1;
                let mut p: usize = 0;
                while i < b.len() && b[i].is_ascii_digit() {
                    p = p.saturating_mul(10).saturating_add((b[i] - b'0') as usize);
                    i += 1;
                }
                if p > 100_000 {
                    return Err(format!("Format precision too large in '{s}'"));
                }
                sp.prec = Some(p);
            }
            if i < b.len() && b[i] == b'*' {
                return Err(format!("'*' width/precision not supported in '{s}'"));
            }
            while i < b.len() && matches!(b[i], b'l' | b'h' | b'z' | b'j' | b't' | b'L' | b'q') {
                i += 1;
            }
            if i >= b.len() {
                return Err(format!("Incomplete conversion at end of format '{s}'"));
            }
            match b[i] {
                c @ (b'd' | b'i' | b'u' | b'e' | b'E' | b'f' | b'F' | b'g' | b'G' | b's') => {
                    sp.conv = c;
                }
                _ => {
                    let c = s[i..].chars().next().unwrap_or('?');
                    return Err(format!("Unsupported conversion '%{c}' in format '{s}'"));
                }
            }
            i += 1;
            if !lit.is_empty() {
                segs.push(Seg::Lit(std::mem::take(&mut lit)));
            }
            segs.push(Seg::Conv(sp));
            nconv += 1;
        }
        if !lit.is_empty() {
            segs.push(Seg::Lit(lit));
        }
        Ok(CFormat { segs, nconv })
    }

    /// Splits a `format line "..."` string at blanks into one format per column, the way
    /// LAMMPS assigns the words of the line to the columns in order.
    pub fn split_line(line: &str) -> Result<Vec<CFormat>, String> {
        line.split_whitespace().map(CFormat::parse).collect()
    }

    /// Number of `%` conversions (not counting `%%`).
    pub fn nconv(&self) -> usize {
        self.nconv
    }

    /// The conversions' specs in order.
    pub fn specs(&self) -> impl Iterator<Item = &Spec> {
        self.segs.iter().filter_map(|s| match s {
            Seg::Conv(sp) => Some(sp),
            Seg::Lit(_) => None,
        })
    }

    /// True when the (first) conversion is an integer one (`%d %i %u`).
    pub fn is_int(&self) -> bool {
        self.specs().next().is_some_and(|s| s.is_int())
    }

    /// Appends the format applied to `x`; every conversion receives `x` (coerced as described
    /// in the module docs). Infallible.
    pub fn write_f64(&self, buf: &mut String, x: f64) {
        for seg in &self.segs {
            match seg {
                Seg::Lit(l) => buf.push_str(l),
                Seg::Conv(sp) => write_arg(buf, sp, CArg::Float(x)),
            }
        }
    }

    /// Appends the format applied to `n`; every conversion receives `n`. Infallible.
    pub fn write_i64(&self, buf: &mut String, n: i64) {
        for seg in &self.segs {
            match seg {
                Seg::Lit(l) => buf.push_str(l),
                Seg::Conv(sp) => write_arg(buf, sp, CArg::Int(n)),
            }
        }
    }

    /// Appends the format applied to a list of arguments, one per conversion.
    pub fn write_args(&self, buf: &mut String, args: &[CArg]) -> Result<(), String> {
        let mut it = args.iter();
        for seg in &self.segs {
            match seg {
                Seg::Lit(l) => buf.push_str(l),
                Seg::Conv(sp) => {
                    let a = it
                        .next()
                        .ok_or_else(|| "Too few arguments for format".to_string())?;
                    if matches!(a, CArg::Str(_)) && sp.conv != b's' {
                        return Err(format!(
                            "String argument given to numeric conversion '%{}'",
                            sp.conv as char
                        ));
                    }
                    write_arg(buf, sp, *a);
                }
            }
        }
        if it.next().is_some() {
            return Err("Too many arguments for format".to_string());
        }
        Ok(())
    }

    /// The format applied to `x` as a new string.
    pub fn format_f64(&self, x: f64) -> String {
        let mut s = String::new();
        self.write_f64(&mut s, x);
        s
    }

    /// The format applied to `n` as a new string.
    pub fn format_i64(&self, n: i64) -> String {
        let mut s = String::new();
        self.write_i64(&mut s, n);
        s
    }
}

/// C `sprintf(fmt, args...)`.
pub fn sprintf(fmt: &str, args: &[CArg]) -> Result<String, String> {
    let f = CFormat::parse(fmt)?;
    let mut s = String::new();
    f.write_args(&mut s, args)?;
    Ok(s)
}

fn f64_to_i64(x: f64) -> i64 {
    // `as` truncates toward zero, saturates, and maps NaN to 0.
    x as i64
}

fn write_arg(buf: &mut String, sp: &Spec, a: CArg) {
    match a {
        CArg::Str(s) => {
            if sp.conv == b's' {
                write_str_conv(buf, sp, s)
            } else {
                write_str_conv(buf, sp, "")
            }
        }
        CArg::Int(n) => {
            if sp.is_int() {
                write_int(buf, sp, n)
            } else if sp.is_float() {
                write_float(buf, sp, n as f64)
            } else {
                let t = n.to_string();
                write_str_conv(buf, sp, &t)
            }
        }
        CArg::Float(x) => {
            if sp.is_float() {
                write_float(buf, sp, x)
            } else if sp.is_int() {
                write_int(buf, sp, f64_to_i64(x))
            } else {
                let t = fmt_g(x, 6);
                write_str_conv(buf, sp, &t)
            }
        }
    }
}

fn pad(buf: &mut String, n: usize, c: char) {
    for _ in 0..n {
        buf.push(c);
    }
}

fn write_str_conv(buf: &mut String, sp: &Spec, s: &str) {
    let s = match sp.prec {
        Some(p) => match s.char_indices().nth(p) {
            Some((i, _)) => &s[..i],
            None => s,
        },
        None => s,
    };
    let n = s.chars().count();
    let fill = sp.width.saturating_sub(n);
    if sp.left {
        buf.push_str(s);
        pad(buf, fill, ' ');
    } else {
        pad(buf, fill, ' ');
        buf.push_str(s);
    }
}

/// Lays out `sign` + `body` in the field: blanks, or zeros after the sign when `zero` is set.
fn emit_field(buf: &mut String, sp: &Spec, sign: &str, body: &str, zero_ok: bool) {
    let len = sign.len() + body.len();
    let fill = sp.width.saturating_sub(len);
    if sp.left {
        buf.push_str(sign);
        buf.push_str(body);
        pad(buf, fill, ' ');
    } else if sp.zero && zero_ok {
        buf.push_str(sign);
        pad(buf, fill, '0');
        buf.push_str(body);
    } else {
        pad(buf, fill, ' ');
        buf.push_str(sign);
        buf.push_str(body);
    }
}

fn write_int(buf: &mut String, sp: &Spec, n: i64) {
    let (neg, mag): (bool, u64) = if sp.conv == b'u' {
        (false, n as u64)
    } else {
        (n < 0, n.unsigned_abs())
    };
    let mut digits = String::with_capacity(24);
    match sp.prec {
        // C: precision 0 with value 0 prints no digits.
        Some(0) if mag == 0 => {}
        _ => {
            let _ = write!(digits, "{mag}");
        }
    }
    if let Some(p) = sp.prec {
        if digits.len() < p {
            let mut z = String::with_capacity(p);
            pad(&mut z, p - digits.len(), '0');
            z.push_str(&digits);
            digits = z;
        }
    }
    let sign = if neg {
        "-"
    } else if sp.conv != b'u' && sp.plus {
        "+"
    } else if sp.conv != b'u' && sp.space {
        " "
    } else {
        ""
    };
    // C: the 0 flag is ignored when a precision is given.
    emit_field(buf, sp, sign, &digits, sp.prec.is_none());
}

/// A small stack buffer for formatting without allocation; overflow is reported.
struct StackBuf {
    b: [u8; 64],
    n: usize,
}

impl std::fmt::Write for StackBuf {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let bs = s.as_bytes();
        if self.n + bs.len() > self.b.len() {
            return Err(std::fmt::Error);
        }
        self.b[self.n..self.n + bs.len()].copy_from_slice(bs);
        self.n += bs.len();
        Ok(())
    }
}

/// Decimal digits and exponent of `|x|` rounded to `nd` significant digits (`nd >= 1`):
/// calls `f(digits, exp10)` where `digits` has exactly `nd` ASCII digits.
fn with_e_digits<R>(x: f64, nd: usize, f: impl FnOnce(&[u8], i32) -> R) -> R {
    let ax = x.abs();
    if nd > EXACT_DIGITS {
        // Rust's precision stops at 65,535; past EXACT_DIGITS the digits are zeros
        let s = format!("{:.*e}", EXACT_DIGITS - 1, ax);
        let (mut d, e) = split_e(s.as_bytes());
        d.resize(nd, b'0');
        return f(&d, e);
    }
    let mut sb = StackBuf { b: [0; 64], n: 0 };
    if write!(sb, "{:.*e}", nd - 1, ax).is_ok() {
        let (d, e) = split_e(&sb.b[..sb.n]);
        f(&d, e)
    } else {
        let s = format!("{:.*e}", nd - 1, ax);
        let (d, e) = split_e(s.as_bytes());
        f(&d, e)
    }
}

/// Digits after which every double's exact decimal expansion is zeros: at most 767
/// significant digits and 1,074 decimals.
const EXACT_DIGITS: usize = 1200;

/// Splits Rust's `d.ddde-5` into (digits without the point, exponent).
fn split_e(s: &[u8]) -> (Vec<u8>, i32) {
    let epos = s.iter().position(|&c| c == b'e').unwrap_or(s.len());
    let digits: Vec<u8> = s[..epos].iter().copied().filter(|c| *c != b'.').collect();
    let mut e: i32 = 0;
    let mut neg = false;
    for &c in s.get(epos + 1..).unwrap_or(&[]) {
        match c {
            b'-' => neg = true,
            b'0'..=b'9' => e = e * 10 + (c - b'0') as i32,
            _ => {}
        }
    }
    (digits, if neg { -e } else { e })
}

fn push_exp(body: &mut String, e: i32, upper: bool) {
    body.push(if upper { 'E' } else { 'e' });
    body.push(if e < 0 { '-' } else { '+' });
    let a = e.unsigned_abs();
    if a < 10 {
        body.push('0');
    }
    let _ = write!(body, "{a}");
}

fn strip_zeros(body: &mut String) {
    if body.contains('.') {
        while body.ends_with('0') {
            body.pop();
        }
        if body.ends_with('.') {
            body.pop();
        }
    }
}

/// Body (no sign) of `%.{prec}e` of |x|, finite x.
fn body_e(body: &mut String, x: f64, prec: usize, alt: bool, upper: bool) {
    with_e_digits(x, prec + 1, |d, e| {
        body.push(d[0] as char);
        if prec > 0 || alt {
            body.push('.');
        }
        for &c in &d[1..] {
            body.push(c as char);
        }
        push_exp(body, e, upper);
    });
}

/// Body (no sign) of `%.{prec}f` of |x|, finite x.
fn body_f(body: &mut String, x: f64, prec: usize, alt: bool) {
    if prec > EXACT_DIGITS {
        // past EXACT_DIGITS decimals the digits are zeros (Rust's precision stops at 65,535)
        let _ = write!(body, "{:.*}", EXACT_DIGITS, x.abs());
        pad(body, prec - EXACT_DIGITS, '0');
        return;
    }
    let _ = write!(body, "{:.*}", prec, x.abs());
    if prec == 0 && alt {
        body.push('.');
    }
}

/// Body (no sign) of `%.{prec}g` of |x|, finite x.
fn body_g(body: &mut String, x: f64, prec: usize, alt: bool, upper: bool) {
    let p = if prec == 0 { 1 } else { prec };
    let start = body.len();
    with_e_digits(x, p, |d, e| {
        if e >= -4 && (e as i64) < p as i64 {
            // Fixed notation with p - 1 - e decimals: the same p significant digits.
            if e >= 0 {
                let ip = (e as usize) + 1;
                for &c in &d[..ip] {
                    body.push(c as char);
                }
                if ip < d.len() || alt {
                    body.push('.');
                }
                for &c in &d[ip..] {
                    body.push(c as char);
                }
            } else {
                body.push_str("0.");
                pad(body, (-e - 1) as usize, '0');
                for &c in d {
                    body.push(c as char);
                }
            }
            if !alt {
                let mut tail = body.split_off(start);
                strip_zeros(&mut tail);
                body.push_str(&tail);
            }
        } else {
            body.push(d[0] as char);
            if d.len() > 1 || alt {
                body.push('.');
            }
            for &c in &d[1..] {
                body.push(c as char);
            }
            if !alt {
                let mut tail = body.split_off(start);
                strip_zeros(&mut tail);
                body.push_str(&tail);
            }
            push_exp(body, e, upper);
        }
    });
}

fn write_float(buf: &mut String, sp: &Spec, x: f64) {
    let upper = matches!(sp.conv, b'E' | b'F' | b'G');
    let neg = x.is_sign_negative();
    let sign = if neg {
        "-"
    } else if sp.plus {
        "+"
    } else if sp.space {
        " "
    } else {
        ""
    };
    if !x.is_finite() {
        let t = match (x.is_nan(), upper) {
            (true, false) => "nan",
            (true, true) => "NAN",
            (false, false) => "inf",
            (false, true) => "INF",
        };
        emit_field(buf, sp, sign, t, false);
        return;
    }
    let prec = sp.prec.unwrap_or(6);
    // Fast path: no field to lay out, append directly.
    if sp.width == 0 {
        buf.push_str(sign);
        match sp.conv {
            b'e' | b'E' => body_e(buf, x, prec, sp.alt, upper),
            b'f' | b'F' => body_f(buf, x, prec, sp.alt),
            _ => body_g(buf, x, prec, sp.alt, upper),
        }
        return;
    }
    let mut body = String::with_capacity(32);
    match sp.conv {
        b'e' | b'E' => body_e(&mut body, x, prec, sp.alt, upper),
        b'f' | b'F' => body_f(&mut body, x, prec, sp.alt),
        _ => body_g(&mut body, x, prec, sp.alt, upper),
    }
    emit_field(buf, sp, sign, &body, true);
}

fn plain_spec(conv: u8, prec: usize) -> Spec {
    Spec {
        conv,
        prec: Some(prec),
        ..Spec::default()
    }
}

/// Appends one floating conversion `sp` (`e E f F g G`) of `x`, flags and field included.
pub fn write_spec(buf: &mut String, sp: &Spec, x: f64) {
    write_float(buf, sp, x);
}

/// Appends C `%.{prec}g` of `x` (`%g` is `prec = 6`).
pub fn write_g(buf: &mut String, x: f64, prec: usize) {
    write_float(buf, &plain_spec(b'g', prec), x);
}

/// Appends C `%.{prec}e` of `x`.
pub fn write_e(buf: &mut String, x: f64, prec: usize) {
    write_float(buf, &plain_spec(b'e', prec), x);
}

/// Appends C `%.{prec}f` of `x`.
pub fn write_f(buf: &mut String, x: f64, prec: usize) {
    write_float(buf, &plain_spec(b'f', prec), x);
}

/// Appends C `%d` of `n` (plain decimal).
pub fn write_d(buf: &mut String, n: i64) {
    let _ = write!(buf, "{n}");
}

/// C `%.{prec}g` of `x`.
pub fn fmt_g(x: f64, prec: usize) -> String {
    let mut s = String::with_capacity(16);
    write_g(&mut s, x, prec);
    s
}

/// C `%.{prec}e` of `x`.
pub fn fmt_e(x: f64, prec: usize) -> String {
    let mut s = String::with_capacity(24);
    write_e(&mut s, x, prec);
    s
}

/// C `%.{prec}f` of `x`.
pub fn fmt_f(x: f64, prec: usize) -> String {
    let mut s = String::with_capacity(24);
    write_f(&mut s, x, prec);
    s
}

/// Appends C `%-1.16e` of `x`: dump box bounds and tilts (formats.md §2.1).
pub fn write_box(buf: &mut String, x: f64) {
    write_e(buf, x, 16);
}

/// Appends the {fmt} library's `"{}"` of a double (write_data, formats.md §1): shortest
/// round-trip digits, fixed notation for decimal exponents -4..=15, otherwise `d.ddde±XX`.
pub fn write_shortest(buf: &mut String, x: f64) {
    if x.is_nan() {
        buf.push_str(if x.is_sign_negative() { "-nan" } else { "nan" });
        return;
    }
    if x.is_sign_negative() {
        buf.push('-');
    }
    if x.is_infinite() {
        buf.push_str("inf");
        return;
    }
    let mut sb = StackBuf { b: [0; 64], n: 0 };
    let _ = write!(sb, "{:e}", x.abs());
    let (mut d, e) = split_e(&sb.b[..sb.n]);
    shortest_tie_to_even(x.abs(), &mut d, e);
    let nd = d.len() as i32;
    if (-4..16).contains(&e) {
        if e >= 0 {
            let ip = (e + 1) as usize;
            for i in 0..ip.max(d.len()) {
                if i == ip {
                    buf.push('.');
                }
                buf.push(if i < d.len() { d[i] as char } else { '0' });
            }
        } else {
            buf.push_str("0.");
            pad(buf, (-e - 1) as usize, '0');
            for &c in &d {
                buf.push(c as char);
            }
        }
    } else {
        buf.push(d[0] as char);
        if nd > 1 {
            buf.push('.');
            for &c in &d[1..] {
                buf.push(c as char);
            }
        }
        push_exp(buf, e, false);
    }
}

/// {fmt} (Dragonbox) and Rust both print the shortest digits that read back as `x`, the
/// closest of them to `x`; when two are equally close (`x` lies exactly half-way, e.g.
/// 1531527395372414.25 between ...414.2 and ...414.3) {fmt} takes the even last digit and
/// Rust may not. `d`/`e`: Rust's digits and decimal exponent, fixed up in place.
fn shortest_tie_to_even(x: f64, d: &mut [u8], e: i32) {
    let n = d.len();
    let last = d[n - 1];
    if (last - b'0') % 2 == 0 {
        return;
    }
    // the exact decimal expansion of x (a double has at most 767 significant digits)
    let exact = format!("{:.800e}", x);
    let (xd, xe) = split_e(exact.as_bytes());
    if xe != e || xd.len() <= n {
        return;
    }
    let tail_is_half = xd[n] == b'5' && xd[n + 1..].iter().all(|&c| c == b'0');
    if !tail_is_half {
        return;
    }
    if xd[..n - 1] != d[..n - 1] {
        return;
    }
    if xd[n - 1] + 1 == last {
        // Rust rounded the half up to an odd digit: take the even one below
        d[n - 1] = xd[n - 1];
    } else if xd[n - 1] == last && last != b'9' {
        d[n - 1] = last + 1;
    }
}

/// The {fmt} library's `"{}"` of a double, see [`write_shortest`].
pub fn shortest(x: f64) -> String {
    let mut s = String::with_capacity(24);
    write_shortest(&mut s, x);
    s
}

/// Thermo one/custom float field: C `% -14.8g` (formats.md §5.4).
pub fn thermo_float(x: f64) -> String {
    let mut s = String::with_capacity(16);
    write_thermo_float(&mut s, x);
    s
}

/// Appends a thermo one/custom float field, see [`thermo_float`].
pub fn write_thermo_float(buf: &mut String, x: f64) {
    let sp = Spec {
        left: true,
        space: true,
        width: 14,
        prec: Some(8),
        conv: b'g',
        ..Spec::default()
    };
    write_float(buf, &sp, x);
}

/// Thermo one/custom integer field: `%10d` followed by one blank (11 characters).
pub fn thermo_int(n: i64) -> String {
    let mut s = String::with_capacity(12);
    write_thermo_int(&mut s, n);
    s
}

/// Appends a thermo one/custom integer field, see [`thermo_int`].
pub fn write_thermo_int(buf: &mut String, n: i64) {
    let _ = write!(buf, "{n:>10} ");
}

/// Thermo multi float value: `%14.4f`.
pub fn thermo_multi_float(x: f64) -> String {
    let sp = Spec {
        width: 14,
        prec: Some(4),
        conv: b'f',
        ..Spec::default()
    };
    let mut s = String::with_capacity(16);
    write_float(&mut s, &sp, x);
    s
}

/// Thermo multi integer value: `%14d`.
pub fn thermo_multi_int(n: i64) -> String {
    format!("{n:>14}")
}

/// Thermo header cell: `name` centred in `width` blanks, the odd blank to the right; a name
/// at least as wide as the field is returned unchanged. Int columns use 11, floats 14.
pub fn center(name: &str, width: usize) -> String {
    let n = name.chars().count();
    if n >= width {
        return name.to_string();
    }
    let fill = width - n;
    let left = fill / 2;
    let mut s = String::with_capacity(width);
    pad(&mut s, left, ' ');
    s.push_str(name);
    pad(&mut s, fill - left, ' ');
    s
}

#[cfg(test)]
// Exact binary values are spelled out on purpose.
#[allow(clippy::excessive_precision, clippy::approx_constant)]
mod tests {
    use super::*;

    fn c(f: &str, x: f64) -> String {
        sprintf(f, &[CArg::Float(x)]).unwrap()
    }
    fn ci(f: &str, n: i64) -> String {
        sprintf(f, &[CArg::Int(n)]).unwrap()
    }

    /// Precisions past Rust's 65,535 (glibc takes them): the digits past the exact expansion
    /// are zeros, and the capped path gives what the direct one gives where both work.
    #[test]
    fn huge_precision() {
        let f = c("%.70000f", 1.5);
        assert_eq!(f.len(), 70002);
        assert!(f.starts_with("1.5") && f[3..].bytes().all(|b| b == b'0'));
        let e = c("%.70000e", 0.1);
        assert!(e.starts_with("1.000000000000000055511151231257827021181583404541015625000"));
        assert!(e.ends_with("0e-01") && e.len() == 70006);
        // %g strips the zeros again: the exact value of 0.1
        assert_eq!(
            c("%.70000g", 0.1),
            "0.1000000000000000055511151231257827021181583404541015625"
        );
        assert_eq!(c("%#.70000g", 5e-324).len(), 70006);
        for x in [1.0 / 3.0, 5e-324, 1.7976931348623157e308, 0.1] {
            for p in [1300usize, 2000] {
                let direct_e = format!("{:.*e}", p, x);
                let (m, ex) = direct_e.split_once('e').unwrap();
                let ex: i32 = ex.parse().unwrap();
                let want = format!("{}e{}{:02}", m, if ex < 0 { '-' } else { '+' }, ex.abs());
                assert_eq!(c(&format!("%.{}e", p), x), want);
                assert_eq!(c(&format!("%.{}f", p), x), format!("{:.*}", p, x));
            }
        }
    }

    #[test]
    fn shortest_ties_go_to_the_even_digit_as_fmt() {
        // exact halves between two 17-digit candidates (LAMMPS 22 Jul 2025 dump extxyz
        // Temperature= values)
        assert_eq!(shortest(1531527395372414.25), "1531527395372414.2");
        assert_eq!(shortest(1511788553578800.25), "1511788553578800.2");
        assert_eq!(shortest(3730506241656642.5), "3730506241656642.5");
        assert_eq!(shortest(0.1), "0.1");
        assert_eq!(shortest(92838114751180.72), "92838114751180.72");
    }

    #[test]
    fn g_examples_from_spec() {
        let cases: &[(f64, &str)] = &[
            (8.37758e-05, "8.37758e-05"),
            (0.0098, "0.0098"),
            (123456789.0, "1.23457e+08"),
            (123457.0, "123457"),
            (123456.789, "123457"),
            (-0.000821841, "-0.000821841"),
            (1e-07, "1e-07"),
            (-0.0, "-0"),
            (0.0, "0"),
            (0.0023, "0.0023"),
            (0.00199995, "0.00199995"),
            (25.0, "25"),
            (-2.18764e-05, "-2.18764e-05"),
            (1.5e-05, "1.5e-05"),
            (0.0001, "0.0001"),
            (1e-05, "1e-05"),
            (0.00001234567, "1.23457e-05"),
            (999999.0, "999999"),
            (999999.5, "1e+06"),
            (1e6, "1e+06"),
            (100000.0, "100000"),
            (1e100, "1e+100"),
            (1.5e-300, "1.5e-300"),
            (5e-324, "4.94066e-324"),
            (2.2250738585072014e-308, "2.22507e-308"),
            (f64::MAX, "1.79769e+308"),
            (1e16, "1e+16"),
            (0.1, "0.1"),
            (1.0 / 3.0, "0.333333"),
        ];
        for &(x, want) in cases {
            assert_eq!(fmt_g(x, 6), want, "x = {x:e}");
            assert_eq!(c("%g", x), want);
        }
    }

    #[test]
    fn g_rounding_edges() {
        assert_eq!(fmt_g(9.9999995, 6), "10");
        assert_eq!(fmt_g(9.9999995, 8), "9.9999995");
        assert_eq!(fmt_g(9.99999949, 7), "9.999999");
        assert_eq!(fmt_g(0.000099999995, 6), "0.0001");
        assert_eq!(fmt_g(0.0000999999, 6), "9.99999e-05");
        assert_eq!(fmt_g(0.5, 0), "0.5");
        assert_eq!(fmt_g(2.5, 1), "2");
        assert_eq!(fmt_g(3.5, 1), "4");
        assert_eq!(fmt_g(1.0 / 3.0, 20), "0.33333333333333331483");
        assert_eq!(fmt_g(1.0 / 3.0, 15), "0.333333333333333");
        assert_eq!(fmt_g(0.1 * 3.0, 15), "0.3");
        assert_eq!(fmt_g(0.1 * 3.0, 17), "0.30000000000000004");
        assert_eq!(fmt_g(1e15, 15), "1e+15");
        assert_eq!(fmt_g(123456789012345.0, 15), "123456789012345");
        assert_eq!(fmt_g(6e-07, 15), "6e-07");
    }

    #[test]
    fn g_nonfinite() {
        assert_eq!(fmt_g(f64::INFINITY, 6), "inf");
        assert_eq!(fmt_g(f64::NEG_INFINITY, 6), "-inf");
        assert_eq!(fmt_g(f64::NAN, 6), "nan");
        assert_eq!(fmt_g(-f64::NAN, 6), "-nan");
        assert_eq!(c("%G", f64::INFINITY), "INF");
        assert_eq!(c("%08g", f64::INFINITY), "     inf");
        assert_eq!(c("%+g", f64::NAN), "+nan");
        assert_eq!(c("%-6f|", f64::NEG_INFINITY), "-inf  |");
    }

    #[test]
    fn g_flags() {
        assert_eq!(c("%#g", 1.0), "1.00000");
        assert_eq!(c("%#g", 1e-7), "1.00000e-07");
        assert_eq!(c("%#.3g", 100.0), "100.");
        assert_eq!(c("%G", 1e-7), "1E-07");
        assert_eq!(c("%+g", 1.5), "+1.5");
        assert_eq!(c("% g", 1.5), " 1.5");
        assert_eq!(c("%010g", -1.5), "-0000001.5");
        assert_eq!(c("%-10g|", 1.5), "1.5       |");
        assert_eq!(c("%10g", 1.5), "       1.5");
        assert_eq!(c("%20.15g", 0.001), "               0.001");
        assert_eq!(c("%12.5g", 1.2e-5), "     1.2e-05");
        assert_eq!(c("%12.5g", 6.545e-09), "   6.545e-09");
    }

    #[test]
    fn e_and_f() {
        assert_eq!(c("%-1.16e", 0.0), "0.0000000000000000e+00");
        assert_eq!(c("%-1.16e", -0.005), "-5.0000000000000001e-03");
        assert_eq!(c("%-1.16e", 0.011), "1.0999999999999999e-02");
        assert_eq!(c("%-1.16e", 0.01 + 0.002), "1.2000000000000000e-02");
        assert_eq!(fmt_e(0.004998, 16), "4.9979999999999998e-03");
        assert_eq!(c("%12.6e", 0.001), "1.000000e-03");
        assert_eq!(c("%12.6e", -0.0042), "-4.200000e-03");
        assert_eq!(c("%10.4e", 1.4e-5), "1.4000e-05");
        assert_eq!(c("%e", 1e300), "1.000000e+300");
        assert_eq!(c("%E", 1e-300), "1.000000E-300");
        assert_eq!(c("%.0e", 2.5), "2e+00");
        assert_eq!(c("%#.0e", 2.5), "2.e+00");
        assert_eq!(c("%e", -0.0), "-0.000000e+00");
        assert_eq!(c("%e", 5e-324), "4.940656e-324");
        assert_eq!(c("%10.3f", 0.0), "     0.000");
        assert_eq!(c("%10.3f", 123456.789), "123456.789");
        assert_eq!(c("%10.4f", -0.0042), "   -0.0042");
        assert_eq!(c("%10.4f", 1.23e-6), "    0.0000");
        assert_eq!(c("%14.8f", 1.6e-5), "    0.00001600");
        assert_eq!(c("%.3f", 2.5), "2.500");
        assert_eq!(c("%.0f", 0.5), "0");
        assert_eq!(c("%.0f", 1.5), "2");
        assert_eq!(c("%#.0f", 1.0), "1.");
        assert_eq!(c("%.2f", -0.0001), "-0.00");
        assert_eq!(c("%F", 1.0), "1.000000");
        assert_eq!(c("%f", 1e20), "100000000000000000000.000000");
        assert_eq!(c("%+08.2f", 2.71828), "+0002.72");
        assert_eq!(fmt_f(332667249853732.1875, 4), "332667249853732.1875");
        assert_eq!(thermo_multi_float(0.0873), "        0.0873");
        assert_eq!(
            thermo_multi_float(332667249853732.1875),
            "332667249853732.1875"
        );
    }

    #[test]
    fn ints() {
        assert_eq!(ci("%d", 1), "1");
        assert_eq!(ci("%d", -1), "-1");
        assert_eq!(ci("%5d", 1), "    1");
        assert_eq!(ci("%-5d|", 1), "1    |");
        assert_eq!(ci("%03d", 1), "001");
        assert_eq!(ci("%03d", -1), "-01");
        assert_eq!(ci("%6d", 12), "    12");
        assert_eq!(ci("%+d", 5), "+5");
        assert_eq!(ci("% d", 5), " 5");
        assert_eq!(ci("%.3d", 5), "005");
        assert_eq!(ci("%08.3d", 5), "     005");
        assert_eq!(ci("%.0d", 0), "");
        assert_eq!(ci("%ld", i64::MIN), "-9223372036854775808");
        assert_eq!(ci("%lld", i64::MAX), "9223372036854775807");
        assert_eq!(ci("%i", 42), "42");
        assert_eq!(ci("%u", -1), "18446744073709551615");
        assert_eq!(ci("%10d", 0), "         0");
    }

    #[test]
    fn coercions_and_strings() {
        assert_eq!(ci("%g", 20), "20");
        assert_eq!(ci("%.3f", 2), "2.000");
        assert_eq!(c("%d", 2.9), "2");
        assert_eq!(c("%d", -2.9), "-2");
        assert_eq!(c("%d", f64::NAN), "0");
        assert_eq!(c("%d", 1e300), "9223372036854775807");
        assert_eq!(
            sprintf(
                "%s=%5s|%-5s|%.2s",
                &[
                    CArg::Str("a"),
                    CArg::Str("b"),
                    CArg::Str("c"),
                    CArg::Str("xyz")
                ]
            )
            .unwrap(),
            "a=    b|c    |xy"
        );
        assert_eq!(sprintf("%s", &[CArg::Float(1e-7)]).unwrap(), "1e-07");
        assert_eq!(sprintf("100%% %d", &[CArg::Int(3)]).unwrap(), "100% 3");
        assert!(sprintf("%d", &[CArg::Str("x")]).is_err());
        assert!(sprintf("%d %d", &[CArg::Int(1)]).is_err());
        assert!(sprintf("%d", &[CArg::Int(1), CArg::Int(2)]).is_err());
        assert!(sprintf("%q", &[]).is_err());
        assert!(sprintf("%", &[]).is_err());
        assert!(sprintf("%*d", &[CArg::Int(1)]).is_err());
        assert!(sprintf("%5", &[]).is_err());
    }

    #[test]
    fn line_formats() {
        let f = CFormat::parse("%8d %10.4e %d %g %g %.3f").unwrap();
        assert_eq!(f.nconv(), 6);
        let mut s = String::new();
        f.write_args(
            &mut s,
            &[
                CArg::Int(14),
                CArg::Float(1.4e-5),
                CArg::Int(20),
                CArg::Float(1.309e-7),
                CArg::Float(0.0),
                CArg::Float(2.5),
            ],
        )
        .unwrap();
        assert_eq!(s, "      14 1.4000e-05 20 1.309e-07 0 2.500");
        let cols = CFormat::split_line("%5d %3d %12.6e %12.6e %12.6e %10.3f %g").unwrap();
        assert_eq!(cols.len(), 7);
        assert!(cols[0].is_int() && !cols[2].is_int());
        assert_eq!(cols[0].format_i64(1), "    1");
        assert_eq!(cols[5].format_f64(123456.789), "123456.789");
        assert_eq!(cols[6].format_f64(123456789.0), "1.23457e+08");
        assert_eq!(CFormat::parse("x=%g m").unwrap().format_f64(2.0), "x=2 m");
        assert_eq!(CFormat::parse("%ld").unwrap().format_i64(7), "7");
        assert_eq!(CFormat::parse("%6d").unwrap().format_f64(12.0), "    12");
    }

    #[test]
    fn shortest_examples() {
        let cases: &[(f64, &str)] = &[
            (0.002299999732413455, "0.002299999732413455"),
            (0.0019999514851730903, "0.0019999514851730903"),
            (2500.0, "2500"),
            (123456789.0, "123456789"),
            (1e-07, "1e-07"),
            (-2.5e-12, "-2.5e-12"),
            (1e20, "1e+20"),
            (-1e-05, "-1e-05"),
            (123456.789, "123456.789"),
            (999.9999999999999, "999.9999999999999"),
            (0.0, "0"),
            (-0.0, "-0"),
            (0.0001, "0.0001"),
            (0.00012, "0.00012"),
            (1e16, "1e+16"),
            (1.5e16, "1.5e+16"),
            (1e15, "1000000000000000"),
            (1234567890123456.8, "1234567890123456.8"),
            (0.01, "0.01"),
            (24.999990079824144, "24.999990079824144"),
            (-3.115578079959361, "-3.115578079959361"),
            (5e-324, "5e-324"),
            (1e300, "1e+300"),
            (1e100, "1e+100"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "nan"),
        ];
        for &(x, want) in cases {
            assert_eq!(shortest(x), want, "x = {x:e}");
        }
    }

    #[test]
    fn thermo_helpers() {
        assert_eq!(thermo_float(3.3266725e14), " 3.3266725e+14");
        assert_eq!(thermo_float(-12345.678), "-12345.678    ");
        assert_eq!(thermo_float(0.0), " 0            ");
        assert_eq!(thermo_float(1.5), " 1.5          ");
        assert_eq!(thermo_float(6.3242726e20), " 6.3242726e+20");
        assert_eq!(thermo_float(0.026194829), " 0.026194829  ");
        assert_eq!(thermo_int(0), "         0 ");
        assert_eq!(thermo_int(10), "        10 ");
        assert_eq!(thermo_multi_int(4), "             4");
        assert_eq!(center("Step", 11), "   Step    ");
        assert_eq!(center("Temp", 14), "     Temp     ");
        assert_eq!(center("E_pair", 14), "    E_pair    ");
        assert_eq!(center("E_mol", 14), "    E_mol     ");
        assert_eq!(center("v_f", 14), "     v_f      ");
        assert_eq!(center("a_very_long_name", 14), "a_very_long_name");
        // The row and header of formats.md §5.4 "step v_f v_g".
        let row = [thermo_int(0), thermo_float(1.5), thermo_float(-12345.678)].join(" ");
        assert_eq!(row, "         0   1.5           -12345.678    ");
        let hdr = [center("Step", 11), center("v_f", 14), center("v_g", 14)].join(" ");
        assert_eq!(hdr, "   Step          v_f            v_g      ");
    }

    #[test]
    fn g_matches_reference_grid() {
        // Self-consistency over many magnitudes: %g equals the %e or %f form C would choose.
        let mut x = 1.2345678901234567e-310_f64;
        while x < 1e308 {
            for p in [1usize, 3, 6, 8, 15, 17] {
                let g = fmt_g(x, p);
                let e = format!("{:.*e}", p - 1, x);
                let exp: i32 = e.split('e').nth(1).unwrap().parse().unwrap();
                let want = if exp >= -4 && exp < p as i32 {
                    let mut f = format!("{:.*}", (p as i32 - 1 - exp) as usize, x);
                    strip_zeros(&mut f);
                    f
                } else {
                    let mut m = e.split('e').next().unwrap().to_string();
                    strip_zeros(&mut m);
                    let mut s = m;
                    push_exp(&mut s, exp, false);
                    s
                };
                assert_eq!(g, want, "x={x:e} p={p}");
                // %g text re-reads to a value that prints the same (dump round trips).
                let back: f64 = g.parse().unwrap();
                assert_eq!(fmt_g(back, p), g);
            }
            x *= 7.389056098930651;
        }
    }
}
