//! `fix nve`: plain velocity-Verlet for point particles (LAMMPS `FixNVE`): the group's v
//! and x, no rotation.
//!
//! Room: the two half steps only. The mass is the per-atom `rmass` (sphere), or the type
//! mass for atomic, which `Atom` mirrors into `rmass` (`mass[type[i]]`, the same value),
//! so one loop serves both with LAMMPS's arithmetic `dtf / m`.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, FINAL_INTEGRATE, INITIAL_INTEGRATE};

pub struct Nve {
    base: FixBase,
    members: crate::atom::GroupCache,
}

impl Nve {
    /// LAMMPS takes no arguments after the style and ignores any that are given.
    pub fn new(_lmp: &mut Lammps, base: FixBase, _args: &[String]) -> Result<Self> {
        Ok(Nve {
            base,
            members: Default::default(),
        })
    }
}

impl Nve {
    /// One half step of velocity Verlet for the group: v by half a step of force; in the
    /// initial half (`INITIAL`) x by a full step of the new v.
    fn half_step<const INITIAL: bool>(&mut self, lmp: &mut Lammps) {
        let dtv = lmp.update.dt;
        let dtf = 0.5 * lmp.update.dt * lmp.units.ftm2v;
        let a = &mut lmp.atom;
        let members = a.group_members(self.base.groupbit, &mut self.members);
        for &i in members {
            let i = i as usize;
            let dtfm = dtf / a.rmass[i];
            let f = a.f[i];
            let v = &mut a.v[i];
            v[0] += dtfm * f[0];
            v[1] += dtfm * f[1];
            v[2] += dtfm * f[2];
            if INITIAL {
                let v = *v;
                let x = &mut a.x[i];
                x[0] += dtv * v[0];
                x[1] += dtv * v[1];
                x[2] += dtv * v[2];
            }
        }
    }
}

impl Fix for Nve {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        INITIAL_INTEGRATE | FINAL_INTEGRATE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn initial_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.half_step::<true>(lmp);
        Ok(())
    }
    fn final_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.half_step::<false>(lmp);
        Ok(())
    }
}
