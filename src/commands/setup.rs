//! Setup commands that configure styles and settings (no atoms created here).
use crate::atom::AtomStyle;
use crate::domain::parse_boundary_arg;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::neighbor::NeighStyle;
use crate::region::{parse_region, RegionCtx};
use crate::units::Units;
use crate::{args, bail, err};

pub fn units(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!(
            "Illegal units command: expected 1 argument but found {}",
            w.len()
        );
    }
    if lmp.domain.box_exist {
        bail!("Units command after simulation box is defined");
    }
    let u = Units::new(&w[0])?;
    lmp.units = u;
    lmp.update.dt = u.dt;
    lmp.update.dt_default = true;
    lmp.neighbor.skin = u.skin;
    Ok(())
}

pub fn dimension(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal dimension command");
    }
    if lmp.domain.box_exist {
        bail!("Dimension command after simulation box is defined");
    }
    let d = args::inumeric32(&w[0])?;
    if d != 2 && d != 3 {
        bail!("Invalid dimension argument: {}", w[0]);
    }
    lmp.domain.dimension = d as usize;
    Ok(())
}

pub fn newton(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() || w.len() > 2 {
        bail!("Illegal newton command");
    }
    lmp.newton_pair = args::logical(&w[0])?;
    Ok(())
}

pub fn boundary(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if lmp.domain.box_exist {
        bail!("Boundary command after simulation box is defined");
    }
    if w.len() != 3 {
        bail!(
            "Illegal boundary command: expected 3 arguments but found {}",
            w.len()
        );
    }
    let b = [
        parse_boundary_arg(&w[0])?,
        parse_boundary_arg(&w[1])?,
        parse_boundary_arg(&w[2])?,
    ];
    lmp.domain.set_boundary(b);
    Ok(())
}

pub fn atom_style(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if lmp.domain.box_exist {
        bail!("Atom_style command after simulation box is defined");
    }
    match w.first().map(|s| s.as_str()) {
        Some("sphere") => {
            let dynamic = match w.get(1).map(|s| s.as_str()) {
                None | Some("0") => false,
                Some("1") => true,
                Some(x) => bail!("Illegal atom_style sphere command: {}", x),
            };
            lmp.atom.style = Some(AtomStyle::Sphere { dynamic });
            Ok(())
        }
        Some("atomic") => {
            if w.len() > 1 {
                bail!("Invalid atom_style command");
            }
            lmp.atom.style = Some(AtomStyle::Atomic);
            Ok(())
        }
        Some(s) => bail!(
            "atom_style {} is not supported by lmp-rs (only sphere and atomic)",
            s
        ),
        None => bail!("Illegal atom_style command"),
    }
}

pub fn atom_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let mut i = 0;
    if w.is_empty() {
        bail!("Illegal atom_modify command");
    }
    while i < w.len() {
        match w[i].as_str() {
            "map" => {
                if lmp.domain.box_exist {
                    bail!("Atom_modify map command after simulation box is defined");
                }
                match w.get(i + 1).map(|s| s.as_str()) {
                    Some("array" | "hash" | "yes") => lmp.atom.map_user = true,
                    _ => bail!("Illegal atom_modify map command"),
                }
                i += 2;
            }
            "sort" => {
                if i + 2 >= w.len() + 0 && w.len() < i + 3 {
                    bail!("Illegal atom_modify sort command");
                }
                lmp.atom.sortfreq = args::inumeric32(&w[i + 1])?;
                lmp.atom.sortbin = args::numeric(&w[i + 2])?;
                if lmp.atom.sortfreq < 0 || lmp.atom.sortbin < 0.0 {
                    bail!("Illegal atom_modify sort command");
                }
                i += 3;
            }
            "id" => {
                if !args::logical(
                    w.get(i + 1)
                        .ok_or_else(|| err!("Illegal atom_modify id command"))?,
                )? {
                    bail!("atom_modify id no is not supported by lmp-rs");
                }
                i += 2;
            }
            "first" => bail!("atom_modify first is not yet implemented in lmp-rs"),
            k => return Err(err!("Illegal atom_modify command argument: {}", k).at_arg(i)),
        }
    }
    Ok(())
}

