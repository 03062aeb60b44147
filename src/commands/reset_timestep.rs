//! The `reset_timestep` command.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

pub fn reset_timestep(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() {
        bail!("Illegal reset_timestep command: missing argument(s)");
    }
    let n = args::inumeric(&w[0])?;
    if n < 0 {
        bail!("Timestep must be >= 0");
    }
    for f in &lmp.modify.fixes {
        let b = f.borrow();
        if b.time_depend() {
            bail!(
                "Cannot reset timestep with time-dependent fix {} defined",
                b.base().style
            );
        }
    }
    let mut time = None;
    if w.len() > 1 {
        if w[1] != "time" {
            bail!("Unknown reset_timestep option {}", w[1]);
        }
        let t = w
            .get(2)
            .ok_or_else(|| err!("Illegal reset_timestep time command: missing argument(s)"))?;
        time = Some(args::numeric(t)?);
    }
    let u = &mut lmp.update;
    u.ntimestep = n;
    u.atimestep = n;
    u.atime = time.unwrap_or(n as f64 * u.dt);
    for d in lmp.output.dumps.iter_mut() {
        d.last = -1;
    }
    lmp.atom.nextsort = 0;
    Ok(())
}
