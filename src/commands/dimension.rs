//! The `dimension` command.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

pub fn dimension(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal dimension command");
    }
    if lmp.domain.box_exist {
        bail!("Dimension command after simulation box is defined");
    }
    let d = args::inumeric32(&w[0])?;
    if d != 2 && d != 3 {
        bail!("Invalid dimension argument: {}", w[0]);
    }
    lmp.domain.dimension = d as usize;
    Ok(())
}