pub fn lattice(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let lat = crate::lattice::Lattice::parse(w, lmp.units.style == "lj", lmp.domain.dimension)?;
    if lat.style != "none" {
        let s = lat.spacing;
        lmp.console.println(&format!(
            "Lattice spacing in x,y,z = {} {} {}",
            crate::fmt::fmt_g(s[0], 8),
            crate::fmt::fmt_g(s[1], 8),
            crate::fmt::fmt_g(s[2], 8)
        ));
    }
    lmp.lattice = lat;
    Ok(())
}

pub fn region(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal region command: missing argument(s)");
    }
    let id = &w[0];
    if w[1] == "delete" {
        let k = lmp
            .regions
            .iter()
            .position(|r| &r.id == id)
            .ok_or_else(|| err!("Delete region {} does not exist", id))?;
        lmp.regions.remove(k);
        return Ok(());
    }
    if lmp.find_region(id).is_some() {
        bail!("Reuse of region ID {}", id);
    }
    let ctx = RegionCtx {
        box_exist: lmp.domain.box_exist,
        boxlo: lmp.domain.boxlo,
        boxhi: lmp.domain.boxhi,
        lattice: lmp.lattice.spacing,
    };
    let r = parse_region(id, &w[1..], &ctx)?;
    if lmp.lattice.style == "none" && lmp.lattice.spacing == [1.0; 3] {
        // lattice units with the default lattice are box units (commands.md)
    }
    lmp.regions.push(r);
    Ok(())
}

/// `mass I value`: per-type mass (atom_style atomic only; I may be a range `*`, `m*n`).
pub fn mass(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 2 {
        bail!(
            "Illegal mass command: expected 2 arguments but found {}",
            w.len()
        );
    }
    if !lmp.domain.box_exist {
        bail!("Mass command before simulation box is defined");
    }
    if lmp.atom.style != Some(AtomStyle::Atomic) {
        bail!(
            "Cannot set per-type atom mass for atom style {}",
            lmp.atom.style_name()
        );
    }
    let ntypes = lmp.atom.ntypes;
    let (lo, hi) = args::bounds(&w[0], 1, ntypes as i64)?;
    let value = args::numeric(&w[1])?;
    let a = &mut lmp.atom;
    if a.type_mass.len() < ntypes + 1 {
        a.type_mass.resize(ntypes + 1, 0.0);
        a.type_mass_set.resize(ntypes + 1, false);
    }
    for t in lo..=hi {
        let t = t as usize;
        a.type_mass[t] = value;
        a.type_mass_set[t] = true;
        if value <= 0.0 {
            bail!("Invalid atom mass value {} for type {}", w[1], t);
        }
    }
    a.sync_type_mass();
    Ok(())
}

pub fn timestep(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal timestep command");
    }
    // LAMMPS takes any number here, zero and negative included
    let dt = args::numeric(&w[0])?;
    // time accumulated so far stays with the old dt
    let u = &mut lmp.update;
    u.atime += (u.ntimestep - u.atimestep) as f64 * u.dt;
    u.atimestep = u.ntimestep;
    u.dt = dt;
    u.dt_default = false;
    Ok(())
}

pub fn reset_timestep(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() {
        bail!("Illegal reset_timestep command: missing argument(s)");
    }
    let n = args::inumeric(&w[0])?;
    if n < 0 {
        bail!("Timestep must be >= 0");
    }
    for f in &lmp.modify.fixes {
        let b = f.borrow();
        if b.time_depend() {
            bail!(
                "Cannot reset timestep with time-dependent fix {} defined",
                b.base().style
            );
        }
    }
    let mut time = None;
    if w.len() > 1 {
        if w[1] != "time" {
            bail!("Unknown reset_timestep option {}", w[1]);
        }
        let t = w
            .get(2)
            .ok_or_else(|| err!("Illegal reset_timestep time command: missing argument(s)"))?;
        time = Some(args::numeric(t)?);
    }
    let u = &mut lmp.update;
    u.ntimestep = n;
    u.atimestep = n;
    u.atime = time.unwrap_or(n as f64 * u.dt);
    for d in lmp.output.dumps.iter_mut() {
        d.last = -1;
    }
    lmp.atom.nextsort = 0;
    Ok(())
}

