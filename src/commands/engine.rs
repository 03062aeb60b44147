//! `engine auto|exact|frozen_bed` (an lmp-rs extension, not a LAMMPS command): which engine
//! runs the following runs. `-engine` on the command line does the same without changing
//! the script, so that it still runs in LAMMPS.
use crate::bail;
use crate::engine::Choice;
use crate::error::Result;
use crate::lammps::Lammps;

pub fn engine(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() != 1 {
        bail!("Illegal engine command: expected one of auto, exact, frozen_bed");
    }
    match Choice::parse(&words[0]) {
        Some(c) => lmp.engine = c,
        None => bail!(
            "Illegal engine command: unknown engine {} (auto, exact, frozen_bed)",
            words[0]
        ),
    }
    Ok(())
}
