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
    Ok((Shape::Prism { lo, hi, xy, xz, yz }, 6, if s.inside { 3 } else { 1 }))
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
