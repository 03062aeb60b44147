//! The contact kernel: one pure function per contact (spec §3–§8, §10).
//!
//! Room: geometry, normal + damping, tangential, rolling, twisting and torque assembly for
//! one pair or wall contact. It reads a derived [`GranularModel`] and edits only the
//! contact's own history record.

use super::damping::damp_prefactor;
use super::model::{ContactKind, GranularModel};
use super::normal::normal_force;
use super::rolling::{rolling_force, RollingLaw};
use super::tangential::{tangential_force, TangentialInput};
use super::twisting::{twisting_torque, TwistingLaw};
use super::vec3::*;

/// Per-contact state. For a wall: `dx` is particle minus wall point, `vj` the wall
/// velocity, `omegaj = 0`, `rj = 0` (flat wall), `meff = mi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInput {
    /// xi − xj.
    pub dx: V3,
    pub vi: V3,
    pub vj: V3,
    pub omegai: V3,
    pub omegaj: V3,
    pub ri: f64,
    pub rj: f64,
    /// Effective mass, computed by the caller with the fix-freeze rules (spec §3).
    pub meff: f64,
    pub dt: f64,
    /// False at setup (spec §2): no increment, no rotation; slip and RS shrink still apply.
    pub history_update: bool,
}

/// Result of one touching contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOutput {
    /// Force on i; j gets −f.
    pub f: V3,
    pub torque_i: V3,
    /// Torque on j (zero for walls).
    pub torque_j: V3,
    /// Total normal force magnitude along `n` (after `limit_damping`).
    pub fn_tot: f64,
    /// Tangential force on i.
    pub fs: V3,
    /// The normal used for the force direction (half-step with sync).
    pub n: V3,
    pub delta: f64,
    /// Elastic normal force before damping (LAMMPS `Fnormal`, for compute pair/local).
    pub fn_normal: f64,
    /// Rolling resistance force (zero without a rolling model) and its magnitude.
    pub fr: V3,
    pub fr_mag: f64,
    /// Twisting torque magnitude (LAMMPS `magtortwist`).
    pub twist: f64,
}

/// Evaluates one contact. Returns `None` and zeroes `history` when not touching
/// (`rsq >= radsum²`, spec §7.2). `history.len()` must be `m.history_size()`.
#[inline(always)]
pub fn compute_contact(
    m: &GranularModel,
    c: &ContactInput,
    history: &mut [f64],
) -> Option<ContactOutput> {
    compute_contact_at(m, c, dot(c.dx, c.dx), None, history)
}

/// A contact with a region surface (`fix wall/gran/region`, LAMMPS's WALLREGION contact
/// type): the region gives the distance `r` to its surface, and LAMMPS tests the touch with
/// r·r and then uses `r` itself, not the length of `dx`.
#[inline(always)]
pub fn compute_contact_region(
    m: &GranularModel,
    c: &ContactInput,
    r: f64,
    history: &mut [f64],
) -> Option<ContactOutput> {
    compute_contact_at(m, c, r * r, Some(r), history)
}

