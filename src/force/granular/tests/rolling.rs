//! The rolling kernel (`rolling_force`, SDS, spec §7).
//!
//! No golden force case has a rolling model (`shared/golden/granular_cases.json` uses
//! none; the validation cases with `rolling sds` compare whole runs, not single contacts),
//! so these tests check the SDS law itself: zero history at setup leaves only the damping
//! term, an update adds vrl·dt to the spring, and the Coulomb limit μ·Fncrit caps |fr|.
use super::super::rolling::rolling_force;
use super::*;

#[test]
fn golden_cases_have_no_rolling_share() {
    for s in singles() {
        assert_eq!(s.model.rolling, RollingLaw::None, "{}", s.name);
        assert_eq!(s.model.history.rolling, None, "{}", s.name);
        assert_eq!(parts(&s).fr, [0.0; 3]);
    }
}

#[test]
fn sds_spring_damping_and_limit() {
    let n = [1.0, 0.0, 0.0];
    let vrl = [0.0, 2e-3, -1e-3];
    let (k, gamma, mu, dt) = (1e3, 1e-2, 0.1, 1e-6);
    // setup: no history update, zero history: fr = −γ·vrl
    let mut h = [0.0; 3];
    let fr = rolling_force(k, gamma, mu, n, n, vrl, dt, 10.0, false, false, &mut h);
    assert_eq!(fr, [0.0, (-gamma) * vrl[1], (-gamma) * vrl[2]]);
    assert_eq!(h, [0.0; 3]);
    // a step: the spring grows by vrl·dt (the history is in the tangent plane already)
    let fr = rolling_force(k, gamma, mu, n, n, vrl, dt, 10.0, false, true, &mut h);
    assert_eq!(h, [0.0, dt * vrl[1], dt * vrl[2]]);
    for c in 1..3 {
        assert_eq!(fr[c], (-k) * h[c] + (-gamma) * vrl[c]);
    }
    // a tiny normal force: |fr| is capped at μ·Fncrit, along the uncapped force
    let mut h = [0.0, 1.0, 0.0];
    let fncrit = 1e-3;
    let fr = rolling_force(k, gamma, mu, n, n, vrl, dt, fncrit, false, false, &mut h);
    assert!(close(len(fr), mu * fncrit, mu * fncrit, 1e-12), "{fr:?}");
    assert!(fr[1] < 0.0);
}
