//! The `create_box` command, and the tilt checks of LAMMPS's `Domain::set_initial_box`.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::region::Shape;
use crate::{args, bail, err};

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
    let t = lmp.domain.box_line();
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
