//! `region ID cone dim c1 c2 radlo radhi lo hi` (LAMMPS `RegCone`).
//!
//! LAMMPS 22 Jul 2025's arithmetic and quirks, kept for bitwise agreement: `hi` takes the
//! box edge when `lo` (not `hi`) is `EDGE`; a y-axis cone's `hi INF` ends at the box edge;
//! a y-axis cone's end-cap contacts point along z.
use super::cylinder::across;
use super::{axis_index, number, Contact, Shape, StyleArgs};
use crate::bail;
use crate::error::Result;

const BIG: f64 = 1.0e20;

pub fn new(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    for f in 3..6 {
        if s.open_faces[f] {
            bail!("Illegal region cone open face: {}", f + 1);
        }
    }
    let a = s.a;
    let axis = axis_index(&a[0], "cone")?;
    let (o1, o2) = across(axis);
    let c1 = s.sc[o1] * number(&a[1], "cone")?;
    let c2 = s.sc[o2] * number(&a[2], "cone")?;
    let rlo = s.sc[o1] * number(&a[3], "cone")?;
    let rhi = s.sc[o1] * number(&a[4], "cone")?;
    let ctx = s.ctx;
    let (w7, w8) = (a[5].as_str(), a[6].as_str());
    let lo = if w7 == "INF" || w7 == "EDGE" {
        if !ctx.box_exist {
            bail!("Cannot use region INF or EDGE when box does not exist");
        }
        if w7 == "INF" {
            -BIG
        } else {
            ctx.boxlo[axis]
        }
    } else {
        s.sc[axis] * number(w7, "cone")?
    };
    let hi = if w8 == "INF" || w7 == "EDGE" {
        if !ctx.box_exist {
            bail!("Cannot use region INF or EDGE when box does not exist");
        }
        if w8 == "INF" && axis != 1 {
            BIG
        } else {
            ctx.boxhi[axis]
        }
    } else {
        s.sc[axis] * number(w8, "cone")?
    };
    if rlo < 0.0 {
        bail!("Illegal lower radius in region cone command");
    }
    if rhi < 0.0 {
        bail!("Illegal upper radius in region cone command");
    }
    if rlo == 0.0 && rhi == 0.0 {
        bail!("Illegal radius in region cone command");
    }
    if hi <= lo {
        bail!("Illegal cone length in region cone command");
    }
    let shape = Shape::Cone {
        axis,
        c1,
        c2,
        rlo,
        rhi,
        lo,
        hi,
    };
    Ok((shape, 3, if s.inside { 2 } else { 1 }))
}

struct Cone {
    ax: usize,
    o1: usize,
    o2: usize,
    c1: f64,
    c2: f64,
    rlo: f64,
    rhi: f64,
    lo: f64,
    hi: f64,
}

fn unpack(shape: &Shape) -> Cone {
    let Shape::Cone {
        axis,
        c1,
        c2,
        rlo,
        rhi,
        lo,
        hi,
    } = *shape
    else {
        unreachable!()
    };
    let (o1, o2) = across(axis);
    Cone {
        ax: axis,
        o1,
        o2,
        c1,
        c2,
        rlo,
        rhi,
        lo,
        hi,
    }
}

impl Cone {
    fn radius_at(&self, h: f64) -> f64 {
        self.rlo + (h - self.lo) * (self.rhi - self.rlo) / (self.hi - self.lo)
    }
    /// (del1, del2, r) across the axis
    fn radial(&self, x: &[f64; 3]) -> (f64, f64, f64) {
        let del1 = x[self.o1] - self.c1;
        let del2 = x[self.o2] - self.c2;
        (del1, del2, (del1 * del1 + del2 * del2).sqrt())
    }
    /// A point at height h, radius rad, in the direction (del1, del2)/r.
    fn rim(&self, h: f64, del1: f64, del2: f64, rad: f64, r: f64) -> [f64; 3] {
        let mut p = [0.0; 3];
        p[self.o1] = self.c1 + del1 * rad / r;
        p[self.o2] = self.c2 + del2 * rad / r;
        p[self.ax] = h;
        p
    }
}

