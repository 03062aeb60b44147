//! Bin grids and stencils (LAMMPS `NBinStandard::setup_bins`, `NBin::coord2bin`,
//! `NBinStandard::bin_atoms`, `NStencil::create_setup`/`bin_distance`, `NStencilBin::create`).
//!
//! Room: the geometry of one regular grid over the box plus the ghost shell, the bin of a
//! point, the linked bin lists, and the stencil of bin offsets for a cutoff. Everything is
//! computed with LAMMPS's formulas and roundings because the bin an atom lands in decides the
//! order of its neighbors, and that order is the order in which contact forces are summed.
//! Triclinic boxes bin in box coordinates over the tilted box's bounding box.
use crate::bail;
use crate::error::Result;

const SMALL: f64 = 1.0e-6;
const CUT2BIN_RATIO: f64 = 100.0;

/// One grid (style bin has one; style multi has one per collection).
#[derive(Debug, Clone, Default)]
pub struct BinGrid {
    pub bboxlo: [f64; 3],
    pub bboxhi: [f64; 3],
    pub nbin: [i64; 3],
    pub binsize: [f64; 3],
    pub bininv: [f64; 3],
    pub mbinlo: [i64; 3],
    pub mbin: [i64; 3],
    /// Number of bins including LAMMPS's one spare.
    pub mbins: usize,
}

impl BinGrid {
    /// `setup_bins` for one grid of preferred edge `binsize_optimal` over the box
    /// `bboxlo..bboxhi`, covering the sub-box extended by `cutghost`. `check_flat_z`: also
    /// reject a z bin much thinner than the cutoff in 2d (style bin does, multi does not).
    #[allow(clippy::too_many_arguments)]
    pub fn setup(
        bboxlo: [f64; 3],
        bboxhi: [f64; 3],
        sublo: [f64; 3],
        subhi: [f64; 3],
        cutghost: f64,
        binsize_optimal: f64,
        dimension: usize,
        check_flat_z: bool,
    ) -> Result<BinGrid> {
        let bsublo = [
            sublo[0] - cutghost,
            sublo[1] - cutghost,
            sublo[2] - cutghost,
        ];
        let bsubhi = [
            subhi[0] + cutghost,
            subhi[1] + cutghost,
            subhi[2] + cutghost,
        ];
        Self::setup_bsub(
            bboxlo,
            bboxhi,
            bsublo,
            bsubhi,
            binsize_optimal,
            dimension,
            check_flat_z,
        )
    }

    /// `setup_bins` with the ghost-extended sub-box `bsublo..bsubhi` given directly (for a
    /// triclinic box: the bounding box of the lamda sub-box extended by the lamda ghost
    /// cutoffs; `bboxlo..bboxhi` is then the bounding box of the tilted box).
    pub fn setup_bsub(
        bboxlo: [f64; 3],
        bboxhi: [f64; 3],
        bsublo: [f64; 3],
        bsubhi: [f64; 3],
        binsize_optimal: f64,
        dimension: usize,
        check_flat_z: bool,
    ) -> Result<BinGrid> {
        let mut g = BinGrid {
            bboxlo,
            bboxhi,
            ..Default::default()
        };
        let bbox = [
            bboxhi[0] - bboxlo[0],
            bboxhi[1] - bboxlo[1],
            bboxhi[2] - bboxlo[2],
        ];
        let binsize_optimal = if binsize_optimal == 0.0 {
            bbox[0]
        } else {
            binsize_optimal
        };
        let binsizeinv = 1.0 / binsize_optimal;
        for d in 0..3 {
            if bbox[d] * binsizeinv > i32::MAX as f64 {
                bail!("Domain too large for neighbor bins");
            }
        }
        for d in 0..3 {
            let n = if d == 2 && dimension == 2 {
                1
            } else {
                (bbox[d] * binsizeinv) as i64
            };
            g.nbin[d] = n.max(1);
            g.binsize[d] = bbox[d] / g.nbin[d] as f64;
            g.bininv[d] = 1.0 / g.binsize[d];
        }
        for d in 0..3 {
            if d == 2 && dimension == 2 && !check_flat_z {
                continue;
            }
            if binsize_optimal * g.bininv[d] > CUT2BIN_RATIO {
                bail!("Cannot use neighbor bins - box size << cutoff");
            }
        }
        for d in 0..3 {
            if d == 2 && dimension == 2 {
                g.mbinlo[d] = 0;
                g.mbin[d] = 1;
                continue;
            }
            let coord = bsublo[d] - SMALL * bbox[d];
            let mut lo = ((coord - bboxlo[d]) * g.bininv[d]) as i64;
            if coord < bboxlo[d] {
                lo -= 1;
            }
            let coord = bsubhi[d] + SMALL * bbox[d];
            let hi = ((coord - bboxlo[d]) * g.bininv[d]) as i64;
            g.mbinlo[d] = lo - 1;
            g.mbin[d] = (hi + 1) - (lo - 1) + 1;
        }
        // LAMMPS allows 2^31 bins; lmp-rs stops at 2^27 (512 MiB of bin heads), far past any
        // sensible grid: an absurd ghost cutoff is an error, not a runaway allocation
        let total = g.mbin[0] as i128 * g.mbin[1] as i128 * g.mbin[2] as i128 + 1;
        if !(0..=(1i128 << 27)).contains(&total) || g.mbin.iter().any(|&m| m <= 0) {
            bail!("Too many neighbor bins");
        }
        g.mbins = total as usize;
        Ok(g)
    }

