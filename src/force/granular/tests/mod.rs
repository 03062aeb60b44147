//! Unit tests of the sub-model kernels (normal, damping, tangential, rolling, twisting)
//! against the golden force cases of `shared/golden/granular_cases.json`.
//!
//! The single-step golden cases (`run 0`: history zero and not updated, spec §2) give one
//! contact's force and torques as LAMMPS computed them. [`parts`] calls each kernel the way
//! [`compute_contact`] does; the tests beside each kernel read that kernel's share off the
//! golden numbers (the normal component of the force, its tangential part, the twist about
//! the normal), and [`kernels_compose_to_the_golden_force`] checks the composition bit for
//! bit. A missing golden file fails these tests: it is never a skip.
use super::damping::damp_prefactor;
use super::normal::normal_force;
use super::rolling::RollingLaw;
use super::tangential::{tangential_force, TangentialInput};
use super::twisting::{twisting_torque, TwistingLaw};
use super::vec3::*;
use super::{
    compute_contact, mix, parse_pair_coeff, parse_wall_model, ContactInput, ContactKind,
    GranularModel,
};
use serde_json::Value;

mod damping;
mod normal;
mod rolling;
mod tangential;
mod twisting;

/// One golden contact at setup: the model, the kernel's input and what LAMMPS wrote.
pub(super) struct Single {
    pub name: String,
    pub model: GranularModel,
    pub c: ContactInput,
    /// Contact force on i (for the wall case, the dumped force less fix gravity's share).
    pub f: V3,
    pub torque_i: V3,
    /// Torque on j (pairs only).
    pub torque_j: Option<V3>,
    /// The dumped force on i, bit for bit (for the composition test).
    pub f_dumped: V3,
    /// What fix gravity added before the wall (wall case only, else zero).
    pub f_before: V3,
}

fn golden() -> Value {
    let p = crate::testutil::granular_cases_path();
    let s = std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("golden force cases missing: {}: {e}", p.display()));
    serde_json::from_str(&s).expect("granular_cases.json parses")
}

fn v3(v: &Value) -> V3 {
    let a = v.as_array().expect("a 3-vector");
    [0, 1, 2].map(|k| a[k].as_f64().expect("a number"))
}

fn words_after<'a>(input: &'a str, cmd: &str) -> Vec<Vec<&'a str>> {
    input
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.first() == Some(&cmd)).then(|| w[1..].to_vec())
        })
        .collect()
}

