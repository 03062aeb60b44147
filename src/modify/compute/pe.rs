//! `compute pe`: potential energy.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

/// `compute ID all pe [pair bond angle dihedral improper kspace fix]`: the potential
/// energy. Every interaction lmp-rs has (the granular and zero pair styles, granular walls,
/// gravity as a force) tallies no energy in LAMMPS either, so the value is 0 there too,
/// plus (with `fix`, the default when no keyword is given) the energies of the fixes with
/// `fix_modify ID energy yes` (LAMMPS `Modify::energy_global`, in fix order).
pub struct Pe {
    pub base: Base,
    pub fixflag: bool,
}

impl Pe {
    pub fn new(lmp: &Lammps, base: Base, a: &[String]) -> Result<Pe> {
        if base.groupbit != lmp.groups.bit("all")? {
            bail!("Compute pe must use group all");
        }
        let mut fixflag = a.is_empty();
        for w in a {
            match w.as_str() {
                "pair" | "bond" | "angle" | "dihedral" | "improper" | "kspace" => {}
                "fix" => fixflag = true,
                w => bail!("Unknown compute pe keyword {}", w),
            }
        }
        Ok(Pe { base, fixflag })
    }
}

impl Compute for Pe {
    fn base(&self) -> &Base {
        &self.base
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        let mut one = 0.0;
        if self.fixflag {
            let mut e = 0.0;
            for f in &lmp.modify.fixes {
                let Ok(b) = f.try_borrow() else {
                    return Some(Err(crate::err!("Fix {} is busy", "?")));
                };
                if b.thermo_energy() {
                    match b.scalar(lmp) {
                        Some(Ok(v)) => e += v,
                        Some(Err(er)) => return Some(Err(er)),
                        None => {}
                    }
                }
            }
            one += e;
        }
        Some(Ok(one))
    }
}
