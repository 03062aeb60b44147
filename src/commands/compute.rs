//! The `compute` and `uncompute` commands (the styles are `crate::modify::compute`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{bail, err};

pub fn compute(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let c = crate::modify::compute::create(lmp, w)?;
    lmp.modify.computes.push(crate::modify::Cached::wrap(c));
    Ok(())
}

pub fn uncompute(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal uncompute command");
    }
    let k = lmp
        .modify
        .find_compute(&w[0])
        .ok_or_else(|| err!("Could not find compute ID {} to delete", w[0]).no_last_line())?;
    lmp.modify.computes.remove(k);
    Ok(())
}
