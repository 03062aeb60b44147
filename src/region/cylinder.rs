//! `region ID cylinder dim c1 c2 radius lo hi` (LAMMPS `RegCylinder`).
use super::{axis_index, bound, number, Contact, Shape, StyleArgs};
use crate::bail;
use crate::error::Result;

/// The two coordinates across an axis.
pub fn across(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

pub fn new(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    for f in 3..6 {
        if s.open_faces[f] {
            bail!("Illegal region cylinder open face: {}", f + 1);
        }
    }
    let a = s.a;
    let axis = axis_index(&a[0], "cylinder")?;
    let (o1, o2) = across(axis);
    let c1 = number(&a[1], "cylinder")? * s.sc[o1];
    let c2 = number(&a[2], "cylinder")? * s.sc[o2];
    let r = number(&a[3], "cylinder")? * s.sc[o1];
    let lo = bound(&a[4], axis, true, s.ctx, s.sc[axis])?;
    let hi = bound(&a[5], axis, false, s.ctx, s.sc[axis])?;
    let shape = Shape::Cylinder {
        axis,
        c1,
        c2,
        r,
        lo,
        hi,
    };
    Ok((shape, 3, if s.inside { 2 } else { 1 }))
}

pub fn inside(shape: &Shape, x: &[f64; 3]) -> bool {
    let Shape::Cylinder {
        axis,
        c1,
        c2,
        r,
        lo,
        hi,
    } = shape
    else {
        unreachable!()
    };
    let (o1, o2) = across(*axis);
    let d1 = x[o1] - c1;
    let d2 = x[o2] - c2;
    let rsq = d1 * d1 + d2 * d2;
    rsq <= r * r && x[*axis] >= *lo && x[*axis] <= *hi
}

/// The curved wall (face 3) and the two ends (faces 1, 2), those not open, closer than
/// the cutoff; none from outside, no curved-wall contact on the axis.
pub fn surface_interior(
    shape: &Shape,
    open: &[bool; 6],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let Shape::Cylinder {
        axis,
        c1,
        c2,
        r: radius,
        lo,
        hi,
    } = shape
    else {
        unreachable!()
    };
    let ax = *axis;
    let (o1, o2) = across(ax);
    let del1 = x[o1] - c1;
    let del2 = x[o2] - c2;
    let r = (del1 * del1 + del2 * del2).sqrt();
    if r > *radius || x[ax] < *lo || x[ax] > *hi {
        return;
    }
    let delta = radius - r;
    if delta < cutoff && r > 0.0 && !open[2] {
        let k = 1.0 - radius / r;
        let mut del = [0.0; 3];
        del[o1] = del1 * k;
        del[o2] = del2 * k;
        out.push(Contact {
            r: delta,
            del,
            radius: -2.0 * radius,
            iwall: 2,
            ..Default::default()
        });
    }
    let delta = x[ax] - lo;
    if delta < cutoff && !open[0] {
        let mut del = [0.0; 3];
        del[ax] = delta;
        out.push(Contact {
            r: delta,
            del,
            iwall: 0,
            ..Default::default()
        });
    }
    let delta = hi - x[ax];
    if delta < cutoff && !open[1] {
        let mut del = [0.0; 3];
        del[ax] = -delta;
        out.push(Contact {
            r: delta,
            del,
            iwall: 1,
            ..Default::default()
        });
    }
}

/// The nearest point of the cylinder's closed surface (curved wall, end caps, their
/// edges) within the cutoff of a point outside or on it. With open faces LAMMPS takes the
/// nearest of the closed faces and gives the contact no curvature radius.
pub fn surface_exterior(
    shape: &Shape,
    openflag: bool,
    open: &[bool; 6],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let Shape::Cylinder {
        axis,
        c1,
        c2,
        r: radius,
        lo,
        hi,
    } = *shape
    else {
        unreachable!()
    };
    let ax = axis;
    let (o1, o2) = across(ax);
    let del1 = x[o1] - c1;
    let del2 = x[o2] - c2;
    let r = (del1 * del1 + del2 * del2).sqrt();
    if r >= radius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
        return;
    }
    if r < radius && x[ax] > lo && x[ax] < hi {
        return;
    }
    let mut crad = 0.0;
    let mut p = [0.0; 3];
    if !openflag {
        if r > radius {
            p[o1] = c1 + del1 * radius / r;
            p[o2] = c2 + del2 * radius / r;
            crad = 2.0 * radius;
        } else {
            p[o1] = x[o1];
            p[o2] = x[o2];
        }
        p[ax] = if x[ax] < lo {
            lo
        } else if x[ax] > hi {
            hi
        } else {
            x[ax]
        };
    } else {
        let mut d2prev = 1.0e20;
        let dr = r - radius;
        let dr2 = dr * dr;
        if !open[2] {
            p[o1] = c1 + del1 * radius / r;
            p[o2] = c2 + del2 * radius / r;
            let dx;
            if x[ax] < lo {
                dx = lo - x[ax];
                p[ax] = lo;
            } else if x[ax] > hi {
                dx = x[ax] - hi;
                p[ax] = hi;
            } else {
                dx = 0.0;
                p[ax] = x[ax];
            }
            d2prev = dr2 + dx * dx;
        }
        for (face, h) in [(0, lo), (1, hi)] {
            if open[face] {
                continue;
            }
            let dx = h - x[ax];
            let d2 = if r < radius { dx * dx } else { dr2 + dx * dx };
            if d2 < d2prev {
                p[ax] = h;
                if r < radius {
                    p[o1] = x[o1];
                    p[o2] = x[o2];
                }
                d2prev = d2;
            }
        }
    }
    let mut c = super::block::add_contact(x, &p);
    c.radius = crad;
    if c.r < cutoff {
        out.push(c);
    }
}
