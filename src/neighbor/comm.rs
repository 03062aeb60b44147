//! Ghost atoms of a serial run: the periodic images LAMMPS's `CommBrick` makes on one rank.
//!
//! Room: which images exist and in which order (`borders`), their positions every step
//! (`forward`) and the summing of forces on images back into their atoms (`reverse`). Reads
//! owned positions, owns the ghost arrays; never touches the owned atoms except in `reverse`.
//!
//! LAMMPS order reproduced (`CommBrick::setup`/`borders`, one rank so every swap is with
//! itself and crosses the periodic boundary): dimensions x, y, z in turn; in each periodic
//! dimension `maxneed = int(cutghost/prd) + 1` pairs of swaps. The even swap of a pair sends
//! atoms with `x[dim] <= sublo + cutghost` (from the second pair on, only those above the
//! sub-box midpoint) shifted by `+prd`, the odd swap atoms with `x[dim] >= subhi - cutghost`
//! shifted by `-prd`. The first pair of a dimension scans owned atoms and all ghosts made so
//! far (so corner images come from images); later pairs scan only the ghosts made by the
//! previous pair. New ghosts are appended in scan order. A ghost's position is always
//! recomputed from its source's current position plus the shift, as LAMMPS's forward
//! communication does; velocities and per-atom properties are those of the owning atom.
//! Reverse communication walks the swaps backwards and adds each ghost's force and torque to
//! its source (which may itself be a ghost, passed on by an earlier swap).

/// One swap: ghosts `first..first + n` are copies of atoms shifted along `dim`.
#[derive(Debug, Clone, Copy)]
struct Swap {
    first: usize,
    n: usize,
    /// `pbc * prd` in each dimension (LAMMPS adds all three; two are zero).
    shift: [f64; 3],
    /// The swap's image offsets (`pbc[0..3]`: +1 for the even swap of a pair, -1 for the odd).
    image: [i32; 3],
}

/// Ghost atoms, indexed `0..nghost`; as a neighbor index ghost `g` is `nlocal + g`.
#[derive(Debug, Clone, Default)]
pub struct Ghosts {
    pub nlocal: usize,
    /// Atom each ghost copies (an index over owned + ghost atoms).
    pub src: Vec<u32>,
    /// Owned atom each ghost is an image of.
    pub owner: Vec<u32>,
    /// Current positions.
    pub x: Vec<[f64; 3]>,
    /// Force and torque accumulated on each ghost by the pair loop (scratch).
    pub f: Vec<[f64; 3]>,
    pub torque: Vec<[f64; 3]>,
    swaps: Vec<Swap>,
    /// Ghosts whose owner may move, ascending (a ghost's source always precedes it), with
    /// the shift of the swap that made each one.
    mobile: Vec<(u32, [f64; 3])>,
    /// Ghosts whose `f`/`torque` received something this step (pair loop scratch).
    pub dirty: Vec<bool>,
    pub dirty_list: Vec<u32>,
    /// The shifts changed since positions were last made (`set_prd`): the next `forward`
    /// recomputes every ghost, not only the mobile ones.
    all_stale: bool,
    /// Ghost velocities made by [`Ghosts::forward_vel`] (fix deform `remap v`); empty when
    /// ghosts take their owner's velocity.
    pub v: Vec<[f64; 3]>,
    /// Ghost angular velocities as of the last force computation, kept (with `v`) only
    /// while a compute pair/local needs them after the owners have moved on.
    pub omega: Vec<[f64; 3]>,
    /// Triclinic boxes: the ghosts hold the positions `borders` gave them in lamda
    /// coordinates (`lamda2x(lamda + shift)`), which LAMMPS keeps until the next step's
    /// forward communication: the first `forward` after a build leaves them alone, and the
    /// one after that recomputes every ghost from its source plus the box-unit shift.
    fresh: bool,
}

