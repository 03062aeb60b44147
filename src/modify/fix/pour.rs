//! `fix ID group pour N type seed region R [diam one D | range Dlo Dhi | poly N D1 P1 ...]
//! [dens lo hi] [vol fraction Nattempt] [rate V] [vel vxlo vxhi vylo vyhi vz | 2d: vxlo vxhi
//! vy] [id max|next] [ignore]` (LAMMPS `FixPour`): inserts spheres into a block or z-cylinder
//! region every `nfreq` steps (the time to fall through the region under fix gravity), at
//! most the region's volume fraction per insertion, each at a random height biased for a
//! uniform stream, rejected when it overlaps an atom near the region or one inserted before
//! it; its velocity is the one it would have after falling from the top of the region.
//! Random numbers (LAMMPS RanPark, one stream for every rank) are drawn in LAMMPS's order.
//! Insertions happen in pre_exchange on the steps the fix forces a neighbor rebuild.
//! Molecule insertion (`mol`, `molfrac`, `rigid`, `shake`) is an error.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, PRE_EXCHANGE};
use crate::random::RanPark;
use crate::region::Shape;
use crate::{args, bail, err};

#[derive(Clone, Copy, PartialEq)]
enum Geometry {
    Block {
        xlo: f64,
        xhi: f64,
        ylo: f64,
        yhi: f64,
    },
    Cylinder {
        xc: f64,
        yc: f64,
        rc: f64,
    },
}

#[derive(Clone, PartialEq)]
enum Diam {
    One(f64),
    Range(f64, f64),
    Poly(Vec<(f64, f64)>),
}

pub struct Pour {
    base: FixBase,
    ninsert: i64,
    ntype: usize,
    geom: Geometry,
    /// z (3d) or y (2d) bounds of the region.
    lo: f64,
    hi: f64,
    diam: Diam,
    radius_max: f64,
    density: (f64, f64),
    volfrac: f64,
    maxattempt: i64,
    rate: f64,
    vx: (f64, f64),
    vy: (f64, f64),
    vy2d: f64,
    vz: f64,
    idnext: bool,
    random: RanPark,
    grav: f64,
    nfreq: i64,
    nper: i64,
    nfirst: i64,
    next_reneighbor: i64,
    ninserted: i64,
    maxtag_all: i64,
    printed: bool,
}

