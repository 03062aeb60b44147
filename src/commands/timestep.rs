//! The `timestep` command.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

pub fn timestep(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal timestep command");
    }
    // LAMMPS takes any number here, zero and negative included
    let dt = args::numeric(&w[0])?;
    // time accumulated so far stays with the old dt
    let u = &mut lmp.update;
    u.atime += (u.ntimestep - u.atimestep) as f64 * u.dt;
    u.atimestep = u.ntimestep;
    u.dt = dt;
    u.dt_default = false;
    Ok(())
}
