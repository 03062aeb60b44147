//! `region ID union N reg1 reg2 ...` and `region ID intersect N reg1 reg2 ...` (LAMMPS
//! `RegUnion`, `RegIntersect`).
//!
//! The sub-regions are copies taken at definition time (LAMMPS holds pointers to them and
//! looks them up again at init; a sub-region deleted and redefined later is not seen
//! here). Wall contacts: each sub-region's surface points, kept where no other sub-region
//! (union) / every other sub-region (intersect) holds the point; wall ids offset by the
//! earlier sub-regions' `cmax`; on the exterior side the sub-regions' sides are flipped.
//!
//! Measured against LAMMPS 22 Jul 2025 (bitwise, `granregion_mixer`): the sub-regions'
//! contacts are used as their own `surface` gives them (moved and rotated), and the wall
//! velocity at a union/intersect contact is zero even when a sub-region moves or rotates.
use super::{Contact, Region, Shape, StyleArgs};
use crate::error::Result;
use crate::{bail, err};

fn subs(s: &StyleArgs, style: &str) -> Result<Vec<Region>> {
    let n = crate::args::inumeric(&s.a[0])? as usize;
    let mut out = vec![];
    for id in &s.a[1..1 + n] {
        let r = s
            .ctx
            .regions
            .iter()
            .find(|r| &r.id == id)
            .ok_or_else(|| err!("Region {} region {} does not exist", style, id))?;
        out.push(r.clone());
    }
    Ok(out)
}

pub fn new_union(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    let r = subs(s, "union")?;
    let cmax = r.iter().map(|r| r.cmax).sum();
    let tmax = if s.inside {
        r.iter().map(|r| r.tmax).sum()
    } else {
        r.len()
    };
    Ok((Shape::Union(r), cmax, tmax))
}

pub fn new_intersect(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    let r = subs(s, "intersect")?;
    if r.is_empty() {
        bail!("Illegal region intersect command: missing argument(s)");
    }
    let cmax = r.iter().map(|r| r.cmax).sum();
    let tmax = if s.inside {
        r.iter().map(|r| r.tmax).sum()
    } else {
        r.len()
    };
    Ok((Shape::Intersect(r), cmax, tmax))
}

/// Which contacts of sub-region `i` survive: `keep(j, xs)` for every other sub-region j.
fn combine(
    subs: &[Region],
    x: &[f64; 3],
    cutoff: f64,
    flip: bool,
    out: &mut Vec<Contact>,
    keep: &dyn Fn(&Region, &[f64; 3]) -> bool,
    exterior: bool,
) {
    let mut walloffset = 0i32;
    let mut mine = Vec::with_capacity(6);
    for (i, reg) in subs.iter().enumerate() {
        reg.surface_side(x, cutoff, &mut mine, flip);
        for c in &mine {
            let xs = [x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]];
            let kept = subs.iter().enumerate().all(|(j, o)| j == i || keep(o, &xs));
            if kept {
                let mut k = *c;
                // LAMMPS 22 Jul 2025 moves a union/intersect wall with zero velocity
                k.vwall = [0.0; 3];
                k.iwall = if exterior {
                    i as i32
                } else {
                    c.iwall + walloffset
                };
                out.push(k);
            }
        }
        walloffset += reg.cmax as i32;
    }
}

pub fn union_interior(subs: &[Region], x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
    combine(
        subs,
        x,
        cutoff,
        false,
        out,
        &|o, xs| !o.contains(xs) || o.openflag,
        false,
    );
}

pub fn union_exterior(subs: &[Region], x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
    combine(
        subs,
        x,
        cutoff,
        true,
        out,
        &|o, xs| o.contains_side(xs, true),
        true,
    );
}

pub fn intersect_interior(subs: &[Region], x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
    combine(subs, x, cutoff, false, out, &|o, xs| o.contains(xs), false);
}

pub fn intersect_exterior(subs: &[Region], x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
    combine(
        subs,
        x,
        cutoff,
        true,
        out,
        &|o, xs| !o.contains_side(xs, true),
        true,
    );
}
