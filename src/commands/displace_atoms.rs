//! The `displace_atoms` command: move, ramp, random, rotate.
use crate::commands::set::set_values;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::random::RanPark;
use crate::{args, bail, err};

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
