//! `comm_style brick|tiled` (LAMMPS `Input::comm_style`): brick is the default and the only
//! layout lmp-rs has (one rank per world, nothing to lay out); `tiled` stops with an error.
//! LAMMPS ignores further words.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;

pub fn comm_style(_lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let Some(style) = w.first() else {
        bail!("Illegal comm_style command: missing argument(s)");
    };
    match style.as_str() {
        "brick" => Ok(()),
        "tiled" => bail!("comm_style tiled is not yet implemented in lmp-rs"),
        _ => bail!("Unknown comm_style argument: {}", style),
    }
}
