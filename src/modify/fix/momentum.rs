//! `fix ID group momentum N [linear xflag yflag zflag] [angular] [rescale]` (LAMMPS
//! `FixMomentum`): every N steps (end of step) removes the group's centre-of-mass velocity
//! (the flagged components) and/or its rigid-body rotation ω × r (unwrapped positions, ω
//! from the group's angular momentum and inertia as the `omega()` group function computes
//! it), then with `rescale` scales the group's velocities back to the kinetic energy before.
use crate::error::Result;
use crate::input::env::{Env, GroupFn};
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, END_OF_STEP};
use crate::{args, bail};

pub struct Momentum {
    base: FixBase,
    nevery: i64,
    linear: Option<[bool; 3]>,
    angular: bool,
    rescale: bool,
}

impl Momentum {
    pub fn new(_lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.is_empty() {
            bail!("Illegal fix momentum command");
        }
        let nevery = args::inumeric(&a[0])?;
        if nevery <= 0 {
            bail!("Illegal fix momentum command");
        }
        let mut linear = None;
        let mut angular = false;
        let mut rescale = false;
        let mut i = 1;
        while i < a.len() {
            match a[i].as_str() {
                "linear" => {
                    if i + 4 > a.len() {
                        bail!("Illegal fix momentum command");
                    }
                    let mut fl = [false; 3];
                    for k in 0..3 {
                        fl[k] = match args::inumeric(&a[i + 1 + k])? {
                            0 => false,
                            1 => true,
                            _ => bail!("Illegal fix momentum command"),
                        };
                    }
                    linear = Some(fl);
                    i += 4;
                }
                "angular" => {
                    angular = true;
                    i += 1;
                }
                "rescale" => {
                    rescale = true;
                    i += 1;
                }
                _ => bail!("Illegal fix momentum command"),
            }
        }
        if linear.is_none() && !angular {
            bail!("Illegal fix momentum command");
        }
        Ok(Momentum {
            base,
            nevery,
            linear,
            angular,
            rescale,
        })
    }

    fn ke2(&self, lmp: &Lammps) -> f64 {
        let a = &lmp.atom;
        let mut ke = 0.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.base.groupbit != 0 {
                let v = a.v[i];
                ke += a.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
        ke
    }
}

impl Fix for Momentum {
    fn base(&self) -> &FixBase {
        &self.base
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
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        let g = self.base.group.clone();
        let bit = self.base.groupbit;
        let masstotal = lmp.group_function(GroupFn::Mass, &g, None, None)?;
        if masstotal == 0.0 {
            return Ok(());
        }
        let ekin_old = if self.rescale { self.ke2(lmp) } else { 0.0 };
        if let Some(fl) = self.linear {
            let mut vcm = [0.0; 3];
            for (k, d) in ["x", "y", "z"].iter().enumerate() {
                vcm[k] = lmp.group_function(GroupFn::Vcm, &g, Some(d), None)?;
            }
            let a = &mut lmp.atom;
            for i in 0..a.nlocal() {
                if a.mask[i] & bit != 0 {
                    for k in 0..3 {
                        if fl[k] {
                            a.v[i][k] -= vcm[k];
                        }
                    }
                }
            }
        }
        if self.angular {
            let mut xcm = [0.0; 3];
            let mut w = [0.0; 3];
            for (k, d) in ["x", "y", "z"].iter().enumerate() {
                xcm[k] = lmp.group_function(GroupFn::Xcm, &g, Some(d), None)?;
                w[k] = lmp.group_function(GroupFn::Omega, &g, Some(d), None)?;
            }
            let d = &lmp.domain;
            let a = &mut lmp.atom;
            for i in 0..a.nlocal() {
                if a.mask[i] & bit != 0 {
                    let u = d.unmap(&a.x[i], &a.image[i]);
                    let dx = u[0] - xcm[0];
                    let dy = u[1] - xcm[1];
                    let dz = u[2] - xcm[2];
                    let v = &mut a.v[i];
                    v[0] -= w[1] * dz - w[2] * dy;
                    v[1] -= w[2] * dx - w[0] * dz;
                    v[2] -= w[0] * dy - w[1] * dx;
                }
            }
        }
        if self.rescale {
            let ekin_new = self.ke2(lmp);
            let factor = if ekin_new != 0.0 {
                (ekin_old / ekin_new).sqrt()
            } else {
                1.0
            };
            let a = &mut lmp.atom;
            for i in 0..a.nlocal() {
                if a.mask[i] & bit != 0 {
                    for k in 0..3 {
                        a.v[i][k] *= factor;
                    }
                }
            }
        }
        Ok(())
    }
}
