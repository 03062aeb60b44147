//! The `create_atoms` command: atoms on a lattice (box, region) or one atom at a point.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::random::RanPark;
use crate::{args, bail, err};

/// `create_atoms type style args [keywords]`.
pub fn create_atoms(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        // LAMMPS reports this one without the input line
        return Err(err!("Create_atoms command before simulation box is defined").no_last_line());
    }
    if w.len() < 2 {
        bail!("Illegal create_atoms command: missing argument(s)");
    }
    let itype = args::inumeric(&w[0])?;
    if itype <= 0 || itype as usize > lmp.atom.ntypes {
        // LAMMPS reports this one without the input line
        return Err(err!("Invalid atom type in create_atoms command").no_last_line());
    }
    let itype = itype as usize;
    let style = w[1].as_str();
    let nbefore = lmp.atom.nlocal();
    let (rest, kw_start) = match style {
        "single" => (&w[2..5.min(w.len())], 5),
        "random" => (&w[2..5.min(w.len())], 5),
        "box" => (&w[2..2], 2),
        "region" => (&w[2..3.min(w.len())], 3),
        s => return Err(err!("Unknown create_atoms command option {}", s).at_arg(1)),
    };
    if w.len() < kw_start {
        bail!(
            "Illegal create_atoms {} command: missing argument(s)",
            style
        );
    }
    // keywords
    let mut units_lattice = true;
    let mut remap = false;
    let mut overlap: Option<f64> = None;
    let mut maxtry: i64 = 1000;
    let mut i = kw_start;
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k)
                .ok_or_else(|| err!("Illegal create_atoms {} command: missing argument", w[i]))
        };
        match w[i].as_str() {
            "units" => {
                units_lattice = match need(1)?.as_str() {
                    "box" => false,
                    "lattice" => true,
                    u => return Err(err!("Unknown create_atoms units option {}", u).at_arg(i + 1)),
                };
                i += 2;
            }
            "remap" => {
                remap = args::logical(need(1)?)?;
                i += 2;
            }
            "overlap" => {
                let d = args::numeric(need(1)?)?;
                if d <= 0.0 {
                    bail!("Illegal create_atoms overlap value: {}", d);
                }
                overlap = Some(d);
                i += 2;
            }
            "maxtry" => {
                maxtry = args::inumeric(need(1)?)?;
                if maxtry <= 0 {
                    bail!("Illegal create_atoms maxtry value: {}", maxtry);
                }
                i += 2;
            }
            k => bail!("Illegal create_atoms command option {}", k),
        }
    }
    let mut tag = lmp.atom.max_tag();
    match style {
        "single" => {
            let sc = if units_lattice {
                lmp.lattice.spacing
            } else {
                [1.0; 3]
            };
            let mut x = [
                args::numeric(&rest[0])? * sc[0],
                args::numeric(&rest[1])? * sc[1],
                args::numeric(&rest[2])? * sc[2],
            ];
            let mut im = [0; 3];
            if remap {
                lmp.domain.remap(&mut x, &mut im);
            }
            // a point outside the box creates no atom (LAMMPS reports `Created 0 atoms`);
            // triclinic boxes test lamda coordinates, remapped ones forgiving round-off
            let inside = if lmp.domain.triclinic {
                let mut l = lmp.domain.x2lamda(&x);
                for d in 0..3 {
                    if remap && lmp.domain.periodic[d] && !(0.0..1.0).contains(&l[d]) {
                        l[d] = 0.0;
                    }
                }
                (0..3).all(|d| l[d] >= 0.0 && l[d] < 1.0)
            } else {
                lmp.domain.inside(&x)
            };
            if inside {
                tag += 1;
                lmp.atom.add(tag, itype, x, im);
            }
        }
        "random" => {
            let n = args::inumeric32(&rest[0])?;
            let seed = args::inumeric(&rest[1])?;
            if n < 0 {
                return Err(err!("Illegal create_atoms number of random atoms {}", n).at_arg(2));
            }
            if seed <= 0 || seed > i32::MAX as i64 {
                return Err(err!("Illegal create_atoms random seed {}", seed).at_arg(3));
            }
            let region = if rest[2] == "NULL" {
                None
            } else {
                Some(
                    crate::env::region_now(lmp, &rest[2])?
                        .ok_or_else(|| err!("Create_atoms region {} does not exist", rest[2]))?,
                )
            };
            let mut rng = RanPark::new(seed as i32).map_err(|e| err!("{}", e))?;
            for _ in 0..30 {
                rng.uniform();
            }
            let d = &lmp.domain;
            // a triclinic box draws points in its bounding box (and tests lamda coords)
            let (mut lo, mut hi) = if d.triclinic {
                (d.boxlo_bound, d.boxhi_bound)
            } else {
                (d.boxlo, d.boxhi)
            };
            if let Some((rl, rh)) = region.as_ref().and_then(|r| r.extent()) {
                for k in 0..3 {
                    lo[k] = lo[k].max(rl[k]);
                    hi[k] = hi[k].min(rh[k]);
                }
            }
            if lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2] {
                bail!("No overlap of box and region for create_atoms");
            }
            let zmid = lo[2] + 0.5 * (hi[2] - lo[2]);
            // LAMMPS scales the overlap distance by the x lattice spacing in lattice units
            let overlap = overlap.map(|o| {
                if units_lattice {
                    o * lmp.lattice.spacing[0]
                } else {
                    o
                }
            });
            let odistsq = overlap.map(|o| o * o);
            // the atoms an overlap test compares with, in cells (orthogonal boxes; a
            // triclinic box keeps the all-pairs loop)
            let mut grid = match overlap {
                Some(o) if !lmp.domain.triclinic => {
                    let d = &lmp.domain;
                    let mut g =
                        crate::neighbor::cellgrid::CellGrid::new(d.boxlo, d.boxhi, o, d.periodic);
                    for (i, p) in lmp.atom.x.iter().enumerate() {
                        g.insert(i as u32, p);
                    }
                    Some(g)
                }
                _ => None,
            };
            let mut near = Vec::new();
            let mut ninsert = 0;
            for _ in 0..n {
                let mut ok = None;
                for _ in 0..maxtry {
                    let mut x = [0.0; 3];
                    x[0] = lo[0] + rng.uniform() * (hi[0] - lo[0]);
                    x[1] = lo[1] + rng.uniform() * (hi[1] - lo[1]);
                    x[2] = lo[2] + rng.uniform() * (hi[2] - lo[2]);
                    if lmp.domain.dimension == 2 {
                        x[2] = zmid;
                    }
                    if let Some(r) = &region {
                        if !r.contains(&x) {
                            continue;
                        }
                    }
                    if lmp.domain.triclinic {
                        let l = lmp.domain.x2lamda(&x);
                        if (0..3).any(|k| l[k] < 0.0 || l[k] >= 1.0) {
                            continue;
                        }
                    }
                    if let Some(od) = odistsq {
                        let mut reject = false;
                        let xs = &lmp.atom.x;
                        let cands: Box<dyn Iterator<Item = &[f64; 3]>> = match &grid {
                            Some(g) => {
                                g.candidates(&x, &mut near);
                                Box::new(near.iter().map(|&j| &xs[j as usize]))
                            }
                            None => Box::new(xs.iter()),
                        };
                        for p in cands {
                            let mut dx = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
                            lmp.domain.minimum_image(&mut dx);
                            let distsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                            if distsq < od {
                                reject = true;
                                break;
                            }
                        }
                        if reject {
                            continue;
                        }
                    }
                    ok = Some(x);
                    break;
                }
                if let Some(x) = ok {
                    ninsert += 1;
                    if lmp.domain.inside(&x) {
                        tag += 1;
                        lmp.atom.add(tag, itype, x, [0; 3]);
                        if let Some(g) = grid.as_mut() {
                            g.insert((lmp.atom.nlocal() - 1) as u32, &x);
                        }
                    }
                }
            }
            if ninsert < n {
                crate::warning!(
                    lmp.console,
                    "Only inserted {} particles out of {}",
                    ninsert,
                    n
                );
            }
        }
        "box" | "region" => {
            let region = if style == "region" {
                Some(crate::env::region_now(lmp, &rest[0])?.ok_or_else(|| {
                    err!("Create_atoms region {} does not exist", rest[0]).at_arg(2)
                })?)
            } else {
                None
            };
            if lmp.lattice.style == "none" {
                bail!("Cannot create atoms with undefined lattice");
            }
            let lat = lmp.lattice.clone();
            let d = &lmp.domain;
            // triclinic: lattice points of the box's bounding box, kept by lamda coords
            let (mut lo, mut hi) = if d.triclinic {
                d.bbox(
                    &crate::domain::Domain::SUBLO_LAMDA,
                    &crate::domain::Domain::SUBHI_LAMDA,
                )
            } else {
                (d.boxlo, d.boxhi)
            };
            if let Some((rl, rh)) = region.as_ref().and_then(|r| r.extent()) {
                for k in 0..3 {
                    lo[k] = lo[k].max(rl[k]);
                    hi[k] = hi[k].min(rh[k]);
                }
            }
            // LAMMPS keeps a site whose (lamda, if triclinic) coordinates lie in the box
            // shifted down by EPSILON along periodic dimensions (of the length, orthogonal),
            // so that exactly one of two periodic images on the boundary is made
            const EPSILON: f64 = 1.0e-6;
            let tri = lmp.domain.triclinic;
            let mut sublo = if tri { [0.0; 3] } else { lmp.domain.boxlo };
            let mut subhi = if tri { [1.0; 3] } else { lmp.domain.boxhi };
            for k in 0..3 {
                if lmp.domain.periodic[k] {
                    let eps = if tri {
                        EPSILON
                    } else {
                        lmp.domain.prd[k] * EPSILON
                    };
                    sublo[k] -= eps;
                    subhi[k] -= 2.0 * eps;
                }
            }
            // sites: (cell index + basis) times the lattice constant, shifted by the origin
            // in spacings (LAMMPS `Lattice::lattice2box` for the default orientation); the
            // index range covers the box in cells
            let sc = lat.scale;
            let shift = [
                lat.spacing[0] * lat.origin[0],
                lat.spacing[1] * lat.origin[1],
                lat.spacing[2] * lat.origin[2],
            ];
            let mut ilo = [0i64; 3];
            let mut ihi = [0i64; 3];
            for k in 0..3 {
                ilo[k] = ((lo[k] - shift[k]) / sc).floor() as i64 - 1;
                ihi[k] = ((hi[k] - shift[k]) / sc).ceil() as i64 + 1;
            }
            if lmp.domain.dimension == 2 {
                ilo[2] = 0;
                ihi[2] = 0;
            }
            // LAMMPS counts the sites first and stops past 2^31-1 (it counts them one by one,
            // which for `lattice sc 1e-9` in a 1 m box never ends); here the cell range tells
            let nsites = (0..3)
                .map(|k| (ihi[k] as f64 - ilo[k] as f64 + 1.0).max(0.0))
                .product::<f64>()
                * lat.basis.len() as f64;
            if !(nsites <= i32::MAX as f64) {
                bail!("Create_atoms lattice size overflow on 1 or more procs");
            }
            for kz in ilo[2]..=ihi[2] {
                for ky in ilo[1]..=ihi[1] {
                    for kx in ilo[0]..=ihi[0] {
                        for b in &lat.basis {
                            let x = [
                                (kx as f64 + b[0]) * sc + shift[0],
                                (ky as f64 + b[1]) * sc + shift[1],
                                if lmp.domain.dimension == 2 {
                                    0.0
                                } else {
                                    (kz as f64 + b[2]) * sc + shift[2]
                                },
                            ];
                            if !in_lattice_subbox(&lmp.domain, &x) {
                                continue;
                            }
                            if let Some(r) = &region {
                                if !r.contains(&x) {
                                    continue;
                                }
                            }
                            tag += 1;
                            lmp.atom.add(tag, itype, x, [0; 3]);
                        }
                    }
                }
            }
        }
        _ => unreachable!("style checked above"),
    }
    let created = lmp.atom.nlocal() - nbefore;
    lmp.atom.natoms_total = lmp.atom.nlocal() as u64;
    lmp.console.println(&format!("Created {} atoms", created));
    let t = lmp.domain.box_line();
    lmp.console.println(&format!(
        "  using {} units in {}",
        if units_lattice { "lattice" } else { "box" },
        t
    ));
    lmp.console.println("  create_atoms CPU = 0.000 seconds");
    Ok(())
}

/// The ownership test of LAMMPS `CreateAtoms::add_lattice` on one process: the sub-box,
/// in lamda coordinates for a triclinic box, with periodic dimensions shifted down by
/// EPSILON at the lo end and 2 EPSILON at the hi end (relative to the box length for an
/// orthogonal box, absolute in lamda units for a triclinic one), so that exactly one of two
/// periodic images on the boundary is created.
fn in_lattice_subbox(d: &crate::domain::Domain, x: &[f64; 3]) -> bool {
    const EPSILON: f64 = 1.0e-6;
    let (c, lo, hi) = if d.triclinic {
        (
            d.x2lamda(x),
            crate::domain::Domain::SUBLO_LAMDA,
            crate::domain::Domain::SUBHI_LAMDA,
        )
    } else {
        (*x, d.boxlo, d.boxhi)
    };
    (0..3).all(|k| {
        let (mut l, mut h) = (lo[k], hi[k]);
        if d.periodic[k] {
            let eps = if d.triclinic {
                EPSILON
            } else {
                d.prd[k] * EPSILON
            };
            l -= eps;
            h -= 2.0 * eps;
        }
        c[k] >= l && c[k] < h
    })
}
