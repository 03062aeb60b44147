//! `compute temp`, and the group temperature and kinetic-energy tensor thermo shares.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

/// Temperature of a group (LAMMPS `ComputeTemp` with the default extra dof = dimension):
/// returns (T, dof). The atom count behind dof is the one of the last run setup
/// (`Update::dof_counts`), as LAMMPS's computes keep theirs.
pub fn temperature(lmp: &Lammps, groupbit: u32) -> (f64, f64) {
    temperature_with(lmp, groupbit, true)
}

/// Temperature with dof from the atoms now (a compute that is initialised on the spot, as
/// `velocity` makes its own).
pub fn temperature_fresh(lmp: &Lammps, groupbit: u32) -> (f64, f64) {
    temperature_with(lmp, groupbit, false)
}

fn temperature_with(lmp: &Lammps, groupbit: u32, frozen: bool) -> (f64, f64) {
    let a = &lmp.atom;
    let mut t = 0.0;
    let mut count = 0u64;
    for i in 0..a.nlocal() {
        if a.mask[i] & groupbit != 0 {
            let v = a.v[i];
            t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i];
            count += 1;
        }
    }
    let dim = lmp.domain.dimension as f64;
    let (dynamic, extra) = lmp
        .update
        .dof_settings
        .get(&groupbit)
        .copied()
        .unwrap_or((false, dim));
    if frozen && !dynamic {
        count = *lmp
            .update
            .dof_counts
            .borrow_mut()
            .entry(groupbit)
            .or_insert(count);
    }
    let dof = dim * count as f64 - extra;
    let tfactor = if dof > 0.0 {
        lmp.units.mvv2e / (dof * lmp.units.boltz)
    } else {
        0.0
    };
    (t * tfactor, dof)
}

/// Kinetic tensor of a group, sum_i m v_a v_b * mvv2e (xx yy zz xy xz yz), as ComputeTemp::compute_vector.
pub fn ke_tensor(lmp: &Lammps, groupbit: u32) -> [f64; 6] {
    let a = &lmp.atom;
    let mut t = [0.0; 6];
    for i in 0..a.nlocal() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        let m = a.rmass[i];
        let v = a.v[i];
        t[0] += m * v[0] * v[0];
        t[1] += m * v[1] * v[1];
        t[2] += m * v[2] * v[2];
        t[3] += m * v[0] * v[1];
        t[4] += m * v[0] * v[2];
        t[5] += m * v[1] * v[2];
    }
    for x in t.iter_mut() {
        *x *= lmp.units.mvv2e;
    }
    t
}

pub struct Temp(pub Base);

impl Compute for Temp {
    fn base(&self) -> &Base {
        &self.0
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(temperature(lmp, self.0.groupbit).0))
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        Some(Ok(ke_tensor(lmp, self.0.groupbit).to_vec()))
    }
    fn temperature_group(&self) -> Option<u32> {
        Some(self.0.groupbit)
    }
}