    /// LAMMPS `coord2bin`: ghosts beyond the box get bins past the edge even with round-off.
    #[inline]
    pub fn coord2bin(&self, x: &[f64; 3]) -> usize {
        let mut c = [0i64; 3];
        for d in 0..3 {
            c[d] = if x[d] >= self.bboxhi[d] {
                ((x[d] - self.bboxhi[d]) * self.bininv[d]) as i64 + self.nbin[d]
            } else if x[d] >= self.bboxlo[d] {
                (((x[d] - self.bboxlo[d]) * self.bininv[d]) as i64).min(self.nbin[d] - 1)
            } else {
                ((x[d] - self.bboxlo[d]) * self.bininv[d]) as i64 - 1
            };
        }
        ((c[2] - self.mbinlo[2]) * self.mbin[1] * self.mbin[0]
            + (c[1] - self.mbinlo[1]) * self.mbin[0]
            + (c[0] - self.mbinlo[0])) as usize
    }

    /// Closest distance² between the central bin and bin offset (i, j, k).
    fn bin_distance(&self, i: i64, j: i64, k: i64) -> f64 {
        let one = |n: i64, size: f64| -> f64 {
            if n > 0 {
                (n - 1) as f64 * size
            } else if n == 0 {
                0.0
            } else {
                (n + 1) as f64 * size
            }
        };
        let dx = one(i, self.binsize[0]);
        let dy = one(j, self.binsize[1]);
        let dz = one(k, self.binsize[2]);
        dx * dx + dy * dy + dz * dz
    }

    /// Stencil extent `sx, sy, sz` for a cutoff (`create_setup`).
    fn extent(&self, cut: f64, dimension: usize) -> [i64; 3] {
        let mut s = [0i64; 3];
        for d in 0..3 {
            s[d] = (cut * self.bininv[d]) as i64;
            if (s[d] as f64) * self.binsize[d] < cut {
                s[d] += 1;
            }
        }
        if dimension == 2 {
            s[2] = 0;
        }
        s
    }

