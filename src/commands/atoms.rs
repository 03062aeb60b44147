//! Commands that create, change or remove atoms: `create_atoms`, `set`, `velocity`,
//! `delete_atoms`, `displace_atoms`, and LAMMPS's spatial sort.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::random::{RanMars, RanPark};
use crate::{args, bail, err, err_one};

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
                    lmp.find_region(&rest[2])
                        .ok_or_else(|| err!("Create_atoms region {} does not exist", rest[2]))?
                        .clone(),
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
                Some(
                    lmp.find_region(&rest[0])
                        .ok_or_else(|| {
                            err!("Create_atoms region {} does not exist", rest[0]).at_arg(2)
                        })?
                        .clone(),
                )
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
    let t = crate::commands::boxcmd::box_line(lmp);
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

/// Selection of `set` / others: which local atoms.
fn select(lmp: &Lammps, style: &str, id: &str) -> Result<Vec<bool>> {
    let a = &lmp.atom;
    Ok(match style {
        "atom" => {
            let (lo, hi) = args::bounds(id, 1, a.max_tag().max(1))?;
            a.tag.iter().map(|&t| t >= lo && t <= hi).collect()
        }
        "type" => {
            let (lo, hi) = args::bounds(id, 1, a.ntypes as i64)?;
            a.type_
                .iter()
                .map(|&t| t as i64 >= lo && t as i64 <= hi)
                .collect()
        }
        "group" => {
            let bit = lmp
                .groups
                .bit(id)
                .map_err(|_| err!("Could not find set group ID {}", id))?;
            a.mask.iter().map(|&m| m & bit != 0).collect()
        }
        "region" => {
            let r = lmp
                .find_region(id)
                .ok_or_else(|| err!("Set region {} does not exist", id))?;
            a.x.iter().map(|x| r.contains(x)).collect()
        }
        "mol" => bail!("set mol is not supported by lmp-rs (no molecules)"),
        s => bail!("Unknown set or fix set command style: {}", s),
    })
}

/// A `set` value: a number or a per-atom `v_name`.
fn set_values(lmp: &Lammps, word: &str) -> Result<Vec<f64>> {
    if let Some(v) = word.strip_prefix("v_") {
        lmp.vars.compute_atom(v, lmp, None)
    } else {
        let x = args::numeric(word)?;
        Ok(vec![x; lmp.atom.nlocal()])
    }
}

