//! Neighbor lists for finite-size (granular) pair styles, and their rebuild decisions.
//!
//! Room: decides when to rebuild (`every`/`delay`/`check`/`once`, the skin/2 trigger of
//! LAMMPS `Neighbor::decide`), makes the ghost atoms of the periodic boundaries
//! ([`comm`], LAMMPS `CommBrick::borders`), bins owned and ghost atoms ([`bin`]), builds the
//! half size list ([`npair`]) and carries per-pair contact history across rebuilds by atom
//! tags (LAMMPS `FixNeighHistory`). The pair loop (`force::pair`) sums forces in list order
//! into owned atoms and ghosts and then folds the ghosts back with [`comm::Ghosts::reverse`];
//! with the same list order as LAMMPS the sums are the same sequence of additions.
//!
//! Styles: `bin` and `multi` ([`multi`]) reproduce LAMMPS's order (newton on and off, comm
//! mode single or multi). `nsq` is LAMMPS's all-pairs build (`NPairNsq`, no bins), in its
//! order too.
pub mod bin;
pub mod cellgrid;
pub mod comm;
pub mod ghost_rule;
pub mod multi;
pub mod npair;

use bin::{BinGrid, Binned};
use comm::{BorderBox, Ghosts};
use multi::Collections;
use npair::{AllAtoms, Built, Exclusion};
use std::collections::HashMap;

use crate::error::Result;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NeighStyle {
    Bin,
    Nsq,
    Multi,
}

/// The pair list (LAMMPS `NeighList` plus the `FixNeighHistory` per-pair data).
///
/// Owned atom i's pairs are `firstneigh[i]..firstneigh[i + 1]`; `pairs[k]` is the partner j
/// as an index over owned + ghost atoms (`j >= nlocal` is ghost `j - nlocal`).
#[derive(Debug, Clone, Default)]
pub struct NeighList {
    pub nlocal: usize,
    /// Built with newton on (each pair once) or off (pairs with ghosts kept by both atoms).
    pub newton: bool,
    pub firstneigh: Vec<u32>,
    pub pairs: Vec<u32>,
    /// `hsize` history values per pair (zero when not touching).
    pub history: Vec<f64>,
    /// LAMMPS's per-pair history flag: set while the pair touches.
    pub touch: Vec<bool>,
    pub hsize: usize,
    /// Tags of each owned atom and of each pair's partner, for carrying history by tags.
    pub itag: Vec<i64>,
    pub jtag: Vec<i64>,
}

impl NeighList {
    /// Range of owned atom i's pairs.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.firstneigh[i] as usize..self.firstneigh[i + 1] as usize
    }

    /// True when the list was built for `nlocal` atoms (or is empty and there are none).
    pub fn fits(&self, nlocal: usize) -> bool {
        if self.firstneigh.is_empty() {
            nlocal == 0
        } else {
            self.nlocal == nlocal && self.firstneigh.len() == nlocal + 1
        }
    }
}

/// History saved before a rebuild, keyed by (tag of atom, tag of partner); the first value
/// stored under a key wins, as LAMMPS's partner lookup takes the first match.
#[derive(Default)]
struct Saved {
    at: HashMap<(i64, i64), usize>,
    values: Vec<f64>,
}

