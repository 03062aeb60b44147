//! The `boundary` command.
use crate::bail;
use crate::domain::parse_boundary_arg;
use crate::error::Result;
use crate::lammps::Lammps;

pub fn boundary(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if lmp.domain.box_exist {
        bail!("Boundary command after simulation box is defined");
    }
    if w.len() != 3 {
        bail!(
            "Illegal boundary command: expected 3 arguments but found {}",
            w.len()
        );
    }
    let b = [
        parse_boundary_arg(&w[0])?,
        parse_boundary_arg(&w[1])?,
        parse_boundary_arg(&w[2])?,
    ];
    lmp.domain.set_boundary(b);
    Ok(())
}
