//! A uniform cell grid for the setup commands that test pairs (`create_atoms ... overlap`,
//! `delete_atoms overlap`): the candidates within a distance of a point in near-linear time.
//! Callers apply their own exact test to every candidate, so their results are those of
//! an all-pairs loop; only the work changes.

/// Points binned in cells at least `cut` wide; points outside the grid's bounds in a
/// non-periodic dimension are kept aside and always returned.
#[derive(Debug, Clone)]
pub struct CellGrid {
    lo: [f64; 3],
    inv: [f64; 3],
    n: [i64; 3],
    periodic: [bool; 3],
    cells: Vec<Vec<u32>>,
    far: Vec<u32>,
}

impl CellGrid {
    /// A grid over `lo..hi`, cells at least `cut` wide (at most 128 per dimension);
    /// `periodic` dimensions wrap.
    pub fn new(lo: [f64; 3], hi: [f64; 3], cut: f64, periodic: [bool; 3]) -> CellGrid {
        let mut n = [1i64; 3];
        let mut inv = [0.0; 3];
        for d in 0..3 {
            let len = hi[d] - lo[d];
            if len.is_finite() && len > 0.0 && cut.is_finite() && cut > 0.0 {
                n[d] = ((len / cut).floor() as i64).clamp(1, 128);
            }
            inv[d] = if len > 0.0 && len.is_finite() {
                n[d] as f64 / len
            } else {
                0.0
            };
        }
        let ncell = (n[0] * n[1] * n[2]) as usize;
        CellGrid {
            lo,
            inv,
            n,
            periodic,
            cells: vec![Vec::new(); ncell],
            far: Vec::new(),
        }
    }

    /// The cell coordinates of `x`, or None when it lies outside a non-periodic side.
    fn coords(&self, x: &[f64; 3]) -> Option<[i64; 3]> {
        let mut c = [0i64; 3];
        for d in 0..3 {
            let f = ((x[d] - self.lo[d]) * self.inv[d]).floor();
            if !f.is_finite() {
                return None;
            }
            let k = f as i64;
            c[d] = if self.periodic[d] {
                k.rem_euclid(self.n[d])
            } else if k < 0 || k >= self.n[d] {
                return None;
            } else {
                k
            };
        }
        Some(c)
    }

    fn index(&self, c: [i64; 3]) -> usize {
        ((c[2] * self.n[1] + c[1]) * self.n[0] + c[0]) as usize
    }

    pub fn insert(&mut self, id: u32, x: &[f64; 3]) {
        match self.coords(x) {
            Some(c) => {
                let k = self.index(c);
                self.cells[k].push(id);
            }
            None => self.far.push(id),
        }
    }

    /// Every point that may lie within `cut` of `x` (a superset), appended to `out` in
    /// ascending id order.
    pub fn candidates(&self, x: &[f64; 3], out: &mut Vec<u32>) {
        out.clear();
        out.extend_from_slice(&self.far);
        let mut ranges: [Vec<i64>; 3] = [vec![], vec![], vec![]];
        let c = self.coords(x);
        for d in 0..3 {
            let n = self.n[d];
            if n <= 3 || c.is_none() {
                ranges[d] = (0..n).collect();
                continue;
            }
            let cd = c.expect("checked")[d];
            ranges[d] = if self.periodic[d] {
                vec![(cd - 1).rem_euclid(n), cd, (cd + 1).rem_euclid(n)]
            } else {
                ((cd - 1).max(0)..=(cd + 1).min(n - 1)).collect()
            };
        }
        for &z in &ranges[2] {
            for &y in &ranges[1] {
                for &xx in &ranges[0] {
                    out.extend_from_slice(&self.cells[self.index([xx, y, z])]);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_cover_every_near_point() {
        let periodic = [true, true, false];
        let mut g = CellGrid::new([0.0; 3], [1.0; 3], 0.1, periodic);
        let mut pts = vec![];
        let mut s = 7u64;
        for i in 0..2000u32 {
            let mut p = [0.0; 3];
            for v in p.iter_mut() {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                *v = (s >> 11) as f64 / (1u64 << 53) as f64 * 1.2 - 0.1;
            }
            g.insert(i, &p);
            pts.push(p);
        }
        let mut out = vec![];
        for q in pts.iter().take(200) {
            g.candidates(q, &mut out);
            for (j, p) in pts.iter().enumerate() {
                let mut d2 = 0.0;
                for d in 0..3 {
                    let mut dx = q[d] - p[d];
                    if periodic[d] {
                        dx -= dx.round();
                    }
                    d2 += dx * dx;
                }
                if d2 < 0.01 {
                    assert!(out.binary_search(&(j as u32)).is_ok(), "missed {j}");
                }
            }
        }
    }
}
