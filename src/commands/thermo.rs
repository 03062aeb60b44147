//! The `thermo` command: thermo output frequency.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

pub fn thermo(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal thermo command");
    }
    if w[0].starts_with("v_") {
        bail!("thermo with a variable frequency is not yet implemented in lmp-rs");
    }
    let n = args::inumeric32(&w[0])?;
    if n < 0 {
        return Err(err!("Illegal thermo output frequency {}", n).at_arg(0));
    }
    lmp.output.thermo.every = n;
    Ok(())
}
