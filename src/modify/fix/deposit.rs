//! `fix ID group deposit N type M seed region R [keyword value ...]` (LAMMPS `FixDeposit`,
//! atom mode): one atom of the type is inserted every M steps (the first at the step after
//! the fix is defined), N in all, at a random point of the region's bounding box that lies
//! in the region (or a gaussian point, `gaussian xmid ymid zmid sigma`), raised by
//! `rate`·time, placed `global lo hi` above the highest atom or `local lo hi delta` above
//! the highest atom within a lateral distance, rejected when closer than `near` to an atom
//! (`attempt` tries per insertion), with a uniform random velocity in the `vx`/`vy`/`vz`
//! ranges, aimed at `target` if given. IDs: `id max` (the largest current ID + 1, default)
//! or `id next`. Distances and velocities are in lattice units unless `units box`. New atoms
//! have LAMMPS's create_atom defaults (diameter 1, density 1). Random numbers come from one
//! RanPark stream in LAMMPS's order (30 warm-up draws). Scalar = insertions so far.
//! Not implemented (errors): `mol`, `molfrac`, `rigid`, `shake`, `orient`, `var`/`set`;
//! the fix's state is not written to restart files.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, PRE_EXCHANGE};
use crate::random::RanPark;
use crate::{args, bail, err};

enum Dist {
    Uniform,
    Gaussian { mid: [f64; 3], sigma: f64 },
}

pub struct Deposit {
    base: FixBase,
    ninsert: i64,
    ntype: usize,
    nfreq: i64,
    region: String,
    lo_ext: [f64; 3],
    hi_ext: [f64; 3],
    idnext: bool,
    /// 0 none, 1 global, 2 local
    height: u8,
    lo: f64,
    hi: f64,
    deltasq: f64,
    nearsq: f64,
    maxattempt: i64,
    rate: Option<f64>,
    v: [[f64; 2]; 3],
    dist: Dist,
    target: Option<[f64; 3]>,
    random: RanPark,
    nfirst: i64,
    next_reneighbor: i64,
    ninserted: i64,
    maxtag_all: i64,
    warnflag: bool,
}