pub fn neighbor(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 2 {
        return Err(err!(
            "Illegal neighbor command: expected 2 arguments but found {}",
            w.len()
        )
        .at_arg(0));
    }
    let skin = args::numeric(&w[0])?;
    if skin < 0.0 {
        return Err(err!("Invalid neighbor argument: {}", w[0]).at_arg(0));
    }
    lmp.neighbor.skin = skin;
    lmp.neighbor.style = match w[1].as_str() {
        "bin" => NeighStyle::Bin,
        "nsq" => NeighStyle::Nsq,
        "multi" => NeighStyle::Multi,
        "multi/old" => bail!("neighbor multi/old is not supported by lmp-rs; use multi"),
        s => return Err(err!("Unknown neighbor {} argument: {}", w[0], s).at_arg(1)),
    };
    Ok(())
}

pub fn neigh_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let n = &mut lmp.neighbor;
    let ntypes = lmp.atom.ntypes as i64;
    let mut i = 0;
    if w.is_empty() {
        bail!("Illegal neigh_modify command");
    }
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k)
                .ok_or_else(|| err!("Illegal neigh_modify {} command: missing argument", w[i]))
        };
        match w[i].as_str() {
            "every" => {
                n.every = args::inumeric32(need(1)?)?;
                if n.every <= 0 {
                    return Err(
                        err!("Invalid neigh_modify every argument: {}", n.every).at_arg(i + 1)
                    );
                }
                i += 2;
            }
            "delay" => {
                n.delay = args::inumeric32(need(1)?)?;
                if n.delay < 0 {
                    return Err(
                        err!("Invalid neigh_modify delay argument: {}", n.delay).at_arg(i + 1)
                    );
                }
                i += 2;
            }
            "check" => {
                n.check = args::logical(need(1)?)?;
                i += 2;
            }
            "once" => {
                n.once = args::logical(need(1)?)?;
                i += 2;
            }
            "cluster" => {
                args::logical(need(1)?)?;
                i += 2;
            }
            "one" => {
                n.one = args::inumeric32(need(1)?)?;
                i += 2;
            }
            "page" => {
                n.page = args::inumeric32(need(1)?)?;
                i += 2;
            }
            "binsize" => {
                n.binsize_user = args::numeric(need(1)?)?;
                i += 2;
            }
            "include" => {
                if need(1)? != "all" {
                    bail!("neigh_modify include is not yet implemented in lmp-rs");
                }
                i += 2;
            }
            "exclude" => {
                let what = need(1)?.clone();
                match what.as_str() {
                    "type" => {
                        let a = args::inumeric(need(2)?)?;
                        let b = args::inumeric(need(3)?)?;
                        if a < 1 || a > ntypes || b < 1 || b > ntypes {
                            bail!("Illegal neigh_modify exclude type");
                        }
                        n.ex_types.push((a as usize, b as usize));
                        i += 4;
                    }
                    "group" => {
                        let g1 = lmp.groups.bit(need(2)?)?;
                        let g2 = lmp.groups.bit(need(3)?)?;
                        n.ex_groups.push((g1, g2));
                        i += 4;
                    }
                    "none" => {
                        n.ex_types.clear();
                        n.ex_groups.clear();
                        i += 2;
                    }
                    "molecule/intra" | "molecule/inter" => bail!(
                        "neigh_modify exclude {} is not supported by lmp-rs (no molecules)",
                        what
                    ),
                    _ => bail!("Illegal neigh_modify exclude command: {}", what),
                }
            }
            "collection/type" => {
                let nc = args::inumeric(need(1)?)? as usize;
                let mut cols = vec![];
                let mut seen = vec![false; ntypes as usize + 1];
                for k in 0..nc {
                    let spec = w
                        .get(i + 2 + k)
                        .ok_or_else(|| err!("Illegal neigh_modify collection/type command"))?;
                    let mut types = vec![];
                    for part in spec.split(',') {
                        let (lo, hi) = args::bounds(part, 1, ntypes)?;
                        for t in lo..=hi {
                            seen[t as usize] = true;
                            types.push(t as usize);
                        }
                    }
                    cols.push(types);
                }
                if seen.iter().skip(1).any(|s| !s) {
                    bail!("Type missing in neigh_modify collection/type");
                }
                n.collection_types = Some(cols);
                n.collection_interval = None;
                i += 2 + nc;
            }
            "collection/interval" => {
                let nc = args::inumeric(need(1)?)? as usize;
                let mut b = vec![];
                for k in 0..nc {
                    b.push(args::numeric(w.get(i + 2 + k).ok_or_else(|| {
                        err!("Illegal neigh_modify collection/interval command")
                    })?)?);
                }
                n.collection_interval = Some(b);
                n.collection_types = None;
                i += 2 + nc;
            }
            k => return Err(err!("Unknown neigh_modify keyword: {}", k).at_arg(i)),
        }
    }
    Ok(())
}

