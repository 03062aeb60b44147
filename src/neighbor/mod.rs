//! Neighbor lists for finite-size (granular) pair styles, and their rebuild decisions.
//!
//! Room: decides when to rebuild (`every`/`delay`/`check`/`once`, the skin/2 trigger of
//! LAMMPS `Neighbor::decide`), finds every pair whose centres are within ri + rj + skin
//! (and within the master cutoff fixed at run setup, as LAMMPS's bins/stencils are), applies
//! exclusions, and carries per-pair contact history across rebuilds by atom tags.
//!
//! Algorithm (ours, not LAMMPS's): periodic images are explicit ghost entries (owner index plus
//! an integer image shift); owned atoms and ghosts are binned on one grid of edge >= the master
//! cutoff and each owned atom searches the 27 surrounding bins. Each physical pair is stored once
//! with i < j in local order (a self-image pair keeps the positive shift). `bin`, `nsq` and
//! `multi` all use this search; `multi` collections are accepted and validated.
use std::collections::HashMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NeighStyle {
    Bin,
    Nsq,
    Multi,
}

/// One pair in the list. The partner's position is `x[j] + shift * prd`.
#[derive(Debug, Clone, Copy)]
pub struct NeighPair {
    pub i: u32,
    pub j: u32,
    pub shift: [i8; 3],
}

#[derive(Debug, Clone, Default)]
pub struct NeighList {
    pub pairs: Vec<NeighPair>,
    /// `hsize` history values per pair (zero when not touching).
    pub history: Vec<f64>,
    pub touch: Vec<bool>,
    pub hsize: usize,
    /// (tag_i, tag_j) of each pair, to carry history across the next rebuild.
    pub tags: Vec<(i64, i64)>,
}

#[derive(Debug, Clone)]
pub struct Neighbor {
    pub skin: f64,
    pub style: NeighStyle,
    pub every: i64,
    pub delay: i64,
    pub check: bool,
    pub once: bool,
    pub one: i64,
    pub page: i64,
    pub binsize_user: f64,
    /// Symmetric type-pair exclusions (1-based types).
    pub ex_types: Vec<(usize, usize)>,
    pub ex_groups: Vec<(u32, u32)>,
    /// `collection/type` lists or `collection/interval` bounds (accepted; see module doc).
    pub collection_types: Option<Vec<Vec<usize>>>,
    pub collection_interval: Option<Vec<f64>>,
    // ---- state ----
    pub cutneighmax: f64,
    pub ago: i64,
    pub ncalls: i64,
    pub ndanger: i64,
    pub lastcall: i64,
    pub xhold: Vec<[f64; 3]>,
    pub list: NeighList,
    /// Boundary crossing check needs positions at the last build.
    pub last_setup_cut: f64,
}

impl Default for Neighbor {
    fn default() -> Self {
        Neighbor {
            skin: 0.3,
            style: NeighStyle::Bin,
            every: 1,
            delay: 0,
            check: true,
            once: false,
            one: 2000,
            page: 100000,
            binsize_user: 0.0,
            ex_types: vec![],
            ex_groups: vec![],
            collection_types: None,
            collection_interval: None,
            cutneighmax: 0.0,
            ago: -1,
            ncalls: 0,
            ndanger: 0,
            lastcall: -1,
            xhold: vec![],
            list: NeighList::default(),
            last_setup_cut: 0.0,
        }
    }
}

/// What the list build needs to know about atoms and box.
pub struct BuildInput<'a> {
    pub x: &'a [[f64; 3]],
    pub radius: &'a [f64],
    pub type_: &'a [usize],
    pub mask: &'a [u32],
    pub tag: &'a [i64],
    pub boxlo: [f64; 3],
    pub boxhi: [f64; 3],
    pub prd: [f64; 3],
    pub periodic: [bool; 3],
}

impl Neighbor {
    /// LAMMPS `Neighbor::decide`: is a rebuild due on this step?
    pub fn decide(&mut self, x: &[[f64; 3]]) -> bool {
        self.ago += 1;
        if self.ago >= self.delay && self.ago % self.every == 0 {
            if self.once {
                return false;
            }
            if !self.check {
                return true;
            }
            if self.check_distance(x) {
                if self.ago == self.delay.max(self.every) {
                    self.ndanger += 1;
                }
                return true;
            }
            false
        } else {
            false
        }
    }

