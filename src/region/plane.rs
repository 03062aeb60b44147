//! `region ID plane px py pz nx ny nz` (LAMMPS `RegPlane`): the half-space on the normal
//! side of the plane through p.
use super::{number, Contact, Shape, StyleArgs};
use crate::bail;
use crate::error::Result;

pub fn new(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    let a = s.a;
    let mut p = [0.0; 3];
    let mut n = [0.0; 3];
    for d in 0..3 {
        p[d] = s.sc[d] * number(&a[d], "plane")?;
    }
    for d in 0..3 {
        n[d] = s.sc[d] * crate::args::numeric(&a[3 + d])?;
    }
    let rsq = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if rsq == 0.0 {
        bail!(
            "Illegal region plane normal vector: {} {} {}",
            n[0],
            n[1],
            n[2]
        );
    }
    for v in &mut n {
        *v /= rsq.sqrt();
    }
    Ok((Shape::Plane { p, normal: n }, 1, 1))
}

fn dot(p: &[f64; 3], n: &[f64; 3], x: &[f64; 3]) -> f64 {
    (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2]
}

pub fn inside(p: &[f64; 3], n: &[f64; 3], x: &[f64; 3]) -> bool {
    dot(p, n, x) >= 0.0
}

pub fn surface_interior(
    p: &[f64; 3],
    n: &[f64; 3],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let d = dot(p, n, x);
    if d < cutoff && d >= 0.0 {
        out.push(Contact {
            r: d,
            del: [d * n[0], d * n[1], d * n[2]],
            ..Default::default()
        });
    }
}

pub fn surface_exterior(
    p: &[f64; 3],
    n: &[f64; 3],
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let d = -dot(p, n, x);
    if d < cutoff && d >= 0.0 {
        out.push(Contact {
            r: d,
            del: [-d * n[0], -d * n[1], -d * n[2]],
            ..Default::default()
        });
    }
}
