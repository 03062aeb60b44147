//! The `thermo_style` command.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;

pub fn thermo_style(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Thermo_style command before simulation box is defined");
    }
    crate::output::thermo::check_refs(lmp, w)?;
    let modified = lmp.output.thermo.modified;
    lmp.output.thermo.set_style(w)?;
    if modified {
        crate::warning!(
            lmp.console,
            "New thermo_style command, previous thermo_modify settings will be lost"
        );
    }
    Ok(())
}