impl Pour {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if !lmp.atom.has_attr("radius") {
            bail!("Fix pour requires atom attributes radius, rmass");
        }
        if a.len() < 3 {
            bail!("Illegal fix pour command: missing argument(s)");
        }
        let ninsert = args::inumeric(&a[0])?;
        let ntype = args::inumeric(&a[1])?;
        let seed = args::inumeric(&a[2])?;
        if seed <= 0 {
            bail!("Illegal fix pour command");
        }
        let mut region = None;
        let mut diam = Diam::One(0.5);
        let mut radius_max = 0.5;
        let mut density = (1.0, 1.0);
        let mut volfrac = 0.25;
        let mut maxattempt = 50;
        let mut rate = 0.0;
        let (mut vx, mut vy, mut vy2d, mut vz) = ((0.0, 0.0), (0.0, 0.0), 0.0, 0.0);
        let mut idnext = false;
        let dim3 = lmp.domain.dimension == 3;
        let mut i = 3;
        while i < a.len() {
            let need = |n: usize| -> Result<()> {
                if i + n >= a.len() {
                    bail!("Illegal fix pour {} command: missing argument(s)", a[i]);
                }
                Ok(())
            };
            match a[i].as_str() {
                "region" => {
                    need(1)?;
                    match lmp.find_region(&a[i + 1]) {
                        None => bail!("Fix pour region {} does not exist", a[i + 1]),
                        Some(r) if !r.bboxflag() => bail!(
                            "Fix pour region {} does not support a bounding box",
                            a[i + 1]
                        ),
                        Some(_) => {}
                    }
                    region = Some(a[i + 1].clone());
                    i += 2;
                }
                "diam" => {
                    need(2)?;
                    match a[i + 1].as_str() {
                        "one" => {
                            let r = 0.5 * args::numeric(&a[i + 2])?;
                            diam = Diam::One(r);
                            radius_max = r;
                            i += 3;
                        }
                        "range" => {
                            need(3)?;
                            let lo = 0.5 * args::numeric(&a[i + 2])?;
                            let hi = 0.5 * args::numeric(&a[i + 3])?;
                            diam = Diam::Range(lo, hi);
                            radius_max = hi;
                            i += 4;
                        }
                        "poly" => {
                            let n = args::inumeric(&a[i + 2])?;
                            if n <= 0 {
                                bail!("Illegal fix pour command");
                            }
                            let n = n as usize;
                            if i + 3 + 2 * n > a.len() {
                                bail!("Illegal fix pour diam poly command: missing argument(s)");
                            }
                            let mut p = vec![];
                            radius_max = 0.0;
                            for k in 0..n {
                                let r = 0.5 * args::numeric(&a[i + 3 + 2 * k])?;
                                let f = args::numeric(&a[i + 4 + 2 * k])?;
                                if r <= 0.0 || f < 0.0 {
                                    bail!("Illegal fix pour command");
                                }
                                radius_max = f64::max(radius_max, r);
                                p.push((r, f));
                            }
                            let sum: f64 = p.iter().map(|x| x.1).sum();
                            if (sum - 1.0).abs() > 1.0e-6 {
                                bail!("Fix pour polydisperse fractions do not sum to 1.0");
                            }
                            diam = Diam::Poly(p);
                            i += 3 + 2 * n;
                        }
                        w => bail!("Illegal fix pour diam style {}", w),
                    }
                }
                "dens" => {
                    need(2)?;
                    density = (args::numeric(&a[i + 1])?, args::numeric(&a[i + 2])?);
                    i += 3;
                }
                "vol" => {
                    need(2)?;
                    volfrac = args::numeric(&a[i + 1])?;
                    maxattempt = args::inumeric(&a[i + 2])?;
                    i += 3;
                }
                "rate" => {
                    need(1)?;
                    rate = args::numeric(&a[i + 1])?;
                    i += 2;
                }
                "vel" => {
                    if dim3 {
                        need(5)?;
                        vx = (args::numeric(&a[i + 1])?, args::numeric(&a[i + 2])?);
                        vy = (args::numeric(&a[i + 3])?, args::numeric(&a[i + 4])?);
                        vz = args::numeric(&a[i + 5])?;
                        i += 6;
                    } else {
                        need(3)?;
                        vx = (args::numeric(&a[i + 1])?, args::numeric(&a[i + 2])?);
                        vy2d = args::numeric(&a[i + 3])?;
                        i += 4;
                    }
                }
                "id" => {
                    need(1)?;
                    idnext = match a[i + 1].as_str() {
                        "max" => false,
                        "next" => true,
                        w => bail!("Illegal fix pour id argument {}", w),
                    };
                    i += 2;
                }
                // only line and triangle particles are ignored; atom_style sphere has none
                "ignore" => i += 1,
                w @ ("mol" | "molfrac" | "rigid" | "shake") => {
                    bail!("fix pour {} is not yet implemented in lmp-rs", w)
                }
                w => bail!("Illegal fix pour command argument: {}", w),
            }
        }
        if ntype <= 0 || ntype as usize > lmp.atom.ntypes {
            bail!("Invalid atom type in fix pour command");
        }
        let Some(rid) = region else {
            bail!("Must specify a region in fix pour");
        };
        let reg = lmp.find_region(&rid).expect("checked above");
        let d = &lmp.domain;
        let (geom, lo, hi) = match (&reg.shape, reg.inside) {
            (Shape::Block { lo, hi }, true) => {
                if lo[0] < d.boxlo[0]
                    || hi[0] > d.boxhi[0]
                    || lo[1] < d.boxlo[1]
                    || hi[1] > d.boxhi[1]
                    || lo[2] < d.boxlo[2]
                    || hi[2] > d.boxhi[2]
                {
                    bail!("Insertion region extends outside simulation box");
                }
                let g = Geometry::Block {
                    xlo: lo[0],
                    xhi: hi[0],
                    ylo: lo[1],
                    yhi: hi[1],
                };
                if dim3 {
                    (g, lo[2], hi[2])
                } else {
                    (g, lo[1], hi[1])
                }
            }
            (
                Shape::Cylinder {
                    axis,
                    c1,
                    c2,
                    r,
                    lo,
                    hi,
                },
                true,
            ) => {
                if *axis != 2 {
                    bail!("Must use a z-axis cylinder region with fix pour");
                }
                if !dim3 {
                    bail!("Must use a block region with fix pour for 2d simulations");
                }
                if c1 - r < d.boxlo[0]
                    || c1 + r > d.boxhi[0]
                    || c2 - r < d.boxlo[1]
                    || c2 + r > d.boxhi[1]
                    || *lo < d.boxlo[2]
                    || *hi > d.boxhi[2]
                {
                    bail!("Insertion region extends outside simulation box");
                }
                (
                    Geometry::Cylinder {
                        xc: *c1,
                        yc: *c2,
                        rc: *r,
                    },
                    *lo,
                    *hi,
                )
            }
            _ => bail!("Must use a block or cylinder region with fix pour"),
        };
        let mut random = RanPark::new(seed as i32).map_err(|e| err!("{}", e))?;
        // LAMMPS warms the generator up with 30 draws (consecutive seeds would otherwise
        // give correlated first particles)
        for _ in 0..30 {
            random.uniform();
        }
        let next = lmp.update.ntimestep + 1;
        lmp.neighbor.forced.push(next);
        let maxtag_all = if idnext { lmp.atom.max_tag() } else { 0 };
        Ok(Pour {
            base,
            ninsert,
            ntype: ntype as usize,
            geom,
            lo,
            hi,
            diam,
            radius_max,
            density,
            volfrac,
            maxattempt,
            rate,
            vx,
            vy,
            vy2d,
            vz,
            idnext,
            random,
            grav: 0.0,
            nfreq: 0,
            nper: 0,
            nfirst: next,
            next_reneighbor: next,
            ninserted: 0,
            maxtag_all,
            printed: false,
        })
    }

    fn radius_sample(&mut self) -> f64 {
        match &self.diam {
            Diam::One(r) => *r,
            Diam::Range(lo, hi) => lo + self.random.uniform() * (hi - lo),
            Diam::Poly(p) => {
                let value = self.random.uniform();
                let mut i = 0;
                let mut sum = 0.0;
                while sum < value && i < p.len() {
                    sum += p[i].1;
                    i += 1;
                }
                p[i.max(1) - 1].0
            }
        }
    }

    fn xyz_random(&mut self, h: f64, dim3: bool) -> [f64; 3] {
        match self.geom {
            Geometry::Block { xlo, xhi, ylo, yhi } => {
                if dim3 {
                    let x = xlo + self.random.uniform() * (xhi - xlo);
                    let y = ylo + self.random.uniform() * (yhi - ylo);
                    [x, y, h]
                } else {
                    [xlo + self.random.uniform() * (xhi - xlo), h, 0.0]
                }
            }
            Geometry::Cylinder { xc, yc, rc } => {
                let (r1, r2) = loop {
                    let r1 = self.random.uniform() - 0.5;
                    let r2 = self.random.uniform() - 0.5;
                    if r1 * r1 + r2 * r2 < 0.25 {
                        break (r1, r2);
                    }
                };
                [xc + 2.0 * r1 * rc, yc + 2.0 * r2 * rc, h]
            }
        }
    }

    /// Atom i could touch a sphere inserted this step (LAMMPS `overlap`/`outside`, periodic
    /// images considered).
    fn overlap(&self, lmp: &Lammps, i: usize, lo_c: f64, hi_c: f64) -> bool {
        let d = &lmp.domain;
        let outside = |dim: usize, v: f64, lo: f64, hi: f64| -> bool {
            if d.periodic[dim] {
                let (blo, bhi) = (d.boxlo[dim], d.boxhi[dim]);
                if lo < blo && hi > bhi {
                    return false;
                } else if lo < blo {
                    if v > hi && v < lo + d.prd[dim] {
                        return true;
                    }
                } else if hi > bhi {
                    if v > hi - d.prd[dim] && v < lo {
                        return true;
                    }
                } else if v < lo || v > hi {
                    return true;
                }
            }
            v < lo || v > hi
        };
        let delta = lmp.atom.radius[i] + self.radius_max;
        let x = lmp.atom.x[i];
        if d.dimension == 3 {
            match self.geom {
                Geometry::Block { xlo, xhi, ylo, yhi } => {
                    if outside(0, x[0], xlo - delta, xhi + delta)
                        || outside(1, x[1], ylo - delta, yhi + delta)
                        || outside(2, x[2], lo_c - delta, hi_c + delta)
                    {
                        return false;
                    }
                }
                Geometry::Cylinder { xc, yc, rc } => {
                    let mut del = [x[0] - xc, x[1] - yc, 0.0];
                    d.minimum_image(&mut del);
                    let rsq = del[0] * del[0] + del[1] * del[1];
                    let r = rc + delta;
                    if rsq > r * r || outside(2, x[2], lo_c - delta, hi_c + delta) {
                        return false;
                    }
                }
            }
        } else if let Geometry::Block { xlo, xhi, .. } = self.geom {
            if outside(0, x[0], xlo - delta, xhi + delta)
                || outside(1, x[1], lo_c - delta, hi_c + delta)
            {
                return false;
            }
        }
        true
    }
}

