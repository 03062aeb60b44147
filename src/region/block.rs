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
/// cutoff of a point outside or on the surface; with open faces, the nearest point of the
/// closed faces (LAMMPS `find_closest_point`).
pub fn surface_exterior(
    lo: &[f64; 3],
    hi: &[f64; 3],
    openflag: bool,
    open: &[bool; 6],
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
    if !openflag {
        for d in 0..3 {
            p[d] = if x[d] < lo[d] {
                lo[d]
            } else if x[d] > hi[d] {
                hi[d]
            } else {
                x[d]
            };
        }
    } else {
        let corners = corners(lo, hi);
        let mut mindist = 1.0e20;
        for i in 0..6 {
            if open[i] {
                continue;
            }
            let (dist, c) = find_closest_point(lo, hi, &corners[i], i, x);
            if dist < mindist {
                p = c;
                mindist = dist;
            }
        }
    }
    let c = add_contact(x, &p);
    if c.r < cutoff {
        out.push(c);
    }
}

/// The four corners of each face, in LAMMPS's order.
fn corners(lo: &[f64; 3], hi: &[f64; 3]) -> [[[f64; 3]; 4]; 6] {
    let f0 = [
        [lo[0], lo[1], lo[2]],
        [lo[0], lo[1], hi[2]],
        [lo[0], hi[1], hi[2]],
        [lo[0], hi[1], lo[2]],
    ];
    let f1 = [
        [hi[0], lo[1], lo[2]],
        [hi[0], lo[1], hi[2]],
        [hi[0], hi[1], hi[2]],
        [hi[0], hi[1], lo[2]],
    ];
    [
        f0,
        f1,
        [f0[0], f1[0], f1[1], f0[1]],
        [f0[3], f0[2], f1[2], f1[3]],
        [f0[0], f0[3], f1[3], f1[0]],
        [f0[1], f1[1], f1[2], f0[2]],
    ]
}

/// Outward normal of face i.
const FACE: [[f64; 3]; 6] = [
    [-1.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, -1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, -1.0],
    [0.0, 0.0, 1.0],
];

/// LAMMPS `RegBlock::find_closest_point`: squared distance to face i and the point.
fn find_closest_point(
    lo: &[f64; 3],
    hi: &[f64; 3],
    c: &[[f64; 3]; 4],
    i: usize,
    x: &[f64; 3],
) -> (f64, [f64; 3]) {
    let f = FACE[i];
    let xr = [x[0] - c[0][0], x[1] - c[0][1], x[2] - c[0][2]];
    let dot = f[0] * xr[0] + f[1] * xr[1] + f[2] * xr[2];
    let xproj = [xr[0] - dot * f[0], xr[1] - dot * f[1], xr[2] - dot * f[2]];
    let inside_face = |a: usize, b: usize| {
        xproj[a] > 0.0 && xproj[a] < hi[a] - lo[a] && xproj[b] > 0.0 && xproj[b] < hi[b] - lo[b]
    };
    let inside = match i {
        0 | 1 => inside_face(1, 2),
        2 | 3 => inside_face(0, 2),
        _ => inside_face(0, 1),
    };
    if inside {
        return (
            dot * dot,
            [xproj[0] + c[0][0], xproj[1] + c[0][1], xproj[2] + c[0][2]],
        );
    }
    let mut d2min = 1.0e20;
    let mut best = [0.0; 3];
    for k in 0..4 {
        let p = super::cone::point_on_line_segment(&c[k], &c[(k + 1) % 4], x);
        let d2 = (p[0] - x[0]) * (p[0] - x[0])
            + (p[1] - x[1]) * (p[1] - x[1])
            + (p[2] - x[2]) * (p[2] - x[2]);
        if d2 < d2min {
            d2min = d2;
            best = p;
        }
    }
    (d2min, best)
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
