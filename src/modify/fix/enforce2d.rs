//! `fix ID group enforce2d` (LAMMPS `FixEnforce2D`): in a 2d simulation, zero the z
//! components of velocity and force and the x, y components of angular velocity and torque
//! of the group's atoms, at setup and after every force computation (minimization too).
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};

pub struct Enforce2d {
    base: FixBase,
}

impl Enforce2d {
    pub fn new(_lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if !a.is_empty() {
            bail!("Illegal fix enforce2d command");
        }
        Ok(Enforce2d { base })
    }
}

impl Fix for Enforce2d {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        POST_FORCE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        if lmp.domain.dimension == 3 {
            bail!("Cannot use fix enforce2d with 3d simulation");
        }
        Ok(())
    }
    fn min_setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn min_post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let a = &mut lmp.atom;
        let bit = self.base.groupbit;
        let sphere = a.has_attr("omega");
        for i in 0..a.nlocal() {
            if a.mask[i] & bit != 0 {
                a.v[i][2] = 0.0;
                a.f[i][2] = 0.0;
                if sphere {
                    a.omega[i][0] = 0.0;
                    a.omega[i][1] = 0.0;
                    a.torque[i][0] = 0.0;
                    a.torque[i][1] = 0.0;
                }
            }
        }
        Ok(())
    }
}
