//! The damping kernel (`damp_prefactor`, spec §5) against the golden force cases.
use super::super::damping::{damp_prefactor, DampingLaw};
use super::*;

/// `coeff_restitution` damps like `tsuji` (damp·sqrt(meff·Fn/δ)); its share of the golden
/// normal force is f·n − Fn(elastic), and it opposes the normal relative velocity.
#[test]
fn damping_share_of_the_golden_force() {
    for s in singles() {
        let p = parts(&s);
        assert_eq!(s.model.damping, DampingLaw::Tsuji, "{}", s.name);
        let q = (s.c.meff * p.fnormal / p.delta).sqrt();
        assert_eq!(p.dpre, s.model.damp * q, "{}", s.name);
        let share = dot(s.f, p.n) - p.fnormal;
        assert!(
            close(share, -p.dpre * p.vnnr, len(s.f), 1e-12),
            "{}: damping share {} vs kernel {}",
            s.name,
            share,
            -p.dpre * p.vnnr
        );
        // approaching (vnnr < 0 along n = xi − xj) is resisted: the share is repulsive
        assert_eq!(share > 0.0, p.vnnr < 0.0, "{}", s.name);
    }
}

#[test]
fn the_other_laws() {
    let (damp, meff, a, fnormal, delta) = (0.3, 2e-6, 1e-4, 0.5, 2e-5);
    let pre = |law| damp_prefactor(law, damp, meff, a, fnormal, delta);
    assert_eq!(pre(DampingLaw::None), 0.0);
    assert_eq!(pre(DampingLaw::Velocity), damp);
    assert_eq!(pre(DampingLaw::MassVelocity), damp * meff);
    assert_eq!(pre(DampingLaw::Viscoelastic), damp * meff * a);
    // tsuji at zero overlap: C's MAX(0, x) guards the square root
    assert_eq!(
        damp_prefactor(DampingLaw::Tsuji, damp, meff, a, fnormal, 0.0),
        0.0
    );
}