/// The single-step (`run 0`) golden cases as kernel inputs.
pub(super) fn singles() -> Vec<Single> {
    let g = golden();
    let cases = g["cases"].as_array().expect("cases");
    let mut out = vec![];
    for case in cases {
        if case["nsteps"].as_i64() != Some(0) {
            continue;
        }
        let name = case["name"].as_str().unwrap().to_string();
        let input = case["input"].as_str().unwrap();
        let dt = case["dt"].as_f64().unwrap();
        let init = case["initial_state"].as_array().unwrap();
        let out0 = case["output"]["0"].as_array().unwrap();
        let atom = |k: usize| {
            let a = &init[k];
            (
                v3(&a["x"]),
                v3(&a["v"]),
                v3(&a["omega"]),
                0.5 * a["diameter"].as_f64().unwrap(),
                a["rmass"].as_f64().unwrap(),
            )
        };
        let walls = words_after(input, "fix")
            .into_iter()
            .filter(|w| w.get(2) == Some(&"wall/gran"))
            .collect::<Vec<_>>();
        if let Some(w) = walls.first() {
            // fix ID group wall/gran granular MODEL... zplane lo NULL
            assert_eq!(w[3], "granular");
            let (spec, used) = parse_wall_model(&w[4..]).unwrap();
            let rest = &w[4 + used..];
            assert_eq!(rest[0], "zplane", "{name}: the golden wall is a zplane");
            let lo: f64 = rest[1].parse().unwrap();
            let (x, v, om, r, m) = atom(0);
            let grav = words_after(input, "fix")
                .into_iter()
                .find(|w| w.get(2) == Some(&"gravity"))
                .expect("the golden wall case has gravity");
            let mag: f64 = grav[3].parse().unwrap();
            let dir = [5, 6, 7].map(|k| grav[k].parse::<f64>().unwrap());
            let l = dot(dir, dir).sqrt();
            // fix gravity (defined first) adds m*acc to a zero force, then the wall adds
            let f_before = [0, 1, 2].map(|k| 0.0 + m * (mag * (dir[k] / l)));
            let f_dumped = v3(&out0[0]["f"]);
            out.push(Single {
                name,
                model: spec.derive(ContactKind::Wall).unwrap(),
                c: ContactInput {
                    dx: [0.0, 0.0, x[2] - lo],
                    vi: v,
                    vj: [0.0; 3],
                    omegai: om,
                    omegaj: [0.0; 3],
                    ri: r,
                    rj: 0.0,
                    meff: m,
                    dt,
                    history_update: false,
                },
                f: sub(f_dumped, f_before),
                torque_i: v3(&out0[0]["torque"]),
                torque_j: None,
                f_dumped,
                f_before,
            });
            continue;
        }
        let coeffs = words_after(input, "pair_coeff");
        let spec_of = |w: &Vec<&str>| parse_pair_coeff(&w[2..]).unwrap();
        let spec = if coeffs.len() == 1 {
            spec_of(&coeffs[0])
        } else {
            // pair_coeff 1 1 ... and 2 2 ...: the 1-2 pair is mixed
            mix(&spec_of(&coeffs[0]), &spec_of(&coeffs[1])).unwrap()
        };
        let (xi, vi, oi, ri, mi) = atom(0);
        let (xj, vj, oj, rj, mj) = atom(1);
        out.push(Single {
            name,
            model: spec.derive(ContactKind::Pair).unwrap(),
            c: ContactInput {
                dx: sub(xi, xj),
                vi,
                vj,
                omegai: oi,
                omegaj: oj,
                ri,
                rj,
                meff: mi * mj / (mi + mj),
                dt,
                history_update: false,
            },
            f: v3(&out0[0]["f"]),
            torque_i: v3(&out0[0]["torque"]),
            torque_j: Some(v3(&out0[1]["torque"])),
            f_dumped: v3(&out0[0]["f"]),
            f_before: [0.0; 3],
        });
    }
    let names: Vec<&str> = out.iter().map(|s| s.name.as_str()).collect();
    for want in [
        "single_step_pair",
        "single_step_pair_sync",
        "single_step_pair_mixed",
        "single_step_wall",
    ] {
        assert!(
            names.contains(&want),
            "golden case {want} missing: {names:?}"
        );
    }
    out
}

/// Each kernel's output for one contact, called in [`compute_contact`]'s order and with its
/// arithmetic (spec §3–§8).
pub(super) struct Parts {
    pub n: V3,
    pub delta: f64,
    pub reff: f64,
    pub a: f64,
    pub vnnr: f64,
    pub vtr: V3,
    pub relrot: V3,
    pub fnormal: f64,
    pub dpre: f64,
    pub fdamp: f64,
    pub fntot: f64,
    pub fs: V3,
    pub damp_t: f64,
    pub twist: f64,
    pub fr: V3,
}