impl Saved {
    fn put(&mut self, key: (i64, i64), v: &[f64]) {
        if let std::collections::hash_map::Entry::Vacant(e) = self.at.entry(key) {
            e.insert(self.values.len());
            self.values.extend_from_slice(v);
        }
    }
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
    /// Largest pair cutoff + skin (LAMMPS `cutneighmax`), set by the pair style's init.
    pub cutneighmax: f64,
    /// (pair cutoff + skin)² of every type pair, (ntypes+1)², set by the pair style's init.
    pub cutneighsq: Vec<f64>,
    /// The pair style's cutoffs follow particle sizes (LAMMPS `finitecutflag`).
    pub finitecut: bool,
    /// Ghost cutoff of the last build (LAMMPS `comm->cutghost`).
    pub cutghost: f64,
    pub ago: i64,
    pub ncalls: i64,
    pub ndanger: i64,
    pub lastcall: i64,
    pub xhold: Vec<[f64; 3]>,
    /// Group bits of the fixes that move atoms (time integrators), set at run setup; atoms
    /// outside them keep their positions for the whole run.
    pub mobile_bits: u32,
    /// Owned atoms that may move (in `mobile_bits`), from the last build: only they can
    /// trigger a rebuild, and only their images need new positions each step.
    pub mobile: Vec<u32>,
    pub list: NeighList,
    /// Per-atom contact history from `read_restart` (tag, LAMMPS `FixNeighHistory` record:
    /// partner count, then partner tag and values per partner), used by the next build.
    pub restart_history: Vec<(i64, Vec<f64>)>,
    pub ghosts: Ghosts,
    /// Boundary crossing check needs positions at the last build.
    pub last_setup_cut: f64,
    /// LAMMPS `boxcheck`: a fix changes the box during the run and some dimension is
    /// periodic; the rebuild trigger then shrinks by how far the box bounds moved since the
    /// last build (set at run init).
    pub boxcheck: bool,
    /// Box bounds at the last build (`boxlo_hold`/`boxhi_hold`) and now.
    pub box_hold: [[f64; 3]; 2],
    pub box_now: [[f64; 3]; 2],
    /// Triclinic boxes: the 8 box corners at the last build (`corners_hold`) and now; the
    /// trigger then uses the two largest corner displacements (LAMMPS `check_distance`).
    pub corners_hold: Option<[[f64; 3]; 8]>,
    pub corners_now: [[f64; 3]; 8],
    /// Steps on which a fix forces reneighboring (LAMMPS `next_reneighbor` of fixes with
    /// `force_reneighbor`, e.g. fix deform after a box flip), checked before the every/delay
    /// logic without counting the step in `ago` (see [`Self::forced_at`]).
    pub forced: Vec<i64>,
    grids: Vec<BinGrid>,
    binned: Binned,
    built: Built,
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
            cutneighsq: vec![],
            finitecut: false,
            cutghost: 0.0,
            ago: -1,
            ncalls: 0,
            ndanger: 0,
            lastcall: -1,
            xhold: vec![],
            mobile_bits: u32::MAX,
            mobile: vec![],
            list: NeighList::default(),
            restart_history: vec![],
            ghosts: Ghosts::default(),
            last_setup_cut: 0.0,
            boxcheck: false,
            box_hold: [[0.0; 3]; 2],
            box_now: [[0.0; 3]; 2],
            corners_hold: None,
            corners_now: [[0.0; 3]; 8],
            forced: vec![],
            grids: Vec::new(),
            binned: Binned::default(),
            built: Built::default(),
        }
    }
}

/// What the list build needs to know about atoms, box and communication settings.
pub struct BuildInput<'a> {
    pub x: &'a [[f64; 3]],
    pub radius: &'a [f64],
    pub type_: &'a [usize],
    pub mask: &'a [u32],
    pub tag: &'a [i64],
    pub ntypes: usize,
    pub boxlo: [f64; 3],
    pub boxhi: [f64; 3],
    pub prd: [f64; 3],
    pub periodic: [bool; 3],
    pub dimension: usize,
    pub triclinic: bool,
    /// The box of a triclinic run (then `x` holds lamda coordinates, LAMMPS's state between
    /// `x2lamda` and `lamda2x` around `borders`).
    pub tri_domain: Option<&'a crate::domain::Domain>,
    /// LAMMPS `force->angstrom` (the triclinic half list's coordinate tolerance is 0.01 of it).
    pub angstrom: f64,
    pub newton: bool,
    /// `comm_modify cutoff`.
    pub cutghostuser: f64,
    /// `comm_modify mode multi` and its `reduce/multi` flag.
    pub comm_multi: bool,
    pub multi_reduce: bool,
    /// `comm_modify cutoff/multi` values per collection (-1 = unset).
    pub cutusermulti: Option<&'a [f64]>,
    /// The pair style interacts beyond contact (LAMMPS `beyond_contact`): history is
    /// restored for every listed pair, not only those touching at the build.
    pub beyond_contact: bool,
}

