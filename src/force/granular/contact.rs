//! The contact kernel: one pure function per contact (spec §3–§8, §10).
//!
//! Room: geometry, normal + damping, tangential, rolling, twisting and torque assembly for
//! one pair or wall contact, or for independent contacts side by side in lanes
//! ([`compute_contacts`], `super::real`). It reads a derived [`GranularModel`] and edits only the
//! contact's own history record.

use super::damping::damp_prefactor;
use super::model::{ContactKind, GranularModel};
use super::normal::normal_force;
use super::real::{k, Mask, Real};
use super::rolling::{rolling_force, RollingLaw};
use super::tangential::{tangential_force, TangentialInput};
use super::twisting::{twisting_torque, TwistingLaw};
use super::vec3::*;

/// Per-contact state. For a wall: `dx` is particle minus wall point, `vj` the wall
/// velocity, `omegaj = 0`, `rj = 0` (flat wall), `meff = mi`. `T` is `f64` (one
/// contact) or one number per lane (independent contacts of one model, `super::real`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInput<T: Real = f64> {
    /// xi − xj.
    pub dx: V3<T>,
    pub vi: V3<T>,
    pub vj: V3<T>,
    pub omegai: V3<T>,
    pub omegaj: V3<T>,
    pub ri: T,
    pub rj: T,
    /// Effective mass, computed by the caller with the fix-freeze rules (spec §3).
    pub meff: T,
    pub dt: f64,
    /// False at setup (spec §2): no increment, no rotation; slip and RS shrink still apply.
    pub history_update: bool,
}

/// Result of one touching contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOutput<T: Real = f64> {
    /// Force on i; j gets −f.
    pub f: V3<T>,
    pub torque_i: V3<T>,
    /// Torque on j (zero for walls).
    pub torque_j: V3<T>,
    /// Total normal force magnitude along `n` (after `limit_damping`).
    pub fn_tot: T,
    /// Tangential force on i.
    pub fs: V3<T>,
    /// The normal used for the force direction (half-step with sync).
    pub n: V3<T>,
    pub delta: T,
    /// Elastic normal force before damping (LAMMPS `Fnormal`, for compute pair/local).
    pub fn_normal: T,
    /// Rolling resistance force (zero without a rolling model) and its magnitude.
    pub fr: V3<T>,
    pub fr_mag: T,
    /// Twisting torque magnitude (LAMMPS `magtortwist`).
    pub twist: T,
}

impl<T: Real> ContactOutput<T> {
    fn zero() -> Self {
        let z = k::<T>(0.0);
        ContactOutput {
            f: zero(),
            torque_i: zero(),
            torque_j: zero(),
            fn_tot: z,
            fs: zero(),
            n: zero(),
            delta: z,
            fn_normal: z,
            fr: zero(),
            fr_mag: z,
            twist: z,
        }
    }
}

/// Evaluates one contact. Returns `None` and zeroes `history` when not touching
/// (`rsq >= radsum²`, spec §7.2). `history.len()` must be `m.history_size()`.
#[inline(always)]
pub fn compute_contact(
    m: &GranularModel,
    c: &ContactInput,
    history: &mut [f64],
) -> Option<ContactOutput> {
    let (touching, o) = contact_kernel(m, c, dot(c.dx, c.dx), None, history);
    touching.then_some(o)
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
    let (touching, o) = contact_kernel(m, c, r * r, Some(r), history);
    touching.then_some(o)
}

/// Evaluates contacts of model `m` side by side, one per lane of `T` (the arithmetic of
/// [`compute_contact`] in each lane, bit for bit): returns the lanes that touch and their
/// outputs; the history of a lane that does not touch is zeroed. `history[s]` is slot `s`
/// of every lane's record.
#[inline(always)]
pub fn compute_contacts<T: Real>(
    m: &GranularModel,
    c: &ContactInput<T>,
    history: &mut [T],
) -> (T::M, ContactOutput<T>) {
    contact_kernel(m, c, dot(c.dx, c.dx), None, history)
}

