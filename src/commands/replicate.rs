//! `replicate nx ny nz` (LAMMPS `Replicate`, its default algorithm): the box grows to nx×ny×nz
//! times the old one and every atom is copied into each replica from its unwrapped position,
//! then wrapped into the new box with fresh image flags. Copy (ix, iy, iz) of an atom gets the
//! tag `tag + ((iz·ny + iy)·nx + ix)·maxtag`; atoms are stored replica by replica (ix outer,
//! iz inner), each in the old storage order. Groups, velocities, radii, masses and angular
//! velocities are copied. The `bbox` and `bond/periodic` keywords are not implemented (lmp-rs
//! has no bonds; `bbox` only changes how the work is split across ranks).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

/// LAMMPS replicate.cpp's EPSILON: periodic bounds widened by it (times the box length for
/// orthogonal boxes) so that every replicated atom is owned despite round-off.
const EPSILON: f64 = 1.0e-6;

pub fn replicate(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Replicate command before simulation box is defined");
    }
    if w.len() < 3 || w.len() > 4 {
        bail!("Illegal replicate command");
    }
    let n = [
        args::inumeric32(&w[0])?,
        args::inumeric32(&w[1])?,
        args::inumeric32(&w[2])?,
    ];
    if n.iter().any(|&k| k <= 0) {
        bail!(
            "Illegal replication grid {}x{}x{}. All replications must be > 0",
            n[0],
            n[1],
            n[2]
        );
    }
    let nrep = n[0] * n[1] * n[2];
    lmp.console.println(&format!(
        "Replication is creating a {}x{}x{} = {} times larger system...",
        n[0], n[1], n[2], nrep
    ));
    if let Some(kw) = w.get(3) {
        match kw.as_str() {
            "bbox" | "bond/periodic" => {
                bail!("replicate {} is not yet implemented in lmp-rs", kw)
            }
            _ => bail!("Illegal replicate command"),
        }
    }
    if lmp.domain.dimension == 2 && n[2] != 1 {
        bail!("Cannot replicate 2d simulation in z dimension");
    }
    if (0..3).any(|k| n[k] > 1 && !lmp.domain.periodic[k]) {
        lmp.console
            .warning("Replicating in a non-periodic dimension", file!(), line!());
    }
    if stores_peratom(lmp) {
        bail!("Cannot replicate with fixes that store per-atom quantities");
    }
    let t0 = std::time::Instant::now();
    let maxtag = lmp.atom.tag.iter().copied().max().unwrap_or(0);
    let natoms_old = lmp.atom.nlocal() as i64;
    if maxtag + (nrep - 1) * natoms_old >= i32::MAX as i64 {
        bail!("Replicated system atom IDs are too big");
    }
    // unwrapped positions in the old box
    let d = &lmp.domain;
    let unwrapped: Vec<[f64; 3]> = (0..lmp.atom.nlocal())
        .map(|i| d.unmap(&lmp.atom.x[i], &lmp.atom.image[i]))
        .collect();
    let old_prd = d.prd;
    let (old_xy, old_xz, old_yz) = (d.xy, d.xz, d.yz);
    let triclinic = d.triclinic;
    // the new box
    {
        let d = &mut lmp.domain;
        for k in 0..3 {
            d.boxhi[k] = d.boxlo[k] + n[k] as f64 * old_prd[k];
        }
        if triclinic {
            d.xy *= n[1] as f64;
            d.xz *= n[2] as f64;
            d.yz *= n[2] as f64;
        }
    }
    lmp.console.println(&format!("  {}", lmp.domain.box_line()));
    lmp.domain.set_initial_box(true);
    lmp.domain.set_global_box();
    let grid = crate::output::runinfo::procgrid_line(lmp)?;
    lmp.console.println(&grid);
    // the bounds an atom must fall in (LAMMPS: the one rank's sub-domain, lamda coordinates
    // for triclinic boxes, widened in periodic dimensions)
    let d = &lmp.domain;
    let (mut sublo, mut subhi) = if triclinic {
        ([0.0; 3], [1.0; 3])
    } else {
        (d.boxlo, d.boxhi)
    };
    for k in 0..3 {
        if d.periodic[k] {
            let eps = if triclinic {
                EPSILON
            } else {
                d.prd[k] * EPSILON
            };
            sublo[k] -= eps;
            subhi[k] += eps;
        }
    }
    let mut src = vec![];
    let mut xs = vec![];
    let mut images = vec![];
    let mut tags = vec![];
    for ix in 0..n[0] {
        for iy in 0..n[1] {
            for iz in 0..n[2] {
                let (fx, fy, fz) = (ix as f64, iy as f64, iz as f64);
                for (i, u) in unwrapped.iter().enumerate() {
                    let mut x = if triclinic {
                        [
                            u[0] + fx * old_prd[0] + fy * old_xy + fz * old_xz,
                            u[1] + fy * old_prd[1] + fz * old_yz,
                            u[2] + fz * old_prd[2],
                        ]
                    } else {
                        [
                            u[0] + fx * old_prd[0],
                            u[1] + fy * old_prd[1],
                            u[2] + fz * old_prd[2],
                        ]
                    };
                    let mut image = [0; 3];
                    d.remap(&mut x, &mut image);
                    let c = if triclinic { d.x2lamda(&x) } else { x };
                    if (0..3).all(|k| c[k] >= sublo[k] && c[k] < subhi[k]) {
                        src.push(i);
                        xs.push(x);
                        images.push(image);
                        let offset = ((iz * n[1] + iy) * n[0] + ix) * maxtag;
                        tags.push(lmp.atom.tag[i] + offset);
                    }
                }
            }
        }
    }
    let a = &mut lmp.atom;
    a.permute(&src);
    a.x = xs;
    a.image = images;
    a.tag = tags;
    for f in a.f.iter_mut().chain(a.torque.iter_mut()) {
        *f = [0.0; 3];
    }
    a.rebuild_map();
    a.generation += 1;
    let natoms = a.nlocal() as i64;
    lmp.console.println(&format!("  {} atoms", natoms));
    if natoms != natoms_old * nrep {
        bail!("Replicate did not assign all atoms correctly");
    }
    lmp.atom.natoms_total = natoms as u64;
    crate::commands::read_data::tag_check(lmp)?;
    lmp.console.println(&format!(
        "  replicate CPU = {:.3} seconds",
        t0.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// LAMMPS `atom->nextra_grow || nextra_restart || nextra_store`: a fix (or a compute's
/// internal fix) keeps per-atom values — fix move and spring/self, granular walls with
/// contact history, compute msd, and pair granular's contact history once a run has built it.
fn stores_peratom(lmp: &Lammps) -> bool {
    let fixes = lmp.modify.fixes.iter().any(|f| {
        let b = f.borrow();
        b.restart_peratom_size() > 0
            || matches!(
                b.base().style.as_str(),
                "move" | "spring/self" | "wall/gran" | "wall/gran/region"
            )
    });
    let computes = lmp.modify.computes.iter().any(|c| c.style() == "msd");
    let history =
        lmp.pair.as_ref().is_some_and(|p| p.history_size() > 0) && lmp.neighbor.list.hsize > 0;
    fixes || computes || history
}
