//! A library-level driver (LAMMPS's C library interface: `lammps_open`, `lammps_command`,
//! `lammps_commands_string`, `lammps_file`, the `extract` functions): one instance that
//! executes command strings and returns each error as a value, for embedding lmp-rs (the
//! Python module in `python/` is built on it).
//!
//! Differences from running a script with the `lmp-rs` program (`main.rs`):
//! - nothing here ends the process: an error is returned (and, as LAMMPS's library does by
//!   default, its report is also written to the screen and log), `quit` returns
//!   [`Stop::Quit`] instead of exiting, and the instance stays usable after either;
//! - commands run by [`Session::command`] carry lmp-rs's own source location in error
//!   messages (as LAMMPS's carry its C++ location); commands run from a file or a text block
//!   carry the file (or `<string>`) and line, as with `lmp-rs -in`.
use crate::error::{LmpError, Result};
use crate::input::cmdline::{self, Dest};
use crate::input::Stop;
use crate::lammps::Lammps;

/// The first line printed by every instance (and by the `lmp-rs` program).
pub const BANNER: &str = concat!(
    "LAMMPS (22 Jul 2025 - Update 4) [lmp-rs ",
    env!("CARGO_PKG_VERSION"),
    "]"
);

/// lmp-rs's version (Cargo.toml), as `lmp-rs --version` prints it.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The LAMMPS version lmp-rs follows, as LAMMPS's `lammps_version()` gives it.
pub const LAMMPS_VERSION: i32 = 20250722;

/// Name of the text source of [`Session::commands_string`] in error messages.
pub const STRING_SOURCE: &str = "<string>";

pub struct Session {
    pub lmp: Lammps,
}

impl Session {
    /// A new instance configured by command-line flags (without the program name), as
    /// LAMMPS's `lammps_open` takes them: `-log`, `-screen`, `-echo`, `-var`, `-nocite`,
    /// `-cite`, `-nonbuf`, `-skiprun`, `-suffix`, `-package` (accepted) and `-twist-flip`;
    /// `-in` is accepted and ignored (as by LAMMPS's library), `-partition` and `-help` are
    /// errors. Prints the banner, as LAMMPS does.
    pub fn open(args: &[String]) -> Result<Session> {
        let cl = cmdline::parse(args)?;
        if cl.help {
            crate::bail!("The -help flag is not available to library instances");
        }
        if !cl.partition.is_empty() {
            crate::bail!("-partition is not supported by library instances of lmp-rs");
        }
        crate::threads::init_pool()?;
        let mut lmp = Lammps::new();
        match &cl.screen {
            Dest::None => lmp.console.screen = None,
            Dest::File(f) => {
                let h = std::fs::File::create(f).map_err(|e| {
                    crate::err_one!(
                        "Cannot open screen file {}: {}",
                        f,
                        crate::input::reader::io_reason(&e)
                    )
                })?;
                lmp.console.screen = Some(Box::new(std::io::BufWriter::new(h)));
            }
            Dest::Default => {}
        }
        let log = match &cl.log {
            Dest::None => None,
            Dest::File(f) => Some(f.clone()),
            Dest::Default => Some("log.lammps".to_string()),
        };
        if let Some(l) = log {
            lmp.console.open_log(&l, false).map_err(|e| {
                crate::err_one!(
                    "Cannot open logfile {}: {}",
                    l,
                    crate::input::reader::io_reason(&e)
                )
            })?;
        }
        cl.apply_settings(&mut lmp);
        lmp.console.println(BANNER);
        for (name, values) in &cl.vars {
            lmp.vars.define_index(name, values)?;
        }
        lmp.console.flush();
        Ok(Session { lmp })
    }

    /// Execute one command (LAMMPS `lammps_command`): echoed as LAMMPS echoes it, `include`
    /// and `jump` processed to their end.
    pub fn command(&mut self, line: &str) -> std::result::Result<(), Stop> {
        let r = self.command_inner(line);
        self.finish(r)
    }

