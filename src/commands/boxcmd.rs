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

pub fn create_box(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal create_box command: missing argument(s)");
    }
    if lmp.domain.box_exist {
        bail!("Cannot create_box after simulation box is defined");
    }
    if lmp.atom.style.is_none() {
        bail!("lmp-rs needs 'atom_style sphere' before create_box (the only atom style it implements)");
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
        Shape::Prism { .. } => {
            bail!("triclinic boxes (region prism) are not yet implemented in lmp-rs")
        }
        _ => bail!("Create_box region does not support a bounding box"),
    }
    if lmp.domain.dimension == 2 && (lmp.domain.boxlo[2] >= 0.0 || lmp.domain.boxhi[2] <= 0.0) {
        bail!("Create_box region zlo/zhi for 2d simulation must straddle 0.0");
    }
    lmp.domain.set_global_box();
    lmp.domain.minlo = lmp.domain.boxlo;
    lmp.domain.minhi = lmp.domain.boxhi;
    lmp.domain.box_exist = true;
    lmp.atom.ntypes = n as usize;
    let t = box_text(lmp);
    lmp.console
        .println(&format!("Created orthogonal box = {}", t));
    lmp.console.println("  1 by 1 by 1 MPI processor grid");
    Ok(())
}

/// `change_box group-ID op args ... [units box|lattice]`, operations applied in order.
pub fn change_box(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Change_box command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal change_box command: missing argument(s)");
    }
    let groupbit = lmp
        .groups
        .bit(&w[0])
        .map_err(|_| err!("Group ID {} requested by change_box does not exist", w[0]))?;
    // units keyword applies to all operations
    let mut scale = lmp.lattice.spacing;
    if let Some(p) = w.iter().position(|s| s == "units") {
        match w.get(p + 1).map(|s| s.as_str()) {
            Some("box") => scale = [1.0; 3],
            Some("lattice") => {}
            Some(u) => return Err(err!("Invalid change_box units argument: {}", u).at_arg(p + 1)),
            None => bail!("Illegal change_box command: missing argument(s)"),
        }
    }
    lmp.console.println("Changing box ...");
    let mut i = 1;
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k).ok_or_else(|| match w.get(i + 1) {
                Some(op) if k > 1 => {
                    err!(
                        "Illegal change_box {} {} command: missing argument(s)",
                        w[i],
                        op
                    )
                }
                _ => err!("Illegal change_box {} command: missing argument(s)", w[i]),
            })
        };
        match w[i].as_str() {
            "x" | "y" | "z" => {
                let d = (w[i].as_bytes()[0] - b'x') as usize;
                match need(1)?.as_str() {
                    "final" => {
                        lmp.domain.boxlo[d] = args::numeric(need(2)?)? * scale[d];
                        lmp.domain.boxhi[d] = args::numeric(need(3)?)? * scale[d];
                        i += 4;
                    }
                    "delta" => {
                        lmp.domain.boxlo[d] += args::numeric(need(2)?)? * scale[d];
                        lmp.domain.boxhi[d] += args::numeric(need(3)?)? * scale[d];
                        i += 4;
                    }
                    "scale" => {
                        let f = args::numeric(need(2)?)?;
                        let mid = 0.5 * (lmp.domain.boxlo[d] + lmp.domain.boxhi[d]);
                        let half = 0.5 * (lmp.domain.boxhi[d] - lmp.domain.boxlo[d]) * f;
                        lmp.domain.boxlo[d] = mid - half;
                        lmp.domain.boxhi[d] = mid + half;
                        i += 3;
                    }
                    "volume" => bail!("change_box volume is not yet implemented in lmp-rs"),
                    o => bail!("Illegal change_box {} operation {}", w[i], o),
                }
                if lmp.domain.boxlo[d] >= lmp.domain.boxhi[d] {
                    bail!("Change_box produced an invalid box (lo >= hi) in {}", w[i]);
                }
                lmp.domain.set_global_box();
                lmp.console
                    .println(&format!("  orthogonal box = {}", box_text(lmp)));
            }
            "boundary" => {
                let b = [
                    parse_boundary_arg(need(1)?)?,
                    parse_boundary_arg(need(2)?)?,
                    parse_boundary_arg(need(3)?)?,
                ];
                for d in 0..3 {
                    if b[d][0] == crate::domain::Face::P && !lmp.domain.periodic[d] {
                        // becoming periodic: image flags restart at 0 in that dimension
                        for im in lmp.atom.image.iter_mut() {
                            im[d] = 0;
                        }
                    }
                    if b[d][0] != crate::domain::Face::P && lmp.domain.periodic[d] {
                        for im in lmp.atom.image.iter_mut() {
                            im[d] = 0;
                        }
                    }
                }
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
                lmp.domain.set_boundary(b);
                lmp.domain.minlo = lmp.domain.boxlo;
                lmp.domain.minhi = lmp.domain.boxhi;
                i += 4;
            }
            "remap" => {
                // scale group atoms with the box change since the last remap: done by keeping
                // fractional coordinates relative to the box before the operations
                bail!("change_box remap is not yet implemented in lmp-rs");
            }
            "units" => i += 2,
            "ortho" | "triclinic" | "xy" | "xz" | "yz" | "set" => {
                bail!("change_box {} is not yet implemented in lmp-rs", w[i])
            }
            o => bail!("Unknown change_box keyword: {}", o),
        }
    }
    let _ = groupbit;
    Ok(())
}
