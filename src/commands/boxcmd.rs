//! `create_box` and `change_box`.
use crate::domain::parse_boundary_arg;
use crate::error::Result;
use crate::fmt::fmt_g;
use crate::lammps::Lammps;
use crate::region::Shape;
use crate::{args, bail, err};

pub fn box_text(lmp: &Lammps) -> String {
    let d = &lmp.domain;
    format!(
        "({} {} {}) to ({} {} {})",
        fmt_g(d.boxlo[0], 8),
        fmt_g(d.boxlo[1], 8),
        fmt_g(d.boxlo[2], 8),
        fmt_g(d.boxhi[0], 8),
        fmt_g(d.boxhi[1], 8),
        fmt_g(d.boxhi[2], 8)
    )
}

/// LAMMPS `Domain::print_box` text after its prefix: `orthogonal box = (..) to (..)` or
/// `triclinic box = (..) to (..) with tilt (xy xz yz)`.
pub fn box_line(lmp: &Lammps) -> String {
    let d = &lmp.domain;
    if d.triclinic {
        format!(
            "triclinic box = {} with tilt ({} {} {})",
            box_text(lmp),
            fmt_g(d.xy, 8),
            fmt_g(d.xz, 8),
            fmt_g(d.yz, 8)
        )
    } else {
        format!("orthogonal box = {}", box_text(lmp))
    }
}

/// The tilt checks of LAMMPS 22 Jul 2025 `Domain::set_initial_box`: 2d boxes cannot tilt in
/// z (an error); a large skew (|xy|/ly above 0.5 with y periodic, or (|xz|+|yz|)/lz above 0.5
/// with z periodic) is only a warning, which this prints.
pub fn check_tilt(lmp: &mut Lammps) -> Result<()> {
    let d = &lmp.domain;
    if d.dimension == 2 && (d.xz != 0.0 || d.yz != 0.0) {
        bail!("Cannot skew triclinic box in z for 2d simulation");
    }
    if d.triclinic
        && (((d.xy / (d.boxhi[1] - d.boxlo[1])).abs() > 0.5 && d.periodic[1])
            || ((d.xz.abs() + d.yz.abs()) / (d.boxhi[2] - d.boxlo[2]) > 0.5 && d.periodic[2]))
    {
        crate::warning!(
            lmp.console,
            "Triclinic box skew is large. LAMMPS will run inefficiently."
        );
    }
    Ok(())
}

pub fn create_box(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal create_box command: missing argument(s)");
    }
    if lmp.domain.box_exist {
        bail!("Cannot create_box after simulation box is defined");
    }
    if lmp.atom.style.is_none() {
        // LAMMPS's default atom style
        lmp.atom.style = Some(crate::atom::AtomStyle::Atomic);
    }
    let n = args::inumeric(&w[0])?;
    // zero types is accepted, as by LAMMPS
    if n < 0 {
        return Err(err!("Illegal create_box number of atom types: {}", n).at_arg(0));
    }
    let r = lmp
        .find_region(&w[1])
        .ok_or_else(|| err!("Create_box region {} does not exist", w[1]))?
        .clone();
    if w.len() > 2 {
        // extra/... keywords reserve bond types etc.; nothing to reserve for spheres
        let mut i = 2;
        while i < w.len() {
            match w[i].as_str() {
                "extra/atom/types" | "extra/bond/per/atom" | "extra/special/per/atom" => i += 2,
                k => bail!("create_box keyword {} is not supported by lmp-rs", k),
            }
        }
    }
    match r.shape {
        Shape::Block { lo, hi } => {
            if !r.inside {
                bail!("Create_box region must be of type inside");
            }
            for d in 0..3 {
                if lo[d] <= -1e300 || hi[d] >= 1e300 {
                    bail!("Create_box region extent is unbounded");
                }
            }
            lmp.domain.boxlo = lo;
            lmp.domain.boxhi = hi;
        }
        Shape::Prism { lo, hi, xy, xz, yz } => {
            if !r.inside {
                bail!("Create_box region must be of type inside");
            }
            lmp.domain.triclinic = true;
            lmp.domain.boxlo = lo;
            lmp.domain.boxhi = hi;
            lmp.domain.xy = xy;
            lmp.domain.xz = xz;
            lmp.domain.yz = yz;
        }
        _ => bail!("Create_box region does not support a bounding box"),
    }
    if lmp.domain.dimension == 2 && (lmp.domain.boxlo[2] >= 0.0 || lmp.domain.boxhi[2] <= 0.0) {
        bail!("Create_box region zlo/zhi for 2d simulation must straddle 0.0");
    }
    let t = box_line(lmp);
    lmp.domain.set_global_box();
    lmp.domain.minlo = lmp.domain.boxlo;
    lmp.domain.minhi = lmp.domain.boxhi;
    lmp.domain.set_initial_box(true);
    lmp.domain.set_global_box();
    lmp.domain.box_exist = true;
    lmp.atom.ntypes = n as usize;
    if let Some(p) = lmp.pair.as_mut() {
        p.fit_to_ntypes(n as usize)?;
    }
    lmp.console.println(&format!("Created {}", t));
    // LAMMPS Domain::set_initial_box: a zero-width (or NaN) box
    if (0..3).any(|k| !(lmp.domain.boxlo[k] < lmp.domain.boxhi[k])) {
        return Err(crate::err_one!("Box bounds are invalid or missing"));
    }
    check_tilt(lmp)?;
    let grid = crate::output::runinfo::procgrid_line(lmp)?;
    lmp.console.println(&grid);
    Ok(())
}

