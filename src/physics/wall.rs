//! Per-atom forces of `fix gravity`, `fix viscous` and the geometry of a flat `fix
//! wall/gran` plane (spec granular.md §10).

/// Signed gap of a flat wall pair `lo`/`hi` along one axis: the distance to the nearer
/// plane, negative when the hi plane is nearer (LAMMPS `FixWallGran::post_force`: `del1 <
/// del2 ? del1 : -del2`). The contact's `dx` has this one non-zero component.
#[inline(always)]
pub fn flat_wall_gap(xd: f64, lo: f64, hi: f64) -> f64 {
    let del1 = xd - lo;
    let del2 = hi - xd;
    if del1 < del2 {
        del1
    } else {
        -del2
    }
}

/// `f + m·acc` (fix gravity's post_force).
#[inline(always)]
pub fn gravity_force(f: [f64; 3], m: f64, acc: [f64; 3]) -> [f64; 3] {
    [f[0] + m * acc[0], f[1] + m * acc[1], f[2] + m * acc[2]]
}

/// `f − γ·v` (fix viscous's post_force).
#[inline(always)]
pub fn viscous_force(f: [f64; 3], gamma: f64, v: [f64; 3]) -> [f64; 3] {
    [
        f[0] - gamma * v[0],
        f[1] - gamma * v[1],
        f[2] - gamma * v[2],
    ]
}

/// A pair's six virial terms `dx·f` (xx, yy, zz, xy, xz, yz: LAMMPS `ev_tally_xyz`).
#[inline(always)]
pub fn virial_terms(dx: [f64; 3], f: [f64; 3]) -> [f64; 6] {
    [
        dx[0] * f[0],
        dx[1] * f[1],
        dx[2] * f[2],
        dx[0] * f[1],
        dx[0] * f[2],
        dx[1] * f[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gap_picks_the_nearer_plane() {
        assert_eq!(flat_wall_gap(0.1, 0.0, 1.0), 0.1);
        assert_eq!(flat_wall_gap(0.9, 0.0, 1.0), -(1.0 - 0.9));
        assert_eq!(flat_wall_gap(0.5, 0.0, 1.0), -0.5);
    }

    #[test]
    fn gravity_and_drag() {
        assert_eq!(
            gravity_force([1.0, 0.0, 0.0], 2.0, [0.0, 0.0, -9.81]),
            [1.0, 0.0, -19.62]
        );
        assert_eq!(
            viscous_force([1.0, 1.0, 1.0], 0.5, [2.0, -2.0, 0.0]),
            [0.0, 2.0, 1.0]
        );
    }
}
