//! The `set` command: per-atom properties of an atom, type, group or region.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::random::select_subset;
use crate::random::{RanMars, RanPark};
use crate::{args, bail, err, err_one};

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
            let r = crate::env::region_now(lmp, id)?
                .ok_or_else(|| err!("Set region {} does not exist", id))?;
            a.x.iter().map(|x| r.contains(x)).collect()
        }
        "mol" => bail!("set mol is not supported by lmp-rs (no molecules)"),
        s => bail!("Unknown set or fix set command style: {}", s),
    })
}

/// A `set` value: a number or a per-atom `v_name`.
pub(crate) fn set_values(lmp: &Lammps, word: &str) -> Result<Vec<f64>> {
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
