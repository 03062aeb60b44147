//! `region ID block xlo xhi ylo yhi zlo zhi` (LAMMPS `RegBlock`).
use super::{bound, Contact, Shape, StyleArgs};
use crate::bail;
use crate::error::Result;

pub fn new(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for d in 0..3 {
        lo[d] = bound(&s.a[2 * d], d, true, s.ctx, s.sc[d])?;
        hi[d] = bound(&s.a[2 * d + 1], d, false, s.ctx, s.sc[d])?;
    }
    for d in 0..3 {
        if lo[d] > hi[d] {
            bail!(
                "Illegal region block {}lo > {}hi",
                ['x', 'y', 'z'][d],
                ['x', 'y', 'z'][d]
            );
        }
    }
    Ok((Shape::Block { lo, hi }, 6, if s.inside { 3 } else { 1 }))
}

pub fn inside(lo: &[f64; 3], hi: &[f64; 3], x: &[f64; 3]) -> bool {
    (0..3).all(|d| x[d] >= lo[d] && x[d] <= hi[d])
}

/// One contact per face (not open) closer than the cutoff; none from outside.
pub fn surface_interior(
    lo: &[f64; 3],
    hi: &[f64; 3],
    open: &[bool; 6],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    if !inside(lo, hi, x) {
        return;
    }
    for d in 0..3 {
        let delta = x[d] - lo[d];
        if delta < cutoff && !open[2 * d] {
            let mut del = [0.0; 3];
            del[d] = delta;
            out.push(Contact {
                r: delta,
                del,
                iwall: 2 * d as i32,
                ..Default::default()
            });
        }
        let delta = hi[d] - x[d];
        if delta < cutoff && !open[2 * d + 1] {
            let mut del = [0.0; 3];
            del[d] = -delta;
            out.push(Contact {
                r: delta,
                del,
                iwall: 2 * d as i32 + 1,
                ..Default::default()
            });
        }
    }
}

/// The nearest point of the block's surface (a face, edge or corner), if within the
/// cutoff of a point outside or on the surface.
pub fn surface_exterior(
    lo: &[f64; 3],
    hi: &[f64; 3],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    if (0..3).any(|d| x[d] <= lo[d] - cutoff || x[d] >= hi[d] + cutoff) {
        return;
    }
    if (0..3).all(|d| x[d] > lo[d] && x[d] < hi[d]) {
        return;
    }
    let mut p = [0.0; 3];
    for d in 0..3 {
        p[d] = if x[d] < lo[d] {
            lo[d]
        } else if x[d] > hi[d] {
            hi[d]
        } else {
            x[d]
        };
    }
    let c = add_contact(x, &p);
    if c.r < cutoff {
        out.push(c);
    }
}

/// LAMMPS `add_contact`: the contact from a surface point.
pub fn add_contact(x: &[f64; 3], p: &[f64; 3]) -> Contact {
    let del = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
    Contact {
        r: (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt(),
        del,
        ..Default::default()
    }
}
