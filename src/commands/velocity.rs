//! The `velocity` command: create, set, scale, ramp velocities; zero momentum and rotation.
use crate::commands::set::set_values;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::random::RanPark;
use crate::{args, bail, err};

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
