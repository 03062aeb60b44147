//! Command-line flags of the `lmp` binary (spec §7), parsed into [`CmdLine`].
//!
//! Only parsing and validation live here; acting on the flags is the caller's job.
use crate::bail;
use crate::error::Result;

/// Where output of one kind goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Dest {
    Default,
    None,
    File(String),
}

/// Parsed command line.
#[derive(Debug, Clone, PartialEq)]
pub struct CmdLine {
    /// `-in FILE`; `None`: read standard input. `-in none` gives `Some("none")`.
    pub input: Option<String>,
    /// `-var NAME V1 V2 ...` in command-line order.
    pub vars: Vec<(String, Vec<String>)>,
    pub log: Dest,
    pub screen: Dest,
    pub plog: Dest,
    pub pscreen: Dest,
    /// `-echo`: none|screen|log|both (default log).
    pub echo: String,
    pub nocite: bool,
    /// `-twist-flip` (lmp-rs only): reproduce LAMMPS's negation of the Marshall twist history
    /// when a pair's i/j order flips at a neighbor rebuild — a LAMMPS defect (spec
    /// granular.md §7.3), for bitwise comparisons with LAMMPS.
    pub twist_flip: bool,
    /// `-cite none|screen|log|both|FILE`.
    pub cite: Option<String>,
    pub help: bool,
    pub skiprun: bool,
    pub nonbuf: bool,
    /// `-suffix` style(s): accepted and recorded; lmp-rs has no accelerated variants, so the
    /// base styles run (what LAMMPS does for styles lacking the suffixed variant).
    pub suffix: Vec<String>,
    /// `-package style args...`, each run as a `package` command before the script.
    pub packages: Vec<Vec<String>>,
    /// `-partition` words (only one world is supported: `1` or `1x1`).
    pub partition: Vec<String>,
}

impl Default for CmdLine {
    fn default() -> Self {
        CmdLine {
            input: None,
            vars: Vec::new(),
            log: Dest::Default,
            screen: Dest::Default,
            plog: Dest::Default,
            pscreen: Dest::Default,
            echo: "log".into(),
            nocite: false,
            twist_flip: false,
            cite: None,
            help: false,
            skiprun: false,
            nonbuf: false,
            suffix: Vec::new(),
            packages: Vec::new(),
            partition: Vec::new(),
        }
    }
}

fn dest(s: &str) -> Dest {
    if s == "none" {
        Dest::None
    } else {
        Dest::File(s.to_string())
    }
}

/// Number of worlds a `-partition` word asks for (`MxN` = M worlds, `N` = 1 world).
fn worlds(word: &str) -> Option<usize> {
    match word.split_once('x') {
        Some((m, n)) => {
            let m: usize = m.parse().ok()?;
            let _n: usize = n.parse().ok()?;
            Some(m)
        }
        None => word.parse::<usize>().ok().map(|_| 1),
    }
}

/// Parse `args` (without the program name).
pub fn parse(args: &[String]) -> Result<CmdLine> {
    let mut c = CmdLine::default();
    let mut i = 0;
    let bad =
        |a: &str| -> crate::error::LmpError { crate::err!("Invalid command-line argument: {}", a) };
    // Words after `i` up to the next one starting with '-'.
    let until_dash = |from: usize| -> usize {
        let mut j = from;
        while j < args.len() && !args[j].starts_with('-') {
            j += 1;
        }
        j
    };
    while i < args.len() {
        let a = args[i].as_str();
        let one = |i: usize| -> Result<&String> { args.get(i + 1).ok_or_else(|| bad(a)) };
        match a {
            "-in" | "-i" => {
                c.input = Some(one(i)?.clone());
                i += 2;
            }
            "-var" | "-v" => {
                let name = one(i)?.clone();
                // The first value may start with '-' (`-var x -1`).
                if i + 2 >= args.len() {
                    return Err(bad(a));
                }
                let end = until_dash(i + 3);
                c.vars.push((name, args[i + 2..end].to_vec()));
                i = end;
            }
            "-log" | "-l" => {
                c.log = dest(one(i)?);
                i += 2;
            }
            "-screen" | "-sc" => {
                c.screen = dest(one(i)?);
                i += 2;
            }
            "-plog" | "-pl" => {
                c.plog = dest(one(i)?);
                i += 2;
            }
            "-pscreen" | "-ps" => {
                c.pscreen = dest(one(i)?);
                i += 2;
            }
            "-echo" | "-e" => {
                let v = one(i)?;
                if !matches!(v.as_str(), "none" | "screen" | "log" | "both") {
                    bail!("Invalid command-line argument: {} {}", a, v);
                }
                c.echo = v.clone();
                i += 2;
            }
            "-nocite" | "-nc" => {
                c.nocite = true;
                i += 1;
            }
            "-twist-flip" => {
                c.twist_flip = true;
                i += 1;
            }
            "-cite" | "-c" => {
                c.cite = Some(one(i)?.clone());
                i += 2;
            }
            "-help" | "-h" => {
                c.help = true;
                i += 1;
            }
            "-skiprun" | "-sr" => {
                c.skiprun = true;
                i += 1;
            }
            "-nonbuf" | "-nb" => {
                c.nonbuf = true;
                i += 1;
            }
            "-suffix" | "-sf" => {
                let s = one(i)?.clone();
                if s == "hybrid" {
                    if i + 3 >= args.len() {
                        return Err(bad(a));
                    }
                    c.suffix = args[i + 2..i + 4].to_vec();
                    i += 4;
                } else {
                    c.suffix = vec![s];
                    i += 2;
                }
            }
            "-package" | "-pk" => {
                one(i)?;
                let end = until_dash(i + 2);
                c.packages.push(args[i + 1..end].to_vec());
                i = end;
            }
            "-partition" | "-p" => {
                let end = until_dash(i + 1);
                if end == i + 1 {
                    return Err(bad(a));
                }
                c.partition = args[i + 1..end].to_vec();
                let mut total = 0;
                for w in &c.partition {
                    total += worlds(w).ok_or_else(|| bad(w))?;
                }
                if total != 1 {
                    // One process: only a single world fits, as LAMMPS on one rank says.
                    bail!("Processor partitions do not match number of allocated processors");
                }
                i = end;
            }
            _ => return Err(bad(a)),
        }
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Result<CmdLine> {
        parse(&s.split_whitespace().map(String::from).collect::<Vec<_>>())
    }

    #[test]
    fn flags() {
        let c =
            p("-in in.x -var T 500 -var x -1 -v list a b c -log none -sc out -echo both -nc -sr")
                .unwrap();
        assert_eq!(c.input.as_deref(), Some("in.x"));
        assert_eq!(c.vars[0], ("T".into(), vec!["500".into()]));
        assert_eq!(c.vars[1], ("x".into(), vec!["-1".into()]));
        assert_eq!(c.vars[2].1.len(), 3);
        assert_eq!((c.log, c.screen), (Dest::None, Dest::File("out".into())));
        assert!(c.nocite && c.skiprun && c.echo == "both");
        assert_eq!(
            p("-var x -1 -2").unwrap_err().msg,
            "Invalid command-line argument: -2"
        );
        assert_eq!(
            p("-bogus").unwrap_err().msg,
            "Invalid command-line argument: -bogus"
        );
        assert!(p("-partition 1").is_ok());
        assert!(p("-partition 2x1").is_err());
        assert!(p("-in").is_err());
    }
}
