//! User-facing errors, printed LAMMPS-style as `ERROR: message (file:line)`.
use std::fmt;

/// Which LAMMPS error path this mirrors: `error->all` (plain `ERROR:`) or `error->one`
/// (`ERROR on proc 0:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    All,
    One,
}

#[derive(Debug, Clone)]
pub struct LmpError {
    pub kind: ErrorKind,
    pub msg: String,
    /// Source location inside lmp-rs (`src/x.rs:NN`), shown in parentheses like LAMMPS's FLERR.
    pub location: &'static str,
    pub line: u32,
}

pub type Result<T> = std::result::Result<T, LmpError>;

impl LmpError {
    pub fn all(msg: impl Into<String>, location: &'static str, line: u32) -> Self {
        LmpError {
            kind: ErrorKind::All,
            msg: msg.into(),
            location,
            line,
        }
    }
    pub fn one(msg: impl Into<String>, location: &'static str, line: u32) -> Self {
        LmpError {
            kind: ErrorKind::One,
            msg: msg.into(),
            location,
            line,
        }
    }
}

impl fmt::Display for LmpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            ErrorKind::All => write!(f, "ERROR: {} ({}:{})", self.msg, self.location, self.line),
            ErrorKind::One => {
                write!(
                    f,
                    "ERROR on proc 0: {} ({}:{})",
                    self.msg, self.location, self.line
                )
            }
        }
    }
}

impl std::error::Error for LmpError {}

/// `err!("fmt", args..)` builds an `error->all`-style `LmpError` at the call site.
#[macro_export]
macro_rules! err {
    ($($arg:tt)*) => {
        $crate::error::LmpError::all(format!($($arg)*), file!(), line!())
    };
}

/// `err_one!(..)`: the `error->one` flavour (`ERROR on proc 0:`).
#[macro_export]
macro_rules! err_one {
    ($($arg:tt)*) => {
        $crate::error::LmpError::one(format!($($arg)*), file!(), line!())
    };
}

/// `bail!(..)`: return early with an `err!`.
#[macro_export]
macro_rules! bail {
    ($($arg:tt)*) => {
        return Err($crate::err!($($arg)*))
    };
}
