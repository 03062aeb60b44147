//! The LAMMPS input language: reading, substitution, word splitting, variables, formulas,
//! `if` Booleans and the command line — and the dispatch of each command (LAMMPS `Input`).
//!
//! Room: this file owns the per-command pipeline (echo → comment strip → `$` substitution →
//! words → dispatch) and the flow-control commands; every other command is looked up in
//! `crate::commands::COMMANDS`.
pub mod accel;
pub(crate) mod cfmt;
pub mod cmdline;
pub mod env;
pub mod formula;
pub mod ifexpr;
pub mod reader;
pub(crate) mod strmatch;
pub mod subst;
pub mod suggest;
pub mod variable;
pub mod words;

use crate::error::Result;
use crate::lammps::Lammps;
use crate::{bail, err};

/// Commands handled here rather than in the command registry.
pub const INPUT_COMMANDS: &[&str] = &[
    "clear",
    "echo",
    "if",
    "include",
    "jump",
    "label",
    "log",
    "next",
    "package",
    "partition",
    "print",
    "python",
    "quit",
    "shell",
    "suffix",
    "variable",
    "run",
];

pub fn is_input_command(name: &str) -> bool {
    INPUT_COMMANDS.contains(&name)
}

/// Ends input processing: `quit N`.
#[derive(Debug)]
pub struct Quit(pub i32);

/// What stopped input processing.
pub enum Stop {
    Error(crate::error::LmpError),
    Quit(i32),
}

impl From<crate::error::LmpError> for Stop {
    fn from(e: crate::error::LmpError) -> Self {
        Stop::Error(e)
    }
}

impl Lammps {
    /// Read and execute the script until its end (LAMMPS `Input::file`).
    /// Errors get the script file and line of the command being executed (see
    /// `crate::error`): a reader error during a label search, the `jump` that started it.
    pub fn file(&mut self) -> std::result::Result<(), Stop> {
        let mut at: Option<(String, usize)> = None;
        let here = |e: crate::error::LmpError, at: &Option<(String, usize)>| match at {
            Some((f, l)) => Stop::Error(e.in_script(f, *l)),
            None => Stop::Error(e),
        };
        loop {
            let line = match self.reader.next_line() {
                Ok(Some(l)) => l,
                Ok(None) => return Ok(()),
                Err(e) => return Err(here(e, &at)),
            };
            at = Some((line.source.clone(), line.line));
            self.console.echo(&line.text);
            match self.one(&line.text) {
                Err(Stop::Error(e)) => return Err(here(e, &at)),
                r => r?,
            }
        }
    }

    /// Process one command line (already joined), with echo of substitutions.
    pub fn one(&mut self, text: &str) -> std::result::Result<(), Stop> {
        // LAMMPS reports the raw line (before comment removal and substitution)
        self.last_line = text.to_string();
        let mut stripped = words::strip_comment(text).to_string();
        // LAMMPS Input::parse: known non-ASCII look-alikes are replaced, with one warning a run
        if let Some(s) = words::utf8_subst(&stripped) {
            stripped = s;
            if !self.utf8_warned {
                self.utf8_warned = true;
                crate::warning!(
                    self.console,
                    "Detected non-ASCII characters in input. Will try to continue by replacing with ASCII equivalents where known."
                );
            }
        }
        let mut progress: Vec<String> = Vec::new();
        let substituted = {
            let mut cb = |s: &str| progress.push(s.to_string());
            subst::substitute(&stripped, &self.vars, &*self, Some(&mut cb))?
        };
        for p in progress {
            self.console.echo(&p);
        }
        let w = words::split_words(&substituted)?;
        if w.is_empty() {
            return Ok(());
        }
        self.execute(&w[0], &w[1..])
    }

    /// Execute one command given as words. An error that names one argument gets its
    /// `^^^^` marker resolved against these words.
    pub fn execute(&mut self, cmd: &str, args: &[String]) -> std::result::Result<(), Stop> {
        match self.execute_words(cmd, args) {
            Err(Stop::Error(mut e)) => {
                e.resolve_marker(cmd, args);
                if e.hint.is_none() && suggest::is_unknown_word(&e.msg) {
                    if let (Some(w), Some(k)) = (
                        suggest::named_word(&e.msg, args),
                        suggest::keywords(cmd, args),
                    ) {
                        e = e.suggest(w, k.iter().copied());
                    }
                }
                Err(Stop::Error(e))
            }
            r => r,
        }
    }

