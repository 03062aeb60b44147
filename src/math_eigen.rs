//! Eigen-decomposition of a symmetric 3x3 matrix by cyclic-by-maximum Jacobi rotations, as
//! LAMMPS's `MathEigen::jacobi3` (the jacobi_pd algorithm): each iteration rotates away the
//! largest off-diagonal entry of the upper triangle, tracked per row; an entry negligible next to
//! both diagonal entries is zeroed; eigenvalues are sorted in decreasing order.
//!
//! Room: bit-for-bit reproduction needs the same pivot choice, the same rotation formulas and
//! the same update order of the working matrix, so the working matrix keeps LAMMPS's layout
//! (upper triangle live, lower triangle as scratch for the values before a rotation).

const N: usize = 3;

struct Work {
    m: [[f64; N]; N],
    /// Column of the largest |m[i][j]|, j > i, for each row i < N-1.
    max_idx_row: [usize; N],
    c: f64,
    s: f64,
    t: f64,
}

impl Work {
    fn max_entry_row(&self, i: usize) -> usize {
        let mut jm = i + 1;
        for j in i + 2..N {
            if self.m[i][j].abs() > self.m[i][jm].abs() {
                jm = j;
            }
        }
        jm
    }

    fn max_entry(&self) -> (usize, usize) {
        let mut im = 0;
        let mut jm = self.max_idx_row[0];
        let mut big = self.m[im][jm].abs();
        for i in 1..N - 1 {
            let j = self.max_idx_row[i];
            if self.m[i][j].abs() > big {
                big = self.m[i][j].abs();
                im = i;
                jm = j;
            }
        }
        (im, jm)
    }

    /// Rotation angle that zeroes m[i][j]: t = tan, the root of t^2 + 2 t kappa - 1 = 0 of
    /// smaller magnitude, kappa = (m_jj - m_ii) / (2 m_ij).
    fn calc_rot(&mut self, i: usize, j: usize) {
        self.t = 1.0;
        let djj_ii = self.m[j][j] - self.m[i][i];
        if djj_ii != 0.0 {
            let mut kappa = djj_ii;
            self.t = 0.0;
            let mij = self.m[i][j];
            if mij != 0.0 {
                kappa /= 2.0 * mij;
                self.t = 1.0 / ((1.0 + kappa * kappa).sqrt() + kappa.abs());
                if kappa < 0.0 {
                    self.t = -self.t;
                }
            }
        }
        self.c = 1.0 / (1.0 + self.t * self.t).sqrt();
        self.s = self.c * self.t;
    }

    /// Similarity transform R^T M R on the upper triangle, keeping the per-row maxima current.
    fn apply_rot(&mut self, i: usize, j: usize) {
        let (c, s, t) = (self.c, self.s, self.t);
        let m = &mut self.m;
        m[i][i] -= t * m[i][j];
        m[j][j] += t * m[i][j];
        m[i][j] = 0.0;
        // row/column i (old values parked below the diagonal)
        for w in 0..i {
            let m = &mut self.m;
            m[i][w] = m[w][i];
            m[w][i] = c * m[w][i] - s * m[w][j];
            self.refresh_after(w, i);
        }
        let m = &mut self.m;
        for w in i + 1..j {
            m[w][i] = m[i][w];
            m[i][w] = c * m[i][w] - s * m[w][j];
        }
        for w in j + 1..N {
            m[w][i] = m[i][w];
            m[i][w] = c * m[i][w] - s * m[j][w];
        }
        self.max_idx_row[i] = self.max_entry_row(i);
        // row/column j from the parked values
        for w in 0..i {
            let m = &mut self.m;
            m[w][j] = s * m[i][w] + c * m[w][j];
            self.refresh_after(w, j);
        }
        for w in i + 1..j {
            let m = &mut self.m;
            m[w][j] = s * m[w][i] + c * m[w][j];
            self.refresh_after(w, j);
        }
        for w in j + 1..N {
            let m = &mut self.m;
            m[j][w] = s * m[w][i] + c * m[j][w];
        }
        if j < N - 1 {
            self.max_idx_row[j] = self.max_entry_row(j);
        }
    }

    /// Row w's entry in column k changed: rescan if k held the maximum, else compare.
    fn refresh_after(&mut self, w: usize, k: usize) {
        if self.max_idx_row[w] == k {
            self.max_idx_row[w] = self.max_entry_row(w);
        } else if self.m[w][k].abs() > self.m[w][self.max_idx_row[w]].abs() {
            self.max_idx_row[w] = k;
        }
    }
}

/// Eigenvalues and eigenvectors of the symmetric `mat`: `(eval, evec)` with eigenvector k in
/// column k of `evec` (`evec[r][k]`), eigenvalues in decreasing order. `Err(())` when 50 sweeps
/// do not converge (LAMMPS: "Insufficient Jacobi rotations").
#[allow(clippy::result_unit_err)]
pub fn jacobi3(mat: &[[f64; 3]; 3]) -> Result<([f64; 3], [[f64; 3]; 3]), ()> {
    let mut wk = Work {
        m: *mat,
        max_idx_row: [0; N],
        c: 0.0,
        s: 0.0,
        t: 0.0,
    };
    // rows of `e` are the eigenvectors while rotating
    let mut e = [[0.0; N]; N];
    for (r, row) in e.iter_mut().enumerate() {
        row[r] = 1.0;
    }
    for i in 0..N - 1 {
        wk.max_idx_row[i] = wk.max_entry_row(i);
    }
    let max_iters = 50 * N * (N - 1) / 2;
    let mut iters = 0;
    while iters < max_iters {
        let (i, j) = wk.max_entry();
        if wk.m[i][i] + wk.m[i][j] == wk.m[i][i] && wk.m[j][j] + wk.m[i][j] == wk.m[j][j] {
            wk.m[i][j] = 0.0;
            wk.max_idx_row[i] = wk.max_entry_row(i);
        }
        if wk.m[i][j] == 0.0 {
            break;
        }
        wk.calc_rot(i, j);
        wk.apply_rot(i, j);
        let (c, s) = (wk.c, wk.s);
        for v in 0..N {
            let eiv = e[i][v];
            e[i][v] = c * e[i][v] - s * e[j][v];
            e[j][v] = s * eiv + c * e[j][v];
        }
        iters += 1;
    }
    let mut eval = [wk.m[0][0], wk.m[1][1], wk.m[2][2]];
    // selection sort, decreasing
    for i in 0..N - 1 {
        let mut im = i;
        for j in i + 1..N {
            if eval[j] > eval[im] {
                im = j;
            }
        }
        eval.swap(i, im);
        e.swap(i, im);
    }
    if iters == max_iters {
        return Err(());
    }
    let mut evec = [[0.0; N]; N];
    for r in 0..N {
        for k in 0..N {
            evec[r][k] = e[k][r];
        }
    }
    Ok((eval, evec))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonalizes_a_symmetric_matrix() {
        let a = [[2.0, 1.0, 0.5], [1.0, 3.0, 0.25], [0.5, 0.25, 1.0]];
        let (ev, v) = jacobi3(&a).unwrap();
        assert!(ev[0] >= ev[1] && ev[1] >= ev[2]);
        for k in 0..3 {
            for r in 0..3 {
                let av: f64 = (0..3).map(|c| a[r][c] * v[c][k]).sum();
                assert!((av - ev[k] * v[r][k]).abs() < 1e-12);
            }
        }
    }
}
