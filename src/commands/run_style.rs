//! `run_style verlet` (LAMMPS `Update::create_integrate`): Verlet is the only integrator
//! lmp-rs has and the default. LAMMPS ignores further words after `verlet`; the other styles
//! (`respa`, `verlet/split`, ...) stop with an error naming them.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;

pub fn run_style(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Run_style command before simulation box is defined");
    }
    let Some(style) = w.first() else {
        bail!("Illegal run_style command: missing argument(s)");
    };
    match style.as_str() {
        "verlet" => Ok(()),
        "respa" | "respa/omp" | "verlet/split" => {
            bail!("run_style {} is not yet implemented in lmp-rs", style)
        }
        _ => bail!("Unknown integrate style {}", style),
    }
}
