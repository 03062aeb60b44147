//! The `delete_atoms` command: by group, region, overlap or at random.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::random::select_subset;
use crate::random::RanMars;
use crate::{args, bail, err, err_one};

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
            let r = crate::env::region_now(lmp, &w[1])?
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
            crate::env::region_now(lmp, &w[5])?
                .ok_or_else(|| err!("Could not find delete_atoms random region ID {}", w[5]))?,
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
