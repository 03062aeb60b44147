//! Replays every golden case of `shared/golden/granular_cases.json` with the lmp-rs
//! granular kernel and a minimal in-test run loop (spec §2, §9–§11), comparing x, v, ω, f
//! and τ bit for bit. Also checks the RNG sequences (spec §12).

use lmp_rs::force::granular::{
    compute_contact, mix, parse_pair_coeff, parse_wall_model, ContactInput, ContactKind,
    GranularModel, ModelSpec,
};
use lmp_rs::random::{RanMars, RanPark};
use serde_json::Value;
use std::collections::{BTreeSet, HashMap};

const KB: f64 = 1.3806504e-23;

fn golden() -> Value {
    let p = lmp_rs::testutil::granular_cases_path();
    let s = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&s).unwrap()
}

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    ]
}

fn num(w: &str) -> f64 {
    w.parse().unwrap()
}

/// Type range `*`, `n`, `n*`, `*m`, `n*m` → inclusive (lo, hi).
fn range(w: &str, ntypes: usize) -> (usize, usize) {
    if let Some((a, b)) = w.split_once('*') {
        let lo = if a.is_empty() { 1 } else { a.parse().unwrap() };
        let hi = if b.is_empty() {
            ntypes
        } else {
            b.parse().unwrap()
        };
        (lo, hi)
    } else {
        let n = w.parse().unwrap();
        (n, n)
    }
}

#[allow(clippy::large_enum_variant)]
enum Fix {
    Nve {
        group: BTreeSet<usize>,
    },
    Freeze {
        group: BTreeSet<usize>,
    },
    Gravity {
        group: BTreeSet<usize>,
        mag: f64,
        dir: [f64; 3],
    },
    Wall {
        group: BTreeSet<usize>,
        model: GranularModel,
        axis: usize,
        lo: f64,
        hi: f64,
    },
    Langevin {
        group: BTreeSet<usize>,
        t0: f64,
        t1: f64,
        damp: f64,
        rng: RanMars,
        omega: bool,
        zero: bool,
        ratio: Vec<f64>,
    },
}

struct Snap {
    x: Vec<[f64; 3]>,
    v: Vec<[f64; 3]>,
    w: Vec<[f64; 3]>,
    f: Vec<[f64; 3]>,
    t: Vec<[f64; 3]>,
}