/// `set style ID keyword value ...`, keywords applied in order (spec commands.md §1).
pub fn set(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Set command before simulation box is defined");
    }
    if w.len() < 4 {
        bail!("Illegal set command: missing argument(s)");
    }
    let sel = select(lmp, &w[0], &w[1])?;
    if lmp.atom.natoms() == 0 {
        bail!("Set command on system without atoms");
    }
    // LAMMPS checks every keyword before it reports anything: the report is printed whole
    // at the end, so an error leaves none of it behind
    let mut report = String::from("Setting atom values ...\n");
    let mut i = 2;
    while i < w.len() {
        let kw = w[i].clone();
        let need = |k: usize| -> Result<String> {
            w.get(i + k)
                .cloned()
                .ok_or_else(|| err!("Illegal set {} command: missing argument(s)", kw))
        };
        let mut count = 0;
        let n = lmp.atom.nlocal();
        if matches!(
            kw.as_str(),
            "diameter" | "density" | "density/disc" | "mass" | "omega"
        ) && !lmp.atom.has_attr("radius")
        {
            bail!(
                "Cannot set attribute {} for atom style {}",
                kw,
                lmp.atom.style_name()
            );
        }
        match kw.as_str() {
            "type" => {
                let t = args::inumeric(&need(1)?)?;
                if t <= 0 || t as usize > lmp.atom.ntypes {
                    return Err(err_one!("Invalid atom type in set command"));
                }
                for k in 0..n {
                    if sel[k] {
                        lmp.atom.type_[k] = t as usize;
                        count += 1;
                    }
                }
                i += 2;
            }
            "type/fraction" => {
                let t = args::inumeric(&need(1)?)?;
                let frac = args::numeric(&need(2)?)?;
                let seed = args::inumeric(&need(3)?)?;
                if t <= 0 || t as usize > lmp.atom.ntypes {
                    return Err(err_one!("Invalid atom type in set command"));
                }
                if !(0.0..=1.0).contains(&frac) {
                    bail!("Invalid fraction in set command");
                }
                if seed <= 0 {
                    bail!("Invalid random number seed in set command");
                }
                // LAMMPS also seeds a Marsaglia generator here (unused), which rejects
                // seeds above its range
                RanMars::new(seed).map_err(|e| err_one!("{}", e))?;
                let mut rng = RanPark::new(1).map_err(|e| err!("{}", e))?;
                for k in 0..n {
                    if sel[k] {
                        rng.reset(seed as i32, lmp.atom.x[k]);
                        if rng.uniform() > frac {
                            continue;
                        }
                        lmp.atom.type_[k] = t as usize;
                        count += 1;
                    }
                }
                i += 4;
            }
            "diameter" => {
                let v = set_values(lmp, &need(1)?)?;
                for k in 0..n {
                    if sel[k] {
                        if v[k] < 0.0 {
                            // LAMMPS's wording, keyword where the value would be
                            return Err(err!("Invalid diameter value diameter in set command")
                                .at_arg(i + 1));
                        }
                        lmp.atom.radius[k] = 0.5 * v[k];
                        count += 1;
                    }
                }
                i += 2;
            }
            "density" | "density/disc" => {
                let disc = kw == "density/disc";
                if disc && lmp.domain.dimension != 2 {
                    bail!("Set density/disc requires 2d simulation");
                }
                let v = set_values(lmp, &need(1)?)?;
                for k in 0..n {
                    if sel[k] {
                        if v[k] <= 0.0 {
                            bail!("Invalid density in set command");
                        }
                        let r = lmp.atom.radius[k];
                        lmp.atom.rmass[k] = if r > 0.0 && disc {
                            std::f64::consts::PI * r * r * v[k]
                        } else if r > 0.0 {
                            4.0 * std::f64::consts::PI / 3.0 * r * r * r * v[k]
                        } else {
                            v[k]
                        };
                        count += 1;
                    }
                }
                i += 2;
            }
            "mass" => {
                let v = set_values(lmp, &need(1)?)?;
                for k in 0..n {
                    if sel[k] {
                        if v[k] <= 0.0 {
                            bail!("Invalid mass in set command");
                        }
                        lmp.atom.rmass[k] = v[k];
                        count += 1;
                    }
                }
                i += 2;
            }
            "vx" | "vy" | "vz" | "x" | "y" | "z" => {
                let v = set_values(lmp, &need(1)?)?;
                let d = (kw.as_bytes()[kw.len() - 1] - b'x') as usize;
                for k in 0..n {
                    if sel[k] {
                        if kw.starts_with('v') {
                            lmp.atom.v[k][d] = v[k];
                        } else {
                            lmp.atom.x[k][d] = v[k];
                        }
                        count += 1;
                    }
                }
                i += 2;
            }
            "omega" => {
                let vx = set_values(lmp, &need(1)?)?;
                let vy = set_values(lmp, &need(2)?)?;
                let vz = set_values(lmp, &need(3)?)?;
                for k in 0..n {
                    if sel[k] {
                        lmp.atom.omega[k] = [vx[k], vy[k], vz[k]];
                        count += 1;
                    }
                }
                i += 4;
            }
            "image" => {
                let mut im = [None; 3];
                for d in 0..3 {
                    let s = need(1 + d)?;
                    if s != "NULL" {
                        im[d] = Some(args::inumeric(&s)? as i32);
                    }
                }
                for k in 0..n {
                    if sel[k] {
                        for d in 0..3 {
                            if let Some(v) = im[d] {
                                lmp.atom.image[k][d] = v;
                            }
                        }
                        count += 1;
                    }
                }
                i += 4;
            }
            "type/ratio" | "type/subset" => {
                let t = args::inumeric(&need(1)?)?;
                if t <= 0 || t as usize > lmp.atom.ntypes {
                    bail!("Invalid atom type in set command");
                }
                let ratio = kw == "type/ratio";
                let (frac, nwant) = if ratio {
                    let f = args::numeric(&need(2)?)?;
                    if !(0.0..=1.0).contains(&f) {
                        bail!("Invalid fraction in set command");
                    }
                    (f, 0)
                } else {
                    let b = args::inumeric(&need(2)?)?;
                    if b < 0 {
                        bail!("Invalid subset size in set command");
                    }
                    (0.0, b)
                };
                let seed = args::inumeric(&need(3)?)?;
                if seed <= 0 {
                    bail!("Invalid random number seed in set command");
                }
                let mut mars = RanMars::new(seed).map_err(|e| err_one!("{}", e))?;
                let eligible = sel.iter().filter(|&&s| s).count();
                let nsubset = if ratio {
                    (frac * eligible as f64) as i64
                } else {
                    if nwant > eligible as i64 {
                        bail!("Set type/subset value exceeds eligible atoms");
                    }
                    nwant
                };
                let flag = select_subset(&mut mars, nsubset, eligible);
                let mut e = 0;
                for k in 0..n {
                    if !sel[k] {
                        continue;
                    }
                    if flag[e] {
                        lmp.atom.type_[k] = t as usize;
                        count += 1;
                    }
                    e += 1;
                }
                i += 4;
            }
            k => bail!("Unrecognized set or fix set command keyword {}", k),
        }
        report.push_str(&format!("  {} settings made for {}\n", count, kw));
    }
    lmp.atom.sync_type_mass();
    lmp.console.print(&report);
    Ok(())
}

