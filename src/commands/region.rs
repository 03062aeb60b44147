//! The `region` command (the shapes are `crate::region`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::region::{parse_region, RegionCtx};
use crate::{bail, err};

pub fn region(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal region command: missing argument(s)");
    }
    let id = &w[0];
    if w[1] == "delete" {
        let k = lmp
            .regions
            .iter()
            .position(|r| &r.id == id)
            .ok_or_else(|| err!("Delete region {} does not exist", id))?;
        lmp.regions.remove(k);
        return Ok(());
    }
    if lmp.find_region(id).is_some() {
        bail!("Reuse of region ID {}", id);
    }
    let ctx = RegionCtx {
        box_exist: lmp.domain.box_exist,
        boxlo: lmp.domain.boxlo,
        boxhi: lmp.domain.boxhi,
        lattice: lmp.lattice.spacing,
        regions: &lmp.regions,
    };
    let r = parse_region(id, &w[1..], &ctx)?;
    lmp.regions.push(r);
    Ok(())
}
