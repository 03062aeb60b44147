//! Under which atom a half list keeps a pair.
//!
//! A half list holds each pair once: under i with j, or under j with i. Across a periodic
//! boundary the two copies give the contact different bits (`x_i - (x_j + L)` against
//! `(x_i - L) - x_j`); inside the box they differ only in the order of the history record
//! (and so in the signs of its zeros). An engine that evaluates such pairs itself must use
//! the copy the list would have: [`GhostRule`] answers that from the same bins, stencils and
//! filters the build uses (`npair`, `multi`).
use super::bin::BinGrid;
use super::multi::{Collections, Stencils};
use super::npair::{above, ghost_pair_kept};
use super::{NeighStyle, Neighbor};
use crate::error::Result;

#[derive(Debug, Clone)]
enum Kind {
    /// newton off: every owned atom keeps its pairs with images.
    All,
    Nsq,
    Bin {
        grid: BinGrid,
        stencil: Vec<isize>,
    },
    Multi {
        colls: Collections,
        grids: Vec<BinGrid>,
        st: Stencils,
        skip: Vec<bool>,
    },
}

/// The ghost-pair decision of the current neighbor settings (orthogonal boxes).
#[derive(Debug, Clone)]
pub struct GhostRule {
    kind: Kind,
}

/// An atom as the rule sees it: position, tag, its collection (style multi), its local
/// index, and whether it is a ghost (an image) in the pair asked about.
#[derive(Debug, Clone, Copy)]
pub struct Site {
    pub x: [f64; 3],
    pub tag: i64,
    pub coll: usize,
    pub index: usize,
    pub ghost: bool,
}

impl GhostRule {
    /// Collection of an atom (0 unless style multi).
    pub fn collection(&self, radius: f64, type_: usize) -> Result<usize> {
        match &self.kind {
            Kind::Multi { colls, .. } => colls.of(radius, type_),
            _ => Ok(0),
        }
    }

    /// Whether the list keeps the pair under owned atom `i` with `j` (an owned atom, or an
    /// image when `j.ghost`).
    pub fn kept_under(&self, i: &Site, j: &Site) -> bool {
        // owned pairs of the same bin (and every owned pair of nsq / newton off): the list
        // walks j after i, by index
        let later = j.ghost || j.index > i.index;
        match &self.kind {
            Kind::All => later,
            Kind::Nsq => {
                if j.ghost {
                    ghost_pair_kept(i.tag, j.tag, &i.x, &j.x, None)
                } else {
                    later
                }
            }
            Kind::Bin { grid, stencil } => {
                let off = grid.coord2bin(&j.x) as isize - grid.coord2bin(&i.x) as isize;
                match stencil.iter().position(|&s| s == off) {
                    None => false,
                    Some(0) => later && (!j.ghost || above(&i.x, &j.x, None)),
                    Some(_) => true,
                }
            }
            Kind::Multi {
                colls,
                grids,
                st,
                skip,
            } => {
                let (ic, jc) = (i.coll, j.coll);
                let n = colls.n;
                if skip[ic * n + jc] {
                    return false;
                }
                let stencil = &st.offsets[ic * n + jc];
                let jbin = grids[jc].coord2bin(&i.x) as isize;
                let bj = grids[jc].coord2bin(&j.x) as isize;
                match stencil.iter().position(|&s| s == bj - jbin) {
                    None => false,
                    Some(0) if st.same[ic * n + jc] => {
                        later && (!j.ghost || above(&i.x, &j.x, None))
                    }
                    Some(_) => true,
                }
            }
        }
    }
}

impl Neighbor {
    /// The rule of the last build (call after a build; orthogonal boxes). `types`: the
    /// (type, radius) of every atom, for the collections present (style multi skips a
    /// collection pair whose every present type pair is excluded).
    pub fn ghost_rule(
        &self,
        newton: bool,
        ntypes: usize,
        dimension: usize,
        atoms: &[(usize, f64)],
    ) -> Result<GhostRule> {
        if !newton {
            // full stencils: every owned atom keeps its images; owned pairs by index
            return Ok(GhostRule { kind: Kind::All });
        }
        let kind = match self.style {
            NeighStyle::Nsq => Kind::Nsq,
            NeighStyle::Bin => {
                let grid = self
                    .grids
                    .first()
                    .cloned()
                    .ok_or_else(|| crate::err!("invariant: a bin build has a grid"))?;
                let cut = self.cutneighmax;
                let stencil = grid.stencil(cut, cut * cut, true, dimension);
                Kind::Bin { grid, stencil }
            }
            NeighStyle::Multi => {
                let colls = Collections::new(
                    self.collection_types.as_ref(),
                    self.collection_interval.as_ref(),
                    ntypes,
                    &self.cutneighsq,
                    self.skin,
                    self.finitecut,
                )?;
                let grids = self.grids.clone();
                let st = colls.stencils(&grids, true, dimension, false);
                let n = colls.n;
                let nt1 = ntypes + 1;
                let mut present = vec![false; n * nt1];
                for &(t, r) in atoms {
                    present[colls.of(r, t)? * nt1 + t] = true;
                }
                let mut extypes = vec![false; nt1 * nt1];
                for &(a, b) in &self.ex_types {
                    if a < nt1 && b < nt1 {
                        extypes[a * nt1 + b] = true;
                        extypes[b * nt1 + a] = true;
                    }
                }
                let mut skip = vec![false; n * n];
                for ic in 0..n {
                    for jc in 0..n {
                        skip[ic * n + jc] = (1..nt1).all(|ti| {
                            !present[ic * nt1 + ti]
                                || (1..nt1)
                                    .all(|tj| !present[jc * nt1 + tj] || extypes[ti * nt1 + tj])
                        });
                    }
                }
                Kind::Multi {
                    colls,
                    grids,
                    st,
                    skip,
                }
            }
        };
        Ok(GhostRule { kind })
    }
}
