//! User-facing errors, printed LAMMPS-style as `ERROR: message (file:line)`, followed (as
//! LAMMPS does for errors raised by an input command) by `Last input line: ...` and, where the
//! error names one argument, a `^^^^` marker line under it (spec formats.md §7,
//! input-language.md §6).
//!
//! # What the parenthesis names
//! LAMMPS puts its own C++ source location there (`(src/input.cpp:314)`), which tells a user
//! nothing about their script. lmp-rs names the **script file and line of the command being
//! executed** instead (issue 2): `ERROR: Unknown command: fixx 1 all (in.x:3)`. The message
//! text before the parenthesis is LAMMPS's, so `grep ^ERROR` and searches for the wording
//! work as with LAMMPS, and tools that strip a trailing `(file:line)` strip ours as well.
//!
//! - The location is the first physical line of the logical line being executed (a command
//!   continued with `&` or a `"""` block is named by its first line); for a command run from
//!   inside another one (`if ... then`, `run N every M "cmd"`, `partition`) it is the line of
//!   the outer command; in an `include`d or `jump`ed-to file it is that file.
//! - Errors not tied to a script command — command-line mistakes, a missing `-in` file, a bad
//!   `-var`, or a library caller executing commands directly — keep lmp-rs's own Rust source
//!   location (`src/x.rs:NN`), which is what LAMMPS does for all errors.
//! - The Rust location is always kept in [`LmpError::location`]/[`LmpError::line`] (it also
//!   decides which errors LAMMPS reports without `Last input line`); the script location is
//!   [`LmpError::script`], set by the input reader (`Lammps::file`).
//! - Warnings keep their source location, as LAMMPS's.
use std::fmt;

/// Which LAMMPS error path this mirrors: `error->all` (plain `ERROR:`) or `error->one`
/// (`ERROR on proc 0:`, followed by an MPI abort and never by `Last input line`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    All,
    One,
}

/// What follows the message: LAMMPS prints the last input line for errors of input commands,
/// but not for errors of formula evaluation or lost atoms (its `NOLASTLINE`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LastLine {
    Show,
    Hide,
    /// Point at argument `i` (0-based, after the command name) of the command being run.
    Arg(usize),
    /// Resolved by the input dispatcher: the command rebuilt from its words (each followed by
    /// one blank), and the character range of the offending word in it.
    Marked {
        line: String,
        start: usize,
        len: usize,
    },
}

#[derive(Debug, Clone)]
pub struct LmpError {
    pub kind: ErrorKind,
    pub msg: String,
    /// Source location inside lmp-rs (`src/x.rs:NN`), shown in parentheses like LAMMPS's FLERR.
    pub location: &'static str,
    pub line: u32,
    pub last: LastLine,
    /// Script file and 1-based line of the command being executed, when the error comes from
    /// one; printed in the parenthesis instead of [`Self::location`].
    pub script: Option<(String, usize)>,
    /// A hint printed on its own line after the `ERROR` line(s) (LAMMPS prints no such line;
    /// the first line stays LAMMPS's text): `Did you mean 'fix'?`.
    pub hint: Option<String>,
}

pub type Result<T> = std::result::Result<T, LmpError>;

/// The abort text MPICH writes to stderr after an `error->one` (spec formats.md §7).
pub const MPI_ABORT_LINE: &str =
    "Abort(1) on node 0 (rank 0 in comm 0): application called MPI_Abort(MPI_COMM_WORLD, 1) - process 0";

/// LAMMPS's `https://docs.lammps.org/errNNNN` explanation pages, for the messages that carry
/// one in LAMMPS 22 Jul 2025 (checked against its output).
pub fn doc_code(msg: &str) -> Option<u32> {
    if msg.starts_with("Unknown identifier in data file") {
        Some(1)
    } else if msg.starts_with("Incorrect format in ") && msg.contains(" section of data file") {
        Some(2)
    } else if msg.starts_with("Lost atoms") {
        Some(8)
    } else if msg.starts_with("Substitution for illegal variable") {
        Some(13)
    } else if msg.starts_with("Numeric index ") && msg.contains(" is out of bounds") {
        Some(19)
    } else if msg.starts_with("Incorrect args for pair coefficients") {
        Some(21)
    } else if msg == "Energy was not tallied on needed timestep" {
        Some(22)
    } else if msg.starts_with("No fixes with time integration") {
        Some(28)
    } else if msg == "One or more atoms are time integrated more than once" {
        Some(32)
    } else if msg.ends_with("before simulation box is defined")
        && !(msg.starts_with("Fix ") && msg.ends_with(" command before simulation box is defined"))
    {
        // (Modify::add_fix's message has no link)
        Some(33)
    } else if msg.ends_with("after simulation box is defined") {
        Some(34)
    } else {
        None
    }
}

/// The explanation link LAMMPS adds to `msg`, if any.
pub fn doc_url(msg: &str) -> Option<String> {
    // LAMMPS links this one to the page rather than to a numbered entry
    if msg == "Set command before simulation box is defined" {
        return Some("https://docs.lammps.org/Errors_details.html".into());
    }
    doc_code(msg).map(|c| format!("https://docs.lammps.org/err{:04}", c))
}