/// `velocity group style args [keywords]`.
pub fn velocity(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Velocity command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal velocity command: missing argument(s)");
    }
    lmp.atom.check_mass()?;
    let bit = lmp
        .groups
        .bit(&w[0])
        .map_err(|_| err!("Could not find velocity group ID {}", w[0]))?;
    let style = w[1].as_str();
    let nargs = match style {
        "create" => 2,
        "set" => 3,
        "scale" => 1,
        "zero" => 1,
        "ramp" => 6,
        s => bail!("Unknown velocity keyword: {}", s),
    };
    if w.len() < 2 + nargs {
        bail!("Illegal velocity command: missing argument(s)");
    }
    let mut dist_gauss = false;
    let mut sum = false;
    let mut mom = true;
    let mut rot = false;
    let mut loop_mode = "all".to_string();
    let mut units_lattice = true;
    let mut i = 2 + nargs;
    while i < w.len() {
        let v = w
            .get(i + 1)
            .ok_or_else(|| err!("Illegal velocity {} command: missing argument(s)", w[i]))?;
        match w[i].as_str() {
            "dist" => {
                dist_gauss = match v.as_str() {
                    "uniform" => false,
                    "gaussian" => true,
                    _ => bail!("Unknown velocity dist argument: {}", v),
                }
            }
            "sum" => sum = args::logical(v)?,
            "mom" => mom = args::logical(v)?,
            "rot" => rot = args::logical(v)?,
            "loop" => {
                if !["all", "local", "geom"].contains(&v.as_str()) {
                    bail!("Unknown velocity loop argument: {}", v);
                }
                loop_mode = v.clone();
            }
            "units" => {
                units_lattice = match v.as_str() {
                    "box" => false,
                    "lattice" => true,
                    _ => bail!("Unknown velocity units argument: {}", v),
                }
            }
            "temp" | "bias" => bail!("velocity keyword {} is not yet implemented in lmp-rs", w[i]),
            k => bail!("Unknown velocity keyword: {}", k),
        }
        i += 2;
    }
    let n = lmp.atom.nlocal();
    let in_group: Vec<bool> = lmp.atom.mask.iter().map(|&m| m & bit != 0).collect();
    match style {
        "set" => {
            let sc = if units_lattice {
                lmp.lattice.spacing
            } else {
                [1.0; 3]
            };
            for d in 0..3 {
                let word = &w[2 + d];
                if word == "NULL" {
                    continue;
                }
                // LAMMPS Velocity::set: an equal-style variable gives every atom one value
                let vals = match word.strip_prefix("v_") {
                    Some(name) => {
                        use crate::input::variable::Style;
                        match lmp.vars.style_of(name) {
                            None => bail!("Variable name for velocity set does not exist"),
                            Some(Style::Equal | Style::Internal | Style::Timer) => {
                                vec![lmp.vars.compute_equal(name, lmp)?; n]
                            }
                            Some(Style::Atom | Style::AtomFile) => set_values(lmp, word)?,
                            Some(_) => bail!("Variable for velocity set is invalid style"),
                        }
                    }
                    None => set_values(lmp, word)?,
                };
                for k in 0..n {
                    if in_group[k] {
                        let val = vals[k] * sc[d];
                        if sum {
                            lmp.atom.v[k][d] += val;
                        } else {
                            lmp.atom.v[k][d] = val;
                        }
                    }
                }
            }
        }
        "ramp" => {
            let sc = if units_lattice {
                lmp.lattice.spacing
            } else {
                [1.0; 3]
            };
            let v_dim = match w[2].as_str() {
                "vx" => 0,
                "vy" => 1,
                "vz" => 2,
                _ => bail!("Illegal velocity command"),
            };
            if v_dim == 2 && lmp.domain.dimension == 2 {
                bail!("Velocity ramp in z for a 2d problem");
            }
            let v_lo = sc[v_dim] * args::numeric(&w[3])?;
            let v_hi = sc[v_dim] * args::numeric(&w[4])?;
            let c_dim = match w[5].as_str() {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => bail!("Illegal velocity command"),
            };
            let c_lo = sc[c_dim] * args::numeric(&w[6])?;
            let c_hi = sc[c_dim] * args::numeric(&w[7])?;
            let a = &mut lmp.atom;
            for k in 0..n {
                if in_group[k] {
                    let mut f = (a.x[k][c_dim] - c_lo) / (c_hi - c_lo);
                    f = f.max(0.0);
                    f = f.min(1.0);
                    let vramp = v_lo + f * (v_hi - v_lo);
                    if sum {
                        a.v[k][v_dim] += vramp;
                    } else {
                        a.v[k][v_dim] = vramp;
                    }
                }
            }
        }
        "zero" => match w[2].as_str() {
            "linear" => zero_momentum(lmp, bit),
            "angular" => zero_rotation(lmp, bit),
            _ => bail!("Illegal velocity command"),
        },
        "scale" => {
            let t_new = args::numeric(&w[2])?;
            let (t, _) = crate::modify::compute::temperature_fresh(lmp, bit);
            rescale(lmp, bit, t, t_new);
        }
        "create" => {
            let t_desired = args::numeric(&w[2])?;
            let seed = args::inumeric(&w[3])?;
            if seed <= 0 {
                bail!("Illegal velocity create seed argument: {}", seed);
            }
            let vold: Vec<[f64; 3]> = lmp.atom.v.clone();
            let triple = |p: &mut RanPark| -> [f64; 3] {
                if dist_gauss {
                    [p.gaussian(), p.gaussian(), p.gaussian()]
                } else {
                    [p.uniform() - 0.5, p.uniform() - 0.5, p.uniform() - 0.5]
                }
            };
            let a = &mut lmp.atom;
            match loop_mode.as_str() {
                "all" => {
                    let natoms = a.max_tag();
                    if natoms as u64 != a.natoms() {
                        bail!("Atom IDs must be consecutive for velocity create loop all");
                    }
                    let mut p = RanPark::new(seed as i32).map_err(|e| err!("{}", e))?;
                    for t in 1..=natoms {
                        let tr = triple(&mut p);
                        if let Some(k) = a.map(t) {
                            if in_group[k] {
                                let f = 1.0 / a.rmass[k].sqrt();
                                a.v[k] = [tr[0] * f, tr[1] * f, tr[2] * f];
                            }
                        }
                    }
                }
                "local" => {
                    let mut p = RanPark::new(seed as i32).map_err(|e| err!("{}", e))?;
                    for _ in 0..100 {
                        p.uniform();
                    }
                    for k in 0..n {
                        if in_group[k] {
                            let tr = triple(&mut p);
                            let f = 1.0 / a.rmass[k].sqrt();
                            a.v[k] = [tr[0] * f, tr[1] * f, tr[2] * f];
                        }
                    }
                }
                _ => {
                    let mut p = RanPark::new(seed as i32).map_err(|e| err!("{}", e))?;
                    for k in 0..n {
                        if in_group[k] {
                            p.reset(seed as i32, a.x[k]);
                            let tr = triple(&mut p);
                            let f = 1.0 / a.rmass[k].sqrt();
                            a.v[k] = [tr[0] * f, tr[1] * f, tr[2] * f];
                        }
                    }
                }
            }
            // LAMMPS Velocity::create draws vz but sets it to 0 in 2d
            if lmp.domain.dimension == 2 {
                for k in 0..n {
                    if in_group[k] {
                        lmp.atom.v[k][2] = 0.0;
                    }
                }
            }
            if mom {
                zero_momentum(lmp, bit);
            }
            if rot {
                zero_rotation(lmp, bit);
            }
            let (t, _) = crate::modify::compute::temperature_fresh(lmp, bit);
            rescale(lmp, bit, t, t_desired);
            if sum {
                for k in 0..n {
                    if in_group[k] {
                        for d in 0..3 {
                            lmp.atom.v[k][d] += vold[k][d];
                        }
                    }
                }
            }
        }
        _ => unreachable!("style checked above"),
    }
    Ok(())
}