/// What `borders` needs to know about the box.
pub struct BorderBox {
    pub sublo: [f64; 3],
    pub subhi: [f64; 3],
    pub prd: [f64; 3],
    pub periodic: [bool; 3],
    pub dimension: usize,
    /// Factor turning a cutoff into this box's units per dimension: 1 for orthogonal boxes,
    /// the `h_inv` row lengths for triclinic ones, whose ghosts are made in lamda coordinates
    /// (LAMMPS `Comm::setup`: `cutghost[dim] = cut * length_dim`).
    pub scale: [f64; 3],
}

/// Refuse a ghost cutoff whose periodic images would number more than 2^31 atoms (LAMMPS
/// overflows its counters there and crashes): checked before any ghost is made.
pub fn check_images(bx: &BorderBox, cutmax: f64, nlocal: usize) -> crate::error::Result<()> {
    let mut images = nlocal.max(1) as f64;
    for dim in 0..3 {
        if !bx.periodic[dim] || (bx.dimension == 2 && dim == 2) {
            continue;
        }
        let maxneed = (cutmax * bx.scale[dim] / bx.prd[dim]).floor() + 1.0;
        images *= 2.0 * maxneed + 1.0;
    }
    if !(images <= i32::MAX as f64) {
        crate::bail!(
            "Ghost cutoff {} too large for the periodic box: more than 2^31 ghost atoms",
            crate::fmt::fmt_g(cutmax, 6)
        );
    }
    Ok(())
}

impl Ghosts {
    pub fn nghost(&self) -> usize {
        self.src.len()
    }

    /// LAMMPS `CommBrick::setup` + `borders` for one rank. `cut(i)` is the ghost cutoff of
    /// (an image of) owned atom i: `cutghost` in comm mode single, its collection's cutoff
    /// in mode multi. `cutmax` is the single-mode `cutghost` (it sets the number of swaps).
    pub fn borders(
        &mut self,
        x: &[[f64; 3]],
        bx: &BorderBox,
        cutmax: f64,
        cut: &dyn Fn(usize) -> f64,
    ) {
        let nlocal = x.len();
        self.nlocal = nlocal;
        self.src.clear();
        self.owner.clear();
        self.x.clear();
        self.swaps.clear();
        self.all_stale = false;
        self.fresh = false;
        self.v.clear();
        const BIG: f64 = 1.0e20;
        for dim in 0..3 {
            if !bx.periodic[dim] || (bx.dimension == 2 && dim == 2) {
                continue;
            }
            let maxneed = (cutmax * bx.scale[dim] * 1.0 / bx.prd[dim]) as i64 + 1;
            let mut nlast = 0usize;
            let mut nfirst = 0usize;
            for ineed in 0..2 * maxneed {
                let even = ineed % 2 == 0;
                let mid = 0.5 * (bx.sublo[dim] + bx.subhi[dim]);
                if even {
                    nfirst = nlast;
                    nlast = nlocal + self.src.len();
                }
                let first = self.src.len();
                for i in nfirst..nlast {
                    let (xi, own) = if i < nlocal {
                        (x[i], i as u32)
                    } else {
                        (self.x[i - nlocal], self.owner[i - nlocal])
                    };
                    let c = cut(own as usize) * bx.scale[dim];
                    let (lo, hi) = if even {
                        (if ineed < 2 { -BIG } else { mid }, bx.sublo[dim] + c)
                    } else {
                        (bx.subhi[dim] - c, if ineed < 2 { BIG } else { mid })
                    };
                    if xi[dim] >= lo && xi[dim] <= hi {
                        self.src.push(i as u32);
                        self.owner.push(own);
                        self.x.push([0.0; 3]);
                    }
                }
                let mut shift = [0.0; 3];
                let pbc = if even { 1.0 } else { -1.0 };
                shift[dim] = pbc * bx.prd[dim];
                let mut image = [0; 3];
                image[dim] = if even { 1 } else { -1 };
                let sw = Swap {
                    first,
                    n: self.src.len() - first,
                    shift,
                    image,
                };
                self.swaps.push(sw);
                // positions of this swap's ghosts are needed by later swaps' scans
                self.forward_swap(x, sw);
            }
        }
    }