/// `message` plus LAMMPS's optional explanation link, then ` (file:line)`.
pub fn with_location(msg: &str, location: &str, line: u32) -> String {
    with_where(msg, &format!("{}:{}", location, line))
}

/// `message` plus LAMMPS's optional explanation link, then ` (WHERE)`.
pub fn with_where(msg: &str, place: &str) -> String {
    match doc_url(msg) {
        Some(u) => format!("{}\nFor more information see {} ({})", msg, u, place),
        None => format!("{} ({})", msg, place),
    }
}

impl LmpError {
    pub fn all(msg: impl Into<String>, location: &'static str, line: u32) -> Self {
        LmpError {
            kind: ErrorKind::All,
            msg: msg.into(),
            location,
            line,
            last: LastLine::Show,
            script: None,
            hint: None,
        }
    }
    pub fn one(msg: impl Into<String>, location: &'static str, line: u32) -> Self {
        LmpError {
            kind: ErrorKind::One,
            msg: msg.into(),
            location,
            line,
            last: LastLine::Hide,
            script: None,
            hint: None,
        }
    }

    /// Attach the script location of the command that failed (kept if already set: the
    /// innermost source wins).
    pub fn in_script(mut self, source: &str, line: usize) -> Self {
        if self.script.is_none() {
            self.script = Some((source.to_string(), line));
        }
        self
    }

    /// Add a `Did you mean 'x'?` line when `word` is close to one of `names` (see
    /// [`closest`]).
    pub fn suggest<'a>(mut self, word: &str, names: impl IntoIterator<Item = &'a str>) -> Self {
        if let Some(n) = closest(word, names) {
            self.hint = Some(format!("Did you mean '{}'?", n));
        }
        self
    }

    /// The text inside the trailing parenthesis: `script:line` or `src/x.rs:line`.
    pub fn where_text(&self) -> String {
        match &self.script {
            Some((f, l)) => format!("{}:{}", f, l),
            None => format!("{}:{}", self.location, self.line),
        }
    }

    /// No `Last input line` (LAMMPS's `NOLASTLINE`).
    pub fn no_last_line(mut self) -> Self {
        self.last = LastLine::Hide;
        self
    }

    /// Mark argument `i` (0-based, after the command name) in the `Last input line`.
    pub fn at_arg(mut self, i: usize) -> Self {
        if self.last == LastLine::Show {
            self.last = LastLine::Arg(i);
        }
        self
    }

    /// Resolve an [`LastLine::Arg`] against the words of the command that failed.
    pub fn resolve_marker(&mut self, cmd: &str, args: &[String]) {
        if let LastLine::Arg(i) = self.last {
            let mut line = format!("{} ", cmd);
            let mut start = 0;
            let mut len = 0;
            for (k, a) in args.iter().enumerate() {
                if k == i {
                    start = line.len();
                    len = a.len();
                }
                line.push_str(a);
                line.push(' ');
            }
            self.last = if i < args.len() {
                LastLine::Marked { line, start, len }
            } else {
                LastLine::Show
            };
        }
    }

    /// The first line of the report: `ERROR: message` without the explanation link line.
    pub fn msg_line(&self) -> String {
        match self.kind {
            ErrorKind::All => format!("ERROR: {}", self.msg),
            ErrorKind::One => format!("ERROR on proc 0: {}", self.msg),
        }
    }

    /// Whether LAMMPS would follow this error with `Last input line:`. Formula evaluation
    /// errors (raised in the formula evaluator, or carrying its `Variable NAME: ` prefix) never
    /// are, nor are `error->one` errors.
    pub fn shows_last_line(&self) -> bool {
        if self.kind == ErrorKind::One || self.last == LastLine::Hide {
            return false;
        }
        // formula evaluation (input/formula/) and the formatting of immediate `$(...:fmt)`
        // values (by the raising file: a move of that code must keep this test true)
        if self.location.contains("input/formula/") || self.location.ends_with("input/cfmt.rs") {
            return false;
        }
        // messages LAMMPS raises without its input line (checked against its output)
        if [
            "Incorrect conversion in format string",
            "Unmatched triple quote in command",
        ]
        .contains(&self.msg.as_str())
        {
            return false;
        }
        if let Some(rest) = self.msg.strip_prefix("Variable ") {
            if let Some(p) = rest.find(": ") {
                if !rest[..p].contains(' ') {
                    return false;
                }
            }
        }
        true
    }

    /// The complete report as printed to screen and log: the `ERROR` line(s), then
    /// `Last input line:` (and a marker line) where LAMMPS prints them. `last_input` is the
    /// raw text of the command being executed (empty when none).
    pub fn report(&self, last_input: &str) -> String {
        let mut s = self.to_string();
        s.push('\n');
        if self.shows_last_line() && !last_input.is_empty() {
            match &self.last {
                LastLine::Marked { line, start, len } => {
                    let pre = "Last input line: ";
                    s.push_str(pre);
                    s.push_str(line);
                    s.push('\n');
                    s.push_str(&" ".repeat(pre.len() + start));
                    s.push_str(&"^".repeat((*len).max(1)));
                    s.push('\n');
                }
                _ => {
                    // LAMMPS shows the raw line with every run of white space (inside quotes
                    // too) as one blank
                    s.push_str("Last input line: ");
                    s.push_str(&last_input.split_whitespace().collect::<Vec<_>>().join(" "));
                    s.push('\n');
                }
            }
        }
        // after LAMMPS's own lines, so that its ERROR / Last input line block stays intact
        if let Some(h) = &self.hint {
            s.push_str(h);
            s.push('\n');
        }
        s
    }
}