fn rescale(lmp: &mut Lammps, bit: u32, t_old: f64, t_new: f64) {
    let factor = (t_new / t_old).sqrt();
    let a = &mut lmp.atom;
    for k in 0..a.nlocal() {
        if a.mask[k] & bit != 0 {
            for d in 0..3 {
                a.v[k][d] *= factor;
            }
        }
    }
}

fn zero_momentum(lmp: &mut Lammps, bit: u32) {
    let a = &lmp.atom;
    let mut p = [0.0; 3];
    let mut mt = 0.0;
    for k in 0..a.nlocal() {
        if a.mask[k] & bit != 0 {
            mt += a.rmass[k];
        }
    }
    for k in 0..a.nlocal() {
        if a.mask[k] & bit != 0 {
            let m = a.rmass[k];
            for d in 0..3 {
                p[d] += a.v[k][d] * m;
            }
        }
    }
    let vcm = if mt > 0.0 {
        [p[0] / mt, p[1] / mt, p[2] / mt]
    } else {
        p
    };
    let a = &mut lmp.atom;
    for k in 0..a.nlocal() {
        if a.mask[k] & bit != 0 {
            for d in 0..3 {
                a.v[k][d] -= vcm[d];
            }
        }
    }
}

fn zero_rotation(lmp: &mut Lammps, bit: u32) {
    use crate::input::env::{Env, GroupFn};
    let gname = lmp.groups.names[bit.trailing_zeros() as usize]
        .clone()
        .unwrap_or_default();
    let cm = crate::modify::compute::xcm(lmp, bit, None);
    let mut w = [0.0; 3];
    for (d, dim) in ["x", "y", "z"].iter().enumerate() {
        w[d] = lmp
            .group_function(GroupFn::Omega, &gname, Some(dim), None)
            .unwrap_or(0.0);
    }
    let prd = lmp.domain.prd;
    let a = &mut lmp.atom;
    for k in 0..a.nlocal() {
        if a.mask[k] & bit != 0 {
            let u = [
                a.x[k][0] + a.image[k][0] as f64 * prd[0],
                a.x[k][1] + a.image[k][1] as f64 * prd[1],
                a.x[k][2] + a.image[k][2] as f64 * prd[2],
            ];
            let dx = u[0] - cm[0];
            let dy = u[1] - cm[1];
            let dz = u[2] - cm[2];
            a.v[k][0] -= w[1] * dz - w[2] * dy;
            a.v[k][1] -= w[2] * dx - w[0] * dz;
            a.v[k][2] -= w[0] * dy - w[1] * dx;
        }
    }
}

