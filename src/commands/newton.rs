//! The `newton` command.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

pub fn newton(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() || w.len() > 2 {
        bail!("Illegal newton command");
    }
    lmp.newton_pair = args::logical(&w[0])?;
    Ok(())
}
