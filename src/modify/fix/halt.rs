//! `fix halt N attribute op value [error hard|soft|continue] [message yes|no]
//! [universe no]`: every N steps (end_of_step) compare an attribute with a value and end
//! the run when the condition holds (LAMMPS `FixHalt`).
//!
//! `hard` is an error; `soft` and `continue` set `Modify::timeout` (LAMMPS's forced timer
//! timeout): the run loop stops before its next step, and later `run` commands are skipped
//! unless `continue` clears the flag again in post_run.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, END_OF_STEP};
use crate::{args, bail};
use std::time::Instant;

#[derive(Clone, Copy, PartialEq)]
enum Attribute {
    /// Longest bond: always 0, lmp-rs has no bonds (as LAMMPS for atom_style sphere).
    BondMax,
    /// Elapsed wall time of the run, seconds.
    TLimit,
    Variable,
}

#[derive(Clone, Copy, PartialEq)]
enum Op {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Neq,
    Xor,
}

#[derive(Clone, Copy, PartialEq)]
enum Eflag {
    Hard,
    Soft,
    Continue,
}

pub struct Halt {
    base: FixBase,
    nevery: i64,
    attribute: Attribute,
    idvar: String,
    op: Op,
    value: f64,
    eflag: Eflag,
    msgflag: bool,
    // tlimit bookkeeping (LAMMPS nextstep/tratio)
    nextstep: i64,
    tratio: f64,
    started: Instant,
}

impl Halt {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 4 {
            bail!("Illegal fix halt command: missing argument(s)");
        }
        let nevery = args::inumeric32(&a[0])?;
        if nevery <= 0 {
            bail!("Illegal fix halt command: nevery must be > 0");
        }
        let mut idvar = String::new();
        let attribute = match a[1].as_str() {
            "tlimit" => Attribute::TLimit,
            "bondmax" => Attribute::BondMax,
            "diskfree" => bail!("fix halt diskfree is not yet implemented in lmp-rs"),
            w if w.starts_with("v_") => {
                let name = &w[2..];
                if name.is_empty() || name.contains('[') {
                    bail!("Invalid fix halt attribute {}", w);
                }
                match var_kind(lmp, name) {
                    None => bail!("Could not find fix halt variable name {}", name),
                    Some(VarKind::Equal) => {}
                    Some(_) => bail!("Fix halt variable is not equal-style variable"),
                }
                idvar = name.to_string();
                Attribute::Variable
            }
            w => bail!("Unknown fix halt keyword {}", w),
        };
        let op = match a[2].as_str() {
            "<" => Op::Lt,
            "<=" => Op::Le,
            ">" => Op::Gt,
            ">=" => Op::Ge,
            "==" => Op::Eq,
            "!=" => Op::Neq,
            "|^" => Op::Xor,
            w => bail!("Invalid fix halt operator {}", w),
        };
        let value = args::numeric(&a[3])?;
        let mut eflag = Eflag::Soft;
        let mut msgflag = true;
        let mut i = 4;
        while i < a.len() {
            if !matches!(a[i].as_str(), "error" | "message" | "universe" | "path") {
                bail!("Unknown fix halt keyword {}", a[i]);
            }
            let Some(v) = a.get(i + 1) else {
                bail!("Illegal fix halt {} command: missing argument(s)", a[i]);
            };
            match a[i].as_str() {
                "error" => {
                    eflag = match v.as_str() {
                        "hard" => Eflag::Hard,
                        "soft" => Eflag::Soft,
                        "continue" => Eflag::Continue,
                        _ => bail!("Unknown fix halt error condition {}", a[i]),
                    }
                }
                "message" => msgflag = args::logical(v)?,
                "universe" => {
                    if args::logical(v)? {
                        bail!("fix halt universe yes is not supported by lmp-rs (no partitions)");
                    }
                }
                "path" => bail!("fix halt path is not yet implemented in lmp-rs (no diskfree)"),
                w => bail!("Unknown fix halt keyword {}", w),
            }
            i += 2;
        }
        Ok(Halt {
            base,
            nevery,
            attribute,
            idvar,
            op,
            value,
            eflag,
            msgflag,
            nextstep: 0,
            tratio: 0.5,
            started: Instant::now(),
        })
    }

    /// LAMMPS `tlimit`: elapsed time; re-estimates the next step to check.
    fn tlimit(&mut self, lmp: &Lammps) -> f64 {
        let mut cpu = self.started.elapsed().as_secs_f64();
        // world rank 0's clock for every rank (LAMMPS's MPI_Bcast), so they halt together
        let world = &lmp.vars.place().world;
        if world.size() > 1 {
            let mut b = cpu.to_le_bytes().to_vec();
            world.bcast_bytes(0, &mut b);
            cpu = f64::from_le_bytes(b.try_into().unwrap_or([0; 8]));
        }
        if cpu < self.value {
            let elapsed = lmp.update.ntimestep - lmp.update.firststep;
            let fin =
                lmp.update.firststep + (self.tratio * self.value / cpu * elapsed as f64) as i64;
            self.nextstep = (fin / self.nevery) * self.nevery + self.nevery;
            if self.nextstep == lmp.update.ntimestep {
                self.nextstep += self.nevery;
            }
            self.tratio = 1.0;
        }
        cpu
    }
}

impl Fix for Halt {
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
        if self.attribute == Attribute::Variable {
            match var_kind(lmp, &self.idvar) {
                None => bail!("Could not find fix halt variable {}", self.idvar),
                Some(VarKind::Equal) => {}
                Some(_) => bail!("Fix halt variable {} is not equal-style", self.idvar),
            }
        }
        let ts = lmp.update.ntimestep;
        self.nextstep = (ts / self.nevery) * self.nevery + self.nevery;
        self.tratio = 0.5;
        self.started = Instant::now();
        Ok(())
    }

    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        let attvalue = match self.attribute {
            Attribute::TLimit => {
                if lmp.update.ntimestep != self.nextstep {
                    return Ok(());
                }
                self.tlimit(lmp)
            }
            Attribute::BondMax => 0.0,
            Attribute::Variable => crate::env::equal_variable(lmp, &self.idvar)?,
        };
        let v = self.value;
        let keep_going = match self.op {
            Op::Lt => attvalue >= v,
            Op::Le => attvalue > v,
            Op::Gt => attvalue <= v,
            Op::Ge => attvalue < v,
            Op::Eq => attvalue != v,
            Op::Neq => attvalue == v,
            Op::Xor => (attvalue == 0.0 && v == 0.0) || (attvalue != 0.0 && v != 0.0),
        };
        if keep_going {
            return Ok(());
        }
        let message = format!(
            "Fix halt condition for fix-id {} met on step {} with value {}\n",
            self.base.id,
            lmp.update.ntimestep,
            crate::fmt::shortest(attvalue)
        );
        match self.eflag {
            Eflag::Hard => bail!("{}", message),
            Eflag::Soft | Eflag::Continue => {
                if self.msgflag {
                    lmp.console.print(&message);
                }
                lmp.modify.timeout = true;
            }
        }
        Ok(())
    }

    fn post_run(&mut self, lmp: &mut Lammps) -> Result<()> {
        if self.eflag == Eflag::Continue {
            lmp.modify.timeout = false;
        }
        Ok(())
    }
}