pub(super) fn parts(s: &Single) -> Parts {
    let (m, c) = (&s.model, &s.c);
    let wall = m.kind == ContactKind::Wall;
    let rsq = dot(c.dx, c.dx);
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
        (c.ri + c.rj, c.ri * c.rj / (c.ri + c.rj))
    };
    assert!(
        rsq < radsum * radsum,
        "{}: the golden contact touches",
        s.name
    );
    let r = rsq.sqrt();
    let delta = radsum - r;
    let n_full = scale(1.0 / r, c.dx);
    let vr = sub(c.vi, c.vj);
    let n = if m.sync {
        unit(sub(c.dx, scale(0.5 * c.dt, vr)))
    } else {
        n_full
    };
    let vnnr = dot(vr, n);
    let vt = sub(vr, scale(vnnr, n));
    let wr = [0, 1, 2].map(|k| c.ri * c.omegai[k] + c.rj * c.omegaj[k]);
    let vtr = sub(vt, cross(wr, n));
    let a = (delta * reff).sqrt();
    let fnormal = normal_force(m.normal, m.kn, a, delta);
    let dpre = damp_prefactor(m.damping, m.damp, c.meff, a, fnormal, delta);
    let fdamp = -dpre * vnnr;
    let mut fntot = fnormal + fdamp;
    if m.limit_damping && fntot < 0.0 {
        fntot = 0.0;
    }
    let fncrit = fntot.abs();
    let mut h = vec![0.0; m.history_size()];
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
        history_update: false,
    };
    let (fs, damp_t) = tangential_force(m.tangential, m.kt, m.xt, m.mu, &tin, &mut h[..ts]);
    let relrot = sub(c.omegai, c.omegaj);
    let twist = match (m.twisting, m.history.twisting) {
        (TwistingLaw::None, _) => 0.0,
        (law, Some(wi)) => twisting_torque(
            law,
            dot(relrot, n),
            c.dt,
            a,
            fncrit,
            damp_t,
            false,
            &mut h[wi],
        ),
        (_, None) => panic!("a twisting model has a history slot"),
    };
    assert_eq!(
        m.rolling,
        RollingLaw::None,
        "no golden case has a rolling model"
    );
    Parts {
        n,
        delta,
        reff,
        a,
        vnnr,
        vtr,
        relrot,
        fnormal,
        dpre,
        fdamp,
        fntot,
        fs,
        damp_t,
        twist,
        fr: [0.0; 3],
    }
}

/// |a − b| within `rel` of `scale` (a kernel's share read off the golden force is a
/// projection, so it agrees to rounding, not bit for bit).
pub(super) fn close(a: f64, b: f64, scale: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * scale.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn kernels_compose_to_the_golden_force() {
    for s in singles() {
        let p = parts(&s);
        // the force and torques from the parts, assembled as compute_contact does
        let f = add(scale(p.fntot, p.n), p.fs);
        let tq = scale(-1.0, cross(p.n, p.fs));
        let wall = s.model.kind == ContactKind::Wall;
        let (mut ti, mut tj) = if wall {
            (scale(s.c.ri, tq), [0.0; 3])
        } else {
            (
                scale(s.c.ri - 0.5 * p.delta, tq),
                scale(s.c.rj - 0.5 * p.delta, tq),
            )
        };
        if s.model.twisting != TwistingLaw::None {
            let tw = scale(p.twist, p.n);
            ti = add(ti, tw);
            if !wall {
                tj = sub(tj, tw);
            }
        }
        assert_eq!(add(s.f_before, f), s.f_dumped, "{}: force", s.name);
        assert_eq!(ti, s.torque_i, "{}: torque on i", s.name);
        if let Some(t) = s.torque_j {
            assert_eq!(tj, t, "{}: torque on j", s.name);
        }
        // and the contact kernel itself gives the same
        let mut h = vec![0.0; s.model.history_size()];
        let o = compute_contact(&s.model, &s.c, &mut h).expect("touching");
        assert_eq!((o.f, o.torque_i), (f, ti), "{}", s.name);
        assert_eq!(
            (o.fn_normal, o.fn_tot, o.fs),
            (p.fnormal, p.fntot, p.fs),
            "{}",
            s.name
        );
        assert_eq!(o.twist, p.twist, "{}", s.name);
        let _ = (p.reff, p.a, p.vtr, p.relrot, p.dpre, p.damp_t, p.fr);
    }
}