    /// `shell cmd args`: LAMMPS's built-in `cd`, `mkdir`, `mv`, `rm [-f]`, `rmdir`, `putenv`;
    /// any other command is joined with spaces and run by the system shell (`sh -c`, as C's
    /// `system()`), its output going straight to the terminal. Failures are WARNINGs worded as
    /// LAMMPS words them; the screen and log are flushed first so the output keeps its place.
    fn shell(&mut self, args: &[String]) -> crate::error::Result<()> {
        if args.is_empty() {
            crate::bail!("Illegal shell command: missing argument(s)");
        }
        // the C library's message for an errno (io::Error adds " (os error N)")
        fn syserr(e: &std::io::Error) -> String {
            let s = e.to_string();
            match s.rfind(" (os error ") {
                Some(p) => s[..p].to_string(),
                None => s,
            }
        }
        let narg = args.len();
        let con = &mut self.console;
        match args[0].as_str() {
            "cd" => {
                if narg != 2 {
                    crate::bail!(
                        "Illegal shell command: expected 2 argument but found {}",
                        narg
                    );
                }
                if let Err(e) = std::env::set_current_dir(&args[1]) {
                    crate::warning!(
                        con,
                        "Shell command 'cd {}' failed with error '{}'",
                        args[1],
                        syserr(&e)
                    );
                }
            }
            "mkdir" | "rmdir" | "putenv" | "rm" if narg < 2 => {
                crate::bail!("Illegal shell {} command: missing argument(s)", args[0]);
            }
            // as LAMMPS: file commands and other programs on rank 0 only
            "mkdir" | "rmdir" | "rm" if !crate::lineio::writes_files() => {}
            "mv" if narg == 3 && !crate::lineio::writes_files() => {}
            c if !matches!(c, "cd" | "putenv" | "mkdir" | "rmdir" | "rm" | "mv")
                && !crate::lineio::writes_files() => {}
            "mkdir" => {
                for a in &args[1..] {
                    if std::path::Path::new(a).is_dir() {
                        continue;
                    }
                    if let Err(e) = std::fs::create_dir_all(a) {
                        crate::warning!(
                            con,
                            "Shell command 'mkdir {}' failed with error '{}'",
                            a,
                            syserr(&e)
                        );
                    }
                }
            }
            "rmdir" => {
                for a in &args[1..] {
                    if let Err(e) = std::fs::remove_dir(a) {
                        crate::warning!(
                            con,
                            "Shell command 'rmdir {}' failed with error '{}'",
                            a,
                            syserr(&e)
                        );
                    }
                }
            }
            "rm" => {
                let quiet = args[1] == "-f";
                for a in &args[if quiet { 2 } else { 1 }..] {
                    if let Err(e) = std::fs::remove_file(a) {
                        if !quiet {
                            crate::warning!(
                                con,
                                "Shell command 'rm {}' failed with error '{}'",
                                a,
                                syserr(&e)
                            );
                        }
                    }
                }
            }
            "putenv" => {
                for a in &args[1..] {
                    match a.split_once('=') {
                        Some((k, v)) if !k.is_empty() => std::env::set_var(k, v),
                        Some(_) => {
                            crate::warning!(
                                con,
                                "Shell command 'putenv {}' failed with error 'Invalid argument'",
                                a
                            )
                        }
                        None => std::env::set_var(a, ""),
                    }
                }
            }
            "mv" => {
                if narg != 3 {
                    crate::bail!(
                        "Illegal shell command: expected 3 argument but found {}",
                        narg
                    );
                }
                if std::path::Path::new(&args[2]).is_dir() {
                    con.flush();
                    let ok = std::process::Command::new("sh")
                        .arg("-c")
                        .arg(format!("mv {} {}", args[1], args[2]))
                        .status()
                        .map(|s| s.success())
                        .unwrap_or(false);
                    if !ok {
                        crate::warning!(
                            con,
                            "Shell command 'mv {} {}' returned with non-zero status",
                            args[1],
                            args[2]
                        );
                    }
                } else if let Err(e) = std::fs::rename(&args[1], &args[2]) {
                    crate::warning!(
                        con,
                        "Shell command 'mv {} {}' failed with error '{}'",
                        args[1],
                        args[2],
                        syserr(&e)
                    );
                }
            }
            _ => {
                let cmd = args.join(" ");
                con.flush();
                let ok = std::process::Command::new("sh")
                    .arg("-c")
                    .arg(&cmd)
                    .status()
                    .map(|s| s.success())
                    .unwrap_or(false);
                if !ok {
                    crate::warning!(con, "Shell command {} returned with non-zero status", cmd);
                }
            }
        }
        Ok(())
    }

