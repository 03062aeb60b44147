//! The `atom_style` command (sphere, atomic).
use crate::atom::AtomStyle;
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;

pub fn atom_style(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if lmp.domain.box_exist {
        bail!("Atom_style command after simulation box is defined");
    }
    match w.first().map(|s| s.as_str()) {
        Some("sphere") => {
            let dynamic = match w.get(1).map(|s| s.as_str()) {
                None | Some("0") => false,
                Some("1") => true,
                Some(x) => bail!("Illegal atom_style sphere command: {}", x),
            };
            lmp.atom.style = Some(AtomStyle::Sphere { dynamic });
            Ok(())
        }
        Some("atomic") => {
            if w.len() > 1 {
                bail!("Invalid atom_style command");
            }
            lmp.atom.style = Some(AtomStyle::Atomic);
            Ok(())
        }
        Some(s) => bail!(
            "atom_style {} is not supported by lmp-rs (only sphere and atomic)",
            s
        ),
        None => bail!("Illegal atom_style command"),
    }
}
