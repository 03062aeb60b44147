//! The twisting kernel (`twisting_torque`, spec §8) against the golden force cases.
use super::super::twisting::{twist_core, TwistingLaw};
use super::*;

/// The golden torque's component along the normal is the twisting torque (the tangential
/// and rolling torques are perpendicular to n); without a twisting model it is zero.
#[test]
fn twist_about_the_normal_of_the_golden_torque() {
    let mut with_twist = 0;
    for s in singles() {
        let p = parts(&s);
        let along = dot(s.torque_i, p.n);
        if s.model.twisting == TwistingLaw::None {
            assert_eq!(p.twist, 0.0);
            assert!(
                close(along, 0.0, len(s.torque_i), 1e-12),
                "{}: {along}",
                s.name
            );
            continue;
        }
        with_twist += 1;
        assert!(
            close(along, p.twist, len(s.torque_i), 1e-12),
            "{}: torque·n = {along} vs twisting_torque {}",
            s.name,
            p.twist
        );
        if let Some(tj) = s.torque_j {
            // j gets the opposite twist
            let along_j = dot(tj, p.n);
            assert!(close(along_j, -p.twist, len(tj), 1e-12), "{}", s.name);
        }
        // Marshall with zero history: only the damping term, −(damp_t·a²/2)·(relrot·n)
        let magtwist = dot(p.relrot, p.n);
        let want = -(0.5 * p.damp_t * p.a * p.a) * magtwist;
        assert!(close(p.twist, want, want, 1e-12), "{}", s.name);
    }
    assert!(
        with_twist >= 2,
        "golden cases with twisting marshall: {with_twist}"
    );
}

#[test]
fn coulomb_limit_caps_the_twist() {
    // k·h above μ·Fncrit: |Mt| = μ·Fncrit, opposite to the twist, and the history is reset
    let mut h = 1.0;
    let mt = twist_core(10.0, 0.0, 0.5, 2.0, 1e-3, 1.0, false, &mut h);
    assert_eq!(mt, -0.5);
    assert_eq!(h, 0.5 / 10.0);
}
