//! `fix print N|v_name "text" [file F | append F] [screen yes|no] [title T]`: every N
//! steps (and at setup when the step is due) print the text after `$` substitution to the
//! screen/log and/or a file (LAMMPS `FixPrint`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{open_output, var_kind, VarKind};
use crate::modify::{Fix, FixBase, END_OF_STEP};
use crate::{args, bail};
use std::fs::File;
use std::io::Write;

pub struct Print {
    base: FixBase,
    nevery: i64,
    /// `v_name`: the next print step is the value of this equal-style variable.
    var_print: Option<String>,
    text: String,
    fp: Option<File>,
    screenflag: bool,
    next_print: i64,
}

impl Print {
    pub fn new(_lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 2 {
            bail!("Illegal fix print command: missing argument(s)");
        }
        let (nevery, var_print) = match a[0].strip_prefix("v_") {
            Some(name) => (1, Some(name.to_string())),
            None => {
                let n = args::inumeric32(&a[0])?;
                if n <= 0 {
                    bail!("Illegal fix print nevery value {}; must be > 0", n);
                }
                (n, None)
            }
        };
        let text = a[1].clone();
        let mut fp = None;
        let mut screenflag = true;
        let mut title: Option<String> = None;
        let mut i = 2;
        while i < a.len() {
            if !matches!(a[i].as_str(), "file" | "append" | "screen" | "title") {
                bail!("Unknown fix print keyword: {}", a[i]);
            }
            let Some(v) = a.get(i + 1) else {
                bail!("Illegal fix print {} command: missing argument(s)", a[i]);
            };
            match a[i].as_str() {
                "file" | "append" => {
                    fp = Some(open_output(v, a[i] == "append", "fix print")?);
                }
                "screen" => screenflag = args::logical(v)?,
                "title" => title = Some(v.clone()),
                w => bail!("Unknown fix print keyword: {}", w),
            }
            i += 2;
        }
        if let Some(f) = fp.as_mut() {
            let head = match &title {
                Some(t) => format!("{}\n", t),
                None => format!("# Fix print output for fix {}\n", base.id),
            };
            let _ = f.write_all(head.as_bytes());
            let _ = f.flush();
        }
        Ok(Print {
            base,
            nevery,
            var_print,
            text,
            fp,
            screenflag,
            next_print: 0,
        })
    }

    fn next_from_variable(&self, lmp: &Lammps, name: &str) -> Result<i64> {
        let next = crate::env::equal_variable(lmp, name)? as i64;
        if next <= lmp.update.ntimestep {
            bail!(
                "Fix print timestep variable {} returned a bad timestep: {}",
                name,
                next
            );
        }
        Ok(next)
    }
}

impl Fix for Print {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        crate::engine::forms::MobileForm::EndOfStep
    }
    fn mask(&self) -> u32 {
        END_OF_STEP
    }
    fn nevery(&self) -> i64 {
        self.nevery
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        let ts = lmp.update.ntimestep;
        if let Some(name) = self.var_print.clone() {
            match var_kind(lmp, &name) {
                None => bail!("Variable {} for fix print timestep does not exist", name),
                Some(VarKind::Equal) => {}
                Some(_) => bail!("Variable {} for fix print timestep is invalid style", name),
            }
            self.next_print = self.next_from_variable(lmp, &name)?;
        } else if ts % self.nevery != 0 {
            self.next_print = (ts / self.nevery) * self.nevery + self.nevery;
        } else {
            self.next_print = ts;
        }
        Ok(())
    }

    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.end_of_step(lmp)
    }

    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        let ts = lmp.update.ntimestep;
        if ts != self.next_print {
            return Ok(());
        }
        let line = crate::input::subst::substitute(&self.text, &lmp.vars, &*lmp, None)?;
        self.next_print = match self.var_print.clone() {
            Some(name) => self.next_from_variable(lmp, &name)?,
            None => (ts / self.nevery) * self.nevery + self.nevery,
        };
        if self.screenflag {
            lmp.console.println(&line);
        }
        if let Some(f) = self.fp.as_mut() {
            let _ = f.write_all(format!("{}\n", line).as_bytes());
            let _ = f.flush();
        }
        Ok(())
    }
}