impl Fix for Pour {
    /// LAMMPS `extract("radius", itype)`: the largest radius this fix inserts, for its type.
    fn extract_radius(&self, itype: usize) -> f64 {
        if itype == self.ntype {
            self.radius_max
        } else {
            0.0
        }
    }
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        PRE_EXCHANGE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn time_depend(&self) -> bool {
        true
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        if lmp.domain.triclinic {
            bail!("Cannot use fix pour with triclinic box");
        }
        // this fix is borrowed while its init runs: the others are the candidates
        let gravs: Vec<_> = lmp
            .modify
            .fixes
            .iter()
            .filter(|f| f.try_borrow().is_ok_and(|b| b.base().style == "gravity"))
            .cloned()
            .collect();
        if gravs.len() != 1 {
            bail!("There must be exactly one fix gravity defined for fix pour");
        }
        let gf = gravs[0].clone();
        let (mag, dir) = {
            let g = gf.borrow();
            let g = g
                .as_any()
                .downcast_ref::<super::gravity::Gravity>()
                .expect("invariant: a fix of style gravity is a Gravity");
            g.magnitude_direction(lmp)?
        };
        self.grav = -mag * lmp.units.ftm2v;
        let dim3 = lmp.domain.dimension == 3;
        let (v_relative, delta) = if dim3 {
            (self.vz - self.rate, self.hi - self.lo)
        } else {
            (self.vy2d - self.rate, self.hi - self.lo)
        };
        let g = self.grav;
        let t = (-v_relative - (v_relative * v_relative - 2.0 * g * delta).sqrt()) / g;
        self.nfreq = (t / lmp.update.dt + 0.5) as i64;
        let pi = std::f64::consts::PI;
        let (volume, volume_one) = if dim3 {
            let volume = match self.geom {
                Geometry::Block { xlo, xhi, ylo, yhi } => {
                    (xhi - xlo) * (yhi - ylo) * (self.hi - self.lo)
                }
                Geometry::Cylinder { rc, .. } => pi * rc * rc * (self.hi - self.lo),
            };
            let one = match &self.diam {
                Diam::Poly(p) => p
                    .iter()
                    .fold(0.0, |s, (r, f)| s + (4.0 / 3.0 * pi * r * r * r) * f),
                _ => {
                    let r = self.radius_max;
                    4.0 / 3.0 * pi * r * r * r
                }
            };
            (volume, one)
        } else {
            let Geometry::Block { xlo, xhi, .. } = self.geom else {
                unreachable!("2d pour regions are blocks");
            };
            let volume = (xhi - xlo) * (self.hi - self.lo);
            let one = match &self.diam {
                Diam::Poly(p) => p.iter().fold(0.0, |s, (r, f)| s + (pi * r * r) * f),
                _ => pi * self.radius_max * self.radius_max,
            };
            (volume, one)
        };
        self.nper = (self.volfrac * volume / volume_one) as i64;
        if self.nper <= 0 {
            bail!("Fix pour insertion count per timestep is 0");
        }
        // LAMMPS checks the direction after the count
        const EPSILON: f64 = 0.001;
        if lmp.domain.dimension == 3 {
            if dir[0].abs() > EPSILON || dir[1].abs() > EPSILON || (dir[2] + 1.0).abs() > EPSILON {
                bail!("Gravity must point in -z to use with fix pour in 3d");
            }
        } else if dir[0].abs() > EPSILON || (dir[1] + 1.0).abs() > EPSILON || dir[2].abs() > EPSILON
        {
            bail!("Gravity must point in -y to use with fix pour in 2d");
        }
        // LAMMPS prints the schedule at the first init only
        if !self.printed {
            self.printed = true;
            let nfinal = lmp.update.ntimestep + 1 + (self.ninsert - 1) / self.nper * self.nfreq;
            lmp.console.println(&format!(
                "Particle insertion: {} every {} steps, {} by step {}",
                self.nper, self.nfreq, self.ninsert, nfinal
            ));
        }
        Ok(())
    }
    fn pre_exchange(&mut self, lmp: &mut Lammps) -> Result<()> {
        let ts = lmp.update.ntimestep;
        if self.next_reneighbor != ts {
            return Ok(());
        }
        if !self.idnext {
            self.maxtag_all = lmp.atom.max_tag();
        }
        let mut nnew = self.nper;
        if self.ninserted + nnew > self.ninsert {
            nnew = self.ninsert - self.ninserted;
        }
        let dim3 = lmp.domain.dimension == 3;
        let shift = (ts - self.nfirst) as f64 * lmp.update.dt * self.rate;
        let lo_c = self.lo + shift;
        let hi_c = self.hi + shift;
        let mut xnear: Vec<[f64; 4]> = vec![];
        for i in 0..lmp.atom.nlocal() {
            if self.overlap(lmp, i, lo_c, hi_c) {
                let x = lmp.atom.x[i];
                xnear.push([x[0], x[1], x[2], lmp.atom.radius[i]]);
            }
        }
        let nprevious = xnear.len() as i64;
        let ntotal = nprevious + nnew;
        let maxiter = nnew * self.maxattempt;
        let mut attempt = 0;
        let groupbit = self.base.groupbit;
        while (xnear.len() as i64) < ntotal {
            let rn = self.random.uniform();
            let h = hi_c - rn * rn * (hi_c - lo_c);
            let radtmp = self.radius_sample();
            let mut success = None;
            while attempt < maxiter {
                attempt += 1;
                let coord = self.xyz_random(h, dim3);
                let hit = xnear.iter().any(|xn| {
                    let mut del = [coord[0] - xn[0], coord[1] - xn[1], coord[2] - xn[2]];
                    lmp.domain.minimum_image(&mut del);
                    let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                    let radsum = radtmp + xn[3];
                    rsq <= radsum * radsum
                });
                if !hit {
                    success = Some(coord);
                    break;
                }
            }
            let Some(coord) = success else {
                break;
            };
            xnear.push([coord[0], coord[1], coord[2], radtmp]);
            let g = self.grav;
            let vnew = if dim3 {
                let vx = self.vx.0 + self.random.uniform() * (self.vx.1 - self.vx.0);
                let vy = self.vy.0 + self.random.uniform() * (self.vy.1 - self.vy.0);
                [
                    vx,
                    vy,
                    -(self.vz * self.vz + 2.0 * g * (coord[2] - hi_c)).sqrt(),
                ]
            } else {
                let vx = self.vx.0 + self.random.uniform() * (self.vx.1 - self.vx.0);
                [
                    vx,
                    -(self.vy2d * self.vy2d + 2.0 * g * (coord[1] - hi_c)).sqrt(),
                    0.0,
                ]
            };
            let denstmp =
                self.density.0 + self.random.uniform() * (self.density.1 - self.density.0);
            // the sub-box test of one rank: inside the box, or above its top
            let d = &lmp.domain;
            let inbox = |k: usize| coord[k] >= d.boxlo[k] && coord[k] < d.boxhi[k];
            let flag = (inbox(0) && inbox(1) && inbox(2))
                || (dim3 && coord[2] >= d.boxhi[2] && inbox(0) && inbox(1))
                || (!dim3 && coord[1] >= d.boxhi[1] && inbox(0));
            if flag {
                let a = &mut lmp.atom;
                let tag = self.maxtag_all + 1;
                a.add(tag, self.ntype, coord, [0, 0, 0]);
                let n = a.nlocal() - 1;
                a.mask[n] = 1 | groupbit;
                a.v[n] = vnew;
                a.radius[n] = radtmp;
                a.rmass[n] = 4.0 * std::f64::consts::PI / 3.0 * radtmp * radtmp * radtmp * denstmp;
            }
            self.maxtag_all += 1;
        }
        let ninserted_atoms = xnear.len() as i64 - nprevious;
        self.ninserted += ninserted_atoms;
        if ninserted_atoms < nnew {
            crate::warning!(lmp.console, "Fewer insertions than requested");
        }
        if ninserted_atoms > 0 {
            lmp.atom.natoms_total += ninserted_atoms as u64;
            lmp.atom.masks_changed();
        }
        let old = self.next_reneighbor;
        lmp.neighbor.forced.retain(|&s| s != old);
        if self.ninserted < self.ninsert {
            self.next_reneighbor += self.nfreq;
            lmp.neighbor.forced.push(self.next_reneighbor);
        } else {
            self.next_reneighbor = 0;
        }
        Ok(())
    }
}