/// Runs one case; returns the snapshot after every step (index = step).
fn run_case(case: &Value) -> Vec<Snap> {
    let st = case["initial_state"].as_array().unwrap();
    let n = st.len();
    let mut x: Vec<[f64; 3]> = st.iter().map(|a| v3(&a["x"])).collect();
    let mut v: Vec<[f64; 3]> = st.iter().map(|a| v3(&a["v"])).collect();
    let mut w: Vec<[f64; 3]> = st.iter().map(|a| v3(&a["omega"])).collect();
    let rad: Vec<f64> = st
        .iter()
        .map(|a| 0.5 * a["diameter"].as_f64().unwrap())
        .collect();
    let m: Vec<f64> = st.iter().map(|a| a["rmass"].as_f64().unwrap()).collect();
    let typ: Vec<usize> = st
        .iter()
        .map(|a| a["type"].as_u64().unwrap() as usize)
        .collect();
    for (i, a) in st.iter().enumerate() {
        assert_eq!(
            a["id"].as_u64().unwrap() as usize,
            i + 1,
            "atoms listed in id order"
        );
    }

    // --- a minimal interpreter of the case's input script ---
    let input = case["input"].as_str().unwrap();
    let mut ntypes = 1;
    let mut groups: HashMap<String, BTreeSet<usize>> = HashMap::new();
    groups.insert("all".into(), (0..n).collect());
    let mut explicit: HashMap<(usize, usize), ModelSpec> = HashMap::new();
    let mut fixes: Vec<Fix> = Vec::new();
    let mut dt = 1e-8;
    let mut nsteps = 0usize;
    for line in input.lines() {
        let line = line.split('#').next().unwrap();
        let wd: Vec<&str> = line.split_whitespace().collect();
        if wd.is_empty() {
            continue;
        }
        match wd[0] {
            "create_box" => ntypes = wd[1].parse().unwrap(),
            "group" => {
                assert_eq!(wd[2], "id");
                let ids = wd[3..]
                    .iter()
                    .map(|s| s.parse::<usize>().unwrap() - 1)
                    .collect();
                groups.insert(wd[1].into(), ids);
            }
            "timestep" => dt = num(wd[1]),
            "run" => nsteps = wd[1].parse().unwrap(),
            "pair_style" => assert_eq!(wd[1], "granular"),
            "pair_coeff" => {
                let spec = parse_pair_coeff(&wd[3..]).unwrap();
                let (ilo, ihi) = range(wd[1], ntypes);
                let (jlo, jhi) = range(wd[2], ntypes);
                for i in ilo..=ihi {
                    for j in jlo..=jhi {
                        explicit.insert((i.min(j), i.max(j)), spec);
                    }
                }
            }
            "fix" => {
                let group = groups[wd[2]].clone();
                let a = &wd[4..];
                fixes.push(match wd[3] {
                    "nve/sphere" => Fix::Nve { group },
                    "freeze" => Fix::Freeze { group },
                    "gravity" => {
                        assert_eq!(a[1], "vector");
                        Fix::Gravity {
                            group,
                            mag: num(a[0]),
                            dir: [num(a[2]), num(a[3]), num(a[4])],
                        }
                    }
                    "wall/gran" => {
                        assert_eq!(a[0], "granular");
                        let (spec, used) = parse_wall_model(&a[1..]).unwrap();
                        let rest = &a[1 + used..];
                        let axis = match rest[0] {
                            "xplane" => 0,
                            "yplane" => 1,
                            "zplane" => 2,
                            other => panic!("wall {other} not replayed"),
                        };
                        let bound = |s: &str, d: f64| if s == "NULL" { d } else { num(s) };
                        assert_eq!(rest.len(), 3, "no wiggle/shear/contacts in golden cases");
                        Fix::Wall {
                            group,
                            model: spec.derive(ContactKind::Wall).unwrap(),
                            axis,
                            lo: bound(rest[1], -1e20),
                            hi: bound(rest[2], 1e20),
                        }
                    }
                    "langevin" => {
                        let mut ratio = vec![1.0; ntypes + 1];
                        let (mut omega, mut zero) = (false, false);
                        let mut k = 4;
                        while k < a.len() {
                            match a[k] {
                                "omega" => omega = a[k + 1] == "yes",
                                "zero" => zero = a[k + 1] == "yes",
                                "tally" => {}
                                "scale" => {
                                    ratio[a[k + 1].parse::<usize>().unwrap()] = num(a[k + 2]);
                                    k += 1;
                                }
                                other => panic!("langevin keyword {other} not replayed"),
                            }
                            k += 2;
                        }
                        Fix::Langevin {
                            group,
                            t0: num(a[0]),
                            t1: num(a[1]),
                            damp: num(a[2]),
                            rng: RanMars::new(a[3].parse::<i64>().unwrap()).unwrap(),
                            omega,
                            zero,
                            ratio,
                        }
                    }
                    other => panic!("fix {other} not replayed"),
                });
            }
            _ => {}
        }
    }
    // init: mix missing I-J pairs, derive every pair model
    let mut models: HashMap<(usize, usize), GranularModel> = HashMap::new();
    for i in 1..=ntypes {
        for j in i..=ntypes {
            let spec = match explicit.get(&(i, j)) {
                Some(s) => *s,
                None => mix(&explicit[&(i, i)], &explicit[&(j, j)]).unwrap(),
            };
            models.insert((i, j), spec.derive(ContactKind::Pair).unwrap());
        }
    }
    let frozen: BTreeSet<usize> = fixes
        .iter()
        .filter_map(|f| {
            if let Fix::Freeze { group } = f {
                Some(group.clone())
            } else {
                None
            }
        })
        .next()
        .unwrap_or_default();
    let nve: BTreeSet<usize> = fixes
        .iter()
        .filter_map(|f| {
            if let Fix::Nve { group } = f {
                Some(group.clone())
            } else {
                None
            }
        })
        .flatten()
        .collect();

    let mut hist: HashMap<(usize, usize), Vec<f64>> = HashMap::new();
    let mut whist: Vec<Vec<f64>> = vec![vec![0.0; 16]; n];

    let forces = |step: usize,
                  upd: bool,
                  x: &[[f64; 3]],
                  v: &[[f64; 3]],
                  w: &[[f64; 3]],
                  hist: &mut HashMap<(usize, usize), Vec<f64>>,
                  whist: &mut Vec<Vec<f64>>,
                  fixes: &mut Vec<Fix>| {
        let mut f = vec![[0.0f64; 3]; n];
        let mut t = vec![[0.0f64; 3]; n];
        for i in 0..n {
            for j in i + 1..n {
                let md = &models[&(typ[i].min(typ[j]), typ[i].max(typ[j]))];
                let h = hist
                    .entry((i, j))
                    .or_insert_with(|| vec![0.0; md.history_size()]);
                let mut meff = m[i] * m[j] / (m[i] + m[j]);
                if frozen.contains(&i) {
                    meff = m[j];
                }
                if frozen.contains(&j) {
                    meff = m[i];
                }
                let c = ContactInput {
                    dx: [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]],
                    vi: v[i],
                    vj: v[j],
                    omegai: w[i],
                    omegaj: w[j],
                    ri: rad[i],
                    rj: rad[j],
                    meff,
                    dt,
                    history_update: upd,
                };
                if let Some(o) = compute_contact(md, &c, h) {
                    for k in 0..3 {
                        f[i][k] += o.f[k];
                        t[i][k] += o.torque_i[k];
                        f[j][k] -= o.f[k];
                        t[j][k] += o.torque_j[k];
                    }
                }
            }
        }
        for fx in fixes.iter_mut() {
            match fx {
                Fix::Nve { .. } => {}
                Fix::Freeze { group } => {
                    for &i in group.iter() {
                        f[i] = [0.0; 3];
                        t[i] = [0.0; 3];
                    }
                }
                Fix::Gravity { group, mag, dir } => {
                    let l = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
                    let acc = [
                        *mag * (dir[0] / l),
                        *mag * (dir[1] / l),
                        *mag * (dir[2] / l),
                    ];
                    for &i in group.iter() {
                        for k in 0..3 {
                            f[i][k] += m[i] * acc[k];
                        }
                    }
                }
                Fix::Wall {
                    group,
                    model,
                    axis,
                    lo,
                    hi,
                } => {
                    for &i in group.iter() {
                        let d1 = x[i][*axis] - *lo;
                        let d2 = *hi - x[i][*axis];
                        let mut dx = [0.0; 3];
                        dx[*axis] = if d1 < d2 { d1 } else { -d2 };
                        let c = ContactInput {
                            dx,
                            vi: v[i],
                            vj: [0.0; 3],
                            omegai: w[i],
                            omegaj: [0.0; 3],
                            ri: rad[i],
                            rj: 0.0,
                            meff: m[i],
                            dt,
                            history_update: upd,
                        };
                        let hs = model.history_size();
                        if let Some(o) = compute_contact(model, &c, &mut whist[i][..hs]) {
                            for k in 0..3 {
                                f[i][k] += o.f[k];
                                t[i][k] += o.torque_i[k];
                            }
                        }
                    }
                }
                Fix::Langevin {
                    group,
                    t0,
                    t1,
                    damp,
                    rng,
                    omega,
                    zero,
                    ratio,
                } => {
                    let mut frac = step as f64;
                    if frac != 0.0 {
                        frac /= nsteps as f64;
                    }
                    let tsqrt = (*t0 + frac * (*t1 - *t0)).sqrt();
                    let mut fsum = [0.0f64; 3];
                    for &i in group.iter() {
                        let r = ratio[typ[i]];
                        let mut g1 = -m[i] / *damp / 1.0;
                        g1 *= 1.0 / r;
                        let mut g2 = m[i].sqrt() * (24.0 * KB / *damp / dt / 1.0).sqrt() / 1.0;
                        g2 *= 1.0 / r.sqrt() * tsqrt;
                        let fr = [
                            g2 * (rng.uniform() - 0.5),
                            g2 * (rng.uniform() - 0.5),
                            g2 * (rng.uniform() - 0.5),
                        ];
                        for k in 0..3 {
                            f[i][k] += g1 * v[i][k] + fr[k];
                            fsum[k] += fr[k];
                        }
                    }
                    if *zero {
                        let cnt = group.len() as f64;
                        for s in fsum.iter_mut() {
                            *s /= cnt;
                        }
                        for &i in group.iter() {
                            for k in 0..3 {
                                f[i][k] -= fsum[k];
                            }
                        }
                    }
                    if *omega {
                        for &i in group.iter() {
                            let r = ratio[typ[i]];
                            let inertia = 0.4 * rad[i] * rad[i] * m[i];
                            let mut g1 = -(10.0 / 3.0) * inertia / *damp / 1.0;
                            g1 *= 1.0 / r;
                            let mut g2 =
                                inertia.sqrt() * (80.0 * KB / *damp / dt / 1.0).sqrt() / 1.0;
                            g2 *= 1.0 / r.sqrt() * tsqrt;
                            let tr = [
                                g2 * (rng.uniform() - 0.5),
                                g2 * (rng.uniform() - 0.5),
                                g2 * (rng.uniform() - 0.5),
                            ];
                            for k in 0..3 {
                                t[i][k] = t[i][k] + g1 * w[i][k] + tr[k];
                            }
                        }
                    }
                }
            }
        }
        (f, t)
    };

    let (mut f, mut t) = forces(0, false, &x, &v, &w, &mut hist, &mut whist, &mut fixes);
    let mut out = vec![Snap {
        x: x.clone(),
        v: v.clone(),
        w: w.clone(),
        f: f.clone(),
        t: t.clone(),
    }];
    let dtf = 0.5 * dt * 1.0;
    for s in 1..=nsteps {
        for &i in &nve {
            let dtfm = dtf / m[i];
            let dtir = (dtf / 0.4) / (rad[i] * rad[i] * m[i]);
            for k in 0..3 {
                v[i][k] += dtfm * f[i][k];
                x[i][k] += dt * v[i][k];
                w[i][k] += dtir * t[i][k];
            }
        }
        (f, t) = forces(s, true, &x, &v, &w, &mut hist, &mut whist, &mut fixes);
        for &i in &nve {
            let dtfm = dtf / m[i];
            let dtir = (dtf / 0.4) / (rad[i] * rad[i] * m[i]);
            for k in 0..3 {
                v[i][k] += dtfm * f[i][k];
                w[i][k] += dtir * t[i][k];
            }
        }
        out.push(Snap {
            x: x.clone(),
            v: v.clone(),
            w: w.clone(),
            f: f.clone(),
            t: t.clone(),
        });
    }
    out
}

fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    key(a).abs_diff(key(b))
}

/// (identical values, total values, max ulp difference, first mismatch description)
fn compare(case: &Value, out: &[Snap]) -> (usize, usize, u64, Option<String>) {
    let (mut same, mut total, mut worst) = (0, 0, 0u64);
    let mut first = None;
    let mut steps: Vec<(usize, &Value)> = case["output"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.parse().unwrap(), v))
        .collect();
    steps.sort_by_key(|s| s.0);
    for (s, rows) in steps {
        for (i, r) in rows.as_array().unwrap().iter().enumerate() {
            let sn = &out[s];
            for (key, mine) in [
                ("x", sn.x[i]),
                ("v", sn.v[i]),
                ("omega", sn.w[i]),
                ("f", sn.f[i]),
                ("torque", sn.t[i]),
            ] {
                let gold = v3(&r[key]);
                for k in 0..3 {
                    total += 1;
                    if gold[k] == mine[k] {
                        same += 1;
                    } else {
                        worst = worst.max(ulps(gold[k], mine[k]));
                        if first.is_none() {
                            first = Some(format!(
                                "step {s} atom {} {key}[{k}]: golden {:e} lmp-rs {:e}",
                                i + 1,
                                gold[k],
                                mine[k]
                            ));
                        }
                    }
                }
            }
        }
    }
    (same, total, worst, first)
}