/// `delete_atoms group|region|overlap|random ... [compress yes|no]`.
pub fn delete_atoms(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Delete_atoms command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal delete_atoms command: missing argument(s)");
    }
    let (del, next): (Vec<bool>, usize) = match w[0].as_str() {
        "group" => {
            let bit = lmp
                .groups
                .bit(&w[1])
                .map_err(|_| err!("Group ID {} requested by delete_atoms does not exist", w[1]))?;
            (lmp.atom.mask.iter().map(|&m| m & bit != 0).collect(), 2)
        }
        "region" => {
            let r = lmp
                .find_region(&w[1])
                .ok_or_else(|| err!("Could not find delete_atoms region ID {}", w[1]))?;
            (lmp.atom.x.iter().map(|x| r.contains(x)).collect(), 2)
        }
        "overlap" => {
            if lmp.pair.is_none() {
                bail!("Delete_atoms requires a pair style be defined");
            }
            if w.len() < 4 {
                bail!("Illegal delete_atoms overlap command");
            }
            let cut = args::numeric(&w[1])?;
            let b1 = lmp.groups.bit(&w[2])?;
            let b2 = lmp.groups.bit(&w[3])?;
            // LAMMPS initializes the system to build its occasional full list
            lmp.console.print("System init for delete_atoms ...\n");
            crate::force::pair::init(lmp)?;
            crate::output::runinfo::neighbor_info(lmp, Some("delete_atoms"));
            if cut > lmp.neighbor.cutneighmax {
                bail!("Delete_atoms cutoff > max neighbor cutoff");
            }
            (overlap_deletions(lmp, cut, b1, b2), 4)
        }
        "random" => (delete_random(lmp, w)?, 7),
        s => bail!("Unknown delete_atoms sub-command: {}", s),
    };
    let mut compress = true;
    let mut i = next;
    while i < w.len() {
        match w[i].as_str() {
            "compress" => {
                compress = args::logical(w.get(i + 1).ok_or_else(|| {
                    err!("Illegal delete_atoms compress command: missing argument(s)")
                })?)?;
                i += 2;
            }
            k => bail!("Unknown delete_atoms option: {}", k),
        }
    }
    let ndel = del.iter().filter(|&&d| d).count();
    lmp.atom.delete_where(&del);
    if compress {
        // renumber; the neighbor list's saved tags follow so history stays with its pairs
        let remap: std::collections::HashMap<i64, i64> = lmp
            .atom
            .tag
            .iter()
            .enumerate()
            .map(|(i, &t)| (t, i as i64 + 1))
            .collect();
        let l = &mut lmp.neighbor.list;
        for t in l.itag.iter_mut().chain(l.jtag.iter_mut()) {
            *t = remap.get(t).copied().unwrap_or(0);
        }
        lmp.atom.compress_tags();
    }
    lmp.atom.natoms_total = lmp.atom.nlocal() as u64;
    // the neighbor list carries history by atom tags, so it survives the deletion (the
    // next run rebuilds the list), as LAMMPS's history fix does
    lmp.console.println(&format!(
        "Deleted {} atoms, new total = {}",
        ndel,
        lmp.atom.nlocal()
    ));
    Ok(())
}

/// LAMMPS `DeleteAtoms::delete_overlap` on one process. The setup it runs first wraps the
/// atoms (x2lamda, pbc, reset_box, lamda2x for a triclinic box) and makes the ghost images
/// (`Comm::borders`); then each owned i of group 1, in order, is deleted when some j of
/// group 2 lies closer than `cut`: an owned j only if j is not deleted already, a ghost j
/// only if the pair is not a candidate pair both ways or the tag of i is not above the
/// tag of j. The separation is taken from the lower tag to the higher one, as LAMMPS does.
fn overlap_deletions(lmp: &mut Lammps, cut: f64, b1: u32, b2: u32) -> Vec<bool> {
    let a = &mut lmp.atom;
    let d = &mut lmp.domain;
    let tri = d.triclinic;
    // positions the borders are made from: lamda coordinates for a triclinic box
    let coords: Vec<[f64; 3]> = if tri {
        d.x2lamda_all(&mut a.x);
        d.pbc_lamda(&mut a.x, &mut a.image);
        d.reset_box_lamda(&mut a.x, &mut a.image);
        let l = a.x.clone();
        d.lamda2x_all(&mut a.x);
        l
    } else {
        d.pbc(&mut a.x, &mut a.image);
        d.shrink_wrap(&a.x);
        a.x.clone()
    };
    let cutghost = lmp.neighbor.cutneighmax.max(lmp.comm.cutghostuser);
    let bx = if tri {
        crate::neighbor::comm::BorderBox {
            sublo: crate::domain::Domain::SUBLO_LAMDA,
            subhi: crate::domain::Domain::SUBHI_LAMDA,
            prd: [1.0; 3],
            periodic: d.periodic,
            dimension: d.dimension,
            scale: d.lamda_lengths(),
        }
    } else {
        crate::neighbor::comm::BorderBox {
            sublo: d.boxlo,
            subhi: d.boxhi,
            prd: d.prd,
            periodic: d.periodic,
            dimension: d.dimension,
            scale: [1.0; 3],
        }
    };
    let mut g = crate::neighbor::comm::Ghosts::default();
    g.borders(&coords, &bx, cutghost, &|_| cutghost);
    if tri {
        let d = &lmp.domain;
        g.lamda_to_box(&|l| d.lamda2x(l), &|pbc| d.image_shift(pbc));
    }
    let a = &lmp.atom;
    let n = a.nlocal();
    let cutsq = cut * cut;
    let mut del = vec![false; n];
    // owned and ghost atoms in cells: the candidates of each i (the test below decides)
    let all = |j: usize| if j < n { a.x[j] } else { g.x[j - n] };
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for j in 0..n + g.nghost() {
        let p = all(j);
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let mut grid = crate::neighbor::cellgrid::CellGrid::new(lo, hi, cut, [false; 3]);
    for j in 0..n + g.nghost() {
        grid.insert(j as u32, &all(j));
    }
    let mut near = Vec::new();
    for i in 0..n {
        if a.mask[i] & b1 == 0 {
            continue;
        }
        let xi = a.x[i];
        let ti = a.tag[i];
        grid.candidates(&xi, &mut near);
        for &j in &near {
            let j = j as usize;
            if j == i {
                continue;
            }
            let (xj, own) = if j < n {
                (a.x[j], j)
            } else {
                (g.x[j - n], g.owner[j - n] as usize)
            };
            let tj = a.tag[own];
            let dx = if ti < tj {
                [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]]
            } else {
                [xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]]
            };
            let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
            if rsq >= cutsq || a.mask[own] & b2 == 0 {
                continue;
            }
            if j < n {
                if del[j] {
                    continue;
                }
            } else if a.mask[i] & b2 != 0 && a.mask[own] & b1 != 0 && ti > tj {
                continue;
            }
            del[i] = true;
            break;
        }
    }
    del
}