    /// LAMMPS `NStencilBin::create` / `NStencilMulti::create` (orthogonal): bin offsets
    /// whose closest corner lies within `cut` (tested as `< cutsq`), in the grid `self`
    /// (offsets in this grid's mbin strides). `half`: the central bin first, then only the
    /// "upper" bins (half list, newton on).
    pub fn stencil(&self, cut: f64, cutsq: f64, half: bool, dimension: usize) -> Vec<isize> {
        let [sx, sy, sz] = self.extent(cut, dimension);
        let dim3 = dimension == 3;
        let sy_min = if half && !dim3 { 0 } else { sy };
        let sz_min = if half && dim3 { 0 } else { sz };
        let mut st = Vec::new();
        if half {
            st.push(0);
        }
        let (mx, my) = (self.mbin[0], self.mbin[1]);
        for k in -sz_min..=sz {
            for j in -sy_min..=sy {
                for i in -sx..=sx {
                    if half && !dim3 && j <= 0 && (j != 0 || i <= 0) {
                        continue;
                    }
                    if half && dim3 && k <= 0 && j <= 0 && (j != 0 || i <= 0) {
                        continue;
                    }
                    if self.bin_distance(i, j, k) < cutsq {
                        st.push((k * my * mx + j * mx + i) as isize);
                    }
                }
            }
        }
        st
    }
}

/// Linked bin lists over owned + ghost atoms (`binhead` per grid, shared `bins`).
#[derive(Debug, Clone, Default)]
pub struct Binned {
    pub head: Vec<Vec<i32>>,
    pub next: Vec<i32>,
    pub atom2bin: Vec<u32>,
}

impl Binned {
    /// `bin_atoms`: atoms are inserted last to first so every list runs in increasing
    /// index order, owned atoms before ghosts. `grid_of(i)` picks the grid of atom i.
    pub fn bin_atoms(
        &mut self,
        grids: &[BinGrid],
        x: &[[f64; 3]],
        grid_of: &dyn Fn(usize) -> usize,
    ) -> Result<()> {
        self.head.resize(grids.len(), Vec::new());
        for (h, g) in self.head.iter_mut().zip(grids) {
            h.clear();
            h.resize(g.mbins, -1);
        }
        let n = x.len();
        self.next.clear();
        self.next.resize(n, -1);
        self.atom2bin.clear();
        self.atom2bin.resize(n, 0);
        for i in (0..n).rev() {
            let p = &x[i];
            if !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()) {
                bail!("Non-numeric positions - simulation unstable");
            }
            let c = grid_of(i);
            let b = grids[c].coord2bin(p);
            // never reached after the run's exchange drops atoms outside the box; a guard so
            // that a position outside the grid is an error, not an out-of-bounds index
            if b >= grids[c].mbins {
                bail!("Atom outside the neighbor bins - simulation unstable");
            }
            self.atom2bin[i] = b as u32;
            self.next[i] = self.head[c][b];
            self.head[c][b] = i as i32;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(cut: f64) -> BinGrid {
        BinGrid::setup(
            [0.0; 3],
            [1.0; 3],
            [0.0; 3],
            [1.0; 3],
            cut,
            0.5 * cut,
            3,
            true,
        )
        .expect("valid grid")
    }

    #[test]
    fn geometry_follows_lammps() {
        let g = grid(0.3);
        assert_eq!(g.nbin, [6; 3]);
        // lowest ghost coordinate -0.3 - 1e-6 -> bin int(-1.8) - 1 = -2, minus 1 spare
        assert_eq!(g.mbinlo, [-3; 3]);
        // highest 1.3 + 1e-6 -> bin 7, plus 1 spare = 8
        assert_eq!(g.mbin, [12; 3]);
        assert_eq!(g.coord2bin(&[0.0, 0.0, 0.0]), 3 * 144 + 3 * 12 + 3);
        // exactly on the upper face counts as the first ghost bin
        assert_eq!(
            g.coord2bin(&[1.0, 0.0, 0.0]) - g.coord2bin(&[0.99, 0.0, 0.0]),
            1
        );
    }

    #[test]
    fn half_stencil_starts_with_the_central_bin() {
        let g = grid(0.3);
        let half = g.stencil(0.3, 0.09, true, 3);
        let full = g.stencil(0.3, 0.09, false, 3);
        assert_eq!(half[0], 0);
        // the full stencil is symmetric and holds the centre once
        assert_eq!(full.len(), 2 * (half.len() - 1) + 1);
        assert!(half[1..].iter().all(|&o| o > 0));
    }
}
