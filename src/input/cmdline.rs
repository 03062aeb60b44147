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
    /// `-engine auto|exact|frozen_bed` (lmp-rs only): which engine runs the runs.
    pub engine: crate::engine::Choice,
    /// `-progress yes|no` (lmp-rs only): the terminal progress line of long runs
    /// (`crate::progress`; default yes, drawn only on an interactive terminal).
    pub progress: bool,
    /// `-cite none|screen|log|both|FILE`.
    pub cite: Option<String>,
    pub help: bool,
    /// `-version` / `--version` (lmp-rs only): print the version and exit.
    pub version: bool,
    pub skiprun: bool,
    pub nonbuf: bool,
    /// `-suffix` style(s) (`hybrid S1 S2` as three words): checked before the script as LAMMPS
    /// does (`input::accel::post_create`: the accelerator packages are missing); other
    /// suffixes are accepted and the base styles run.
    pub suffix: Vec<String>,
    /// `-package style args...`, each run as a `package` command before the script.
    pub packages: Vec<Vec<String>>,
    /// `-partition` words as given (`2x1`, `4`, ...); empty: no `-partition` (one world, no
    /// partition files). See [`CmdLine::worlds`].
    pub partition: Vec<String>,
}

impl CmdLine {
    /// The switches that set up an instance (echo, buffering, -skiprun, -twist-flip,
    /// -engine, -nocite), the same for the program and the library session.
    pub fn apply_settings(&self, lmp: &mut crate::lammps::Lammps) {
        let (es, el) = match self.echo.as_str() {
            "none" => (false, false),
            "screen" => (true, false),
            "both" => (true, true),
            _ => (false, true),
        };
        lmp.console.echo_screen = es;
        lmp.console.echo_log = el;
        lmp.console.nonbuf = self.nonbuf;
        lmp.update.skiprun = self.skiprun;
        lmp.compat_twist_flip = self.twist_flip;
        lmp.engine = self.engine;
        lmp.output.nocite = self.nocite || self.cite.as_deref() == Some("none");
    }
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
            engine: Default::default(),
            progress: true,
            cite: None,
            help: false,
            version: false,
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

/// The worlds one `-partition` word asks for, as LAMMPS's `Universe::add_world` reads it:
/// `MxN` = M worlds of N processes each, `N` = one world of N processes. Only digits and one
/// inner `x` are allowed, and both numbers must be at least 1.
pub fn partition_word(word: &str) -> Result<(usize, usize)> {
    let bad = || crate::err!("Invalid partition string '{}'", word);
    if word.is_empty() || !word.bytes().all(|b| b.is_ascii_digit() || b == b'x') {
        return Err(bad());
    }
    let (n, nper) = match word.split_once('x') {
        Some((m, n)) => {
            if m.is_empty() || n.is_empty() {
                return Err(bad());
            }
            (m.parse::<usize>().map_err(|_| bad())?, leading_int(n))
        }
        None => (1, word.parse::<usize>().map_err(|_| bad())?),
    };
    if n < 1 || nper < 1 {
        return Err(bad());
    }
    Ok((n, nper))
}

/// C `atoi` of digits possibly followed by more text (`1x3` -> 1).
fn leading_int(s: &str) -> usize {
    let d: String = s.chars().take_while(|c| c.is_ascii_digit()).collect();
    d.parse().unwrap_or(0)
}

impl CmdLine {
    /// Processes asked for by each world of `-partition`, in world order (empty without
    /// `-partition`).
    pub fn worlds(&self) -> Result<Vec<usize>> {
        let mut out = Vec::new();
        for w in &self.partition {
            let (n, nper) = partition_word(w)?;
            out.extend(std::iter::repeat_n(nper, n));
        }
        Ok(out)
    }
}

/// Parse `args` (without the program name).
pub fn parse(args: &[String]) -> Result<CmdLine> {
    let mut c = CmdLine::default();
    let mut i = 0;
    let mut kokkos_on = false;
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
            "-engine" => {
                let v = one(i)?;
                c.engine = crate::engine::Choice::parse(v)
                    .ok_or_else(|| crate::err!("Invalid command-line argument: {} {}", a, v))?;
                i += 2;
            }
            "-progress" => {
                let v = one(i)?;
                c.progress = match v.as_str() {
                    "yes" => true,
                    "no" => false,
                    _ => crate::bail!("Invalid command-line argument: {} {}", a, v),
                };
                i += 2;
            }
            "-cite" | "-c" => {
                c.cite = Some(one(i)?.clone());
                i += 2;
            }
            "-help" | "-h" => {
                c.help = true;
                i += 1;
            }
            "-version" | "--version" => {
                c.version = true;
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
            "-kokkos" | "-k" => {
                // `-k on|off [kokkos args ...]`; lmp-rs has no KOKKOS (checked after the loop)
                match args.get(i + 1).map(|s| s.as_str()) {
                    Some("on") => kokkos_on = true,
                    Some("off") => kokkos_on = false,
                    _ => bail!("Invalid command-line argument"),
                }
                i = until_dash(i + 2);
            }
            "-suffix" | "-sf" => {
                let s = one(i)?.clone();
                if s == "hybrid" {
                    if i + 3 >= args.len() {
                        return Err(bad(a));
                    }
                    c.suffix = args[i + 1..i + 4].to_vec();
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
                c.partition.extend(args[i + 1..end].iter().cloned());
                for w in &args[i + 1..end] {
                    partition_word(w)?;
                }
                i = end;
            }
            _ => return Err(bad(a)),
        }
    }
    if kokkos_on {
        bail!("Cannot use -kokkos on without KOKKOS installed");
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
        assert!(p("-in").is_err());
        assert!(p("--version").unwrap().version && p("-version").unwrap().version);
    }

    #[test]
    fn accelerator_switches() {
        assert_eq!(
            p("-k on -in x").unwrap_err().msg,
            "Cannot use -kokkos on without KOKKOS installed"
        );
        assert_eq!(
            p("-k on t 4 -in x").unwrap_err().msg,
            "Cannot use -kokkos on without KOKKOS installed"
        );
        assert_eq!(p("-k off -in x").unwrap().input.as_deref(), Some("x"));
        assert_eq!(p("-k").unwrap_err().msg, "Invalid command-line argument");
        assert_eq!(
            p("-k yes").unwrap_err().msg,
            "Invalid command-line argument"
        );
        assert_eq!(p("-sf gpu").unwrap().suffix, vec!["gpu".to_string()]);
        assert_eq!(p("-sf hybrid opt omp").unwrap().suffix.len(), 3);
        assert_eq!(
            p("-pk omp 4 -pk gpu 1 -in x").unwrap().packages,
            vec![
                vec!["omp".to_string(), "4".to_string()],
                vec!["gpu".to_string(), "1".to_string()]
            ]
        );
    }

    #[test]
    fn partitions() {
        assert_eq!(p("-partition 1").unwrap().worlds().unwrap(), vec![1]);
        assert_eq!(p("-p 2x1 -in x").unwrap().worlds().unwrap(), vec![1, 1]);
        assert_eq!(p("-p 8x2 4 5").unwrap().worlds().unwrap().len(), 10);
        assert_eq!(p("-p 2x3").unwrap().worlds().unwrap(), vec![3, 3]);
        assert!(p("").unwrap().worlds().unwrap().is_empty());
        for w in ["x2", "2x", "0x1", "2x0", "a", "0"] {
            assert_eq!(
                p(&format!("-p {}", w)).unwrap_err().msg,
                format!("Invalid partition string '{}'", w)
            );
        }
    }
}