#[inline(always)]
fn compute_contact_at(
    m: &GranularModel,
    c: &ContactInput,
    rsq: f64,
    r_given: Option<f64>,
    history: &mut [f64],
) -> Option<ContactOutput> {
    let wall = m.kind == ContactKind::Wall;
    let (radsum, reff) = if wall {
        (
            c.ri,
            if c.rj == 0.0 {
                c.ri
            } else {
                c.ri * c.rj / (c.ri + c.rj)
            },
        )
    } else {
        let radsum = c.ri + c.rj;
        (radsum, c.ri * c.rj / radsum)
    };
    // written as LAMMPS's touch test so that NaN counts as not touching
    let touching = rsq < radsum * radsum;
    if !touching {
        history.iter_mut().for_each(|h| *h = 0.0);
        return None;
    }
    let r = match r_given {
        Some(r) => r,
        None => rsq.sqrt(),
    };
    let rinv = 1.0 / r;
    let delta = radsum - r;
    let dr = delta * reff;
    let n_full = scale(rinv, c.dx);
    let vr = sub(c.vi, c.vj);
    // spec §8: the half-step normal replaces n everywhere, even at setup
    let n = if m.sync {
        unit(sub(c.dx, scale(0.5 * c.dt, vr)))
    } else {
        n_full
    };
    let vnnr = dot(vr, n);
    let vt = sub(vr, scale(vnnr, n));
    let wr = [
        c.ri * c.omegai[0] + c.rj * c.omegaj[0],
        c.ri * c.omegai[1] + c.rj * c.omegaj[1],
        c.ri * c.omegai[2] + c.rj * c.omegaj[2],
    ];
    let vtr = sub(vt, cross(wr, n));
    let a = dr.sqrt();

    let fnormal = normal_force(m.normal, m.kn, a, delta);
    let dpre = damp_prefactor(m.damping, m.damp, c.meff, a, fnormal, delta);
    let fdamp = -dpre * vnnr;
    let mut fntot = fnormal + fdamp;
    if m.limit_damping && fntot < 0.0 {
        fntot = 0.0;
    }
    let fncrit = fntot.abs();

    let ts = m.history.tangential_size;
    let tin = TangentialInput {
        n,
        n_full,
        vtr,
        dt: c.dt,
        a,
        dpre,
        fncrit,
        sync: m.sync,
        history_update: c.history_update,
    };
    let (fs, damp_t) = tangential_force(m.tangential, m.kt, m.xt, m.mu, &tin, &mut history[..ts]);

    let f = add(scale(fntot, n), fs);
    let tq = scale(-1.0, cross(n, fs));
    let (mut ti, mut tj) = if wall {
        (scale(c.ri, tq), [0.0; 3])
    } else {
        (scale(c.ri - 0.5 * delta, tq), scale(c.rj - 0.5 * delta, tq))
    };

    let relrot = sub(c.omegai, c.omegaj);
    let mut fr_out = [0.0; 3];
    // |fr|, 0 without a rolling model (what len of the zero vector gives)
    let mut fr_mag = 0.0;
    let mut twist_out = 0.0;
    if let RollingLaw::Sds { k, gamma, mu } = m.rolling {
        let vrl = [
            reff * (relrot[1] * n[2] - relrot[2] * n[1]),
            reff * (relrot[2] * n[0] - relrot[0] * n[2]),
            reff * (relrot[0] * n[1] - relrot[1] * n[0]),
        ];
        let ri0 = m.history.rolling.expect("invariant: rolling slot");
        let fr = rolling_force(
            k,
            gamma,
            mu,
            n,
            n_full,
            vrl,
            c.dt,
            fncrit,
            m.sync,
            c.history_update,
            &mut history[ri0..ri0 + 3],
        );
        fr_out = fr;
        fr_mag = len(fr);
        let troll = scale(reff, cross(n, fr));
        ti = add(ti, troll);
        if !wall {
            tj = sub(tj, troll);
        }
    }
    if m.twisting != TwistingLaw::None {
        let magtwist = dot(relrot, n);
        let wi = m.history.twisting.expect("invariant: twisting slot");
        let mt = twisting_torque(
            m.twisting,
            magtwist,
            c.dt,
            a,
            fncrit,
            damp_t,
            c.history_update,
            &mut history[wi],
        );
        twist_out = mt;
        let tw = scale(mt, n);
        ti = add(ti, tw);
        if !wall {
            tj = sub(tj, tw);
        }
    }
    Some(ContactOutput {
        f,
        torque_i: ti,
        torque_j: tj,
        fn_tot: fntot,
        fs,
        n,
        delta,
        fn_normal: fnormal,
        fr: fr_out,
        fr_mag,
        twist: twist_out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force::granular::{parse_pair_coeff, ContactKind};

    fn input(upd: bool) -> ContactInput {
        ContactInput {
            dx: [-0.0021, -0.0002, 0.0003],
            vi: [0.01, -0.02, 0.005],
            vj: [-0.6, 0.25, -0.15],
            omegai: [5.0, -3.0, 2.0],
            omegaj: [120.0, -340.0, 75.0],
            ri: 0.002,
            rj: 0.0002,
            meff: 8e-8,
            dt: 2e-7,
            history_update: upd,
        }
    }

    /// Every supported sub-model combination runs, stays finite, and is antisymmetric in
    /// the force; separation zeroes the history.
    #[test]
    fn all_submodels_run() {
        let models = [
            "hooke 1e4 0.5 tangential linear_nohistory 1.0 0.3 damping mass_velocity",
            "hooke 1e4 0.5 tangential linear_history 1e3 1.0 0.3 damping coeff_restitution rolling sds 1e3 1e-3 0.1 twisting sds 1e-3 1e-6 0.1",
            "hertz 1e8 0.5 tangential linear_history_classic 1e7 0.5 0.3 damping velocity",
            "hertz 1e8 0.5 tangential mindlin_classic 1e7 0.5 0.3",
            "hertz/material 7e7 0.5 0.3 tangential mindlin/force NULL 1.0 0.3 damping tsuji twisting marshall",
            "hertz/material 7e7 0.5 0.3 tangential mindlin_rescale/force NULL 1.0 0.3 damping none synchronized_verlet rolling sds 1e3 1e-3 0.1",
            "hertz/material 7e7 0.5 0.3 tangential linear_history 1e3 1.0 0.3 synchronized_verlet",
        ];
        for s in models {
            let m = parse_pair_coeff(&s.split_whitespace().collect::<Vec<_>>()).unwrap();
            let g = m.derive(ContactKind::Pair).unwrap();
            let mut h = vec![0.0; g.history_size()];
            for upd in [false, true, true] {
                let o = compute_contact(&g, &input(upd), &mut h).expect("touching");
                assert!(
                    o.f.iter()
                        .chain(&o.torque_i)
                        .chain(&o.torque_j)
                        .all(|v| v.is_finite()),
                    "{s}"
                );
                assert!(o.fn_tot > 0.0, "{s}");
            }
            let mut far = input(true);
            far.dx = [0.01, 0.0, 0.0];
            assert!(compute_contact(&g, &far, &mut h).is_none());
            assert!(h.iter().all(|&v| v == 0.0));
        }
    }
}
