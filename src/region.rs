//! Geometric regions (`region ID style args [side in|out] [units box|lattice]`).
//!
//! Room: shape definition and point membership. Units are resolved at definition time with
//! the lattice spacings, as LAMMPS does.
use crate::error::Result;
use crate::{bail, err};

#[derive(Debug, Clone)]
pub enum Shape {
    Block {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    Sphere {
        c: [f64; 3],
        r: f64,
    },
    /// axis 0/1/2; c1, c2 the other two coordinates (in axis order y,z / x,z / x,y).
    Cylinder {
        axis: usize,
        c1: f64,
        c2: f64,
        r: f64,
        lo: f64,
        hi: f64,
    },
    Prism {
        lo: [f64; 3],
        hi: [f64; 3],
        xy: f64,
        xz: f64,
        yz: f64,
    },
}

#[derive(Debug, Clone)]
pub struct Region {
    pub id: String,
    pub style: String,
    pub shape: Shape,
    pub inside: bool,
}

impl Region {
    /// Membership of a point; points on the surface count as inside (LAMMPS convention).
    pub fn contains(&self, x: &[f64; 3]) -> bool {
        let m = match &self.shape {
            Shape::Block { lo, hi } => (0..3).all(|d| x[d] >= lo[d] && x[d] <= hi[d]),
            Shape::Sphere { c, r } => {
                let dx = x[0] - c[0];
                let dy = x[1] - c[1];
                let dz = x[2] - c[2];
                let r2 = dx * dx + dy * dy + dz * dz;
                r2 <= r * r
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => {
                let (a, b) = match axis {
                    0 => (x[1], x[2]),
                    1 => (x[0], x[2]),
                    _ => (x[0], x[1]),
                };
                let d1 = a - c1;
                let d2 = b - c2;
                let rsq = d1 * d1 + d2 * d2;
                rsq <= r * r && x[*axis] >= *lo && x[*axis] <= *hi
            }
            Shape::Prism { lo, hi, xy, xz, yz } => {
                // RegPrism::inside: tilt coordinates through the prism's inverse matrix
                let (a, b, c) = prism_abc(lo, hi, *xy, *xz, *yz, x);
                (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&c)
            }
        };
        m == self.inside
    }

    /// Bounding box of a bounded region with `side in`; None if unbounded.
    pub fn extent(&self) -> Option<([f64; 3], [f64; 3])> {
        if !self.inside {
            return None;
        }
        match &self.shape {
            Shape::Block { lo, hi } => Some((*lo, *hi)),
            Shape::Sphere { c, r } => Some((
                [c[0] - r, c[1] - r, c[2] - r],
                [c[0] + r, c[1] + r, c[2] + r],
            )),
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => {
                let mut l = [0.0; 3];
                let mut h = [0.0; 3];
                let others: [usize; 2] = match axis {
                    0 => [1, 2],
                    1 => [0, 2],
                    _ => [0, 1],
                };
                l[others[0]] = c1 - r;
                h[others[0]] = c1 + r;
                l[others[1]] = c2 - r;
                h[others[1]] = c2 + r;
                l[*axis] = *lo;
                h[*axis] = *hi;
                Some((l, h))
            }
            Shape::Prism { lo, hi, xy, xz, yz } => {
                let mut xl = lo[0].min(lo[0] + xy);
                xl = xl.min(xl + xz);
                let mut xh = hi[0].max(hi[0] + xy);
                xh = xh.max(xh + xz);
                let yl = lo[1].min(lo[1] + yz);
                let yh = hi[1].max(hi[1] + yz);
                Some(([xl, yl, lo[2]], [xh, yh, hi[2]]))
            }
        }
    }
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

/// Context for resolving region arguments.
pub struct RegionCtx {
    pub box_exist: bool,
    pub boxlo: [f64; 3],
    pub boxhi: [f64; 3],
    pub lattice: [f64; 3],
}

fn bound(word: &str, dim: usize, is_lo: bool, ctx: &RegionCtx, scale: f64) -> Result<f64> {
    match word {
        "INF" | "+INF" if !is_lo => Ok(f64::MAX),
        "INF" | "-INF" if is_lo => Ok(-f64::MAX),
        "INF" | "-INF" | "+INF" => Ok(if is_lo { -f64::MAX } else { f64::MAX }),
        "EDGE" => {
            if !ctx.box_exist {
                bail!("Cannot use region INF or EDGE when box does not exist");
            }
            Ok(if is_lo {
                ctx.boxlo[dim]
            } else {
                ctx.boxhi[dim]
            })
        }
        _ => Ok(crate::args::numeric(word)? * scale),
    }
}

/// The region styles [`parse_region`] knows (for `-help` and "Did you mean").
pub const STYLES: &[&str] = &["block", "cylinder", "prism", "sphere"];

/// Build a region from `region ID style args...` (args after ID).
pub fn parse_region(id: &str, args: &[String], ctx: &RegionCtx) -> Result<Region> {
    if args.is_empty() {
        bail!("Illegal region command: missing style");
    }
    let style = args[0].as_str();
    let nreq = match style {
        "block" => 6,
        "sphere" => 4,
        "cylinder" => 6,
        "prism" => 9,
        "delete" => 0,
        _ => {
            return Err(
                err!("Unrecognized region style '{}'", style).suggest(style, STYLES.to_vec())
            )
        }
    };
    if args.len() < 1 + nreq {
        bail!("Illegal region {} command: missing argument(s)", style);
    }
    // keywords
    let mut inside = true;
    let mut lattice_units = true;
    let mut i = 1 + nreq;
    while i < args.len() {
        match args[i].as_str() {
            "side" => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| err!("Illegal region side command: missing argument"))?;
                inside = match v.as_str() {
                    "in" => true,
                    "out" => false,
                    _ => bail!("Illegal region side command: {}", v),
                };
                i += 2;
            }
            "units" => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| err!("Illegal region units command: missing argument"))?;
                lattice_units = match v.as_str() {
                    "box" => false,
                    "lattice" => true,
                    _ => bail!("Illegal region units command: {}", v),
                };
                i += 2;
            }
            "open" | "move" | "rotate" => {
                bail!(
                    "region keyword '{}' is not yet implemented in lmp-rs",
                    args[i]
                )
            }
            w => bail!("Illegal region command: unknown keyword {}", w),
        }
    }
    let sc = if lattice_units { ctx.lattice } else { [1.0; 3] };
    let a = &args[1..];
    let shape = match style {
        "block" => {
            let mut lo = [0.0; 3];
            let mut hi = [0.0; 3];
            for d in 0..3 {
                lo[d] = bound(&a[2 * d], d, true, ctx, sc[d])?;
                hi[d] = bound(&a[2 * d + 1], d, false, ctx, sc[d])?;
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
            Shape::Block { lo, hi }
        }
        "sphere" => {
            let c = [
                crate::args::numeric(&a[0])? * sc[0],
                crate::args::numeric(&a[1])? * sc[1],
                crate::args::numeric(&a[2])? * sc[2],
            ];
            let r = crate::args::numeric(&a[3])? * sc[0];
            if r < 0.0 {
                bail!("Illegal region sphere radius: {}", r);
            }
            Shape::Sphere { c, r }
        }
        "cylinder" => {
            let axis = match a[0].as_str() {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => bail!("Illegal region cylinder axis: {}", a[0]),
            };
            let (s1, s2) = match axis {
                0 => (sc[1], sc[2]),
                1 => (sc[0], sc[2]),
                _ => (sc[0], sc[1]),
            };
            let c1 = crate::args::numeric(&a[1])? * s1;
            let c2 = crate::args::numeric(&a[2])? * s2;
            let r = crate::args::numeric(&a[3])? * s1;
            let lo = bound(&a[4], axis, true, ctx, sc[axis])?;
            let hi = bound(&a[5], axis, false, ctx, sc[axis])?;
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            }
        }
        "prism" => {
            let mut lo = [0.0; 3];
            let mut hi = [0.0; 3];
            for d in 0..3 {
                lo[d] = bound(&a[2 * d], d, true, ctx, sc[d])?;
                hi[d] = bound(&a[2 * d + 1], d, false, ctx, sc[d])?;
            }
            // RegPrism: INF is +-1e20 (BIG), a finite number a prism's matrix can invert
            const BIG: f64 = 1.0e20;
            for d in 0..3 {
                for (k, v) in [(2 * d, &mut lo[d]), (2 * d + 1, &mut hi[d])] {
                    match a[k].as_str() {
                        "INF" | "-INF" | "+INF" => *v = if k % 2 == 0 { -BIG } else { BIG },
                        _ => {}
                    }
                }
            }
            let xy = crate::args::numeric(&a[6])? * sc[0];
            let xz = crate::args::numeric(&a[7])? * sc[0];
            let yz = crate::args::numeric(&a[8])? * sc[1];
            if lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2] {
                bail!("Illegal region prism command: lo >= hi in some dimension");
            }
            let inf = |d: usize| lo[d] == -BIG && hi[d] == BIG;
            if (xy != 0.0 && (inf(0) || inf(1)))
                || (xz != 0.0 && (inf(0) || inf(2)))
                || (yz != 0.0 && (inf(1) || inf(2)))
            {
                bail!(
                    "Illegal region prism command: non-zero tilt with a dimension INF on both ends"
                );
            }
            Shape::Prism { lo, hi, xy, xz, yz }
        }
        _ => unreachable!("style checked above"),
    };
    Ok(Region {
        id: id.to_string(),
        style: style.to_string(),
        shape,
        inside,
    })
}