    /// Triclinic boxes: ghosts were made in lamda coordinates (shifts of one box length in
    /// lamda units); convert their positions with `lamda2x` (LAMMPS converts owned and ghost
    /// atoms after `borders`) and give each swap its box-coordinate shift for forward
    /// communication (`image_shift` of the swap's image offsets).
    pub fn lamda_to_box(
        &mut self,
        lamda2x: &dyn Fn(&[f64; 3]) -> [f64; 3],
        image_shift: &dyn Fn([i32; 3]) -> [f64; 3],
    ) {
        for p in self.x.iter_mut() {
            *p = lamda2x(p);
        }
        self.fresh = true;
        for sw in self.swaps.iter_mut() {
            let pbc = [sw.shift[0] as i32, sw.shift[1] as i32, sw.shift[2] as i32];
            sw.shift = image_shift(pbc);
        }
        self.fresh = true;
        self.all_stale = true;
    }

    fn forward_swap(&mut self, x: &[[f64; 3]], sw: Swap) {
        let nlocal = self.nlocal;
        for g in sw.first..sw.first + sw.n {
            let s = self.src[g] as usize;
            let p = if s < nlocal { x[s] } else { self.x[s - nlocal] };
            self.x[g] = [p[0] + sw.shift[0], p[1] + sw.shift[1], p[2] + sw.shift[2]];
        }
    }

    /// LAMMPS forward communication of positions: ghosts follow their atoms. Only images of
    /// atoms that may move are recomputed: the others would get the same value they were
    /// given by `borders` (same source position, same shift).
    pub fn forward(&mut self, x: &[[f64; 3]]) {
        debug_assert_eq!(
            x.len(),
            self.nlocal,
            "invariant: ghosts built for these atoms"
        );
        if self.fresh {
            // the step of a rebuild: LAMMPS makes no forward communication
            self.fresh = false;
            return;
        }
        if self.all_stale {
            self.all_stale = false;
            self.forward_all(x);
            return;
        }
        let nlocal = self.nlocal;
        for k in 0..self.mobile.len() {
            let (g, sh) = self.mobile[k];
            let g = g as usize;
            let s = self.src[g] as usize;
            let p = if s < nlocal { x[s] } else { self.x[s - nlocal] };
            self.x[g] = [p[0] + sh[0], p[1] + sh[1], p[2] + sh[2]];
        }
    }

    /// All ghosts, whatever their owner (for `positions`).
    fn forward_all(&mut self, x: &[[f64; 3]]) {
        for k in 0..self.swaps.len() {
            let sw = self.swaps[k];
            self.forward_swap(x, sw);
        }
    }

    /// The box lengths changed (fix deform): every swap's shift becomes its sign times the
    /// new period, as LAMMPS's forward communication computes `pbc * prd` from the current
    /// box. Which ghosts exist stays as `borders` made them until the next rebuild.
    pub fn set_prd(&mut self, prd: [f64; 3]) {
        let rescale = |sh: &mut [f64; 3]| {
            for d in 0..3 {
                if sh[d] > 0.0 {
                    sh[d] = prd[d];
                } else if sh[d] < 0.0 {
                    sh[d] = -prd[d];
                }
            }
        };
        for sw in &mut self.swaps {
            rescale(&mut sw.shift);
        }
        for m in &mut self.mobile {
            rescale(&mut m.1);
        }
        self.all_stale = true;
    }

    /// The box changed shape (fix deform with tilts): every swap's shift becomes
    /// `image_shift` of its image offsets, as LAMMPS's forward communication computes
    /// `pbc[0]*xprd + pbc[5]*xy + pbc[4]*xz` etc. from the current box.
    pub fn set_shifts(&mut self, image_shift: &dyn Fn([i32; 3]) -> [f64; 3]) {
        for sw in &mut self.swaps {
            sw.shift = image_shift(sw.image);
        }
        let mut k = 0;
        for sw in &self.swaps {
            for g in sw.first..sw.first + sw.n {
                if k < self.mobile.len() && self.mobile[k].0 as usize == g {
                    self.mobile[k].1 = sw.shift;
                    k += 1;
                }
            }
        }
        self.all_stale = true;
    }

