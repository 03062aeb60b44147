//! The `atom_modify` command: atom map and sorting.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

pub fn atom_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let mut i = 0;
    if w.is_empty() {
        bail!("Illegal atom_modify command");
    }
    while i < w.len() {
        match w[i].as_str() {
            "map" => {
                if lmp.domain.box_exist {
                    bail!("Atom_modify map command after simulation box is defined");
                }
                match w.get(i + 1).map(|s| s.as_str()) {
                    Some(m @ ("array" | "hash" | "yes")) => {
                        lmp.atom.map_user = true;
                        lmp.atom.map_style = match m {
                            "array" => "array",
                            "hash" => "hash",
                            _ => "yes",
                        };
                    }
                    _ => bail!("Illegal atom_modify map command"),
                }
                i += 2;
            }
            "sort" => {
                if i + 2 >= w.len() + 0 && w.len() < i + 3 {
                    bail!("Illegal atom_modify sort command");
                }
                lmp.atom.sortfreq = args::inumeric32(&w[i + 1])?;
                lmp.atom.sortbin = args::numeric(&w[i + 2])?;
                if lmp.atom.sortfreq < 0 || lmp.atom.sortbin < 0.0 {
                    bail!("Illegal atom_modify sort command");
                }
                i += 3;
            }
            "id" => {
                if !args::logical(
                    w.get(i + 1)
                        .ok_or_else(|| err!("Illegal atom_modify id command"))?,
                )? {
                    bail!("atom_modify id no is not supported by lmp-rs");
                }
                i += 2;
            }
            "first" => bail!("atom_modify first is not yet implemented in lmp-rs"),
            k => return Err(err!("Illegal atom_modify command argument: {}", k).at_arg(i)),
        }
    }
    Ok(())
}