/// `delete_atoms random fraction F exact|count N error group region|NULL seed`: which atoms
/// go, as LAMMPS chooses them (an approximate fraction draws one Marsaglia number per
/// eligible atom; an exact fraction or a count uses `select_subset`).
fn delete_random(lmp: &mut Lammps, w: &[String]) -> Result<Vec<bool>> {
    if w.len() < 7 {
        bail!("Illegal delete_atoms random command: missing argument(s)");
    }
    let (count_style, fraction, mut ncount, flag) = match w[1].as_str() {
        "fraction" => {
            let f = args::numeric(&w[2])?;
            let exact = args::logical(&w[3])?;
            if !(0.0..=1.0).contains(&f) {
                bail!(
                    "Delete_atoms random fraction has invalid value: {}",
                    crate::fmt::shortest(f)
                );
            }
            (false, f, 0, exact)
        }
        "count" => {
            let c = args::inumeric(&w[2])?;
            let errorflag = args::logical(&w[3])?;
            if c < 0 {
                bail!("Delete_atoms random count has invalid value: {}", c);
            }
            (true, 0.0, c, errorflag)
        }
        s => bail!("Unknown delete_atoms random style: {}", s),
    };
    let bit = lmp
        .groups
        .bit(&w[4])
        .map_err(|_| err!("Group ID {} requested by delete_atoms does not exist", w[4]))?;
    let region = if w[5] == "NULL" {
        None
    } else {
        Some(
            lmp.find_region(&w[5])
                .ok_or_else(|| err!("Could not find delete_atoms random region ID {}", w[5]))?
                .clone(),
        )
    };
    let seed = args::inumeric(&w[6])?;
    let mut mars = RanMars::new(seed).map_err(|e| err_one!("{}", e))?;
    let a = &lmp.atom;
    let n = a.nlocal();
    let eligible: Vec<bool> = (0..n)
        .map(|i| a.mask[i] & bit != 0 && region.as_ref().is_none_or(|r| r.contains(&a.x[i])))
        .collect();
    let mut del = vec![false; n];
    if !count_style && !flag {
        for i in 0..n {
            if eligible[i] && mars.uniform() <= fraction {
                del[i] = true;
            }
        }
        return Ok(del);
    }
    let count = eligible.iter().filter(|&&e| e).count();
    if !count_style {
        ncount = (fraction * count as f64) as i64;
    } else if ncount > count as i64 {
        let mesg = format!(
            "Delete_atoms count of {} exceeds number of eligible atoms {}",
            ncount, count
        );
        ncount = count as i64;
        if flag {
            bail!("{}", mesg);
        }
        crate::warning!(lmp.console, "{}", mesg);
    }
    let chosen = select_subset(&mut mars, ncount, count);
    let mut j = 0;
    for i in 0..n {
        if eligible[i] {
            del[i] = chosen[j];
            j += 1;
        }
    }
    Ok(del)
}

/// A random seed argument: an `int` as LAMMPS reads it.
fn int_arg(s: &str) -> Result<i64> {
    let v = args::inumeric(s)?;
    if v < i32::MIN as i64 || v > i32::MAX as i64 {
        bail!("Integer {} in input script or data file is out of range", s);
    }
    Ok(v)
}