    /// Ghost velocities with fix deform `remap v` (LAMMPS `pack_border_vel`/`pack_comm_vel`
    /// with `deform_vremap`): swap by swap, each ghost gets its source's velocity plus the
    /// swap's box-rate shift `dv = (p0 h0 + p5 h5 + p4 h4, p1 h1 + p3 h3, p2 h2)`, where
    /// `p` is LAMMPS's 6-entry `pbc` of the swap (tilt entries only for triclinic boxes). As
    /// in LAMMPS, the group test reads the mask of the atom whose index is the ghost's
    /// position in the swap's send list, not of the atom sent (the same atom when the group
    /// is all).
    pub fn forward_vel(
        &mut self,
        v: &[[f64; 3]],
        mask: &[u32],
        groupbit: u32,
        h_rate: &[f64; 6],
        triclinic: bool,
    ) {
        let nlocal = self.nlocal;
        self.v.clear();
        self.v.resize(self.src.len(), [0.0; 3]);
        let mask_of = |k: usize, owner: &[u32]| -> u32 {
            if k < nlocal {
                mask[k]
            } else {
                mask[owner[k - nlocal] as usize]
            }
        };
        for sw in &self.swaps {
            let [a, b, c] = sw.image;
            let p = if triclinic {
                [a, b, c, c, c, b]
            } else {
                [a, b, c, 0, 0, 0]
            };
            let p: [f64; 6] = p.map(|q| q as f64);
            let dvx = p[0] * h_rate[0] + p[5] * h_rate[5] + p[4] * h_rate[4];
            let dvy = p[1] * h_rate[1] + p[3] * h_rate[3];
            let dvz = p[2] * h_rate[2];
            for k in 0..sw.n {
                let g = sw.first + k;
                let s = self.src[g] as usize;
                let vs = if s < nlocal { v[s] } else { self.v[s - nlocal] };
                self.v[g] = if mask_of(k, &self.owner) & groupbit != 0 {
                    [vs[0] + dvx, vs[1] + dvy, vs[2] + dvz]
                } else {
                    vs
                };
            }
        }
    }

    /// Record which ghosts are images of the atoms in `mobile` (ascending owned indices).
    pub fn set_mobile(&mut self, mobile: &[u32]) {
        let mut is_mobile = vec![false; self.nlocal];
        for &i in mobile {
            is_mobile[i as usize] = true;
        }
        self.mobile.clear();
        for sw in &self.swaps {
            for g in sw.first..sw.first + sw.n {
                if is_mobile[self.owner[g] as usize] {
                    self.mobile.push((g as u32, sw.shift));
                }
            }
        }
    }

    /// Ghost positions for `x` without storing them (for computes that read a `&Lammps`).
    pub fn positions(&self, x: &[[f64; 3]]) -> Vec<[f64; 3]> {
        if self.fresh {
            return self.x.clone();
        }
        let mut g = self.clone();
        g.forward_all(x);
        g.x
    }

    /// LAMMPS reverse communication: adds the ghosts' values (`gv`, per ghost) to their
    /// sources, last swap first. `v` holds the owned atoms' values.
    pub fn reverse(&self, v: &mut [[f64; 3]], gv: &mut [[f64; 3]]) {
        let nlocal = self.nlocal;
        for sw in self.swaps.iter().rev() {
            for g in sw.first..sw.first + sw.n {
                let s = self.src[g] as usize;
                let a = gv[g];
                let t = if s < nlocal {
                    &mut v[s]
                } else {
                    &mut gv[s - nlocal]
                };
                t[0] += a[0];
                t[1] += a[1];
                t[2] += a[2];
            }
        }
    }