    fn check_distance(&self, x: &[[f64; 3]]) -> bool {
        let triggersq = 0.25 * self.skin * self.skin;
        if x.len() != self.xhold.len() {
            return true;
        }
        for (a, b) in x.iter().zip(self.xhold.iter()) {
            let dx = a[0] - b[0];
            let dy = a[1] - b[1];
            let dz = a[2] - b[2];
            let rsq = dx * dx + dy * dy + dz * dz;
            if rsq > triggersq {
                return true;
            }
        }
        false
    }

    pub fn excluded(&self, ti: usize, tj: usize, mi: u32, mj: u32) -> bool {
        for &(a, b) in &self.ex_types {
            if (ti == a && tj == b) || (ti == b && tj == a) {
                return true;
            }
        }
        for &(g1, g2) in &self.ex_groups {
            if (mi & g1 != 0 && mj & g2 != 0) || (mi & g2 != 0 && mj & g1 != 0) {
                return true;
            }
        }
        false
    }

    /// Build the list. `hsize` history values per pair; `transfer` gives the factor applied to
    /// each history value when a pair's orientation is reversed relative to the saved one.
    pub fn build(&mut self, inp: &BuildInput, hsize: usize, transfer: &[f64]) {
        // Save the history of touching pairs, keyed by (tag_i, tag_j).
        let mut saved: HashMap<(i64, i64), usize> = HashMap::new();
        let old = std::mem::take(&mut self.list);
        if old.hsize == hsize && hsize > 0 {
            for k in 0..old.pairs.len() {
                if old.touch[k] {
                    saved.insert(old.tags[k], k);
                }
            }
        }
        let pairs = self.find_pairs(inp);
        let n = pairs.len();
        let mut list = NeighList {
            pairs,
            history: vec![0.0; n * hsize],
            touch: vec![false; n],
            hsize,
            tags: Vec::with_capacity(n),
        };
        for (k, p) in list.pairs.iter().enumerate() {
            let (i, j) = (p.i as usize, p.j as usize);
            let ti = inp.tag[i];
            let tj = inp.tag[j];
            list.tags.push((ti, tj));
            if hsize == 0 {
                continue;
            }
            if let Some(&ko) = saved.get(&(ti, tj)) {
                list.history[k * hsize..(k + 1) * hsize]
                    .copy_from_slice(&old.history[ko * hsize..(ko + 1) * hsize]);
                list.touch[k] = true;
            } else if let Some(&ko) = saved.get(&(tj, ti)) {
                for m in 0..hsize {
                    list.history[k * hsize + m] = old.history[ko * hsize + m] * transfer[m];
                }
                list.touch[k] = true;
            }
        }
        self.list = list;
        self.xhold = inp.x.to_vec();
        self.ago = 0;
        self.ncalls += 1;
    }

