//! `compute erotate/sphere`: rotational kinetic energy of the group's spheres.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

pub struct ERotateSphere(Base);

impl Compute for ERotateSphere {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        let a = &lmp.atom;
        let mut e = 0.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.0.groupbit != 0 {
                let w = a.omega[i];
                e += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
                    * a.radius[i]
                    * a.radius[i]
                    * a.rmass[i];
            }
        }
        Some(Ok(e * (0.5 * lmp.units.mvv2e * 0.4)))
    }
}

impl ERotateSphere {
    /// The `compute ID group erotate/sphere ...` arguments after the style.
    pub fn new(lmp: &Lammps, base: Base, _rest: &[String]) -> Result<ERotateSphere> {
        if !lmp.atom.has_attr("omega") {
            bail!("Compute erotate/sphere requires atom attribute omega");
        }
        Ok(ERotateSphere(base))
    }
}
