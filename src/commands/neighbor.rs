//! The `neighbor` command: skin and style.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::neighbor::NeighStyle;
use crate::{args, bail, err};

pub fn neighbor(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 2 {
        return Err(err!(
            "Illegal neighbor command: expected 2 arguments but found {}",
            w.len()
        )
        .at_arg(0));
    }
    let skin = args::numeric(&w[0])?;
    if skin < 0.0 {
        return Err(err!("Invalid neighbor argument: {}", w[0]).at_arg(0));
    }
    lmp.neighbor.skin = skin;
    lmp.neighbor.style = match w[1].as_str() {
        "bin" => NeighStyle::Bin,
        "nsq" => NeighStyle::Nsq,
        "multi" => NeighStyle::Multi,
        "multi/old" => bail!("neighbor multi/old is not supported by lmp-rs; use multi"),
        s => return Err(err!("Unknown neighbor {} argument: {}", w[0], s).at_arg(1)),
    };
    Ok(())
}
