//! `region ID prism xlo xhi ylo yhi zlo zhi xy xz yz` (LAMMPS `RegPrism`); membership only
//! (no wall contacts in lmp-rs).
use super::{bound, number, Shape, StyleArgs};
use crate::bail;
use crate::error::Result;

pub fn new(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    let a = s.a;
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for d in 0..3 {
        lo[d] = bound(&a[2 * d], d, true, s.ctx, s.sc[d])?;
        hi[d] = bound(&a[2 * d + 1], d, false, s.ctx, s.sc[d])?;
    }
    // RegPrism: INF is +-1e20 (BIG), a finite number a prism's matrix can invert
    const BIG: f64 = 1.0e20;
    for d in 0..3 {
        for (k, v) in [(2 * d, &mut lo[d]), (2 * d + 1, &mut hi[d])] {
            if let "INF" | "-INF" | "+INF" = a[k].as_str() {
                *v = if k % 2 == 0 { -BIG } else { BIG }
            }
        }
    }
    let xy = number(&a[6], "prism")? * s.sc[0];
    let xz = number(&a[7], "prism")? * s.sc[0];
    let yz = number(&a[8], "prism")? * s.sc[1];
    if lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2] {
        bail!("Illegal region prism command: lo >= hi in some dimension");
    }
    let inf = |d: usize| lo[d] == -BIG && hi[d] == BIG;
    if (xy != 0.0 && (inf(0) || inf(1)))
        || (xz != 0.0 && (inf(0) || inf(2)))
        || (yz != 0.0 && (inf(1) || inf(2)))
    {
        bail!("Illegal region prism command: non-zero tilt with a dimension INF on both ends");
    }
    Ok((
        Shape::Prism { lo, hi, xy, xz, yz },
        6,
        if s.inside { 3 } else { 1 },
    ))
}

pub fn inside(lo: &[f64; 3], hi: &[f64; 3], xy: f64, xz: f64, yz: f64, x: &[f64; 3]) -> bool {
    let (a, b, c) = prism_abc(lo, hi, xy, xz, yz, x);
    (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&c)
}

/// Tilt coordinates (0..1 inside) of a point in a prism, as LAMMPS `RegPrism` computes them
/// from its inverse box matrix.
pub fn prism_abc(
    lo: &[f64; 3],
    hi: &[f64; 3],
    xy: f64,
    xz: f64,
    yz: f64,
    x: &[f64; 3],
) -> (f64, f64, f64) {
    let h00 = hi[0] - lo[0];
    let h11 = hi[1] - lo[1];
    let h22 = hi[2] - lo[2];
    let i00 = 1.0 / h00;
    let i01 = -xy / (h00 * h11);
    let i02 = (xy * yz - xz * h11) / (h00 * h11 * h22);
    let i11 = 1.0 / h11;
    let i12 = -yz / (h11 * h22);
    let i22 = 1.0 / h22;
    let a = i00 * (x[0] - lo[0]) + i01 * (x[1] - lo[1]) + i02 * (x[2] - lo[2]);
    let b = i11 * (x[1] - lo[1]) + i12 * (x[2] - lo[2]);
    let c = i22 * (x[2] - lo[2]);
    (a, b, c)
}