/// One parsed `change_box` operation.
enum BoxOp {
    /// x/y/z final|delta (lo, hi) or scale (factor in lo)
    Final(usize, f64, f64),
    Delta(usize, f64, f64),
    Scale(usize, f64),
    /// tilt index (0 xy, 1 xz, 2 yz), final?, value
    Tilt(usize, bool, f64),
    Ortho,
    Triclinic,
    /// index of the first of the three boundary words
    Boundary(usize),
    Set,
    Remap,
}

/// `change_box group-ID op args ... [units box|lattice]`, operations applied in order
/// (LAMMPS's ChangeBox: first wrap atoms into the box, remember the box for `remap`, apply each
/// operation, then put every atom back into the new box).
pub fn change_box(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Change_box command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal change_box command: missing argument(s)");
    }
    lmp.console.println("Changing box ...");
    let groupbit = lmp
        .groups
        .bit(&w[0])
        .map_err(|_| err!("Group ID {} requested by change_box does not exist", w[0]))?;
    let dimension = lmp.domain.dimension;
    let mut ops: Vec<BoxOp> = vec![];
    let mut i = 1;
    while i < w.len() {
        match w[i].as_str() {
            "x" | "y" | "z" => {
                let d = (w[i].as_bytes()[0] - b'x') as usize;
                if i + 2 > w.len() {
                    bail!("Illegal change_box {} command: missing argument(s)", w[i]);
                }
                if dimension == 2 && d == 2 {
                    bail!("Cannot change_box in z dimension for 2d simulation");
                }
                let flavor = w[i + 1].as_str();
                let need = |n: usize| -> Result<()> {
                    if i + n > w.len() {
                        bail!(
                            "Illegal change_box {} {} command: missing argument(s)",
                            w[i],
                            flavor
                        );
                    }
                    Ok(())
                };
                match flavor {
                    "final" | "delta" => {
                        need(4)?;
                        let lo = args::numeric(&w[i + 2])?;
                        let hi = args::numeric(&w[i + 3])?;
                        ops.push(if flavor == "final" {
                            BoxOp::Final(d, lo, hi)
                        } else {
                            BoxOp::Delta(d, lo, hi)
                        });
                        i += 4;
                    }
                    "scale" => {
                        need(3)?;
                        ops.push(BoxOp::Scale(d, args::numeric(&w[i + 2])?));
                        i += 3;
                    }
                    "volume" => {
                        if ops.is_empty() {
                            bail!("Change_box volume used incorrectly");
                        }
                        bail!("change_box volume is not yet implemented in lmp-rs");
                    }
                    o => bail!("Unknown change_box {} argument: {}", w[i], o),
                }
            }
            "xy" | "xz" | "yz" => {
                if dimension == 2 && w[i] != "xy" {
                    bail!("Cannot change_box in xz or yz for 2d simulation");
                }
                if !lmp.domain.triclinic {
                    bail!("Cannot change box tilt factors for orthogonal box");
                }
                if i + 3 > w.len() {
                    bail!("Illegal change_box {} command: missing argument(s)", w[i]);
                }
                let t = match w[i].as_str() {
                    "xy" => 0,
                    "xz" => 1,
                    _ => 2,
                };
                let fin = match w[i + 1].as_str() {
                    "final" => true,
                    "delta" => false,
                    o => bail!("Unknown change_box {} argument: {}", w[i], o),
                };
                ops.push(BoxOp::Tilt(t, fin, args::numeric(&w[i + 2])?));
                i += 3;
            }
            "boundary" => {
                if i + 4 > w.len() {
                    bail!("Illegal change_box boundary command: missing argument(s)");
                }
                ops.push(BoxOp::Boundary(i + 1));
                i += 4;
            }
            "ortho" => {
                ops.push(BoxOp::Ortho);
                i += 1;
            }
            "triclinic" => {
                ops.push(BoxOp::Triclinic);
                i += 1;
            }
            "set" => {
                ops.push(BoxOp::Set);
                i += 1;
            }
            "remap" => {
                ops.push(BoxOp::Remap);
                i += 1;
            }
            _ => break,
        }
    }
    if ops.is_empty() && i < w.len() {
        bail!("Unknown change_box keyword: {}", w[i]);
    }
    let move_atoms = !ops.is_empty();
    // options after the operations
    let mut lattice_units = true;
    while i < w.len() {
        match w[i].as_str() {
            "units" => {
                match w.get(i + 1).map(|s| s.as_str()) {
                    Some("box") => lattice_units = false,
                    Some("lattice") => lattice_units = true,
                    Some(u) => bail!("Invalid change_box units argument: {}", u),
                    None => bail!("Illegal change_box units command: missing argument(s)"),
                }
                i += 2;
            }
            k => bail!("Unknown change_box keyword: {}", k),
        }
    }
    let scale = if lattice_units {
        lmp.lattice.spacing
    } else {
        [1.0; 3]
    };
    // atoms into the current box, shrink-wrapped faces to the atoms, then remember the box
    {
        let a = &mut lmp.atom;
        lmp.domain.pbc_reset_box(&mut a.x, &mut a.image);
    }
    let mut saved = (lmp.domain.boxlo, lmp.domain.h_inv);
    for op in &ops {
        match *op {
            BoxOp::Final(d, lo, hi) => {
                lmp.domain.boxlo[d] = scale[d] * lo;
                lmp.domain.boxhi[d] = scale[d] * hi;
                box_changed(lmp)?;
            }
            BoxOp::Delta(d, lo, hi) => {
                lmp.domain.boxlo[d] += scale[d] * lo;
                lmp.domain.boxhi[d] += scale[d] * hi;
                box_changed(lmp)?;
            }
            BoxOp::Scale(d, f) => {
                let dom = &mut lmp.domain;
                let mid = 0.5 * (dom.boxlo[d] + dom.boxhi[d]);
                let delta = dom.boxlo[d] - mid;
                dom.boxlo[d] = mid + f * delta;
                let delta = dom.boxhi[d] - mid;
                dom.boxhi[d] = mid + f * delta;
                box_changed(lmp)?;
            }
            BoxOp::Boundary(k) => {
                let b = [
                    parse_boundary_arg(&w[k])?,
                    parse_boundary_arg(&w[k + 1])?,
                    parse_boundary_arg(&w[k + 2])?,
                ];
                for f in &lmp.modify.fixes {
                    let fb = f.borrow();
                    if fb.base().style.starts_with("wall/gran") {
                        if let Some(dim) = crate::modify::fix::wall_dim(&*fb) {
                            if b[dim][0] == crate::domain::Face::P {
                                bail!("Cannot use wall in periodic dimension");
                            }
                        }
                    }
                }
                // image flags of dimensions that are not periodic afterwards restart at 0
                for (d, bd) in b.iter().enumerate() {
                    if bd[0] != crate::domain::Face::P {
                        for im in lmp.atom.image.iter_mut() {
                            im[d] = 0;
                        }
                    }
                }
                lmp.domain.set_boundary(b);
                if dimension == 2 && !lmp.domain.periodic[2] {
                    bail!("Cannot change box z boundary to non-periodic for a 2d simulation");
                }
                lmp.domain.minlo = lmp.domain.boxlo;
                lmp.domain.minhi = lmp.domain.boxhi;
                lmp.domain.set_initial_box(true);
                lmp.domain.set_global_box();
            }
            BoxOp::Tilt(t, fin, v) => {
                let sc = if t == 2 { scale[1] } else { scale[0] };
                let d = &mut lmp.domain;
                let tilt = match t {
                    0 => &mut d.xy,
                    1 => &mut d.xz,
                    _ => &mut d.yz,
                };
                if fin {
                    *tilt = sc * v;
                } else {
                    *tilt += sc * v;
                }
                box_changed(lmp)?;
            }
            BoxOp::Ortho | BoxOp::Triclinic => {
                let to_tri = matches!(op, BoxOp::Triclinic);
                let d = &lmp.domain;
                if !to_tri && (d.xy != 0.0 || d.yz != 0.0 || d.xz != 0.0) {
                    bail!("Cannot change box to orthogonal when tilt is non-zero");
                }
                if !lmp.output.dumps.is_empty() {
                    bail!("Cannot change box ortho/triclinic with dumps defined");
                }
                lmp.domain.triclinic = to_tri;
                box_changed(lmp)?;
            }
            BoxOp::Set => saved = (lmp.domain.boxlo, lmp.domain.h_inv),
            BoxOp::Remap => {
                // lamda coordinates in the remembered box, then positions in this one
                // (LAMMPS x2lamda with the saved boxlo/h_inv, lamda2x with the new box)
                let (lo, hi) = saved;
                let d = &lmp.domain;
                let a = &mut lmp.atom;
                for k in 0..a.nlocal() {
                    if a.mask[k] & groupbit != 0 {
                        let x = &mut a.x[k];
                        let d0 = x[0] - lo[0];
                        let d1 = x[1] - lo[1];
                        let d2 = x[2] - lo[2];
                        let l = [
                            hi[0] * d0 + hi[5] * d1 + hi[4] * d2,
                            hi[1] * d1 + hi[3] * d2,
                            hi[2] * d2,
                        ];
                        *x = d.lamda2x(&l);
                    }
                }
                saved = (lmp.domain.boxlo, lmp.domain.h_inv);
            }
        }
    }
    if lmp.domain.shrinkwrap_any() {
        let a = &mut lmp.atom;
        reset_box_roundtrip(&mut lmp.domain, &mut a.x, &mut a.image);
    }
    if !move_atoms {
        return Ok(());
    }
    // every atom back into the (new) periodic box
    let a = &mut lmp.atom;
    for k in 0..a.nlocal() {
        let (mut x, mut im) = (a.x[k], a.image[k]);
        lmp.domain.remap(&mut x, &mut im);
        a.x[k] = x;
        a.image[k] = im;
    }
    reset_box_roundtrip(&mut lmp.domain, &mut a.x, &mut a.image);
    Ok(())
}

/// LAMMPS's `h_inv` diagonal of an orthogonal box: 1/prd.
/// `if (triclinic) x2lamda; reset_box(); if (triclinic) lamda2x` of ChangeBox.
fn reset_box_roundtrip(d: &mut crate::domain::Domain, x: &mut [[f64; 3]], image: &mut [[i32; 3]]) {
    if d.triclinic {
        d.x2lamda_all(x);
        d.reset_box_lamda(x, image);
        d.lamda2x_all(x);
    } else {
        d.shrink_wrap(x);
    }
}

/// After a change of box bounds: LAMMPS's validity check, new lengths, the box line.
fn box_changed(lmp: &mut Lammps) -> Result<()> {
    let d = &lmp.domain;
    if (0..3).any(|k| d.boxlo[k] >= d.boxhi[k]) {
        return Err(crate::err_one!("Box bounds are invalid or missing"));
    }
    check_tilt(lmp)?;
    lmp.domain.set_initial_box(true);
    lmp.domain.set_global_box();
    lmp.console.println(&format!("  {}", box_line(lmp)));
    Ok(())
}