    fn command_inner(&mut self, line: &str) -> std::result::Result<(), Stop> {
        self.lmp.console.echo(line);
        self.lmp.one(line)?;
        // an `include` (or a `jump` to a file) pushed a source: read it to its end
        if self.lmp.reader.depth() > 0 {
            self.lmp.file()?;
        }
        Ok(())
    }

    /// Execute a block of commands separated by newlines, with `&` continuations and
    /// `"""` blocks (LAMMPS `lammps_commands_string`); stops at the first error.
    pub fn commands_string(&mut self, text: &str) -> std::result::Result<(), Stop> {
        self.lmp.reader.push_text(STRING_SOURCE, text);
        let r = self.lmp.file();
        self.finish(r)
    }

    /// Read and execute a script file (LAMMPS `lammps_file`).
    pub fn file(&mut self, path: &str) -> std::result::Result<(), Stop> {
        let r = match self.lmp.reader.push_file(path) {
            Ok(()) => self.lmp.file(),
            Err(e) => Err(Stop::Error(e)),
        };
        self.finish(r)
    }

    /// After each call: on an error, report it on the screen and log (LAMMPS's library
    /// does, by default) and reset what a half-done command left behind, so that the
    /// instance takes further commands; flush the streams.
    fn finish(&mut self, r: std::result::Result<(), Stop>) -> std::result::Result<(), Stop> {
        if r.is_err() {
            // sources left open by the failed (or quit) input are abandoned, as LAMMPS
            // closes them
            self.lmp.reader = Default::default();
            self.lmp.update.run_active = false;
        }
        if let Err(Stop::Error(e)) = &r {
            let report = self.report(e);
            self.lmp.console.print(&report);
            self.lmp.console.print("\n");
        }
        self.lmp.console.flush();
        r
    }

    /// The text LAMMPS's library gives for an error (`lammps_get_last_error_message`): the
    /// `ERROR` line(s), then `Last input line:` where LAMMPS prints it, without a final
    /// newline.
    pub fn report(&self, e: &LmpError) -> String {
        e.report(&self.lmp.last_line).trim_end().to_string()
    }

    /// Close the instance: dumps are closed and the streams flushed (LAMMPS `lammps_close`
    /// also prints the total wall time, which lmp-rs's library leaves out).
    pub fn close(&mut self) {
        crate::output::dump::close_all(&mut self.lmp);
        self.lmp.console.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quiet() -> Session {
        let a: Vec<String> = ["-log", "none", "-screen", "none"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        Session::open(&a).unwrap()
    }

    #[test]
    fn errors_are_values_and_the_instance_goes_on() {
        let mut s = quiet();
        s.commands_string("variable a equal 2\nvariable b equal v_a*3\n")
            .ok()
            .unwrap();
        let e = match s.command("fixx 1 all nve") {
            Err(Stop::Error(e)) => e,
            _ => panic!("expected an error"),
        };
        assert!(s
            .report(&e)
            .starts_with("ERROR: Unknown command: fixx 1 all nve ("));
        assert!(s.report(&e).contains("\nLast input line: fixx 1 all nve"));
        // a block stops at its first error, with the block's line in the message
        let e = match s.commands_string("variable c equal 1\nbogus\nvariable d equal 1") {
            Err(Stop::Error(e)) => e,
            _ => panic!("expected an error"),
        };
        assert!(e.to_string().contains("(<string>:2)"), "{}", e);
        assert!(s.lmp.vars.exists("c") && !s.lmp.vars.exists("d"));
        assert!(matches!(s.command("quit 3"), Err(Stop::Quit(3))));
        s.command("variable e equal v_b+1").ok().unwrap();
        let v = s.lmp.vars.compute_equal("e", &s.lmp).unwrap();
        assert_eq!(v, 7.0);
        assert!(matches!(s.file("no/such/file.in"), Err(Stop::Error(_))));
        assert!(Session::open(&["-bogus".to_string()]).is_err());
    }
}