impl Neighbor {
    /// LAMMPS `Neighbor::decide`: is a rebuild due on this step?
    /// A fix forces reneighboring on step `ts` (LAMMPS `Neighbor::decide`'s `must_check`,
    /// which returns before `ago` is incremented).
    pub fn forced_at(&self, ts: i64) -> bool {
        self.forced.contains(&ts)
    }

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
        let triggersq = self.trigger_sq();
        if x.len() != self.xhold.len() {
            return true;
        }
        // atoms outside the integrators' groups have not moved since the build
        let xhold = &self.xhold[..x.len()];
        for &i in &self.mobile {
            let i = i as usize;
            if i >= x.len() {
                return true;
            }
            let (a, b) = (x[i], xhold[i]);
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

    /// The squared displacement that triggers a rebuild: (skin/2)², or with `boxcheck`
    /// half of the skin less the distances the lo and hi box corners moved since the last
    /// build (LAMMPS `Neighbor::check_distance`, orthogonal box).
    fn trigger_sq(&self) -> f64 {
        if !self.boxcheck {
            return 0.25 * self.skin * self.skin;
        }
        if let Some(hold) = &self.corners_hold {
            let (mut delta1, mut delta2) = (0.0, 0.0);
            for (a, b) in self.corners_now.iter().zip(hold.iter()) {
                let dx = a[0] - b[0];
                let dy = a[1] - b[1];
                let dz = a[2] - b[2];
                let delta = (dx * dx + dy * dy + dz * dz).sqrt();
                if delta > delta1 {
                    delta1 = delta;
                } else if delta > delta2 {
                    delta2 = delta;
                }
            }
            let mut delta = 0.5 * (self.skin - (delta1 + delta2));
            if delta < 0.0 {
                delta = 0.0;
            }
            return delta * delta;
        }
        let moved = |k: usize| {
            let (a, b) = (self.box_now[k], self.box_hold[k]);
            let dx = a[0] - b[0];
            let dy = a[1] - b[1];
            let dz = a[2] - b[2];
            (dx * dx + dy * dy + dz * dz).sqrt()
        };
        let (delta1, delta2) = (moved(0), moved(1));
        let mut delta = 0.5 * (self.skin - (delta1 + delta2));
        if delta < 0.0 {
            delta = 0.0;
        }
        delta * delta
    }

    /// A fix changed the box between builds (fix deform): ghost images now sit one new
    /// period away (LAMMPS's forward communication shifts by the current box length) and
    /// the rebuild trigger measures the box motion from the last build.
    pub fn box_changed(&mut self, boxlo: [f64; 3], boxhi: [f64; 3], prd: [f64; 3]) {
        self.box_now = [boxlo, boxhi];
        self.ghosts.set_prd(prd);
    }

    /// [`Self::box_changed`] for any box: a triclinic box's ghost shifts follow its current
    /// lengths and tilts (LAMMPS `pack_comm`: `pbc * prd` plus the tilt terms) and its
    /// corners feed the rebuild trigger.
    pub fn box_changed_domain(&mut self, d: &crate::domain::Domain) {
        if !d.triclinic {
            self.box_changed(d.boxlo, d.boxhi, d.prd);
            return;
        }
        self.box_now = [d.boxlo, d.boxhi];
        self.corners_now = d.box_corners();
        self.ghosts.set_shifts(&|pbc| d.image_shift(pbc));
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

    /// Number of ghost atoms of the last build.
    pub fn nghost(&self) -> usize {
        self.ghosts.nghost()
    }

    /// Rebuild: save history by tags (LAMMPS `FixNeighHistory::pre_exchange`), make the
    /// ghosts (`Comm::borders`), bin, build the list (`Neighbor::build`), and restore history
    /// (`FixNeighHistory::post_neighbor`). `hsize` history values per pair; `transfer` is
    /// the factor applied to each value for the partner's copy.
    pub fn build(&mut self, inp: &BuildInput, hsize: usize, transfer: &[f64]) -> Result<()> {
        let tri = if inp.triclinic {
            let d = inp
                .tri_domain
                .ok_or_else(|| crate::err!("invariant: a triclinic build needs its box"))?;
            Some(d)
        } else {
            None
        };
        let mut saved = if hsize > 0 && self.list.hsize == hsize {
            self.save_history(transfer)
        } else {
            Saved::default()
        };
        // after read_restart: the per-atom partner records (LAMMPS FixNeighHistory's
        // restart data) stand in for the old list, first match per partner tag
        if hsize > 0 && !self.restart_history.is_empty() {
            saved = Saved::default();
            for (t, rec) in std::mem::take(&mut self.restart_history) {
                for (pt, v) in neigh_partners(&rec, hsize) {
                    saved.put((t, pt), v);
                }
            }
        }
        let nlocal = inp.x.len();

        // collections of style multi (Neighbor::init multi cutoffs)
        let multi = self.style == NeighStyle::Multi;
        let colls = if multi {
            Some(Collections::new(
                self.collection_types.as_ref(),
                self.collection_interval.as_ref(),
                inp.ntypes,
                &self.cutneighsq,
                self.skin,
                self.finitecut,
            )?)
        } else {
            None
        };
        let mut coll = Vec::new();
        if let Some(c) = &colls {
            coll.reserve(nlocal);
            for i in 0..nlocal {
                coll.push(c.of(inp.radius[i], inp.type_[i])?);
            }
        }

        // ghosts (CommBrick::setup + borders); Comm::get_comm_cutoff
        let mut cutghost = self.cutneighmax.max(inp.cutghostuser);
        if let Some(b) = colls.as_ref().and_then(|c| c.bounds.as_ref()) {
            for &v in b {
                cutghost = cutghost.max(v);
            }
        }
        self.cutghost = cutghost;
        let bx = match tri {
            // Comm::setup for triclinic: the lamda sub-box, lamda ghost cutoffs
            Some(d) => BorderBox {
                sublo: crate::domain::Domain::SUBLO_LAMDA,
                subhi: crate::domain::Domain::SUBHI_LAMDA,
                prd: [1.0; 3],
                periodic: inp.periodic,
                dimension: inp.dimension,
                scale: d.lamda_lengths(),
            },
            None => BorderBox {
                sublo: inp.boxlo,
                subhi: inp.boxhi,
                prd: inp.prd,
                periodic: inp.periodic,
                dimension: inp.dimension,
                scale: [1.0; 3],
            },
        };
        // Verlet::setup orders neighbor->setup_bins before comm->borders: a box far smaller
        // than the cutoff stops here, before its ghost images are made
        let mut bin_grid = None;
        if let Some(c) = &colls {
            // NBinMulti::setup_bins for triclinic: bounding boxes, as for style bin
            let tri_boxes = tri.map(|d| {
                let cg = d.cutghost_dims(cutghost);
                let lo = [0.0 - cg[0], 0.0 - cg[1], 0.0 - cg[2]];
                let hi = [1.0 + cg[0], 1.0 + cg[1], 1.0 + cg[2]];
                let (bsublo, bsubhi) = d.bbox(&lo, &hi);
                [d.boxlo_bound, d.boxhi_bound, bsublo, bsubhi]
            });
            self.grids = c.grids(
                inp.boxlo,
                inp.boxhi,
                cutghost,
                self.binsize_user,
                inp.dimension,
                tri_boxes,
            )?;
        } else if self.style != NeighStyle::Nsq {
            let binsize = if self.binsize_user > 0.0 {
                self.binsize_user
            } else {
                0.5 * self.cutneighmax
            };
            bin_grid = Some(match tri {
                Some(d) => {
                    // NBinStandard::setup_bins for triclinic: bounding boxes
                    let cg = d.cutghost_dims(cutghost);
                    let lo = [0.0 - cg[0], 0.0 - cg[1], 0.0 - cg[2]];
                    let hi = [1.0 + cg[0], 1.0 + cg[1], 1.0 + cg[2]];
                    let (bsublo, bsubhi) = d.bbox(&lo, &hi);
                    BinGrid::setup_bsub(
                        d.boxlo_bound,
                        d.boxhi_bound,
                        bsublo,
                        bsubhi,
                        binsize,
                        inp.dimension,
                        true,
                    )?
                }
                None => BinGrid::setup(
                    inp.boxlo,
                    inp.boxhi,
                    inp.boxlo,
                    inp.boxhi,
                    cutghost,
                    binsize,
                    inp.dimension,
                    true,
                )?,
            });
        }
        comm::check_images(&bx, cutghost, nlocal)?;
        match &colls {
            Some(c) if inp.comm_multi => {
                let cg = c.cutghost(inp.multi_reduce, inp.cutusermulti);
                self.ghosts.borders(inp.x, &bx, cutghost, &|i| cg[coll[i]]);
            }
            _ => self.ghosts.borders(inp.x, &bx, cutghost, &|_| cutghost),
        }
        let mut xall = Vec::with_capacity(nlocal + self.ghosts.nghost());
        match tri {
            Some(d) => {
                // Verlet: lamda2x over owned and ghost atoms after borders
                self.ghosts
                    .lamda_to_box(&|l| d.lamda2x(l), &|pbc| d.image_shift(pbc));
                xall.extend(inp.x.iter().map(|l| d.lamda2x(l)));
            }
            None => xall.extend_from_slice(inp.x),
        }
        xall.extend_from_slice(&self.ghosts.x);
        let ng = self.ghosts.nghost();
        let own = |j: usize| -> usize {
            if j < nlocal {
                j
            } else {
                self.ghosts.owner[j - nlocal] as usize
            }
        };
        let radius: Vec<f64> = (0..nlocal + ng).map(|j| inp.radius[own(j)]).collect();
        let type_: Vec<usize> = (0..nlocal + ng).map(|j| inp.type_[own(j)]).collect();
        let mask: Vec<u32> = (0..nlocal + ng).map(|j| inp.mask[own(j)]).collect();
        let all = AllAtoms {
            nlocal,
            x: &xall,
            radius: &radius,
            type_: &type_,
            mask: &mask,
        };

        // exclusion table
        let nt1 = inp.ntypes + 1;
        let mut extypes = vec![false; nt1 * nt1];
        for &(a, b) in &self.ex_types {
            if a < nt1 && b < nt1 {
                extypes[a * nt1 + b] = true;
                extypes[b * nt1 + a] = true;
            }
        }
        let ex = Exclusion {
            types: &extypes,
            ntypes1: nt1,
            groups: &self.ex_groups,
            any: !self.ex_types.is_empty() || !self.ex_groups.is_empty(),
        };
        let one = self.one.max(0) as usize;

        if let Some(c) = &colls {
            // NBinMulti, NStencilMulti, NPairMulti
            for g in nlocal..nlocal + ng {
                coll.push(coll[own(g)]);
            }
            self.binned.bin_atoms(&self.grids, &xall, &|i| coll[i])?;
            let st = c.stencils(&self.grids, inp.newton, inp.dimension, tri.is_some());
            let tag_of = |j: usize| inp.tag[own(j)];
            multi::half_size_multi(
                &mut self.built,
                &all,
                &coll,
                &self.grids,
                &self.binned,
                &st,
                inp.newton,
                &ex,
                self.skin,
                one,
                tri.map(|_| (&tag_of as &dyn Fn(usize) -> i64, 0.01 * inp.angstrom)),
            )?;
        } else if self.style == NeighStyle::Nsq {
            // NPairNsq: no bins
            npair::half_size_nsq(
                &mut self.built,
                &all,
                &|j| inp.tag[own(j)],
                inp.newton,
                &ex,
                self.skin,
                one,
                tri.map(|_| 0.01 * inp.angstrom),
            )?;
            self.grids = vec![];
        } else {
            // NBinStandard, NStencilBin, NPairBin
            let grid = bin_grid.expect("style bin sets up its grid before the ghosts");
            self.binned
                .bin_atoms(std::slice::from_ref(&grid), &xall, &|_| 0)?;
            let cut = self.cutneighmax;
            if tri.is_some() && inp.newton {
                // NStencilBin<HALF, 3D, TRI>: a full stencil; NPairBin<.., TRI=1, ..>
                let stencil = grid.stencil(cut, cut * cut, false, inp.dimension);
                npair::half_size_bin_tri(
                    &mut self.built,
                    &all,
                    &|j| inp.tag[own(j)],
                    &self.binned,
                    &stencil,
                    &ex,
                    self.skin,
                    one,
                    0.01 * inp.angstrom,
                )?;
            } else {
                let stencil = grid.stencil(cut, cut * cut, inp.newton, inp.dimension);
                npair::half_size_bin(
                    &mut self.built,
                    &all,
                    &grid,
                    &self.binned,
                    &stencil,
                    inp.newton,
                    &ex,
                    self.skin,
                    one,
                )?;
            }
            self.grids = vec![grid];
        }

        // the new list, with history restored by tags
        let b = &self.built;
        let n = b.j.len();
        let mut list = NeighList {
            nlocal,
            newton: inp.newton,
            firstneigh: b.first.clone(),
            pairs: b.j.clone(),
            history: vec![0.0; n * hsize],
            touch: vec![false; n],
            hsize,
            itag: inp.tag.to_vec(),
            jtag: b.j.iter().map(|&j| inp.tag[own(j as usize)]).collect(),
        };
        if hsize > 0 && !saved.at.is_empty() {
            for i in 0..nlocal {
                let ti = inp.tag[i];
                for k in list.range(i) {
                    if !(b.touch[k] || inp.beyond_contact) {
                        continue;
                    }
                    if let Some(&o) = saved.at.get(&(ti, list.jtag[k])) {
                        list.history[k * hsize..(k + 1) * hsize]
                            .copy_from_slice(&saved.values[o..o + hsize]);
                        list.touch[k] = true;
                    }
                }
            }
        }
        self.list = list;
        self.xhold = xall[..nlocal].to_vec();
        self.box_hold = [inp.boxlo, inp.boxhi];
        self.box_now = self.box_hold;
        self.corners_hold = inp.tri_domain.map(|d| d.box_corners());
        if let Some(c) = self.corners_hold {
            self.corners_now = c;
        }
        let mb = self.mobile_bits;
        self.mobile = (0..inp.x.len() as u32)
            .filter(|&i| inp.mask[i as usize] & mb != 0)
            .collect();
        self.ghosts.set_mobile(&self.mobile);
        self.ago = 0;
        self.ncalls += 1;
        Ok(())
    }

    /// LAMMPS `FixNeighHistory::pre_exchange`: the history of every touching pair under
    /// (i, j) as stored and under (j, i) transformed by `transfer`. With newton on, the copy
    /// for a ghost partner reaches its owner through reverse communication, after the
    /// owner's direct entries; with newton off the partner keeps its own copy of the pair.
    fn save_history(&self, transfer: &[f64]) -> Saved {
        let l = &self.list;
        let hs = l.hsize;
        let mut saved = Saved::default();
        if l.firstneigh.len() != l.nlocal + 1 || l.itag.len() != l.nlocal {
            return saved;
        }
        let nlocal = l.nlocal;
        let ghosts_ok = self.ghosts.nlocal == nlocal;
        let mut via_ghost: Vec<Vec<(i64, Vec<f64>)>> = Vec::new();
        if l.newton && ghosts_ok {
            via_ghost.resize(self.ghosts.nghost(), Vec::new());
        }
        let mut flipped = vec![0.0; hs];
        for i in 0..nlocal {
            let ti = l.itag[i];
            for k in l.range(i) {
                if !l.touch[k] {
                    continue;
                }
                let h = &l.history[k * hs..(k + 1) * hs];
                let j = l.pairs[k] as usize;
                let tj = l.jtag[k];
                saved.put((ti, tj), h);
                for m in 0..hs {
                    flipped[m] = h[m] * transfer.get(m).copied().unwrap_or(-1.0);
                }
                if j < nlocal {
                    saved.put((tj, ti), &flipped);
                } else if l.newton && ghosts_ok && j - nlocal < via_ghost.len() {
                    via_ghost[j - nlocal].push((ti, flipped.clone()));
                }
            }
        }
        if l.newton && ghosts_ok {
            for (g, src) in self.ghosts.reverse_order() {
                if via_ghost[g].is_empty() {
                    continue;
                }
                let items = std::mem::take(&mut via_ghost[g]);
                if src < nlocal {
                    let ts = l.itag[src];
                    for (ti, v) in &items {
                        saved.put((ts, *ti), v);
                    }
                } else {
                    via_ghost[src - nlocal].extend(items);
                }
            }
        }
        saved
    }
}

/// Per-partner (partner tag, values) of one atom's NEIGH_HISTORY record
/// (as `read_restart` keeps it; a tag is an int64 stored as the bits of a double, LAMMPS `ubuf`).
pub fn neigh_partners(vals: &[f64], hsize: usize) -> Vec<(i64, &[f64])> {
    let mut out = vec![];
    let Some(&np) = vals.first() else {
        return out;
    };
    let np = np.max(0.0) as usize;
    for n in 0..np {
        let at = 1 + n * (hsize + 1);
        if at + hsize + 1 > vals.len() {
            break;
        }
        out.push((vals[at].to_bits() as i64, &vals[at + 1..at + 1 + hsize]));
    }
    out
}
