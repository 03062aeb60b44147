//! `compute pe`: potential energy.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

/// `compute ID all pe`: the potential energy. Every interaction lmp-rs has (the granular and
/// zero pair styles, granular walls, gravity as a force) tallies no energy in LAMMPS either,
/// so the value is 0 there too.
pub struct Pe(pub Base);

impl Compute for Pe {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(0.0))
    }
}