    /// Reverse communication of force and torque restricted to the ghosts marked dirty, then
    /// their buffers are zeroed. Exactly `reverse` on both arrays: a clean ghost holds +0.0,
    /// and adding +0.0 changes no sum (sums that start at +0.0 are never -0.0). Ghosts are
    /// visited in descending index order — the reverse swap order for every target — and a
    /// ghost source that receives becomes dirty itself (it always has a smaller index).
    pub fn reverse_dirty(&mut self, f: &mut [[f64; 3]], t: &mut [[f64; 3]]) {
        let nlocal = self.nlocal;
        let mut heap: std::collections::BinaryHeap<u32> = self.dirty_list.drain(..).collect();
        while let Some(g) = heap.pop() {
            let g = g as usize;
            let (a, b) = (self.f[g], self.torque[g]);
            self.f[g] = [0.0; 3];
            self.torque[g] = [0.0; 3];
            self.dirty[g] = false;
            let s = self.src[g] as usize;
            let (tf, tt) = if s < nlocal {
                (&mut f[s], &mut t[s])
            } else {
                let sg = s - nlocal;
                if !self.dirty[sg] {
                    self.dirty[sg] = true;
                    heap.push(sg as u32);
                }
                (&mut self.f[sg], &mut self.torque[sg])
            };
            for d in 0..3 {
                tf[d] += a[d];
                tt[d] += b[d];
            }
        }
    }

    /// Reverse communication of one number per atom (compute contact/atom).
    pub fn reverse_scalar(&self, v: &mut [f64], gv: &mut [f64]) {
        let nlocal = self.nlocal;
        for sw in self.swaps.iter().rev() {
            for g in sw.first..sw.first + sw.n {
                let s = self.src[g] as usize;
                let a = gv[g];
                if s < nlocal {
                    v[s] += a;
                } else {
                    gv[s - nlocal] += a;
                }
            }
        }
    }

    /// Ghost ranges per swap in reverse order, for carrying per-ghost data (contact history
    /// partners) back to the owners the way LAMMPS's reverse communication does.
    pub fn reverse_order(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.swaps
            .iter()
            .rev()
            .flat_map(move |sw| (sw.first..sw.first + sw.n).map(move |g| (g, self.src[g] as usize)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bx(l: f64) -> BorderBox {
        BorderBox {
            sublo: [0.0; 3],
            subhi: [l; 3],
            prd: [l; 3],
            periodic: [true, true, false],
            dimension: 3,
            scale: [1.0; 3],
        }
    }

    #[test]
    fn corner_images_come_from_images() {
        // one atom near the lower x and y faces: x image, y image, then the xy image of the
        // x image (LAMMPS scans earlier ghosts in later dimensions)
        let x = vec![[0.1, 0.2, 0.5], [0.5, 0.5, 0.5]];
        let mut g = Ghosts::default();
        g.borders(&x, &bx(1.0), 0.3, &|_| 0.3);
        assert_eq!(g.src, vec![0, 0, 2]);
        assert_eq!(g.owner, vec![0, 0, 0]);
        assert_eq!(g.x[0], [0.1 + 1.0, 0.2, 0.5]);
        assert_eq!(g.x[1], [0.1, 0.2 + 1.0, 0.5]);
        assert_eq!(g.x[2], [0.1 + 1.0, 0.2 + 1.0, 0.5]);
        // reverse: ghost 2 -> ghost 0 -> atom 0, ghost 1 -> atom 0
        let mut f = vec![[0.0; 3]; 2];
        let mut gf = vec![[1.0; 3], [2.0; 3], [4.0; 3]];
        g.reverse(&mut f, &mut gf);
        assert_eq!(f[0], [7.0; 3]);
    }

    #[test]
    fn cutoff_longer_than_box_makes_second_images() {
        // cutghost 1.2 > prd 1: two pairs of swaps; the second pair scans only the images
        // made by the first and keeps those still within reach (LAMMPS midpoint slabs)
        let x = vec![[0.1, 0.5, 0.5]];
        let mut g = Ghosts::default();
        let b = BorderBox {
            periodic: [true, false, false],
            ..bx(1.0)
        };
        g.borders(&x, &b, 1.2, &|_| 1.2);
        let xs: Vec<f64> = g.x.iter().map(|p| p[0]).collect();
        assert_eq!(xs, vec![1.1, 0.1 - 1.0, 1.1 + 1.0]);
        assert_eq!(g.src, vec![0, 0, 1]);
    }
}