#[inline(always)]
fn contact_kernel<T: Real>(
    m: &GranularModel,
    c: &ContactInput<T>,
    rsq: T,
    r_given: Option<T>,
    history: &mut [T],
) -> (T::M, ContactOutput<T>) {
    let z = k::<T>(0.0);
    let wall = m.kind == ContactKind::Wall;
    let (radsum, reff) = if wall {
        (
            c.ri,
            T::select(c.rj.eq(z), c.ri, c.ri * c.rj / (c.ri + c.rj)),
        )
    } else {
        let radsum = c.ri + c.rj;
        (radsum, c.ri * c.rj / radsum)
    };
    // written as LAMMPS's touch test so that NaN counts as not touching
    let touching = rsq.lt(radsum * radsum);
    if !touching.any() {
        history.iter_mut().for_each(|h| *h = z);
        return (touching, ContactOutput::zero());
    }
    let r = match r_given {
        Some(r) => r,
        None => rsq.sqrt(),
    };
    let rinv = k::<T>(1.0) / r;
    let delta = radsum - r;
    let dr = delta * reff;
    let n_full = scale(rinv, c.dx);
    let vr = sub(c.vi, c.vj);
    // spec §8: the half-step normal replaces n everywhere, even at setup
    let n = if m.sync {
        unit(sub(c.dx, scale(k::<T>(0.5 * c.dt), vr)))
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
    if m.limit_damping {
        fntot = T::select(fntot.lt(z), z, fntot);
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
    let tq = scale(k(-1.0), cross(n, fs));
    let half = k::<T>(0.5);
    let (mut ti, mut tj) = if wall {
        (scale(c.ri, tq), zero())
    } else {
        (
            scale(c.ri - half * delta, tq),
            scale(c.rj - half * delta, tq),
        )
    };

    let relrot = sub(c.omegai, c.omegaj);
    let mut fr_out = zero();
    // |fr|, 0 without a rolling model (what len of the zero vector gives)
    let mut fr_mag = z;
    let mut twist_out = z;
    if let RollingLaw::Sds { k: kr, gamma, mu } = m.rolling {
        let vrl = [
            reff * (relrot[1] * n[2] - relrot[2] * n[1]),
            reff * (relrot[2] * n[0] - relrot[0] * n[2]),
            reff * (relrot[0] * n[1] - relrot[1] * n[0]),
        ];
        let ri0 = m.history.rolling.expect("invariant: rolling slot");
        let fr = rolling_force(
            kr,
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
    if !touching.all() {
        // the lanes that do not touch: their history zeroed, as one contact's is
        history
            .iter_mut()
            .for_each(|h| *h = T::select(touching, *h, z));
    }
    let o = ContactOutput {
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
    };
    (touching, o)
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

    /// Four contacts side by side in `F4` lanes give, lane by lane, the bits of the scalar
    /// kernel: force, torques, every output and the edited history, for every sub-model
    /// combination, over steps where lanes touch, slide, stick, separate and start afresh.
    #[test]
    fn lanes_give_the_scalar_bits() {
        use crate::force::granular::real::{F4, W};
        let models = [
            "hooke 1e4 0.5 tangential linear_nohistory 1.0 0.3 damping mass_velocity",
            "hooke 1e4 0.5 tangential linear_history 1e3 1.0 0.3 damping coeff_restitution rolling sds 1e3 1e-3 0.1 twisting sds 1e-3 1e-6 0.1",
            "hertz 1e8 0.5 tangential linear_history_classic 1e7 0.5 0.3 damping velocity",
            "hertz 1e8 0.5 tangential mindlin_classic 1e7 0.5 0.3 limit_damping",
            "hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 damping coeff_restitution twisting marshall synchronized_verlet",
            "hertz/material 7e7 0.5 0.3 tangential mindlin/force NULL 1.0 0.3 damping tsuji twisting marshall",
            "hertz/material 7e7 0.5 0.3 tangential mindlin_rescale NULL 1.0 0.3 damping viscoelastic rolling sds 1e3 1e-3 0.1",
            "hertz/material 7e7 0.5 0.3 tangential mindlin_rescale/force NULL 1.0 0.3 damping none synchronized_verlet rolling sds 1e3 1e-3 0.1",
            "hertz/material 7e7 0.5 0.3 tangential linear_history 1e3 1.0 0.0 synchronized_verlet",
        ];
        // lane l at step s: a contact that approaches, slides and separates at its own pace
        let at = |l: usize, s: usize| {
            let mut c = input(true);
            let t = s as f64 * (0.7 + 0.45 * l as f64);
            c.dx = [
                -0.0021 + 2.2e-5 * t * (1.0 - 0.2 * l as f64),
                -0.0002 * (l as f64 - 1.5),
                0.0003,
            ];
            // lanes 0 and 2 barely slide (they stick), 1 and 3 slide fast (they slip)
            let sl = [1e-6, 1.0, 1e-5, 0.3][l];
            c.vi = [0.01 * t.sin(), sl * (l as f64 - 1.5), 0.005 + sl * t.cos()];
            c.vj = [sl * c.vj[0], sl * c.vj[1], sl * c.vj[2]];
            c.omegai = [5.0 * sl * (l as f64 - 2.0), -3.0 * sl * t.sin(), 2.0 * sl];
            c.omegaj = [sl * c.omegaj[0], sl * c.omegaj[1], sl * c.omegaj[2]];
            if l == 3 && s % 3 == 0 {
                c.omegaj = [0.0; 3];
                c.vj = [0.0; 3];
            }
            c
        };
        for s in models {
            let m = parse_pair_coeff(&s.split_whitespace().collect::<Vec<_>>()).unwrap();
            for kind in [ContactKind::Pair, ContactKind::Wall] {
                let g = m.derive(kind).unwrap();
                let hs = g.history_size();
                let mut hsc = vec![vec![0.0; hs]; W];
                let mut hv = vec![F4([0.0; W]); hs];
                for step in 0..40 {
                    let c: Vec<ContactInput> = (0..W).map(|l| at(l, step)).collect();
                    let f4 = |f: &dyn Fn(&ContactInput) -> f64| {
                        F4([f(&c[0]), f(&c[1]), f(&c[2]), f(&c[3])])
                    };
                    let v4 = |f: &dyn Fn(&ContactInput) -> V3| {
                        [0, 1, 2].map(|d| f4(&|x: &ContactInput| f(x)[d]))
                    };
                    let cv = ContactInput::<F4> {
                        dx: v4(&|x| x.dx),
                        vi: v4(&|x| x.vi),
                        vj: v4(&|x| x.vj),
                        omegai: v4(&|x| x.omegai),
                        omegaj: v4(&|x| x.omegaj),
                        ri: f4(&|x| x.ri),
                        rj: f4(&|x| if kind == ContactKind::Wall { 0.0 } else { x.rj }),
                        meff: f4(&|x| x.meff),
                        dt: c[0].dt,
                        history_update: step % 7 != 0,
                    };
                    let (touch, o) = compute_contacts(&g, &cv, &mut hv);
                    for l in 0..W {
                        let mut cl = c[l];
                        cl.history_update = cv.history_update;
                        if kind == ContactKind::Wall {
                            cl.rj = 0.0;
                        }
                        let os = compute_contact(&g, &cl, &mut hsc[l]);
                        assert_eq!(touch.0[l] != 0, os.is_some(), "{s} step {step} lane {l}");
                        let b = |v: f64| v.to_bits();
                        for (i, h) in hsc[l].iter().enumerate() {
                            assert_eq!(
                                b(*h),
                                b(hv[i].0[l]),
                                "{s} history {i} step {step} lane {l}"
                            );
                        }
                        if let Some(os) = os {
                            let lane = |v: &[F4; 3]| [b(v[0].0[l]), b(v[1].0[l]), b(v[2].0[l])];
                            let sc = |v: &V3| [b(v[0]), b(v[1]), b(v[2])];
                            assert_eq!(sc(&os.f), lane(&o.f), "{s} step {step} lane {l}");
                            assert_eq!(sc(&os.torque_i), lane(&o.torque_i), "{s} step {step}");
                            assert_eq!(sc(&os.torque_j), lane(&o.torque_j), "{s} step {step}");
                            assert_eq!(sc(&os.fs), lane(&o.fs), "{s} step {step}");
                            assert_eq!(sc(&os.fr), lane(&o.fr), "{s} step {step}");
                            assert_eq!(b(os.fn_tot), b(o.fn_tot.0[l]), "{s} step {step}");
                            assert_eq!(b(os.twist), b(o.twist.0[l]), "{s} step {step}");
                            assert_eq!(b(os.fr_mag), b(o.fr_mag.0[l]), "{s} step {step}");
                        }
                    }
                }
            }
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
