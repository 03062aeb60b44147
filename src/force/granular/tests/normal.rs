//! The normal kernel (`normal_force`, spec §4) against the golden force cases.
use super::super::normal::{normal_force, NormalLaw};
use super::*;

/// The golden force's component along the contact normal is the normal kernel's elastic
/// force plus the damping kernel's share (no `limit_damping` in these cases).
#[test]
fn normal_component_of_the_golden_force() {
    for s in singles() {
        let p = parts(&s);
        assert!(!s.model.limit_damping || p.fntot > 0.0);
        let along = dot(s.f, p.n);
        assert!(
            close(along - p.fdamp, p.fnormal, len(s.f), 1e-12),
            "{}: f·n − fdamp = {} vs normal_force {}",
            s.name,
            along - p.fdamp,
            p.fnormal
        );
        // Hertz (hertz/material here): F = kn·a·δ with a = sqrt(δ·Reff)
        assert_eq!(s.model.normal, NormalLaw::Hertz, "{}", s.name);
        assert_eq!(p.fnormal, s.model.kn * p.a * p.delta, "{}", s.name);
        assert!(p.fnormal > 0.0, "{}: overlapping spheres repel", s.name);
    }
}

#[test]
fn hooke_is_linear_in_the_overlap() {
    assert_eq!(normal_force(NormalLaw::Hooke, 1e4, 0.3, 2e-4), 1e4 * 2e-4);
    assert_eq!(
        normal_force(NormalLaw::Hertz, 1e4, 0.3, 2e-4),
        1e4 * 0.3 * 2e-4
    );
}
