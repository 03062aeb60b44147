//! `compute com`: the group's centre of mass (and `xcm`, LAMMPS `Group::xcm`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

pub struct Com(pub Base);

/// Unwrapped centre of mass of a group (LAMMPS `Group::xcm`).
pub fn xcm(lmp: &Lammps, groupbit: u32, region: Option<&crate::region::Region>) -> [f64; 3] {
    let a = &lmp.atom;
    let mut c = [0.0; 3];
    let mut mt = 0.0;
    for i in 0..a.nlocal() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        if let Some(r) = region {
            if !r.contains(&a.x[i]) {
                continue;
            }
        }
        let m = a.rmass[i];
        let u = lmp.domain.unmap(&a.x[i], &a.image[i]);
        c[0] += u[0] * m;
        c[1] += u[1] * m;
        c[2] += u[2] * m;
        mt += m;
    }
    if mt > 0.0 {
        for x in c.iter_mut() {
            *x /= mt;
        }
    }
    c
}

impl Compute for Com {
    fn base(&self) -> &Base {
        &self.0
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        Some(Ok(xcm(lmp, self.0.groupbit, None).to_vec()))
    }
}
