//! Neighbor style `multi`: collections, per-collection grids and stencils, and the pair build
//! (LAMMPS `Neighbor::init` multi cutoffs, `Neighbor::build_collection`,
//! `NBinMulti::setup_bins`, `NStencilMulti::set_stencil_properties`/`create`,
//! `NPairMulti<HALF=1, NEWTON, TRI=0, SIZE=1>`).
//!
//! Room: which collection an atom belongs to, the collection-pair cutoffs
//! (`cutcollectionsq`), the ghost cutoff of each collection in comm mode multi, and each
//! owned atom's neighbors in LAMMPS's order: collection by collection (j collection 0, 1,
//! ...), each through its stencil. With newton on a smaller collection searches a larger
//! one with a full stencil in the larger grid, larger ones never search smaller ones, and
//! equal-sized collections use a half stencil with the same home-bin rules as style bin.
use super::bin::{BinGrid, Binned};
use super::npair::{AllAtoms, Built, Exclusion};
use crate::bail;
use crate::error::Result;

/// How atoms are grouped and the cutoff between every two groups.
#[derive(Debug, Clone, Default)]
pub struct Collections {
    pub n: usize,
    /// `cutcollectionsq`, n×n.
    pub cutsq: Vec<f64>,
    /// `collection/interval` upper bounds (LAMMPS `collection2cut`).
    pub bounds: Option<Vec<f64>>,
    /// Membership by atom size (intervals with a finite-size pair style) instead of type.
    by_size: bool,
    type2c: Vec<usize>,
}

impl Collections {
    /// `cutneighsq` is the (ntypes+1)² table of (pair cutoff + skin)²; `finite`: the pair
    /// style has size-based cutoffs (LAMMPS `finitecutflag`, true for granular styles).
    pub fn new(
        types: Option<&Vec<Vec<usize>>>,
        interval: Option<&Vec<f64>>,
        ntypes: usize,
        cutneighsq: &[f64],
        skin: f64,
        finite: bool,
    ) -> Result<Collections> {
        let nt1 = ntypes + 1;
        if cutneighsq.len() != nt1 * nt1 {
            bail!("Neighbor multi needs the pair cutoffs of every type pair (run init first)");
        }
        let mut c = Collections::default();
        let by_type = |c: &mut Collections| {
            let n = c.n;
            c.cutsq = vec![0.0; n * n];
            for i in 1..=ntypes {
                let ic = c.type2c[i];
                for j in 1..=ntypes {
                    let jc = c.type2c[j];
                    let v = cutneighsq[i * nt1 + j];
                    if v > c.cutsq[ic * n + jc] {
                        c.cutsq[ic * n + jc] = v;
                        c.cutsq[jc * n + ic] = v;
                    }
                }
            }
        };
        if let Some(b) = interval {
            c.n = b.len();
            c.bounds = Some(b.clone());
            if finite {
                // radii2cut of non-cohesive granular styles is r_i + r_j
                c.by_size = true;
                let n = c.n;
                c.cutsq = vec![0.0; n * n];
                for i in 0..n {
                    let ri = b[i] * 0.5;
                    for j in 0..n {
                        let rj = b[j] * 0.5;
                        let tmp = (0.0 + (ri + rj)) + skin;
                        c.cutsq[i * n + j] = tmp * tmp;
                    }
                }
            } else {
                c.type2c = vec![0; nt1];
                for t in 1..=ntypes {
                    let cut = cutneighsq[t * nt1 + t].sqrt() - skin;
                    match b.iter().position(|&bound| bound >= cut) {
                        Some(k) => c.type2c[t] = k,
                        None => bail!("Pair cutoff exceeds interval cutoffs for multi"),
                    }
                }
                by_type(&mut c);
            }
        } else {
            c.type2c = vec![0; nt1];
            match types {
                Some(lists) => {
                    c.n = lists.len();
                    for (k, l) in lists.iter().enumerate() {
                        for &t in l {
                            if t < nt1 {
                                c.type2c[t] = k;
                            }
                        }
                    }
                }
                None => {
                    c.n = ntypes;
                    for t in 1..=ntypes {
                        c.type2c[t] = t - 1;
                    }
                }
            }
            by_type(&mut c);
        }
        Ok(c)
    }