/// The prism's geometry as LAMMPS's `RegPrism` sets it up: corners, inward unit face
/// normals (faces 0/1 the z ends, 2/3 the y ends, 4/5 the x ends, odd ones through the
/// high corner), the triangles of each face.
struct Geom {
    clo: [f64; 3],
    chi: [f64; 3],
    corners: [[f64; 3]; 8],
    face: [[f64; 3]; 6],
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

const TRI: [[usize; 3]; 12] = [
    [0, 1, 3],
    [0, 3, 2],
    [4, 7, 5],
    [4, 6, 7],
    [0, 4, 5],
    [0, 5, 1],
    [2, 7, 6],
    [2, 3, 7],
    [2, 6, 4],
    [2, 4, 0],
    [1, 5, 7],
    [1, 7, 3],
];

fn geom(lo: &[f64; 3], hi: &[f64; 3], xy: f64, xz: f64, yz: f64) -> Geom {
    let a = [hi[0] - lo[0], 0.0, 0.0];
    let b = [xy, hi[1] - lo[1], 0.0];
    let c = [xz, yz, hi[2] - lo[2]];
    let (xlo, ylo, zlo) = (lo[0], lo[1], lo[2]);
    let corners = [
        [xlo, ylo, zlo],
        [xlo + a[0], ylo + a[1], zlo + a[2]],
        [xlo + b[0], ylo + b[1], zlo + b[2]],
        [xlo + a[0] + b[0], ylo + a[1] + b[1], zlo + a[2] + b[2]],
        [xlo + c[0], ylo + c[1], zlo + c[2]],
        [xlo + a[0] + c[0], ylo + a[1] + c[1], zlo + a[2] + c[2]],
        [xlo + b[0] + c[0], ylo + b[1] + c[1], zlo + b[2] + c[2]],
        [
            xlo + a[0] + b[0] + c[0],
            ylo + a[1] + b[1] + c[1],
            zlo + a[2] + b[2] + c[2],
        ],
    ];
    let mut face = [
        cross(&a, &b),
        cross(&b, &a),
        cross(&c, &a),
        cross(&a, &c),
        cross(&b, &c),
        cross(&c, &b),
    ];
    for f in &mut face {
        let scale = 1.0 / dot3(f, f).sqrt();
        for v in f.iter_mut() {
            *v *= scale;
        }
    }
    Geom {
        clo: corners[0],
        chi: corners[7],
        corners,
        face,
    }
}

/// LAMMPS numbers a prism's open faces as a block's; its own faces are ordered z, y, x.
fn faces_open(open: &[bool; 6]) -> [bool; 6] {
    [open[4], open[5], open[2], open[3], open[0], open[1]]
}

impl Geom {
    fn dot(&self, i: usize, x: &[f64; 3]) -> f64 {
        let corner = if i % 2 == 1 { &self.chi } else { &self.clo };
        let f = &self.face[i];
        (x[0] - corner[0]) * f[0] + (x[1] - corner[1]) * f[1] + (x[2] - corner[2]) * f[2]
    }
}

pub fn surface_interior(
    shape: &Shape,
    open: &[bool; 6],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<super::Contact>,
) {
    let Shape::Prism { lo, hi, xy, xz, yz } = shape else {
        unreachable!()
    };
    let g = geom(lo, hi, *xy, *xz, *yz);
    if (0..6).any(|i| g.dot(i, x) < 0.0) {
        return;
    }
    for (i, open) in faces_open(open).into_iter().enumerate() {
        if open {
            continue;
        }
        let d = g.dot(i, x);
        if d < cutoff {
            let f = g.face[i];
            out.push(super::Contact {
                r: d,
                del: [d * f[0], d * f[1], d * f[2]],
                iwall: i as i32,
                ..Default::default()
            });
        }
    }
}

fn inside_tri(x: &[f64; 3], v1: &[f64; 3], v2: &[f64; 3], v3: &[f64; 3], norm: &[f64; 3]) -> bool {
    for (p, q) in [(v1, v2), (v2, v3), (v3, v1)] {
        let edge = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
        let pvec = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
        if dot3(&cross(&edge, &pvec), norm) < 0.0 {
            return false;
        }
    }
    true
}

fn closest(x: &[f64; 3], near: &[f64; 3], nearest: &mut [f64; 3], dsq: f64) -> f64 {
    let d = [x[0] - near[0], x[1] - near[1], x[2] - near[2]];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if rsq >= dsq {
        return dsq;
    }
    *nearest = *near;
    rsq
}

pub fn surface_exterior(
    shape: &Shape,
    open: &[bool; 6],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<super::Contact>,
) {
    let Shape::Prism { lo, hi, xy, xz, yz } = shape else {
        unreachable!()
    };
    let g = geom(lo, hi, *xy, *xz, *yz);
    if (0..6).any(|i| g.dot(i, x) <= -cutoff) {
        return;
    }
    if (0..6).all(|i| g.dot(i, x) > 0.0) {
        return;
    }
    // LAMMPS find_nearest: over the faces' triangles (the edge points from the point
    // projected on the face)
    let open = faces_open(open);
    let mut distsq = 1.0e20;
    let mut nearest = [0.0; 3];
    for (itri, t) in TRI.iter().enumerate() {
        let iface = itri / 2;
        if open[iface] {
            continue;
        }
        let (ci, cj, ck) = (&g.corners[t[0]], &g.corners[t[1]], &g.corners[t[2]]);
        let f = &g.face[iface];
        let d = (x[0] - ci[0]) * f[0] + (x[1] - ci[1]) * f[1] + (x[2] - ci[2]) * f[2];
        let xproj = [x[0] - d * f[0], x[1] - d * f[1], x[2] - d * f[2]];
        if inside_tri(&xproj, ci, cj, ck, f) {
            distsq = closest(x, &xproj, &mut nearest, distsq);
        } else {
            for (p, q) in [(ci, cj), (cj, ck), (ci, ck)] {
                let xline = super::cone::point_on_line_segment(p, q, &xproj);
                distsq = closest(x, &xline, &mut nearest, distsq);
            }
        }
    }
    let c = super::block::add_contact(x, &nearest);
    if c.r < cutoff {
        out.push(c);
    }
}
