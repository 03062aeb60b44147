//! The `group` command (the groups are `crate::group`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err};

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
        if lmp.groups.dynamic[g] {
            remove_group_fix(lmp, &name);
            lmp.groups.dynamic[g] = false;
        }
        lmp.groups.names[g] = None;
        return Ok(());
    }
    if style == "dynamic" {
        return dynamic(lmp, &name, &w[2..]);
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
            let r = crate::env::region_now(lmp, &w[2])?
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
        "static" => {
            if w.len() != 2 {
                bail!("Illegal group command");
            }
            if lmp.groups.dynamic[g] {
                remove_group_fix(lmp, &name);
                lmp.groups.dynamic[g] = false;
            }
            vec![false; n]
        }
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
    // LAMMPS reports the count for every style except clear (a dynamic group: that it is)
    if lmp.groups.dynamic[g] {
        lmp.console
            .println(&format!("dynamic group {} defined", name));
    } else if style != "clear" {
        lmp.console
            .println(&format!("{} atoms in group {}", count, name));
    }
    Ok(())
}

/// `group ID dynamic parent [region R] [var V] [every N]` (LAMMPS `Group::assign`): the
/// group is marked dynamic and its membership is left to the fix `GROUP_ID` (defined, or
/// replaced in place, with the parent group as its group).
fn dynamic(lmp: &mut Lammps, name: &str, rest: &[String]) -> Result<()> {
    if rest.len() < 2 {
        bail!("Illegal group command");
    }
    let parent = &rest[0];
    if parent == name {
        bail!("Group dynamic cannot reference itself");
    }
    if lmp.groups.find(parent).is_none() {
        bail!("Group dynamic parent group {} does not exist", parent);
    }
    let g = lmp.groups.find_or_create(name).map_err(|e| {
        if e.msg == "Too many groups" {
            err!("Too many groups (max 32)")
        } else {
            e
        }
    })?;
    if g == 0 {
        bail!("Cannot assign to group all");
    }
    let mut words = vec![
        format!("GROUP_{}", name),
        parent.clone(),
        "GROUP".to_string(),
    ];
    words.extend(rest[1..].iter().cloned());
    // a temperature compute of a dynamic group counts its degrees of freedom at every
    // evaluation (LAMMPS Compute: `dynamic` is set for a dynamic group)
    let dim = lmp.domain.dimension as f64;
    lmp.update
        .dof_settings
        .entry(1u32 << g)
        .or_insert((false, dim))
        .0 = true;
    let had = lmp.groups.dynamic[g];
    lmp.groups.dynamic[g] = true;
    if let Err(e) = crate::modify::fix::fix_command(lmp, &words) {
        lmp.groups.dynamic[g] = had;
        return Err(e);
    }
    lmp.console
        .println(&format!("dynamic group {} defined", name));
    Ok(())
}

fn remove_group_fix(lmp: &mut Lammps, name: &str) {
    if let Some(k) = lmp.modify.find_fix(&format!("GROUP_{}", name)) {
        lmp.modify.fixes.remove(k);
    }
}