    #[inline]
    pub fn cutsq(&self, a: usize, b: usize) -> f64 {
        self.cutsq[a * self.n + b]
    }

    /// LAMMPS `build_collection` for one atom (granular `atom2cut` = diameter).
    pub fn of(&self, radius: f64, type_: usize) -> Result<usize> {
        if self.by_size {
            let cut = radius * 2.0;
            let b = self
                .bounds
                .as_ref()
                .expect("invariant: intervals have bounds");
            match b.iter().position(|&bound| bound >= cut) {
                Some(k) => Ok(k),
                None => bail!("Atom cutoff exceeds interval cutoffs for multi"),
            }
        } else {
            Ok(self.type2c[type_])
        }
    }

    /// Ghost cutoff of each collection in comm mode multi (`CommBrick::setup`): the largest
    /// cutoff to any collection, or with `reduce/multi` to any not larger than itself, and at
    /// least the user's `cutoff/multi` value of the collection.
    pub fn cutghost(&self, reduce: bool, user: Option<&[f64]>) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let mut c: f64 = user.and_then(|u| u.get(i).copied()).unwrap_or(0.0);
                for j in 0..self.n {
                    if reduce && self.cutsq(j, j) > self.cutsq(i, i) {
                        continue;
                    }
                    c = c.max(self.cutsq(i, j).sqrt());
                }
                c
            })
            .collect()
    }

    /// One grid per collection (`NBinMulti::setup_bins`); `binsize_user` applies to the
    /// smallest collection only. `tri`: a triclinic box's bounding box and the bounding box
    /// of its ghost-extended lamda sub-box (`bboxlo, bboxhi, bsublo, bsubhi`), which replace
    /// `boxlo..boxhi` extended by `cutghost`.
    #[allow(clippy::too_many_arguments)]
    pub fn grids(
        &self,
        boxlo: [f64; 3],
        boxhi: [f64; 3],
        cutghost: f64,
        binsize_user: f64,
        dimension: usize,
        tri: Option<[[f64; 3]; 4]>,
    ) -> Result<Vec<BinGrid>> {
        let mut cmin = 0;
        for c in 0..self.n {
            if self.cutsq(c, c) < self.cutsq(cmin, cmin) {
                cmin = c;
            }
        }
        (0..self.n)
            .map(|c| {
                let bs = if c == cmin && binsize_user > 0.0 {
                    binsize_user
                } else {
                    0.5 * self.cutsq(c, c).sqrt()
                };
                match tri {
                    Some([blo, bhi, slo, shi]) => {
                        BinGrid::setup_bsub(blo, bhi, slo, shi, bs, dimension, false)
                    }
                    None => {
                        BinGrid::setup(boxlo, boxhi, boxlo, boxhi, cutghost, bs, dimension, false)
                    }
                }
            })
            .collect()
    }

    /// Stencils of every collection pair (`set_stencil_properties` + `create`). A triclinic
    /// box (`tri`) always has full stencils; equal-sized collections are still flagged
    /// `same` (binned in the i collection's grid) for the pair filter.
    pub fn stencils(
        &self,
        grids: &[BinGrid],
        newton: bool,
        dimension: usize,
        tri: bool,
    ) -> Stencils {
        let n = self.n;
        let mut st = Stencils {
            n,
            offsets: vec![Vec::new(); n * n],
            same: vec![false; n * n],
        };
        for i in 0..n {
            for j in 0..n {
                // half list with newton on: larger collections skip smaller ones
                if newton && self.cutsq(i, i) > self.cutsq(j, j) {
                    continue;
                }
                let same = newton && self.cutsq(i, i) == self.cutsq(j, j);
                let bin_collection = if same { i } else { j };
                let cutsq = self.cutsq(i, j);
                st.same[i * n + j] = same;
                st.offsets[i * n + j] =
                    grids[bin_collection].stencil(cutsq.sqrt(), cutsq, same && !tri, dimension);
            }
        }
        st
    }
}