#[test]
fn golden_cases_bitwise() {
    let doc = golden();
    let mut failures = Vec::new();
    for case in doc["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let out = run_case(case);
        let (same, total, worst, first) = compare(case, &out);
        eprintln!("{name:28} {same}/{total} identical, max ulp {worst}");
        if same != total {
            failures.push(format!(
                "{name}: {same}/{total}, max ulp {worst}; first: {}",
                first.unwrap()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "not bit-identical:\n{}",
        failures.join("\n")
    );
}

/// The §14 headline numbers, straight from the spec text.
#[test]
fn spec_section14_numbers() {
    let doc = golden();
    let case = |name: &str| {
        doc["cases"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap()
            .clone()
    };
    let o = run_case(&case("single_step_pair"));
    assert_eq!(
        o[0].f[0],
        [
            -0.39947179427209517,
            -0.034815776930615605,
            0.053689199369823117
        ]
    );
    assert_eq!(
        o[0].t[0],
        [
            2.7504674285745373e-07,
            6.544090259169338e-06,
            6.254272878654131e-06
        ]
    );
    assert_eq!(
        o[0].t[1],
        [
            1.8060051922489518e-08,
            5.501293458306565e-07,
            5.26954421472135e-07
        ]
    );
    let o = run_case(&case("single_step_pair_sync"));
    assert_eq!(
        o[0].f[0],
        [
            -0.399472985288376,
            -0.034809748732048874,
            0.053684842773943094
        ]
    );
    let o = run_case(&case("single_step_pair_mixed"));
    assert_eq!(
        o[0].f[1],
        [
            0.0926662517125459,
            0.0011489423891997608,
            0.00033600267952131044
        ]
    );
    let o = run_case(&case("single_step_wall"));
    assert_eq!(
        o[0].f[0],
        [
            -0.0011118501802007596,
            0.0005278480653478354,
            0.010915284891458292
        ]
    );
}

#[test]
fn rng_sequences() {
    let doc = golden();
    let seqs = doc["rng_sequences"].as_object().unwrap();
    let mut checked = 0;
    for (key, vals) in seqs {
        // keys like "RanMars(1).uniform x10"
        if key.starts_with("RanPark.reset") {
            continue;
        }
        let (gen, rest) = key.split_once('(').unwrap();
        let (seed, rest) = rest.split_once(')').unwrap();
        let gauss = rest.contains("gaussian");
        let vals: Vec<f64> = vals
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let got: Vec<f64> = match gen {
            "RanMars" => {
                let mut r = RanMars::new(seed.parse().unwrap()).unwrap();
                (0..vals.len())
                    .map(|_| if gauss { r.gaussian() } else { r.uniform() })
                    .collect()
            }
            "RanPark" => {
                let mut r = RanPark::new(seed.parse().unwrap()).unwrap();
                (0..vals.len())
                    .map(|_| if gauss { r.gaussian() } else { r.uniform() })
                    .collect()
            }
            _ => panic!("unknown generator {gen}"),
        };
        assert_eq!(got, vals, "{key}");
        checked += 1;
    }
    assert_eq!(checked, 14);
    let mut p = RanPark::new(1).unwrap();
    p.reset(4928459, [0.0012345, -0.002, 0.0175]);
    let seed_key = "RanPark.reset(4928459,[0.0012345,-0.002,0.0175]) seed_after_warmup";
    assert_eq!(p.state() as i64, seqs[seed_key].as_i64().unwrap());
    let three: Vec<f64> = (0..3).map(|_| p.uniform()).collect();
    let key3 = "RanPark.reset(4928459,[0.0012345,-0.002,0.0175]) then uniform x3";
    let want: Vec<f64> = seqs[key3]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(three, want);
}

/// create_atoms random and velocity create (spec §12.3), driven by the RNGs.
#[test]
fn rng_lammps_cases() {
    let doc = golden();
    let mut r = RanPark::new(12345).unwrap();
    for _ in 0..30 {
        r.uniform();
    }
    let (lo, hi) = ([-0.008, -0.004, 0.001], [0.008, 0.004, 0.019]);
    let pos: Vec<[f64; 3]> = (0..20)
        .map(|_| std::array::from_fn(|k| lo[k] + r.uniform() * (hi[k] - lo[k])))
        .collect();
    for c in doc["rng_lammps_cases"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let m: Vec<f64> = c["rmass"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let nat = m.len();
        let x: Vec<[f64; 3]> = c["x"].as_array().unwrap().iter().map(v3).collect();
        if name == "create_atoms_random" {
            assert_eq!(pos, x, "{name}");
            continue;
        }
        let gauss = name.contains("gaussian");
        let lp = name.split("loop_").nth(1).unwrap();
        let mut p = match lp {
            "all" => RanPark::new(4928459).unwrap(),
            "local" => {
                let mut p = RanPark::new(4928459).unwrap();
                for _ in 0..100 {
                    p.uniform();
                }
                p
            }
            _ => RanPark::new(1).unwrap(),
        };
        let mut vel: Vec<[f64; 3]> = Vec::new();
        for xi in x.iter().take(nat) {
            if lp == "geom" {
                p.reset(4928459, *xi);
            }
            let t: [f64; 3] = std::array::from_fn(|_| {
                if gauss {
                    p.gaussian()
                } else {
                    p.uniform() - 0.5
                }
            });
            let fac = 1.0 / m[vel.len()].sqrt();
            vel.push([t[0] * fac, t[1] * fac, t[2] * fac]);
        }
        let mut mt = 0.0;
        for mi in &m {
            mt += mi;
        }
        let mut pm = [0.0f64; 3];
        for i in 0..nat {
            for k in 0..3 {
                pm[k] += vel[i][k] * m[i];
            }
        }
        let vcm = [pm[0] / mt, pm[1] / mt, pm[2] / mt];
        for vi in vel.iter_mut() {
            for k in 0..3 {
                vi[k] -= vcm[k];
            }
        }
        let mut tt = 0.0;
        for i in 0..nat {
            tt += (vel[i][0] * vel[i][0] + vel[i][1] * vel[i][1] + vel[i][2] * vel[i][2]) * m[i];
        }
        tt *= 1.0 / ((3 * nat - 3) as f64 * KB);
        let s = (300.0 / tt).sqrt();
        for comp in vel.iter_mut().flatten() {
            *comp *= s;
        }
        let want: Vec<[f64; 3]> = c["v"].as_array().unwrap().iter().map(v3).collect();
        assert_eq!(vel, want, "{name}");
    }
}
