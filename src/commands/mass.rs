//! The `mass` command.
use crate::atom::AtomStyle;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

/// `mass I value`: per-type mass (atom_style atomic only; I may be a range `*`, `m*n`).
pub fn mass(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 2 {
        bail!(
            "Illegal mass command: expected 2 arguments but found {}",
            w.len()
        );
    }
    if !lmp.domain.box_exist {
        bail!("Mass command before simulation box is defined");
    }
    if lmp.atom.style != Some(AtomStyle::Atomic) {
        bail!(
            "Cannot set per-type atom mass for atom style {}",
            lmp.atom.style_name()
        );
    }
    let ntypes = lmp.atom.ntypes;
    let (lo, hi) = args::bounds(&w[0], 1, ntypes as i64)?;
    let value = args::numeric(&w[1])?;
    let a = &mut lmp.atom;
    if a.type_mass.len() < ntypes + 1 {
        a.type_mass.resize(ntypes + 1, 0.0);
        a.type_mass_set.resize(ntypes + 1, false);
    }
    for t in lo..=hi {
        let t = t as usize;
        a.type_mass[t] = value;
        a.type_mass_set[t] = true;
        if value <= 0.0 {
            bail!("Invalid atom mass value {} for type {}", w[1], t);
        }
    }
    a.sync_type_mass();
    Ok(())
}