/// Stencil of each (i collection, j collection), empty when skipped.
#[derive(Debug, Clone, Default)]
pub struct Stencils {
    pub(super) n: usize,
    pub(super) offsets: Vec<Vec<isize>>,
    /// Equal-sized collections (half stencil with newton on).
    pub(super) same: Vec<bool>,
}

/// Builds the half size list of style multi. `coll[j]` is the collection of every owned
/// and ghost atom; atoms are binned in their own collection's grid. `tri`: the triclinic
/// filter of `NPairMulti<.., TRI=1, ..>` (full stencils; for equal-sized collections only
/// j > i, ghosts by tag parity and, for images of i, coordinates beyond `tag`-equal `delta`;
/// other collection pairs unfiltered), with `tag` and `delta`.
#[allow(clippy::too_many_arguments)]
pub fn half_size_multi(
    out: &mut Built,
    a: &AllAtoms,
    coll: &[usize],
    grids: &[BinGrid],
    bins: &Binned,
    st: &Stencils,
    newton: bool,
    ex: &Exclusion,
    skin: f64,
    one: usize,
    tri: Option<(&dyn Fn(usize) -> i64, f64)>,
) -> Result<()> {
    out.clear();
    let next = &bins.next;
    let n = st.n;
    // Collection pairs all of whose type pairs are excluded by type never add a pair: their
    // stencils are not walked (the pairs LAMMPS would test there are all rejected by the
    // exclusion test before the distance test, so the list is the same).
    let nt1 = ex.ntypes1;
    let mut present = vec![false; n * nt1];
    for j in 0..a.x.len() {
        present[coll[j] * nt1 + a.type_[j]] = true;
    }
    let mut skip = vec![false; n * n];
    for ic in 0..n {
        for jc in 0..n {
            skip[ic * n + jc] = (1..nt1).all(|ti| {
                !present[ic * nt1 + ti]
                    || (1..nt1).all(|tj| !present[jc * nt1 + tj] || ex.types[ti * nt1 + tj])
            });
        }
    }
    for i in 0..a.nlocal {
        let ic = coll[i];
        let xi = a.x[i];
        let (ti, mi) = (a.type_[i], a.mask[i]);
        let ibin = bins.atom2bin[i] as isize;
        for jc in 0..n {
            if skip[ic * n + jc] {
                continue;
            }
            let jbin = if ic == jc {
                ibin
            } else {
                grids[jc].coord2bin(&xi) as isize
            };
            let stencil = &st.offsets[ic * n + jc];
            let same = st.same[ic * n + jc];
            let head = &bins.head[jc];
            for (k, &s) in stencil.iter().enumerate() {
                if let Some((tag, delta)) = tri {
                    let mut j = head[(jbin + s) as usize];
                    while j >= 0 {
                        let ju = j as usize;
                        j = next[ju];
                        if !newton {
                            if ju <= i {
                                continue;
                            }
                        } else if same {
                            if ju <= i {
                                continue;
                            }
                            if ju >= a.nlocal
                                && !super::npair::ghost_pair_kept(
                                    tag(i),
                                    tag(ju),
                                    &xi,
                                    &a.x[ju],
                                    Some(delta),
                                )
                            {
                                continue;
                            }
                        }
                        if ex.any && ex.excluded(ti, a.type_[ju], mi, a.mask[ju]) {
                            continue;
                        }
                        out.test(a, i, ju, skin);
                    }
                    continue;
                }
                let home = newton && k == 0 && ic == jc;
                let mut j = if home {
                    next[i]
                } else {
                    head[(jbin + s) as usize]
                };
                while j >= 0 {
                    let ju = j as usize;
                    j = next[ju];
                    if !newton {
                        if ju <= i {
                            continue;
                        }
                    } else if k == 0 && same {
                        if ic != jc && ju < i {
                            continue;
                        }
                        if ju >= a.nlocal && !super::npair::above(&xi, &a.x[ju], None) {
                            continue;
                        }
                    }
                    if ex.any && ex.excluded(ti, a.type_[ju], mi, a.mask[ju]) {
                        continue;
                    }
                    out.test(a, i, ju, skin);
                }
            }
        }
        out.close_atom(one)?;
    }
    Ok(())
}
