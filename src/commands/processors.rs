//! `processors Px Py Pz [keywords]` (LAMMPS `Comm::set_processors`): the processor grid.
//! lmp-rs runs each world on one rank, so a grid fits only when every explicit count is 1
//! (`*` leaves a dimension free); a grid with more ranks is LAMMPS's error, either here
//! (`Specified processors != physical processors`) or when the box is made (`Could not create
//! 3d grid of processors`, `output::runinfo::procgrid_line`). `map` orders ranks, a no-op on
//! one rank; `grid onelevel` is the default. The keywords that need a layout lmp-rs lacks
//! (`grid twolevel|numa|custom`, `part`, `file`) stop with an error naming them.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

pub fn processors(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if lmp.domain.box_exist {
        bail!("Processors command after simulation box is defined");
    }
    if w.len() < 3 {
        bail!("Illegal processors command");
    }
    let mut grid = [0usize; 3];
    for d in 0..3 {
        if w[d] != "*" {
            let v = args::inumeric(&w[d])?;
            // 0 means any, as `*` (LAMMPS)
            if v < 0 {
                bail!("Illegal processors command");
            }
            grid[d] = v as usize;
        }
    }
    let nprocs = lmp.vars.place().world.size().max(1);
    if grid.iter().all(|&g| g > 0) && grid.iter().product::<usize>() != nprocs {
        bail!("Specified processors != physical processors");
    }
    let mut i = 3;
    while i < w.len() {
        match w[i].as_str() {
            "grid" => {
                let Some(g) = w.get(i + 1) else {
                    bail!("Illegal processors command");
                };
                match g.as_str() {
                    "onelevel" => {}
                    "twolevel" | "numa" | "custom" => {
                        bail!("processors grid {} is not yet implemented in lmp-rs", g)
                    }
                    _ => bail!("Illegal processors command"),
                }
                i += 2;
            }
            "map" => {
                let Some(m) = w.get(i + 1) else {
                    bail!("Illegal processors command");
                };
                if !matches!(
                    m.as_str(),
                    "cart" | "cart/reorder" | "xyz" | "xzy" | "yxz" | "yzx" | "zxy" | "zyx"
                ) {
                    bail!("Illegal processors command");
                }
                i += 2;
            }
            "part" => {
                if i + 4 > w.len() {
                    bail!("Illegal processors command");
                }
                if lmp.vars.place().nworlds == 1 {
                    bail!("Cannot use processors part command without using partitions");
                }
                bail!("processors part is not yet implemented in lmp-rs");
            }
            "file" => {
                if i + 2 > w.len() {
                    bail!("Illegal processors command");
                }
                bail!("processors file is not yet implemented in lmp-rs");
            }
            _ => bail!("Illegal processors command"),
        }
    }
    lmp.comm.user_procgrid = grid;
    Ok(())
}
