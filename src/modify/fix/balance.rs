//! `fix ID group balance Nfreq thresh shift dims Niter stopthresh | rcb [keywords]` (LAMMPS
//! `FixBalance`) on one rank per world: the imbalance factor is always 1, so balancing never
//! moves a cut, but the fix keeps LAMMPS's side effects and outputs. With Nfreq > 0 it forces
//! a neighbor rebuild every Nfreq steps (LAMMPS `next_reneighbor`, which changes when atoms
//! are wrapped and lists rebuilt); it rebalances (in setup, then on those steps) when the
//! imbalance 1 exceeds thresh. Outputs: scalar = imbalance after the last rebalance (0
//! before any), vector = [max atoms per rank, iterations of the last rebalance (one per
//! shift dimension), imbalance before it].
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, PRE_EXCHANGE};
use crate::{args, bail};

pub struct Balance {
    base: FixBase,
    nevery: i64,
    thresh: f64,
    /// Iterations a rebalance reports: one per dimension of the shift string.
    niter_shift: usize,
    next_reneighbor: i64,
    lastbalance: i64,
    imbfinal: f64,
    imbprev: f64,
    maxload: f64,
    itercount: usize,
}

impl Balance {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 3 {
            bail!("Illegal fix balance command: missing argument(s)");
        }
        let nevery = args::inumeric(&a[0])?;
        if nevery < 0 {
            bail!("Illegal fix balance nevery value {}", a[0]);
        }
        let thresh = args::numeric(&a[1])?;
        let mut i = 2;
        let niter_shift = match a[i].as_str() {
            "shift" => {
                if i + 4 > a.len() {
                    bail!("Illegal fix balance shift command: missing argument(s)");
                }
                if a[i + 1].len() > 3 {
                    bail!("Illegal fix balance shift argument {}", a[i + 1]);
                }
                let n = args::inumeric(&a[i + 2])?;
                if n <= 0 {
                    bail!("Illegal fix balance shift niter argument {}", a[i + 2]);
                }
                let stop = args::numeric(&a[i + 3])?;
                if stop < 1.0 {
                    bail!("Illegal fix balance stop threshold argument {}", a[i + 3]);
                }
                crate::commands::balance::check_shift_string(lmp, &a[i + 1], "Fix balance")?;
                let n = a[i + 1].len();
                i += 4;
                n
            }
            "rcb" => bail!("Fix balance rcb cannot be used with comm_style brick"),
            s => bail!("Unknown fix balance style {}", s),
        };
        crate::commands::balance::options(a, i)?;
        Ok(Balance {
            base,
            nevery,
            thresh,
            niter_shift,
            next_reneighbor: -1,
            lastbalance: -1,
            imbfinal: 0.0,
            imbprev: 0.0,
            maxload: 0.0,
            itercount: 0,
        })
    }

    /// LAMMPS `setup_pre_exchange` / `pre_exchange` after the step test: measure, maybe
    /// rebalance (nothing moves), and schedule the next forced rebuild.
    fn attempt(&mut self, lmp: &mut Lammps) {
        let ts = lmp.update.ntimestep;
        if ts == self.lastbalance {
            return;
        }
        self.lastbalance = ts;
        self.maxload = lmp.atom.nlocal() as f64;
        if 1.0 > self.thresh {
            // LAMMPS Balance::shift balances in lamda coordinates: the positions go there
            // and back (a round-off change), whenever there are atoms
            if lmp.atom.natoms() > 0 {
                crate::commands::balance::lamda_round_trip(lmp);
            }
            self.imbprev = 1.0;
            self.itercount = self.niter_shift;
            self.imbfinal = 1.0;
        }
        if self.nevery > 0 {
            let old = self.next_reneighbor;
            let forced = &mut lmp.neighbor.forced;
            forced.retain(|&s| s != old);
            self.next_reneighbor = (ts / self.nevery) * self.nevery + self.nevery;
            forced.push(self.next_reneighbor);
        }
    }
}

impl Fix for Balance {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        PRE_EXCHANGE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn setup_pre_exchange(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.attempt(lmp);
        Ok(())
    }
    fn setup(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    fn pre_exchange(&mut self, lmp: &mut Lammps) -> Result<()> {
        if self.nevery > 0 && lmp.update.ntimestep < self.next_reneighbor {
            return Ok(());
        }
        self.attempt(lmp);
        Ok(())
    }
    fn post_run(&mut self, lmp: &mut Lammps) -> Result<()> {
        let old = self.next_reneighbor;
        lmp.neighbor.forced.retain(|&s| s != old);
        Ok(())
    }
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(self.imbfinal))
    }
    fn vector(&self, _lmp: &Lammps, i: usize) -> Option<Result<f64>> {
        match i {
            1 => Some(Ok(self.maxload)),
            2 => Some(Ok(self.itercount as f64)),
            3 => Some(Ok(self.imbprev)),
            _ => None,
        }
    }
    fn vector_len(&self) -> usize {
        3
    }
}