pub fn comm_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let mut i = 0;
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k)
                .ok_or_else(|| err!("Illegal comm_modify {} command: missing argument", w[i]))
        };
        match w[i].as_str() {
            "vel" => {
                lmp.comm.ghost_velocity = args::logical(need(1)?)?;
                i += 2;
            }
            "cutoff" => {
                if lmp.comm.mode_multi {
                    bail!("Use cutoff/multi keyword to set cutoff in multi mode");
                }
                let c = args::numeric(need(1)?)?;
                if c < 0.0 {
                    return Err(
                        err!("Invalid cutoff {} in comm_modify command", need(1)?).at_arg(i + 1)
                    );
                }
                lmp.comm.cutghostuser = c;
                i += 2;
            }
            "mode" => {
                // switching mode drops the user cutoffs of the other mode (LAMMPS)
                match need(1)?.as_str() {
                    "single" => {
                        if lmp.comm.mode_multi {
                            lmp.comm.cutghostuser = 0.0;
                        }
                        lmp.comm.cutusermulti = None;
                        lmp.comm.mode_multi = false;
                    }
                    "multi" => {
                        if lmp.neighbor.style != crate::neighbor::NeighStyle::Multi {
                            bail!(
                                "Cannot use comm mode 'multi' without 'multi' style neighbor lists"
                            );
                        }
                        if !lmp.comm.mode_multi {
                            lmp.comm.cutghostuser = 0.0;
                        }
                        lmp.comm.mode_multi = true;
                    }
                    "multi/old" => {
                        bail!("comm_modify mode multi/old is not supported by lmp-rs")
                    }
                    m => bail!("Unknown comm_modify mode argument: {}", m),
                }
                i += 2;
            }
            "reduce/multi" => {
                if !lmp.comm.mode_multi {
                    bail!("Use reduce/multi in mode multi only");
                }
                lmp.comm.reduce_multi = true;
                i += 1;
            }
            "cutoff/multi" => {
                if !lmp.comm.mode_multi {
                    bail!("Use cutoff keyword to set cutoff in single mode");
                }
                if !lmp.domain.box_exist {
                    bail!("Cannot set cutoff/multi before simulation box is defined");
                }
                let n = &lmp.neighbor;
                let ncoll = match (&n.collection_types, &n.collection_interval) {
                    (Some(t), _) => t.len(),
                    (_, Some(b)) => b.len(),
                    _ => lmp.atom.ntypes,
                };
                let u = lmp.comm.cutusermulti.get_or_insert_with(Vec::new);
                if u.len() != ncoll {
                    *u = vec![-1.0; ncoll];
                }
                let (lo, hi) = args::bounds(need(1)?, 1, ncoll as i64)?;
                let s = w.get(i + 2).map(|s| s.as_str()).unwrap_or("");
                let cut = args::numeric(s)?;
                lmp.comm.cutghostuser = lmp.comm.cutghostuser.max(cut);
                if cut < 0.0 {
                    bail!("Invalid cutoff {} in comm_modify command", s);
                }
                if let Some(u) = lmp.comm.cutusermulti.as_mut() {
                    for k in lo..=hi {
                        u[k as usize - 1] = cut;
                    }
                }
                i += 3;
            }
            "group" => {
                if need(1)? != "all" {
                    bail!("comm_modify group is not supported by lmp-rs");
                }
                i += 2;
            }
            k => return Err(err!("Unknown comm_modify keyword: {}", k).at_arg(i)),
        }
    }
    Ok(())
}

pub fn compute(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let c = crate::modify::compute::create(lmp, w)?;
    lmp.modify.computes.push(crate::modify::Cached::wrap(c));
    Ok(())
}

pub fn uncompute(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal uncompute command");
    }
    let k = lmp
        .modify
        .find_compute(&w[0])
        .ok_or_else(|| err!("Could not find compute ID {} to delete", w[0]).no_last_line())?;
    lmp.modify.computes.remove(k);
    Ok(())
}