impl Deposit {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 4 {
            bail!("Illegal fix deposit command");
        }
        let ninsert = args::inumeric(&a[0])?;
        let ntype = args::inumeric(&a[1])?;
        let nfreq = args::inumeric(&a[2])?;
        let seed = args::inumeric(&a[3])?;
        if seed <= 0 {
            bail!("Illegal fix deposit command");
        }
        let mut region: Option<String> = None;
        let mut idnext = false;
        let (mut height, mut lo, mut hi, mut deltasq, mut nearsq) = (0u8, 0.0, 0.0, 0.0, 0.0);
        let mut maxattempt = 10;
        let mut rate = None;
        let mut v = [[0.0; 2]; 3];
        let mut dist = Dist::Uniform;
        let mut target = None;
        let mut scale = true;
        let mut i = 4;
        let illegal = || err!("Illegal fix deposit command");
        while i < a.len() {
            let need = |n: usize| -> Result<()> {
                if i + n > a.len() {
                    Err(illegal())
                } else {
                    Ok(())
                }
            };
            let f = |k: usize| args::numeric(&a[i + k]);
            match a[i].as_str() {
                "region" => {
                    need(2)?;
                    let id = &a[i + 1];
                    if !lmp.regions.iter().any(|r| &r.id == id) {
                        bail!("Region ID {} for fix deposit does not exist", id);
                    }
                    region = Some(id.clone());
                    i += 2;
                }
                "id" => {
                    need(2)?;
                    idnext = match a[i + 1].as_str() {
                        "max" => false,
                        "next" => true,
                        _ => return Err(illegal()),
                    };
                    i += 2;
                }
                "global" => {
                    need(3)?;
                    height = 1;
                    lo = f(1)?;
                    hi = f(2)?;
                    i += 3;
                }
                "local" => {
                    need(4)?;
                    height = 2;
                    lo = f(1)?;
                    hi = f(2)?;
                    deltasq = f(3)? * f(3)?;
                    i += 4;
                }
                "near" => {
                    need(2)?;
                    nearsq = f(1)? * f(1)?;
                    i += 2;
                }
                "attempt" => {
                    need(2)?;
                    maxattempt = args::inumeric(&a[i + 1])?;
                    i += 2;
                }
                "rate" => {
                    need(2)?;
                    rate = Some(f(1)?);
                    i += 2;
                }
                "vx" | "vy" | "vz" => {
                    need(3)?;
                    let k = (a[i].as_bytes()[1] - b'x') as usize;
                    v[k] = [f(1)?, f(2)?];
                    i += 3;
                }
                "units" => {
                    need(2)?;
                    scale = match a[i + 1].as_str() {
                        "box" => false,
                        "lattice" => true,
                        _ => return Err(illegal()),
                    };
                    i += 2;
                }
                "gaussian" => {
                    need(5)?;
                    dist = Dist::Gaussian {
                        mid: [f(1)?, f(2)?, f(3)?],
                        sigma: f(4)?,
                    };
                    i += 5;
                }
                "target" => {
                    need(4)?;
                    target = Some([f(1)?, f(2)?, f(3)?]);
                    i += 4;
                }
                "mol" | "molfrac" | "rigid" | "shake" | "orient" | "var" | "set" => {
                    bail!("fix deposit {} is not yet implemented in lmp-rs", a[i])
                }
                _ => return Err(illegal()),
            }
        }
        if ntype <= 0 || ntype as usize > lmp.atom.ntypes {
            bail!("Invalid atom type in fix deposit command");
        }
        let Some(region) = region else {
            bail!("Must specify a region in fix deposit");
        };
        let r = lmp
            .regions
            .iter()
            .find(|r| r.id == region)
            .expect("invariant: the region was found while parsing");
        let Some((lo_ext, hi_ext)) = r.extent() else {
            bail!("Fix deposit region does not support a bounding box");
        };
        let d = &lmp.domain;
        if d.triclinic {
            bail!("fix deposit in a triclinic box is not yet implemented in lmp-rs");
        }
        if (0..3).any(|k| lo_ext[k] < d.boxlo[k] || hi_ext[k] > d.boxhi[k]) {
            bail!("Deposition region extends outside simulation box");
        }
        // distances and velocities in lattice units
        let s = if scale { lmp.lattice.spacing } else { [1.0; 3] };
        let vert = if d.dimension == 2 { s[1] } else { s[2] };
        lo *= vert;
        hi *= vert;
        let rate = rate.map(|r| r * vert);
        deltasq *= s[0] * s[0];
        nearsq *= s[0] * s[0];
        for k in 0..3 {
            v[k][0] *= s[k];
            v[k][1] *= s[k];
        }
        if let Dist::Gaussian { mid, sigma } = &mut dist {
            for k in 0..3 {
                mid[k] *= s[k];
            }
            *sigma *= s[0];
        }
        if let Some(t) = target.as_mut() {
            for k in 0..3 {
                t[k] *= s[k];
            }
        }
        let maxtag_all = if idnext { lmp.atom.max_tag() } else { 0 };
        let mut random = RanPark::new(seed as i32).map_err(|e| err!("{}", e))?;
        for _ in 0..30 {
            random.uniform();
        }
        let next = lmp.update.ntimestep + 1;
        lmp.neighbor.forced.push(next);
        Ok(Deposit {
            base,
            ninsert,
            ntype: ntype as usize,
            nfreq,
            region,
            lo_ext,
            hi_ext,
            idnext,
            height,
            lo,
            hi,
            deltasq,
            nearsq,
            maxattempt,
            rate,
            v,
            dist,
            target,
            random,
            nfirst: next - nfreq,
            next_reneighbor: next,
            ninserted: 0,
            maxtag_all,
            warnflag: true,
        })
    }

    /// Moves the forced neighbor rebuild from the old insertion step to the new one.
    fn reschedule(&mut self, lmp: &mut Lammps, next: i64) {
        let old = self.next_reneighbor;
        lmp.neighbor.forced.retain(|&s| s != old);
        self.next_reneighbor = next;
        if next != 0 {
            lmp.neighbor.forced.push(next);
        }
    }
}