pub fn inside(shape: &Shape, x: &[f64; 3]) -> bool {
    let c = unpack(shape);
    let (_, _, dist) = c.radial(x);
    let cur = c.radius_at(x[c.ax]);
    dist <= cur && x[c.ax] >= c.lo && x[c.ax] <= c.hi
}

/// LAMMPS `point_on_line_segment`: the point of segment a-b nearest to c.
pub fn point_on_line_segment(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> [f64; 3] {
    let ba = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ca = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let t = (ca[0] * ba[0] + ca[1] * ba[1] + ca[2] * ba[2])
        / (ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2]);
    if t <= 0.0 {
        *a
    } else if t >= 1.0 {
        *b
    } else {
        [a[0] + t * ba[0], a[1] + t * ba[1], a[2] + t * ba[2]]
    }
}

pub fn surface_interior(
    shape: &Shape,
    open: &[bool; 6],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let c = unpack(shape);
    let ax = c.ax;
    let (del1, del2, r) = c.radial(x);
    let cur = c.radius_at(x[ax]);
    if r > cur || x[ax] < c.lo || x[ax] > c.hi {
        return;
    }
    if r > 0.0 && !open[2] {
        let surflo = c.rim(c.lo, del1, del2, c.rlo, r);
        let surfhi = c.rim(c.hi, del1, del2, c.rhi, r);
        let xs = point_on_line_segment(&surflo, &surfhi, x);
        let del = [x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]];
        let dist = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
        if dist < cutoff {
            out.push(Contact {
                r: dist,
                del,
                radius: -2.0 * c.radius_at(xs[ax]),
                iwall: 2,
                ..Default::default()
            });
        }
    }
    // LAMMPS: a y-axis cone's end contacts along z
    let cap = if ax == 1 { 2 } else { ax };
    let delta = x[ax] - c.lo;
    if delta < cutoff && !open[0] {
        let mut del = [0.0; 3];
        del[cap] = delta;
        out.push(Contact {
            r: delta,
            del,
            iwall: 0,
            ..Default::default()
        });
    }
    let delta = c.hi - x[ax];
    if delta < cutoff && !open[1] {
        let mut del = [0.0; 3];
        del[cap] = -delta;
        out.push(Contact {
            r: delta,
            del,
            iwall: 1,
            ..Default::default()
        });
    }
}

/// LAMMPS `RegCone::closest`.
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
    out: &mut Vec<Contact>,
) {
    let c = unpack(shape);
    let ax = c.ax;
    let (del1, del2, r) = c.radial(x);
    let cur = c.radius_at(x[ax]);
    let maxradius = if c.rlo > c.rhi { c.rlo } else { c.rhi };
    if r >= maxradius + cutoff || x[ax] <= c.lo - cutoff || x[ax] >= c.hi + cutoff {
        return;
    }
    if r < cur && x[ax] > c.lo && x[ax] < c.hi {
        return;
    }
    let corner1 = c.rim(c.lo, del1, del2, c.rlo, r);
    let corner2 = c.rim(c.hi, del1, del2, c.rhi, r);
    let mut corner3 = [0.0; 3];
    corner3[c.o1] = c.c1;
    corner3[c.o2] = c.c2;
    corner3[ax] = c.lo;
    let mut corner4 = corner3;
    corner4[ax] = c.hi;
    let mut crad = 0.0;
    let mut distsq = BIG;
    let mut nearest = [0.0; 3];
    if !open[2] {
        let xp = point_on_line_segment(&corner1, &corner2, x);
        distsq = closest(x, &xp, &mut nearest, distsq);
        crad = -2.0 * c.radius_at(nearest[ax]);
    }
    if !open[0] {
        let xp = point_on_line_segment(&corner1, &corner3, x);
        let prev = distsq;
        distsq = closest(x, &xp, &mut nearest, distsq);
        if distsq < prev {
            crad = 0.0;
        }
    }
    if !open[1] {
        let xp = point_on_line_segment(&corner2, &corner4, x);
        let prev = distsq;
        distsq = closest(x, &xp, &mut nearest, distsq);
        if distsq < prev {
            crad = 0.0;
        }
    }
    if distsq == BIG {
        return;
    }
    let mut ct = super::block::add_contact(x, &nearest);
    ct.radius = crad;
    if ct.r < cutoff {
        out.push(ct);
    }
}