impl fmt::Display for LmpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let body = with_where(&self.msg, &self.where_text());
        match self.kind {
            ErrorKind::All => write!(f, "ERROR: {}", body),
            ErrorKind::One => write!(f, "ERROR on proc 0: {}", body),
        }
    }
}

impl std::error::Error for LmpError {}

/// Levenshtein distance (insertions, deletions, substitutions; by characters).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for j in 0..b.len() {
            let up = row[j + 1];
            let sub = diag + usize::from(ca != b[j]);
            row[j + 1] = sub.min(up + 1).min(row[j] + 1);
            diag = up;
        }
    }
    row[b.len()]
}

/// The registered name closest to `word` within edit distance 2 (the first of equally close
/// ones, in the order given), for "Did you mean" hints. Words of up to three characters only
/// match at distance 1 (two edits of `foo` reach `fix`, which helps nobody), and an exact
/// match is no suggestion.
pub fn closest<'a>(word: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    if word.is_empty() || word.len() > 64 {
        return None;
    }
    let limit = if word.chars().count() <= 3 { 1 } else { 2 };
    let mut best: Option<(usize, &str)> = None;
    for n in names {
        if n == word {
            return None;
        }
        let d = edit_distance(word, n);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, n));
        }
    }
    best.map(|(_, n)| n)
}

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

/// `strerror` text for the common cases, as LAMMPS prints it.
pub fn sys_error(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "No such file or directory".to_string(),
        std::io::ErrorKind::PermissionDenied => "Permission denied".to_string(),
        _ => {
            let s = e.to_string();
            match s.find(" (os error") {
                Some(p) => s[..p].to_string(),
                None => s,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marker_under_argument() {
        let mut e =
            LmpError::all("Could not find thermo custom variable name: nosuch", "x", 1).at_arg(2);
        let w: Vec<String> = ["custom", "step", "v_nosuch"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        e.resolve_marker("thermo_style", &w);
        let r = e.report("thermo_style custom step v_nosuch");
        let lines: Vec<&str> = r.lines().collect();
        assert_eq!(
            lines[1],
            "Last input line: thermo_style custom step v_nosuch "
        );
        assert_eq!(lines[2], format!("{}^^^^^^^^", " ".repeat(42)));
    }

    #[test]
    fn script_location_and_hint() {
        let e = LmpError::all(
            "Unknown command: fixx 1 all nve/sphere",
            "src/input/mod.rs",
            9,
        )
        .in_script("in.x", 3)
        .suggest("fixx", ["fix", "fixes", "thermo"]);
        let r = e.report("fixx 1 all nve/sphere");
        assert_eq!(
            r,
            "ERROR: Unknown command: fixx 1 all nve/sphere (in.x:3)\n\
             Last input line: fixx 1 all nve/sphere\n\
             Did you mean 'fix'?\n"
        );
        // the innermost location wins; no script: the Rust source
        assert_eq!(e.clone().in_script("outer", 9).where_text(), "in.x:3");
        assert_eq!(LmpError::all("m", "src/a.rs", 4).where_text(), "src/a.rs:4");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(
            closest("nve/sphre", ["nve", "nve/sphere"]),
            Some("nve/sphere")
        );
        assert_eq!(closest("xyzzy", ["fix"]), None);
        assert_eq!(closest("fix", ["fix", "fixx"]), None);
        assert_eq!(closest("ab", ["xy"]), None);
        assert_eq!(closest("foo", ["fix"]), None);
        assert_eq!(closest("fx", ["fix"]), Some("fix"));
    }

    #[test]
    fn doc_links() {
        let e = LmpError::all(
            "Boundary command after simulation box is defined",
            "a.rs",
            3,
        );
        assert_eq!(
            e.to_string(),
            "ERROR: Boundary command after simulation box is defined\n\
             For more information see https://docs.lammps.org/err0034 (a.rs:3)"
        );
        let e = LmpError::all("Variable x: Invalid syntax in variable formula", "a.rs", 3);
        assert!(!e.shows_last_line());
        assert!(LmpError::all("Unknown command: x", "a.rs", 1).shows_last_line());
        assert!(!LmpError::one("x", "a.rs", 1).shows_last_line());
    }
}