impl Fix for Deposit {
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
    fn extract_radius(&self, itype: usize) -> f64 {
        if itype == self.ntype {
            0.5
        } else {
            0.0
        }
    }
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(self.ninserted as f64))
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.warnflag = true;
        if !lmp.regions.iter().any(|r| r.id == self.region) {
            bail!("Region ID {} for fix deposit does not exist", self.region);
        }
        // finite-size spheres: near below the closest possible approach may overlap
        if lmp.atom.has_attr("radius") {
            let maxrad = lmp.atom.radius.iter().cloned().fold(0.0, f64::max);
            let maxradinsert = 0.5;
            let separation = f64::max(2.0 * maxradinsert, maxrad + maxradinsert);
            if self.nearsq.sqrt() < separation {
                crate::warning!(
                    lmp.console,
                    "Fix deposit near setting < possible overlap separation {}",
                    crate::fmt::shortest(separation)
                );
            }
        }
        Ok(())
    }
    fn setup_pre_exchange(&mut self, lmp: &mut Lammps) -> Result<()> {
        let next = if self.ninserted < self.ninsert {
            let ts = lmp.update.ntimestep;
            self.nfirst + ((ts - self.nfirst) / self.nfreq) * self.nfreq + self.nfreq
        } else {
            0
        };
        self.reschedule(lmp, next);
        Ok(())
    }
    fn pre_exchange(&mut self, lmp: &mut Lammps) -> Result<()> {
        let ts = lmp.update.ntimestep;
        if self.next_reneighbor != ts {
            return Ok(());
        }
        let offset = match self.rate {
            Some(rate) => (ts - self.nfirst) as f64 * lmp.update.dt * rate,
            None => 0.0,
        };
        if !self.idnext {
            self.maxtag_all = lmp.atom.max_tag();
        }
        let dim = lmp.domain.dimension;
        let vdim = if dim == 2 { 1 } else { 2 };
        let region = lmp
            .regions
            .iter()
            .find(|r| r.id == self.region)
            .cloned()
            .ok_or_else(|| err!("Region ID {} for fix deposit does not exist", self.region))?;
        let (lo, hi) = (self.lo_ext, self.hi_ext);
        let mut success = false;
        let mut attempt = 0;
        while attempt < self.maxattempt {
            attempt += 1;
            let mut coord;
            loop {
                coord = match &self.dist {
                    Dist::Uniform => {
                        let x = lo[0] + self.random.uniform() * (hi[0] - lo[0]);
                        let y = lo[1] + self.random.uniform() * (hi[1] - lo[1]);
                        let z = lo[2] + self.random.uniform() * (hi[2] - lo[2]);
                        [x, y, z]
                    }
                    Dist::Gaussian { mid, sigma } => {
                        let x = mid[0] + self.random.gaussian() * sigma;
                        let y = mid[1] + self.random.gaussian() * sigma;
                        let z = mid[2] + self.random.gaussian() * sigma;
                        [x, y, z]
                    }
                };
                if region.contains(&coord) {
                    break;
                }
            }
            coord[vdim] += offset;
            let a = &lmp.atom;
            let d = &lmp.domain;
            if self.height != 0 {
                let mut max = d.boxlo[vdim];
                for i in 0..a.nlocal() {
                    if self.height == 2 {
                        let mut del = [coord[0] - a.x[i][0], coord[1] - a.x[i][1], 0.0];
                        d.minimum_image(&mut del);
                        let rsq = if dim == 2 {
                            del[0] * del[0]
                        } else {
                            del[0] * del[0] + del[1] * del[1]
                        };
                        if rsq > self.deltasq {
                            continue;
                        }
                    }
                    if a.x[i][vdim] > max {
                        max = a.x[i][vdim];
                    }
                }
                coord[vdim] = max + self.lo + self.random.uniform() * (self.hi - self.lo);
            }
            let near = (0..a.nlocal()).any(|i| {
                let mut del = [
                    coord[0] - a.x[i][0],
                    coord[1] - a.x[i][1],
                    coord[2] - a.x[i][2],
                ];
                d.minimum_image(&mut del);
                del[0] * del[0] + del[1] * del[1] + del[2] * del[2] < self.nearsq
            });
            if near {
                continue;
            }
            let mut vnew = [0.0; 3];
            for (vk, range) in vnew.iter_mut().zip(self.v) {
                *vk = range[0] + self.random.uniform() * (range[1] - range[0]);
            }
            if let Some(t) = self.target {
                let vel = (vnew[0] * vnew[0] + vnew[1] * vnew[1] + vnew[2] * vnew[2]).sqrt();
                let del = [t[0] - coord[0], t[1] - coord[1], t[2] - coord[2]];
                let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                if rsq > 0.0 {
                    let rinv = (1.0 / rsq).sqrt();
                    vnew = [
                        del[0] * rinv * vel,
                        del[1] * rinv * vel,
                        del[2] * rinv * vel,
                    ];
                }
            }
            // the one rank owns the box and whatever lies above it in the vertical dimension
            let (blo, bhi) = (d.boxlo, d.boxhi);
            let inside = |k: usize| coord[k] >= blo[k] && coord[k] < bhi[k];
            let owned = (inside(0) && inside(1) && inside(2))
                || (dim == 3 && coord[2] >= bhi[2] && inside(0) && inside(1))
                || (dim == 2 && coord[1] >= bhi[1] && inside(0));
            if owned {
                let groupbit = self.base.groupbit;
                let a = &mut lmp.atom;
                a.add(self.maxtag_all + 1, self.ntype, coord, [0, 0, 0]);
                let n = a.nlocal() - 1;
                a.mask[n] = 1 | groupbit;
                a.v[n] = vnew;
                a.masks_changed();
            }
            success = true;
            break;
        }
        if self.warnflag && !success {
            crate::warning!(
                lmp.console,
                "One or more particle depositions were unsuccessful"
            );
            self.warnflag = false;
        }
        if success {
            lmp.atom.natoms_total += 1;
            self.maxtag_all += 1;
            self.ninserted += 1;
        }
        let next = if self.ninserted < self.ninsert {
            self.next_reneighbor + self.nfreq
        } else {
            0
        };
        self.reschedule(lmp, next);
        Ok(())
    }
}
