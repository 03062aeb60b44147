//! Screen and log streams (LAMMPS `screen` and `logfile`).
//!
//! Everything LAMMPS prints goes to both, except the input echo (log by default) and the
//! `Setting up Verlet run` block (screen only).
use std::fs::File;
use std::io::{BufWriter, Write};

pub struct Console {
    pub screen: Option<Box<dyn Write>>,
    pub log: Option<BufWriter<File>>,
    pub echo_screen: bool,
    pub echo_log: bool,
    pub nonbuf: bool,
    /// The terminal progress line of long runs (`crate::progress`; off unless the program
    /// turns it on for a terminal screen).
    pub progress: crate::progress::Progress,
}

impl Default for Console {
    fn default() -> Self {
        Console {
            screen: Some(Box::new(std::io::stdout())),
            log: None,
            echo_screen: false,
            echo_log: true,
            nonbuf: false,
            progress: Default::default(),
        }
    }
}

impl Console {
    /// Text to screen and log (caller supplies newlines).
    pub fn print(&mut self, s: &str) {
        self.screen(s);
        self.log(s);
    }

    pub fn println(&mut self, s: &str) {
        self.print(s);
        self.print("\n");
    }

    pub fn screen(&mut self, s: &str) {
        if let Some(w) = self.screen.as_mut() {
            if let Some(erase) = self.progress.take_erase() {
                let _ = w.write_all(erase.as_bytes());
            }
            let _ = w.write_all(s.as_bytes());
            if self.nonbuf {
                let _ = w.flush();
            }
        }
    }

    pub fn log(&mut self, s: &str) {
        if let Some(w) = self.log.as_mut() {
            let _ = w.write_all(s.as_bytes());
            if self.nonbuf {
                let _ = w.flush();
            }
        }
    }

    /// Echo of an input line, per the `echo` setting.
    pub fn echo(&mut self, line: &str) {
        if self.echo_screen {
            self.screen(line);
            self.screen("\n");
        }
        if self.echo_log {
            self.log(line);
            self.log("\n");
        }
    }

    pub fn warning(&mut self, msg: &str, file: &str, line: u32) {
        self.print(&format!(
            "WARNING: {}\n",
            crate::error::with_location(msg, file, line)
        ));
    }

    pub fn flush(&mut self) {
        if let Some(w) = self.screen.as_mut() {
            let _ = w.flush();
        }
        if let Some(w) = self.log.as_mut() {
            let _ = w.flush();
        }
    }

    pub fn open_log(&mut self, path: &str, append: bool) -> std::io::Result<()> {
        self.flush();
        if path == "none" || !crate::lineio::writes_files() {
            self.log = None;
            return Ok(());
        }
        let f = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .append(append)
            .truncate(!append)
            .open(path)?;
        self.log = Some(BufWriter::new(f));
        Ok(())
    }
}

#[macro_export]
macro_rules! warning {
    ($con:expr, $($arg:tt)*) => {
        $con.warning(&format!($($arg)*), file!(), line!())
    };
}
