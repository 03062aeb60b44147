//! `compute ke`: translational kinetic energy of the group.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

pub struct Ke(pub Base);

impl Compute for Ke {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        let a = &lmp.atom;
        let mut ke = 0.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.0.groupbit != 0 {
                let v = a.v[i];
                ke += a.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
        Some(Ok(ke * (0.5 * lmp.units.mvv2e)))
    }
}
