//! The static index of the frozen atoms and their periodic images, built once per run.
//!
//! Images are placed exactly as the exact engine's ghost atoms are (`x + shift`, one
//! addition per shifted dimension, spec neighbor.md §2), so a contact with an image has the
//! same `dx` bits as the exact engine's contact with the ghost. They are ordered by the
//! frozen atom's tag, which makes a moving atom's contact order independent of local atom
//! order and of where its candidates were gathered.
use crate::atom::Atom;
use crate::domain::Domain;

/// Frozen atoms and images (structure of arrays), with a cell grid over them.
#[derive(Debug, Clone, Default)]
pub struct Bed {
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub omega: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    pub type_: Vec<usize>,
    pub tag: Vec<i64>,
    /// Local index of the owning frozen atom.
    pub owner: Vec<u32>,
    /// The owner's own position and the image's shift (zero for the atom itself).
    pub base: Vec<[f64; 3]>,
    pub shift: Vec<[f64; 3]>,
    pub shifted: Vec<bool>,
    /// Neighbor collection of the owner (style multi; else 0).
    pub coll: Vec<usize>,
    /// Bit c: the pair with a moving atom of class c is not excluded.
    pub allow: Vec<u32>,
    lo: [f64; 3],
    inv: f64,
    n: [i64; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Bed {
    /// Frozen atoms (mask & `frozen_bit`) and the images of them within `margin` of the box;
    /// grid cells of at least `reach`.
    pub fn build(
        atom: &Atom,
        domain: &Domain,
        frozen_bit: u32,
        reach: f64,
        margin: f64,
        coll_of: &dyn Fn(usize) -> usize,
        allow_of: &dyn Fn(usize) -> u32,
    ) -> Bed {
        let mut bed = Bed::default();
        let nlocal = atom.nlocal();
        // frozen atoms that some moving atom may touch (the others are excluded from all)
        let mut order: Vec<usize> = (0..nlocal)
            .filter(|&i| atom.mask[i] & frozen_bit != 0 && allow_of(i) != 0)
            .collect();
        order.sort_by_key(|&i| atom.tag[i]);
        let (lo, hi, prd) = (domain.boxlo, domain.boxhi, domain.prd);
        let shifts = |k: usize| -> Vec<i32> {
            if domain.periodic[k] {
                vec![0, -1, 1]
            } else {
                vec![0]
            }
        };
        let (s0, s1, s2) = (shifts(0), shifts(1), shifts(2));
        let mut blo = [f64::INFINITY; 3];
        let mut bhi = [f64::NEG_INFINITY; 3];
        for &i in &order {
            let xi = atom.x[i];
            for &a in &s0 {
                for &b in &s1 {
                    for &c in &s2 {
                        let sh = [a, b, c];
                        let shifted = sh != [0, 0, 0];
                        // the ghost formula: position plus the shift vector (± the period
                        // in shifted dimensions, 0 elsewhere)
                        let shift = [
                            sh[0] as f64 * prd[0],
                            sh[1] as f64 * prd[1],
                            sh[2] as f64 * prd[2],
                        ];
                        let p = if shifted {
                            [xi[0] + shift[0], xi[1] + shift[1], xi[2] + shift[2]]
                        } else {
                            xi
                        };
                        let keep = (0..3).all(|k| {
                            sh[k] == 0 || (p[k] >= lo[k] - margin && p[k] <= hi[k] + margin)
                        });
                        if !keep {
                            continue;
                        }
                        for k in 0..3 {
                            blo[k] = blo[k].min(p[k]);
                            bhi[k] = bhi[k].max(p[k]);
                        }
                        bed.x.push(p);
                        bed.v.push(atom.v[i]);
                        bed.omega.push(atom.omega[i]);
                        bed.radius.push(atom.radius[i]);
                        bed.type_.push(atom.type_[i]);
                        bed.tag.push(atom.tag[i]);
                        bed.owner.push(i as u32);
                        bed.base.push(xi);
                        bed.shift.push(shift);
                        bed.shifted.push(shifted);
                        bed.coll.push(coll_of(i));
                        bed.allow.push(allow_of(i));
                    }
                }
            }
        }
        bed.grid(blo, bhi, reach);
        bed
    }

    fn grid(&mut self, blo: [f64; 3], bhi: [f64; 3], reach: f64) {
        if self.x.is_empty() {
            self.n = [1, 1, 1];
            self.lo = [0.0; 3];
            self.inv = 0.0;
            self.start = vec![0, 0];
            return;
        }
        let ext = (0..3).map(|k| bhi[k] - blo[k]).fold(0.0f64, f64::max);
        // at least reach, and at most ~2^21 cells
        let mut cell = reach.max(ext / 128.0).max(f64::MIN_POSITIVE);
        loop {
            let n: Vec<i64> = (0..3)
                .map(|k| (((bhi[k] - blo[k]) / cell) as i64 + 1).max(1))
                .collect();
            if n[0] * n[1] * n[2] <= 1 << 21 {
                self.n = [n[0], n[1], n[2]];
                break;
            }
            cell *= 2.0;
        }
        self.lo = blo;
        self.inv = 1.0 / cell;
        let ncell = (self.n[0] * self.n[1] * self.n[2]) as usize;
        let cells: Vec<usize> = self.x.iter().map(|p| self.cell_of(p)).collect();
        let mut count = vec![0u32; ncell + 1];
        for &c in &cells {
            count[c + 1] += 1;
        }
        for c in 0..ncell {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        self.items = vec![0; self.x.len()];
        for (img, &c) in cells.iter().enumerate() {
            self.items[fill[c] as usize] = img as u32;
            fill[c] += 1;
        }
        self.start = count;
    }

    fn coord(&self, p: &[f64; 3], k: usize) -> i64 {
        let c = ((p[k] - self.lo[k]) * self.inv).floor();
        if c.is_nan() {
            return 0;
        }
        (c as i64).clamp(0, self.n[k] - 1)
    }

    fn cell_of(&self, p: &[f64; 3]) -> usize {
        let (a, b, c) = (self.coord(p, 0), self.coord(p, 1), self.coord(p, 2));
        ((c * self.n[1] + b) * self.n[0] + a) as usize
    }

    /// Images within `ri + r_img + skin` of `p` whose pair with a moving atom of class bit
    /// `class` is not excluded, in ascending image order (tag order), appended to `out`.
    pub fn query(&self, p: &[f64; 3], ri: f64, skin: f64, class: u32, out: &mut Vec<u32>) {
        let start = out.len();
        let c = [self.coord(p, 0), self.coord(p, 1), self.coord(p, 2)];
        for z in (c[2] - 1).max(0)..=(c[2] + 1).min(self.n[2] - 1) {
            for y in (c[1] - 1).max(0)..=(c[1] + 1).min(self.n[1] - 1) {
                for x in (c[0] - 1).max(0)..=(c[0] + 1).min(self.n[0] - 1) {
                    let cell = ((z * self.n[1] + y) * self.n[0] + x) as usize;
                    for &img in
                        &self.items[self.start[cell] as usize..self.start[cell + 1] as usize]
                    {
                        if self.allow[img as usize] & class == 0 {
                            continue;
                        }
                        let q = self.x[img as usize];
                        let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
                        let cut = ri + self.radius[img as usize] + skin;
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cut * cut {
                            out.push(img);
                        }
                    }
                }
            }
        }
        out[start..].sort_unstable();
    }
}
