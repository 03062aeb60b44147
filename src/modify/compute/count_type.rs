//! `compute count/type atom`: the number of group atoms of each type, a global vector
//! (LAMMPS `ComputeCountType`; the bond, angle, dihedral and improper modes need bonds,
//! which atom_style sphere has not).
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

pub struct CountType(Base);

impl CountType {
    pub fn new(_lmp: &Lammps, base: Base, a: &[String]) -> Result<CountType> {
        if a.len() != 1 {
            bail!("Incorrect number of args for compute count/type command");
        }
        match a[0].as_str() {
            "atom" => Ok(CountType(base)),
            // atom styles without bonds: LAMMPS's checks (its angle message says "bond")
            "bond" => bail!("Compute count/type bond command with no bonds defined"),
            "angle" => bail!("Compute count/type bond command with no angles defined"),
            "dihedral" => bail!("Compute count/type dihedral command with no dihedrals defined"),
            "improper" => bail!("Compute count/type improper command with no impropers defined"),
            w => bail!("Invalid compute count/type keyword {}", w),
        }
    }
}

impl Compute for CountType {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extvector(&self) -> bool {
        true
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        let a = &lmp.atom;
        let mut c = vec![0.0; a.ntypes];
        for i in 0..a.nlocal() {
            if a.mask[i] & self.0.groupbit != 0 {
                c[a.type_[i] - 1] += 1.0;
            }
        }
        Some(Ok(c))
    }
}