/// `displace_atoms group move|ramp|random|rotate args [units box|lattice]`.
pub fn displace_atoms(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Displace_atoms command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal displace_atoms command");
    }
    lmp.console.println("Displacing atoms ...");
    // (LAMMPS's own wording, `display_atoms` included)
    let bit = lmp
        .groups
        .bit(&w[0])
        .map_err(|_| err!("Could not find display_atoms group {}", w[0]).at_arg(0))?;
    let style = w[1].as_str();
    let nfixed = match style {
        "move" => 5,
        "ramp" => 8,
        "random" => 6,
        "rotate" => 9,
        s => return Err(err!("Unknown displace_atoms keyword {}", s).at_arg(1)),
    };
    if w.len() < nfixed {
        bail!("Illegal displace_atoms command: missing argument(s)");
    }
    let mut units_lattice = true;
    let mut i = nfixed;
    while i < w.len() {
        match w[i].as_str() {
            "units" => {
                units_lattice = match w.get(i + 1).map(|s| s.as_str()) {
                    Some("box") => false,
                    Some("lattice") => true,
                    Some(u) => {
                        return Err(
                            err!("Unknown displace_atoms units argument {}", u).at_arg(i + 1)
                        )
                    }
                    None => bail!("Illegal displace_atoms units command: missing argument(s)"),
                };
                i += 2;
            }
            k => return Err(err!("Unknown displace_atoms keyword {}", k).at_arg(i)),
        }
    }
    let sc = if units_lattice {
        lmp.lattice.spacing
    } else {
        [1.0; 3]
    };
    let dim_of = |k: usize| -> Result<usize> {
        match w[k].as_str() {
            "x" => Ok(0),
            "y" => Ok(1),
            "z" => Ok(2),
            d => Err(err!("Unknown displace_atoms ramp dimension {}", d).at_arg(k)),
        }
    };
    match style {
        "move" => {
            // one direction after the other: a variable for y sees the moved x
            for d in 0..3 {
                let dv = set_values(lmp, &w[2 + d])?;
                let a = &mut lmp.atom;
                for k in 0..a.nlocal() {
                    if a.mask[k] & bit != 0 {
                        a.x[k][d] += sc[d] * dv[k];
                    }
                }
            }
        }
        "ramp" => {
            let d_dim = dim_of(2)?;
            let d_lo = sc[d_dim] * args::numeric(&w[3])?;
            let d_hi = sc[d_dim] * args::numeric(&w[4])?;
            let c_dim = dim_of(5)?;
            let c_lo = sc[c_dim] * args::numeric(&w[6])?;
            let c_hi = sc[c_dim] * args::numeric(&w[7])?;
            let a = &mut lmp.atom;
            for k in 0..a.nlocal() {
                if a.mask[k] & bit != 0 {
                    let mut f = (a.x[k][c_dim] - c_lo) / (c_hi - c_lo);
                    f = f.max(0.0);
                    f = f.min(1.0);
                    a.x[k][d_dim] += d_lo + f * (d_hi - d_lo);
                }
            }
        }
        "random" => {
            let dx = sc[0] * args::numeric(&w[2])?;
            let dy = sc[1] * args::numeric(&w[3])?;
            let dz = sc[2] * args::numeric(&w[4])?;
            let seed = int_arg(&w[5])?;
            if seed <= 0 {
                return Err(err!("Illegal displace_atoms random seed {}", seed).at_arg(5));
            }
            let mut rng = RanPark::new(1).map_err(|e| err!("{}", e))?;
            let a = &mut lmp.atom;
            for k in 0..a.nlocal() {
                if a.mask[k] & bit != 0 {
                    rng.reset(seed as i32, a.x[k]);
                    a.x[k][0] += dx * 2.0 * (rng.uniform() - 0.5);
                    a.x[k][1] += dy * 2.0 * (rng.uniform() - 0.5);
                    a.x[k][2] += dz * 2.0 * (rng.uniform() - 0.5);
                }
            }
        }
        _ => {
            let point = [
                sc[0] * args::numeric(&w[2])?,
                sc[1] * args::numeric(&w[3])?,
                sc[2] * args::numeric(&w[4])?,
            ];
            let axis = [
                args::numeric(&w[5])?,
                args::numeric(&w[6])?,
                args::numeric(&w[7])?,
            ];
            let theta = args::numeric(&w[8])?;
            let dim = lmp.domain.dimension;
            if dim == 2 && (axis[0] != 0.0 || axis[1] != 0.0) {
                bail!("Invalid displace_atoms rotate axis for 2d");
            }
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            if len == 0.0 {
                return Err(err!("Zero length rotation vector with displace_atoms").no_last_line());
            }
            let r = [axis[0] / len, axis[1] / len, axis[2] / len];
            let angle = (std::f64::consts::PI / 180.0) * theta;
            let cosine = angle.cos();
            let sine = angle.sin();
            let prd = lmp.domain.prd;
            let a = &mut lmp.atom;
            for k in 0..a.nlocal() {
                if a.mask[k] & bit == 0 {
                    continue;
                }
                // rotate the unwrapped position; the image flags start again from zero
                let mut x = a.x[k];
                for d in 0..3 {
                    x[d] += a.image[k][d] as f64 * prd[d];
                }
                a.image[k] = [0; 3];
                let dv = [x[0] - point[0], x[1] - point[1], x[2] - point[2]];
                let ddotr = dv[0] * r[0] + dv[1] * r[1] + dv[2] * r[2];
                let c = [ddotr * r[0], ddotr * r[1], ddotr * r[2]];
                let av = [dv[0] - c[0], dv[1] - c[1], dv[2] - c[2]];
                let bv = [
                    r[1] * av[2] - r[2] * av[1],
                    r[2] * av[0] - r[0] * av[2],
                    r[0] * av[1] - r[1] * av[0],
                ];
                let disp = [
                    av[0] * cosine + bv[0] * sine,
                    av[1] * cosine + bv[1] * sine,
                    av[2] * cosine + bv[2] * sine,
                ];
                x[0] = point[0] + c[0] + disp[0];
                x[1] = point[1] + c[1] + disp[1];
                if dim == 3 {
                    x[2] = point[2] + c[2] + disp[2];
                }
                a.x[k] = x;
            }
        }
    }
    // back into the periodic box
    let a = &mut lmp.atom;
    for k in 0..a.nlocal() {
        let (mut x, mut im) = (a.x[k], a.image[k]);
        lmp.domain.remap(&mut x, &mut im);
        a.x[k] = x;
        a.image[k] = im;
    }
    // triclinic: x2lamda, reset_box and the migration in lamda coordinates, lamda2x (one
    // more round trip, visible in the last bits)
    if lmp.domain.triclinic {
        let d = &mut lmp.domain;
        d.x2lamda_all(&mut a.x);
        d.reset_box_lamda(&mut a.x, &mut a.image);
        d.lamda2x_all(&mut a.x);
    }
    Ok(())
}