pub fn thermo(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() != 1 {
        bail!("Illegal thermo command");
    }
    if w[0].starts_with("v_") {
        bail!("thermo with a variable frequency is not yet implemented in lmp-rs");
    }
    let n = args::inumeric32(&w[0])?;
    if n < 0 {
        return Err(err!("Illegal thermo output frequency {}", n).at_arg(0));
    }
    lmp.output.thermo.every = n;
    Ok(())
}

pub fn thermo_style(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Thermo_style command before simulation box is defined");
    }
    crate::output::thermo::check_refs(lmp, w)?;
    let modified = lmp.output.thermo.modified;
    lmp.output.thermo.set_style(w)?;
    if modified {
        crate::warning!(
            lmp.console,
            "New thermo_style command, previous thermo_modify settings will be lost"
        );
    }
    Ok(())
}

pub fn thermo_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let computes = lmp.output.thermo.modify(w)?;
    // temp / press name computes (LAMMPS Thermo::modify_params), applied in order: they
    // redirect the style's slot, and with it any c_ID column sharing that slot
    for (kw, id) in &computes {
        let th = &lmp.output.thermo;
        if kw == "temp" {
            let Some(slot) = th.temp_slot else {
                bail!("Thermo style does not use temp");
            };
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Could not find thermo_modify temperature compute {}", id))?;
            let c = lmp.modify.computes[k].clone();
            let group = c
                .temperature_group()
                .ok_or_else(|| err!("Thermo_modify compute {} does not compute temperature", id))?;
            if group != 1 {
                crate::warning!(
                    lmp.console,
                    "Temperature for thermo pressure is not for group all"
                );
            }
            // the pressure compute of the style (or thermo_press) follows the temperature
            let th = &lmp.output.thermo;
            let press = match th.press_slot.or(th.pressv_slot) {
                Some(p) => th.slots[p].0.clone(),
                None => "thermo_press".to_string(),
            };
            if let Some(p) = lmp.modify.find_compute(&press) {
                lmp.modify.computes[p].reset_temperature(id);
            }
            lmp.output.thermo.slots[slot].0 = id.clone();
        } else {
            if th.press_slot.is_none() && th.pressv_slot.is_none() {
                bail!("Thermo style does not use press");
            }
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Could not find thermo_modify pressure compute {}", id))?;
            if !is_pressure(&lmp.modify.computes[k]) {
                bail!("Thermo_modify compute {} does not compute pressure", id);
            }
            let th = &mut lmp.output.thermo;
            for slot in [th.press_slot, th.pressv_slot].into_iter().flatten() {
                th.slots[slot].0 = id.clone();
            }
        }
    }
    Ok(())
}

/// Whether a compute is a pressure compute (LAMMPS `pressflag`).
fn is_pressure(c: &crate::modify::ComputeRef) -> bool {
    c.style() == "pressure"
}

