//! The tangential kernel (`tangential_force`, spec §6) against the golden force cases.
use super::*;

/// The golden force less its normal component is the tangential kernel's force, and the
/// golden torques less the twist are −(r − δ/2)·(n × fs) (r for a wall).
#[test]
fn tangential_part_of_the_golden_force() {
    for s in singles() {
        let p = parts(&s);
        let ft = sub(s.f, scale(dot(s.f, p.n), p.n));
        for k in 0..3 {
            assert!(
                close(ft[k], p.fs[k], len(s.f), 1e-12),
                "{}: tangential force {:?} vs kernel {:?}",
                s.name,
                ft,
                p.fs
            );
        }
        assert!(
            close(dot(p.fs, p.n), 0.0, len(p.fs), 1e-12),
            "{}: fs ⟂ n",
            s.name
        );
        let wall = s.model.kind == ContactKind::Wall;
        let arm_i = if wall { s.c.ri } else { s.c.ri - 0.5 * p.delta };
        let ti = sub(s.torque_i, scale(p.twist, p.n));
        let want = scale(-arm_i, cross(p.n, p.fs));
        for k in 0..3 {
            assert!(
                close(ti[k], want[k], len(s.torque_i), 1e-12),
                "{}: torque on i {:?} vs {:?}",
                s.name,
                ti,
                want
            );
        }
        // with zero history (run 0) Mindlin's force is its damping, −damp_t·vtr, below the
        // Coulomb limit
        let fs0 = scale(-p.damp_t, p.vtr);
        if len(fs0) <= s.model.mu * p.fntot.abs() {
            for k in 0..3 {
                assert!(close(p.fs[k], fs0[k], len(fs0), 1e-12), "{}", s.name);
            }
        }
    }
}
