//! `compute ID group stress/atom temp-ID [ke pair bond angle dihedral improper kspace fix
//! virial]` (LAMMPS `ComputeStressAtom`): per-atom stress × volume, six columns xx yy zz xy
//! xz yz, = −(m v⊗v + the per-atom virial)·nktv2p for atoms in the group, 0 for the others.
//! The pair term is ½ of each contact's dx⊗F on both atoms (tallied by the pair loop while
//! the compute exists; a ghost's half reaches its atom by reverse communication). lmp-rs's
//! interactions have no bond, angle, dihedral, improper or kspace terms, and no fix adds a
//! per-atom virial (LAMMPS's granular walls do not by default), so those keywords add
//! nothing. temp-ID is NULL or a temperature compute (lmp-rs's have no velocity bias).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;
use crate::{bail, err};

pub struct StressAtom {
    base: Base,
    keflag: bool,
    pairflag: bool,
}

impl StressAtom {
    pub fn new(lmp: &Lammps, base: Base, a: &[String]) -> Result<StressAtom> {
        if a.is_empty() {
            bail!("Illegal compute stress/atom command");
        }
        if a[0] != "NULL" {
            let Some(k) = lmp.modify.find_compute(&a[0]) else {
                bail!(
                    "Could not find compute stress/atom temperature compute {}",
                    a[0]
                );
            };
            if lmp.modify.computes[k].temperature_group().is_none() {
                bail!(
                    "Compute stress/atom compute {} does not compute temperature",
                    a[0]
                );
            }
        }
        let (mut keflag, mut pairflag) = (true, true);
        if a.len() > 1 {
            keflag = false;
            pairflag = false;
            for w in &a[1..] {
                match w.as_str() {
                    "ke" => keflag = true,
                    "pair" | "virial" => pairflag = true,
                    "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                    _ => bail!("Illegal compute stress/atom command"),
                }
            }
        }
        Ok(StressAtom {
            base,
            keflag,
            pairflag,
        })
    }

    fn stress(&self, lmp: &Lammps) -> Result<Vec<[f64; 6]>> {
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let nb = &lmp.neighbor;
        let mut s = vec![[0.0; 6]; nlocal];
        if self.pairflag {
            if let Some(p) = lmp.pair.as_ref() {
                if p.vatom_step != lmp.update.ntimestep || p.vatom.len() < nlocal {
                    bail!("Per-atom virial was not tallied on needed timestep");
                }
                s.copy_from_slice(&p.vatom[..nlocal]);
                let ghosts = &p.vatom[nlocal..];
                if !ghosts.is_empty() && nb.list.newton && nb.ghosts.nlocal == nlocal {
                    // reverse communication, one column at a time (each column's sums are
                    // the same sequence of additions as a six-column exchange)
                    for n in 0..6 {
                        let mut col: Vec<f64> = s.iter().map(|r| r[n]).collect();
                        let mut gcol: Vec<f64> = ghosts.iter().map(|r| r[n]).collect();
                        nb.ghosts.reverse_scalar(&mut col, &mut gcol);
                        for (r, v) in s.iter_mut().zip(col) {
                            r[n] = v;
                        }
                    }
                }
            }
        }
        for (i, r) in s.iter_mut().enumerate() {
            if a.mask[i] & self.base.groupbit == 0 {
                *r = [0.0; 6];
            }
        }
        if self.keflag {
            let mvv2e = lmp.units.mvv2e;
            for (i, r) in s.iter_mut().enumerate() {
                if a.mask[i] & self.base.groupbit == 0 {
                    continue;
                }
                let onemass = mvv2e * a.rmass[i];
                let v = a.v[i];
                r[0] += onemass * v[0] * v[0];
                r[1] += onemass * v[1] * v[1];
                r[2] += onemass * v[2] * v[2];
                r[3] += onemass * v[0] * v[1];
                r[4] += onemass * v[0] * v[2];
                r[5] += onemass * v[1] * v[2];
            }
        }
        // the group's atoms only: the others keep +0 (LAMMPS writes 0, not -0, for them)
        let nktv2p = -lmp.units.nktv2p;
        for (i, r) in s.iter_mut().enumerate() {
            if a.mask[i] & self.base.groupbit == 0 {
                continue;
            }
            for x in r.iter_mut() {
                *x *= nktv2p;
            }
        }
        Ok(s)
    }
}

impl Compute for StressAtom {
    fn base(&self) -> &Base {
        &self.base
    }
    fn peratom_cols(&self) -> usize {
        6
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let c = match col {
            Some(c @ 1..=6) => c - 1,
            _ => return Some(Err(err!("Compute stress/atom has 6 columns"))),
        };
        Some(self.stress(lmp).map(|s| s.iter().map(|r| r[c]).collect()))
    }
}