    fn find_pairs(&self, inp: &BuildInput) -> Vec<NeighPair> {
        let n = inp.x.len();
        let mut out = Vec::new();
        if n == 0 {
            return out;
        }
        let cut = self.cutneighmax.max(1e-300);
        let skin = self.skin;
        // Ghost images: owned atoms within `cut` of a periodic face, shifted by one period.
        // (Several periods are added if the cutoff exceeds the box length.)
        let mut nimg = [0i32; 3];
        for d in 0..3 {
            if inp.periodic[d] {
                nimg[d] = (cut / inp.prd[d]).ceil() as i32;
            }
        }
        // Entries: (atom index, shift, position).
        let mut ent: Vec<(u32, [i8; 3], [f64; 3])> = Vec::with_capacity(n);
        for i in 0..n {
            ent.push((i as u32, [0; 3], inp.x[i]));
        }
        for sx in -nimg[0]..=nimg[0] {
            for sy in -nimg[1]..=nimg[1] {
                for sz in -nimg[2]..=nimg[2] {
                    if sx == 0 && sy == 0 && sz == 0 {
                        continue;
                    }
                    let s = [sx, sy, sz];
                    for i in 0..n {
                        let mut p = inp.x[i];
                        let mut keep = true;
                        for d in 0..3 {
                            if s[d] != 0 {
                                p[d] += s[d] as f64 * inp.prd[d];
                                if p[d] < inp.boxlo[d] - cut || p[d] >= inp.boxhi[d] + cut {
                                    keep = false;
                                    break;
                                }
                            }
                        }
                        if keep {
                            ent.push((i as u32, [sx as i8, sy as i8, sz as i8], p));
                        }
                    }
                }
            }
        }
        let cutsq = cut * cut;
        let test = |i: usize, e: &(u32, [i8; 3], [f64; 3]), out: &mut Vec<NeighPair>| {
            let j = e.0 as usize;
            let s = e.1;
            if j < i || (j == i && !shift_positive(s)) {
                return;
            }
            if self.excluded(inp.type_[i], inp.type_[j], inp.mask[i], inp.mask[j]) {
                return;
            }
            let xi = inp.x[i];
            let dx = xi[0] - e.2[0];
            let dy = xi[1] - e.2[1];
            let dz = xi[2] - e.2[2];
            let rsq = dx * dx + dy * dy + dz * dz;
            let radsum = inp.radius[i] + inp.radius[j] + skin;
            if rsq <= radsum * radsum && rsq <= cutsq {
                out.push(NeighPair {
                    i: i as u32,
                    j: j as u32,
                    shift: s,
                });
            }
        };
        if self.style == NeighStyle::Nsq || ent.len() < 64 {
            for i in 0..n {
                for e in &ent {
                    test(i, e, &mut out);
                }
            }
            return out;
        }
        // Bin all entries on a grid of edge >= cut.
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for e in &ent {
            for d in 0..3 {
                lo[d] = lo[d].min(e.2[d]);
                hi[d] = hi[d].max(e.2[d]);
            }
        }
        let mut nb = [1usize; 3];
        let mut inv = [0.0; 3];
        for d in 0..3 {
            let len = hi[d] - lo[d];
            let k = (len / cut).floor();
            nb[d] = if k.is_finite() && k >= 1.0 {
                (k as usize).min(1024)
            } else {
                1
            };
            inv[d] = if len > 0.0 { nb[d] as f64 / len } else { 0.0 };
        }
        // Keep the grid no larger than a few bins per entry (sparse systems).
        while nb[0] * nb[1] * nb[2] > 8 * ent.len() + 64 {
            let d = (0..3).max_by_key(|&d| nb[d]).expect("three dims");
            nb[d] = (nb[d] / 2).max(1);
            let len = hi[d] - lo[d];
            inv[d] = if len > 0.0 { nb[d] as f64 / len } else { 0.0 };
        }
        let bin_of = |p: &[f64; 3]| -> [usize; 3] {
            let mut c = [0usize; 3];
            for d in 0..3 {
                let v = ((p[d] - lo[d]) * inv[d]) as isize;
                c[d] = v.clamp(0, nb[d] as isize - 1) as usize;
            }
            c
        };
        let nbins = nb[0] * nb[1] * nb[2];
        let mut head = vec![usize::MAX; nbins];
        let mut next = vec![usize::MAX; ent.len()];
        // Insert in reverse so each bin's chain is in increasing entry order.
        for k in (0..ent.len()).rev() {
            let c = bin_of(&ent[k].2);
            let b = (c[2] * nb[1] + c[1]) * nb[0] + c[0];
            next[k] = head[b];
            head[b] = k;
        }
        for i in 0..n {
            let c = bin_of(&inp.x[i]);
            for oz in -1i64..=1 {
                let z = c[2] as i64 + oz;
                if z < 0 || z >= nb[2] as i64 {
                    continue;
                }
                for oy in -1i64..=1 {
                    let y = c[1] as i64 + oy;
                    if y < 0 || y >= nb[1] as i64 {
                        continue;
                    }
                    for ox in -1i64..=1 {
                        let x = c[0] as i64 + ox;
                        if x < 0 || x >= nb[0] as i64 {
                            continue;
                        }
                        let b = ((z as usize) * nb[1] + y as usize) * nb[0] + x as usize;
                        let mut k = head[b];
                        while k != usize::MAX {
                            test(i, &ent[k], &mut out);
                            k = next[k];
                        }
                    }
                }
            }
        }
        out
    }
}

fn shift_positive(s: [i8; 3]) -> bool {
    (s[2], s[1], s[0]) > (0, 0, 0)
}