/// `group ID style args`.
pub fn group(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal group command: missing argument(s)");
    }
    if !lmp.domain.box_exist {
        bail!("Group command before simulation box is defined");
    }
    let name = w[0].clone();
    let style = w[1].as_str();
    if style == "delete" {
        let g = lmp.groups.find_or_err(&name)?;
        if g == 0 {
            bail!("Cannot delete group all");
        }
        for f in &lmp.modify.fixes {
            if f.borrow().base().groupbit == 1 << g {
                bail!("Cannot delete group currently used by a fix");
            }
        }
        let bit = 1u32 << g;
        for m in lmp.atom.mask.iter_mut() {
            *m &= !bit;
        }
        lmp.atom.masks_changed();
        lmp.groups.names[g] = None;
        return Ok(());
    }
    let g = lmp.groups.find_or_create(&name).map_err(|e| {
        if e.msg == "Too many groups" {
            err!("Too many groups (max 32)")
        } else {
            e
        }
    })?;
    let bit = 1u32 << g;
    let a = &lmp.atom;
    let n = a.nlocal();
    let sel: Vec<bool> = match style {
        "clear" => {
            if g == 0 {
                bail!("Cannot clear group all");
            }
            vec![false; n]
        }
        "empty" => vec![false; n],
        "region" => {
            if w.len() != 3 {
                bail!("Illegal group region command");
            }
            let r = lmp
                .find_region(&w[2])
                .ok_or_else(|| err!("Region {} for group region does not exist", w[2]))?;
            a.x.iter().map(|x| r.contains(x)).collect()
        }
        "type" | "id" => {
            if w.len() < 3 {
                bail!("Illegal group {} command", style);
            }
            let vals: Vec<i64> = if style == "type" {
                a.type_.iter().map(|&t| t as i64).collect()
            } else {
                a.tag.clone()
            };
            let mut s = vec![false; n];
            if ["<", ">", "<=", ">=", "==", "!=", "<>"].contains(&w[2].as_str()) {
                let v1 = args::inumeric(w.get(3).ok_or_else(|| err!("Illegal group command"))?)?;
                let v2 = if w[2] == "<>" {
                    args::inumeric(w.get(4).ok_or_else(|| err!("Illegal group command"))?)?
                } else {
                    0
                };
                for (k, &v) in vals.iter().enumerate() {
                    s[k] = match w[2].as_str() {
                        "<" => v < v1,
                        ">" => v > v1,
                        "<=" => v <= v1,
                        ">=" => v >= v1,
                        "==" => v == v1,
                        "!=" => v != v1,
                        _ => v >= v1 && v <= v2,
                    };
                }
            } else {
                for spec in &w[2..] {
                    // N, N:M, N:M:S, or a type range N*M
                    let int = |t: &str| -> Result<i64> {
                        t.parse::<i64>().map_err(|_| {
                            err!(
                                "Incorrect range string '{}': Not a valid integer number: '{}'",
                                spec,
                                t
                            )
                        })
                    };
                    let (lo, hi, stride) = if spec.contains(':') {
                        let p: Vec<&str> = spec.split(':').collect();
                        let lo = int(p[0])?;
                        let hi = int(p.get(1).copied().unwrap_or("0"))?;
                        let st = if p.len() > 2 { int(p[2])? } else { 1 };
                        if st <= 0 {
                            bail!("Illegal range increment value");
                        }
                        (lo, hi, st)
                    } else if spec.contains('*') {
                        let maxv = if style == "type" {
                            lmp.atom.ntypes as i64
                        } else {
                            lmp.atom.max_tag()
                        };
                        let (lo, hi) = args::bounds(spec, 1, maxv.max(1))?;
                        (lo, hi, 1)
                    } else {
                        let v = int(spec)?;
                        (v, v, 1)
                    };
                    for (k, &v) in vals.iter().enumerate() {
                        if v >= lo && v <= hi && (v - lo) % stride == 0 {
                            s[k] = true;
                        }
                    }
                }
            }
            s
        }
        "subtract" | "union" | "intersect" => {
            if w.len() < 3 {
                bail!("Illegal group {} command", style);
            }
            let mut bits = vec![];
            for gname in &w[2..] {
                bits.push(
                    lmp.groups
                        .bit(gname)
                        .map_err(|_| err!("Group ID {} does not exist", gname))?,
                );
            }
            a.mask
                .iter()
                .map(|&m| match style {
                    "subtract" => m & bits[0] != 0 && bits[1..].iter().all(|b| m & b == 0),
                    "union" => bits.iter().any(|b| m & b != 0),
                    _ => bits.iter().all(|b| m & b != 0),
                })
                .collect()
        }
        "variable" => {
            let name = w
                .get(2)
                .ok_or_else(|| err!("Illegal group variable command"))?;
            let vals =
                lmp.vars
                    .compute_atom(name.strip_prefix("v_").unwrap_or(name), &*lmp, None)?;
            vals.iter().map(|&v| v != 0.0).collect()
        }
        "dynamic" | "static" => bail!("group {} is not yet implemented in lmp-rs", style),
        s => bail!("Unknown group command keyword: {}", s),
    };
    let a = &mut lmp.atom;
    if style == "clear" || style == "empty" {
        for m in a.mask.iter_mut() {
            *m &= !bit;
        }
    }
    for (k, &s) in sel.iter().enumerate() {
        if s {
            a.mask[k] |= bit;
        }
    }
    a.masks_changed();
    let count = a.mask.iter().filter(|&&m| m & bit != 0).count();
    // LAMMPS reports the count for every style except clear
    if style != "clear" {
        lmp.console
            .println(&format!("{} atoms in group {}", count, name));
    }
    Ok(())
}
