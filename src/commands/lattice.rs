//! The `lattice` command (the lattice itself is `crate::lattice`).
use crate::error::Result;
use crate::lammps::Lammps;

pub fn lattice(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let lat = crate::lattice::Lattice::parse(w, lmp.units.style == "lj", lmp.domain.dimension)?;
    if lat.style != "none" {
        let s = lat.spacing;
        lmp.console.println(&format!(
            "Lattice spacing in x,y,z = {} {} {}",
            crate::fmt::fmt_g(s[0], 8),
            crate::fmt::fmt_g(s[1], 8),
            crate::fmt::fmt_g(s[2], 8)
        ));
    }
    lmp.lattice = lat;
    Ok(())
}