    fn execute_words(&mut self, cmd: &str, args: &[String]) -> std::result::Result<(), Stop> {
        crate::force::vflag::note_command(self, cmd, args);
        match cmd {
            "quit" => {
                if args.len() > 1 {
                    return Err(err!(
                        "Illegal quit command: expected 0 or 1 argument but found {}",
                        args.len()
                    )
                    .into());
                }
                let n = match args.first() {
                    Some(a) => crate::args::inumeric(a)? as i32,
                    None => 0,
                };
                return Err(Stop::Quit(n));
            }
            "label" => {
                if args.len() != 1 {
                    return Err(err!(
                        "Illegal label command: expected 1 argument but found {}",
                        args.len()
                    )
                    .into());
                }
            }
            "jump" => {
                if args.is_empty() || args.len() > 2 {
                    return Err(err!(
                        "Illegal jump command: expected 1 or 2 argument(s) but found {}",
                        args.len()
                    )
                    .into());
                }
                if self.reader.take_skip_next_jump() {
                    return Ok(());
                }
                if args[0] == "SELF" {
                    self.reader.rewind();
                } else {
                    self.reader.jump_file(&args[0])?;
                }
                if let Some(l) = args.get(1) {
                    self.reader.start_label_search(l);
                }
            }
            "include" => {
                if args.len() != 1 {
                    return Err(err!("Illegal include command").into());
                }
                self.reader.push_file(&args[0])?;
            }
            "next" => {
                let r = self.vars.next(args);
                for l in self.vars.take_increments() {
                    // a single world's universe streams are its own screen and log
                    self.console.println(&l);
                }
                if r? {
                    self.reader.set_skip_next_jump();
                }
            }
            "variable" => {
                let mut vars = std::mem::take(&mut self.vars);
                let mut progress: Vec<String> = Vec::new();
                let r = {
                    let mut cb = |s: &str| progress.push(s.to_string());
                    vars.command(args, &*self, &mut cb)
                };
                self.vars = vars;
                for p in progress {
                    self.console.echo(&p);
                }
                r?;
            }
            "if" => {
                // LAMMPS's `if` puts each substituted condition in its input line, so errors
                // report the condition being evaluated
                let mut cond = args
                    .first()
                    .and_then(|a| subst::substitute(a, &self.vars, &*self, None).ok());
                let cmds = {
                    let (vars, env) = (&self.vars, &*self);
                    ifexpr::select_branch(args, |b| {
                        let s = subst::substitute(b, vars, env, None)?;
                        cond = Some(s.clone());
                        ifexpr::evaluate_boolean(&s)
                    })
                };
                let cmds = match cmds {
                    Ok(c) => c,
                    Err(e) => {
                        if let Some(c) = cond {
                            self.last_line = c;
                        }
                        return Err(e.into());
                    }
                };
                for c in cmds {
                    self.console.echo(&c);
                    self.one(&c)?;
                }
            }
            "print" => self.print(args)?,
            "echo" => {
                if args.len() != 1 {
                    return Err(err!(
                        "Illegal echo command: expected 1 argument but found {}",
                        args.len()
                    )
                    .into());
                }
                let (s, l) = match args[0].as_str() {
                    "none" => (false, false),
                    "screen" => (true, false),
                    "log" => (false, true),
                    "both" => (true, true),
                    w => return Err(err!("Unknown echo keyword: {}", w).into()),
                };
                self.console.echo_screen = s;
                self.console.echo_log = l;
            }
            "log" => {
                if args.is_empty() || args.len() > 2 {
                    return Err(err!(
                        "Illegal log command: expected 1 or 2 argument(s) but found {}",
                        args.len()
                    )
                    .into());
                }
                let append = match args.get(1).map(|s| s.as_str()) {
                    None => false,
                    Some("append") => true,
                    Some(w) => return Err(err!("Unknown log keyword: {}", w).into()),
                };
                self.console
                    .open_log(&args[0], append)
                    .map_err(|e| crate::err_one!("Cannot open logfile {}: {}", args[0], e))?;
            }
            "clear" => {
                if !args.is_empty() {
                    return Err(err!(
                        "Illegal clear command: unexpected arguments but found {}",
                        args.len()
                    )
                    .into());
                }
                self.clear();
            }
            "shell" => {
                self.shell(args)?;
            }
            "partition" => {
                // `partition yes|no N command...`: run the command on partitions N (1-based,
                // `*` ranges allowed) or on all others
                if args.len() < 3 {
                    return Err(err!("Illegal partition command: missing argument(s)").into());
                }
                let yes = crate::args::logical(&args[0])?;
                let place = self.vars.place();
                let (me, n) = (place.iworld as i64 + 1, place.nworlds as i64);
                let (lo, hi) = crate::args::bounds(&args[1], 1, n)?;
                if args[2] == "partition" {
                    return Err(err!("Illegal partition command").into());
                }
                if yes == (lo <= me && me <= hi) {
                    // LAMMPS runs the rest of the input line from where the command word
                    // first appears in it (quotes kept), echoed as a new command
                    let text = match self.last_line.find(args[2].as_str()) {
                        Some(p) => self.last_line[p..].to_string(),
                        None => args[2..].join(" "),
                    };
                    self.console.echo(&text);
                    self.one(&text)?;
                }
            }
            "python" => return Err(err!("python command is not supported by lmp-rs").into()),
            "suffix" => accel::suffix(self, args)?,
            "package" => accel::package(self, args)?,
            "run" => {
                let mut cb = |lmp: &mut Lammps, cmds: &[String]| -> Result<()> {
                    for c in cmds {
                        // LAMMPS `Input::one` echoes each command as the file loop does
                        lmp.console.echo(c);
                        match lmp.one(c) {
                            Ok(()) => {}
                            Err(Stop::Error(e)) => return Err(e),
                            Err(Stop::Quit(n)) => {
                                bail!("quit {} inside run every is not supported by lmp-rs", n)
                            }
                        }
                    }
                    Ok(())
                };
                crate::run::run_command(self, args, &mut cb)?;
            }
            _ => match crate::commands::find(cmd) {
                Some(c) => (c.run)(self, args)?,
                None => {
                    let names = crate::commands::COMMANDS.iter().map(|c| c.name);
                    let names = names.chain(INPUT_COMMANDS.iter().copied());
                    return Err(err!("Unknown command: {}", self.last_line)
                        .suggest(cmd, names)
                        .into());
                }
            },
        }
        Ok(())
    }

