//! The `change_box` command.
use crate::commands::create_box::check_tilt;
use crate::domain::parse_boundary_arg;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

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
    lmp.console.println(&format!("  {}", lmp.domain.box_line()));
    Ok(())
}
