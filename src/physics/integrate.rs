//! Velocity-Verlet half steps of `fix nve/sphere` (LAMMPS `FixNVESphere`, spec §9).

/// The per-atom factors `dtfm = dtf/m` and `dtirotate = dtfrot/(r·r·m)` with
/// `dtf = ½·dt·ftm2v` and `dtfrot = dtf/inertia`, exactly as LAMMPS forms them.
#[inline]
pub fn sphere_factors(dt: f64, ftm2v: f64, inertia: f64, m: f64, r: f64) -> (f64, f64) {
    let dtf = 0.5 * dt * ftm2v;
    let dtfrot = dtf / inertia;
    sphere_factors_from(dtf, dtfrot, m, r)
}

/// The same factors from `dtf` and `dtfrot` already formed.
#[inline]
pub fn sphere_factors_from(dtf: f64, dtfrot: f64, m: f64, r: f64) -> (f64, f64) {
    (dtf / m, dtfrot / (r * r * m))
}

/// `v + c·f`, component by component (a half-step kick of v by f or of ω by the torque).
#[inline(always)]
pub fn kick(v: [f64; 3], c: f64, f: [f64; 3]) -> [f64; 3] {
    [v[0] + c * f[0], v[1] + c * f[1], v[2] + c * f[2]]
}

/// `x + dtv·v`: the drift of the initial half step.
#[inline(always)]
pub fn drift(x: [f64; 3], dtv: f64, v: [f64; 3]) -> [f64; 3] {
    [x[0] + dtv * v[0], x[1] + dtv * v[1], x[2] + dtv * v[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_are_lammps_expressions() {
        let (dt, m, r) = (2e-7, 1.3e-7, 2e-4);
        let (dtfm, dtirot) = sphere_factors(dt, 1.0, 0.4, m, r);
        let dtf = 0.5 * dt * 1.0;
        assert_eq!(dtfm.to_bits(), (dtf / m).to_bits());
        assert_eq!(dtirot.to_bits(), ((dtf / 0.4) / (r * r * m)).to_bits());
    }

    #[test]
    fn kick_and_drift_componentwise() {
        let v = kick([1.0, -2.0, 0.5], 0.25, [4.0, 8.0, -2.0]);
        assert_eq!(v, [2.0, 0.0, 0.0]);
        assert_eq!(
            drift([1.0, 1.0, 1.0], 0.5, [2.0, -2.0, 0.0]),
            [2.0, 0.0, 1.0]
        );
    }
}
