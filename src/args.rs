//! Typed readers for command arguments: numbers, integers, booleans, type ranges.
//!
//! These follow LAMMPS's `utils::numeric`, `utils::inumeric`, `utils::bounds` rules and error
//! texts, so scripts fail with the messages users know.
use crate::bail;
use crate::error::Result;

/// LAMMPS `utils::is_double`: `[+-]? (digits [. digits?] | . digits) ([eE] [+-]? digits)?`.
pub fn is_float_syntax(s: &str) -> bool {
    // [+-]? (digits [. digits?] | . digits) ([eE] [+-]? digits)?
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut nd = i - start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let s2 = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        nd += i - s2;
    }
    if nd == 0 {
        return false;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let s3 = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == s3 {
            return false;
        }
    }
    i == b.len()
}

/// A floating point argument (LAMMPS `utils::numeric`).
pub fn numeric(s: &str) -> Result<f64> {
    if s.is_empty() {
        bail!("Expected floating point parameter instead of NULL or empty string in input script or data file");
    }
    if !is_float_syntax(s) {
        bail!(
            "Expected floating point parameter instead of '{}' in input script or data file",
            s
        );
    }
    let x = s.parse::<f64>().map_err(|_| {
        crate::err!(
            "Expected floating point parameter instead of '{}' in input script or data file",
            s
        )
    })?;
    if !x.is_finite() {
        bail!(
            "Floating point number {} in input script or data file is out of range",
            s
        );
    }
    Ok(x)
}

/// An integer argument (LAMMPS `utils::inumeric` / `bnumeric`).
pub fn inumeric(s: &str) -> Result<i64> {
    let b = s.as_bytes();
    let digits = if !b.is_empty() && (b[0] == b'+' || b[0] == b'-') {
        &b[1..]
    } else {
        b
    };
    if digits.is_empty() || !digits.iter().all(|c| c.is_ascii_digit()) {
        bail!(
            "Expected integer parameter instead of '{}' in input script or data file",
            s
        );
    }
    s.parse::<i64>()
        .map_err(|_| crate::err!("Integer {} in input script or data file is out of range", s))
}

/// A 32-bit integer argument (LAMMPS `utils::inumeric`, which returns an `int`).
pub fn inumeric32(s: &str) -> Result<i64> {
    let n = inumeric(s)?;
    if n < i32::MIN as i64 || n > i32::MAX as i64 {
        bail!("Integer {} in input script or data file is out of range", s);
    }
    Ok(n)
}

/// yes/no, on/off, true/false (LAMMPS `utils::logical`).
pub fn logical(s: &str) -> Result<bool> {
    match s {
        "yes" | "on" | "true" => Ok(true),
        "no" | "off" | "false" => Ok(false),
        _ => bail!(
            "Expected boolean parameter instead of '{}' in input script or data file",
            s
        ),
    }
}

/// A type range `N`, `*`, `N*`, `*N`, `M*N` resolved against 1..=nmax (`utils::bounds`).
pub fn bounds(s: &str, nmin: i64, nmax: i64) -> Result<(i64, i64)> {
    let (lo, hi) = if let Some(p) = s.find('*') {
        let a = &s[..p];
        let b = &s[p + 1..];
        let lo = if a.is_empty() { nmin } else { inumeric(a)? };
        let hi = if b.is_empty() { nmax } else { inumeric(b)? };
        (lo, hi)
    } else {
        let v = inumeric(s)?;
        (v, v)
    };
    if lo < nmin || hi > nmax || lo > hi {
        bail!("Numeric index {} is out of bounds ({}-{})", s, nmin, nmax);
    }
    Ok((lo, hi))
}

/// Argument cursor with LAMMPS-style "Illegal X command" errors for missing values.
pub struct Args<'a> {
    pub cmd: &'a str,
    pub words: &'a [String],
}

impl<'a> Args<'a> {
    pub fn new(cmd: &'a str, words: &'a [String]) -> Self {
        Args { cmd, words }
    }
    pub fn get(&self, i: usize) -> Result<&'a str> {
        match self.words.get(i) {
            Some(s) => Ok(s.as_str()),
            None => bail!("Illegal {} command: missing argument(s)", self.cmd),
        }
    }
    pub fn f(&self, i: usize) -> Result<f64> {
        numeric(self.get(i)?)
    }
    pub fn i(&self, i: usize) -> Result<i64> {
        inumeric(self.get(i)?)
    }
    pub fn need(&self, n: usize) -> Result<()> {
        if self.words.len() < n {
            bail!("Illegal {} command: missing argument(s)", self.cmd);
        }
        Ok(())
    }
    pub fn exactly(&self, n: usize) -> Result<()> {
        if self.words.len() != n {
            bail!(
                "Illegal {} command: expected {} argument(s) but found {}",
                self.cmd,
                n,
                self.words.len()
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn numbers() {
        assert_eq!(numeric(".5").unwrap(), 0.5);
        assert_eq!(numeric("5.").unwrap(), 5.0);
        assert_eq!(numeric("1.5E+1").unwrap(), 15.0);
        assert_eq!(numeric("+2").unwrap(), 2.0);
        assert!(numeric("abc").is_err());
        assert!(numeric("0x10").is_err());
        assert!(numeric("1e").is_err());
        assert!(inumeric("1e3").is_err());
        assert_eq!(inumeric("-12").unwrap(), -12);
        assert_eq!(bounds("*", 1, 3).unwrap(), (1, 3));
        assert_eq!(bounds("2*", 1, 3).unwrap(), (2, 3));
        assert_eq!(bounds("*2", 1, 3).unwrap(), (1, 2));
        assert!(bounds("4", 1, 3).is_err());
    }
}
