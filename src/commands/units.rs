//! The `units` command.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::units::Units;

pub fn units(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!(
            "Illegal units command: expected 1 argument but found {}",
            w.len()
        );
    }
    if lmp.domain.box_exist {
        bail!("Units command after simulation box is defined");
    }
    let u = Units::new(&w[0])?;
    lmp.units = u;
    lmp.update.dt = u.dt;
    lmp.update.dt_default = true;
    lmp.neighbor.skin = u.skin;
    Ok(())
}