/// LAMMPS's spatial sort (`Atom::sort`, spec granular.md §11.4).
pub fn sort(lmp: &mut Lammps) -> Result<()> {
    let a = &mut lmp.atom;
    let ts = lmp.update.ntimestep;
    a.nextsort = (ts / a.sortfreq) * a.sortfreq + a.sortfreq;
    let n = a.nlocal();
    if n == 0 {
        return Ok(());
    }
    let binsize = if a.sortbin > 0.0 {
        a.sortbin
    } else {
        0.5 * lmp.neighbor.cutneighmax
    };
    if binsize == 0.0 {
        return Ok(());
    }
    let d = &lmp.domain;
    // LAMMPS `Atom::setup_sort_bins`: a triclinic box sorts over its bounding box
    let (blo, bhi) = if d.triclinic {
        d.bbox(
            &crate::domain::Domain::SUBLO_LAMDA,
            &crate::domain::Domain::SUBHI_LAMDA,
        )
    } else {
        (d.boxlo, d.boxhi)
    };
    let mut nb = [1usize; 3];
    let mut inv = [0.0; 3];
    for k in 0..3 {
        let len = bhi[k] - blo[k];
        nb[k] = ((len / binsize) as usize).max(1);
        if lmp.domain.dimension == 2 && k == 2 {
            nb[k] = 1;
        }
        inv[k] = nb[k] as f64 / len;
    }
    if nb.iter().map(|&b| b as f64).product::<f64>() > i32::MAX as f64 {
        bail!("Too many atom sorting bins");
    }
    if nb[0] * nb[1] * nb[2] == 1 {
        return Ok(());
    }
    let bin = |x: &[f64; 3]| -> usize {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let v = ((x[k] - blo[k]) * inv[k]) as i64;
            c[k] = v.clamp(0, nb[k] as i64 - 1) as usize;
        }
        c[2] * nb[1] * nb[0] + c[1] * nb[0] + c[0]
    };
    // LAMMPS `Atom::sort`, triclinic: the atoms (in lamda coordinates here) are binned in
    // box coordinates against the bounding box, then converted back to lamda: one
    // lamda2x/x2lamda round trip on every sort, which shows in the last bits of positions
    let tri = lmp.domain.triclinic;
    if tri {
        lmp.domain.lamda2x_all(&mut a.x);
    }
    let mut keys: Vec<(usize, usize)> = (0..n).map(|i| (bin(&a.x[i]), i)).collect();
    if tri {
        lmp.domain.x2lamda_all(&mut a.x);
    }
    keys.sort();
    let perm: Vec<usize> = keys.into_iter().map(|(_, i)| i).collect();
    if perm.iter().enumerate().all(|(k, &i)| k == i) {
        return Ok(());
    }
    a.permute(&perm);
    // pair history is keyed by tags at the rebuild that follows every sort
    Ok(())
}

/// LAMMPS's `RanMars::select_subset` on one process: marks exactly `ntarget` of `n` items.
/// Passes over an active set (unmarked items when adding, marked ones when removing) flip
/// each item with probability `thresh` = wanted flips / active size (bounded to
/// [0.01, 0.99]); after each pass only the items visited in it form the two active sets.
pub fn select_subset(rng: &mut RanMars, ntarget: i64, n: usize) -> Vec<bool> {
    let mut mark = vec![false; n];
    // linked lists of the two active sets through `next` (-1 ends a list)
    let mut next: Vec<i64> = (1..=n as i64).collect();
    if n > 0 {
        next[n - 1] = -1;
    }
    let mut first: [i64; 2] = [0, -1];
    let mut active: [i64; 2] = [n as i64, 0];
    let mut nmark: i64 = 0;
    if n == 0 {
        first[0] = -1;
    }
    while nmark != ntarget {
        let add = ntarget - nmark > 0;
        let mode = if add { 0 } else { 1 };
        let want = if add {
            ntarget - nmark
        } else {
            nmark - ntarget
        };
        let mut thresh = 1.0 * want as f64 / active[mode] as f64;
        thresh = thresh.max(0.01);
        thresh = thresh.min(0.99);
        let mut newactive = [0i64; 2];
        let mut newfirst = [-1i64; 2];
        let mut newlast = [-1i64; 2];
        let mut index = first[mode];
        let mut nflip = 0;
        let visited = n > 0 && index >= 0;
        while n > 0 && index >= 0 {
            let k = index as usize;
            if rng.uniform() < thresh {
                mark[k] = add;
                nflip += 1;
            }
            index = next[k];
            let which = mark[k] as usize;
            newactive[which] += 1;
            if newfirst[which] < 0 {
                newfirst[which] = k as i64;
            }
            if newlast[which] >= 0 {
                next[newlast[which] as usize] = k as i64;
            }
            newlast[which] = k as i64;
            next[k] = -1;
        }
        if visited {
            active = newactive;
            first = newfirst;
        }
        if add {
            nmark += nflip;
        } else {
            nmark -= nflip;
        }
        if !visited {
            // an empty active set: LAMMPS would loop for ever; callers never ask for more
            // than n items
            break;
        }
    }
    mark
}