    fn print(&mut self, args: &[String]) -> Result<()> {
        if args.is_empty() {
            bail!("Illegal print command: missing argument(s)");
        }
        let text = subst::substitute(&args[0], &self.vars, &*self, None)?;
        // LAMMPS's print puts the substituted text in its input line (seen in error reports)
        self.last_line = text.clone();
        let mut screen = true;
        let mut universe = false;
        let mut file: Option<(String, bool)> = None;
        let mut k = 1;
        while k < args.len() {
            let v = args.get(k + 1);
            match args[k].as_str() {
                "file" | "append" => {
                    let v = v.ok_or_else(|| {
                        err!("Illegal print {} command: missing argument(s)", args[k])
                    })?;
                    file = Some((v.clone(), args[k] == "append"));
                }
                "screen" => {
                    let v =
                        v.ok_or_else(|| err!("Illegal print screen command: missing argument(s)"))?;
                    screen = crate::args::logical(v)?;
                }
                "universe" => {
                    let v = v.ok_or_else(|| {
                        err!("Illegal print universe command: missing argument(s)")
                    })?;
                    universe = crate::args::logical(v)?;
                }
                w => bail!("Unknown print keyword: {}", w),
            }
            k += 2;
        }
        if let Some((path, append)) = file.filter(|_| crate::lineio::writes_files()) {
            use std::io::Write;
            let f = std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .append(append)
                .truncate(!append)
                .open(&path);
            let mut f = f.map_err(|e| crate::err_one!("Cannot open print file {}: {}", path, e))?;
            writeln!(f, "{}", text)
                .map_err(|e| crate::err_one!("Cannot write print file {}: {}", path, e))?;
        }
        // `screen no` keeps the text out of the log as well (LAMMPS writes both or neither)
        if screen {
            self.console.print(&text);
            self.console.print("\n");
        }
        if universe {
            crate::universe::print_universe(self, &text);
        }
        Ok(())
    }
}
