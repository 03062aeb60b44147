//! `region ID sphere xc yc zc radius` (LAMMPS `RegSphere`).
use super::{number, Contact, Shape, StyleArgs};
use crate::bail;
use crate::error::Result;

pub fn new(s: &StyleArgs) -> Result<(Shape, usize, usize)> {
    let a = s.a;
    let c = [
        number(&a[0], "sphere")? * s.sc[0],
        number(&a[1], "sphere")? * s.sc[1],
        number(&a[2], "sphere")? * s.sc[2],
    ];
    let r = number(&a[3], "sphere")? * s.sc[0];
    if r < 0.0 {
        bail!("Illegal region sphere radius: {}", r);
    }
    Ok((Shape::Sphere { c, r }, 1, 1))
}

pub fn inside(c: &[f64; 3], r: f64, x: &[f64; 3]) -> bool {
    let dx = x[0] - c[0];
    let dy = x[1] - c[1];
    let dz = x[2] - c[2];
    dx * dx + dy * dy + dz * dz <= r * r
}

pub fn surface_interior(
    c: &[f64; 3],
    radius: f64,
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let del = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    let r = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
    if r > radius || r == 0.0 {
        return;
    }
    let delta = radius - r;
    if delta < cutoff {
        let k = 1.0 - radius / r;
        out.push(Contact {
            r: delta,
            del: [del[0] * k, del[1] * k, del[2] * k],
            radius: -radius,
            ..Default::default()
        });
    }
}

pub fn surface_exterior(
    c: &[f64; 3],
    radius: f64,
    x: &[f64; 3],
    cutoff: f64,
    out: &mut Vec<Contact>,
) {
    let del = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    let r = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
    if r < radius {
        return;
    }
    let delta = r - radius;
    if delta < cutoff {
        let k = 1.0 - radius / r;
        out.push(Contact {
            r: delta,
            del: [del[0] * k, del[1] * k, del[2] * k],
            radius,
            ..Default::default()
        });
    }
}
