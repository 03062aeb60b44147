//! Analytic checks of the granular engine (issue 4, "Tests that must exist and pass"): small
//! scripts run through the `lmp-rs` binary in a scratch folder, their single-atom dumps compared
//! with closed-form results of contact mechanics and of the integrator.
//!
//! * Hertz head-on impact (no damping): peak force and contact duration (Hertz theory).
//! * `damping coeff_restitution`: the measured restitution for e in {0.1, 0.5, 0.9, 0.99}, and
//!   the number quoted in spec granular.md §14 (0.49996 for e = 0.5, frozen partner).
//! * Sliding-to-rolling of a solid sphere on a `fix wall/gran` plane with friction: final
//!   v = 5/7 v0, and the sliding phase decelerates at mu*g.
//! * Free fall under `fix gravity`: velocity Verlet is exact for a constant acceleration, so
//!   x(t) = x0 + v0 t - g t^2/2 and v(t) = v0 - g t hold to round-off.
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(tag: &str) -> PathBuf {
    let mut p = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    p.push(format!("lmp-rs-analytic-{}-{}", tag, std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// Runs `script` with `-var` pairs in a fresh folder; panics with the screen output on failure.
fn run(tag: &str, script: &str, vars: &[(&str, &str)]) -> PathBuf {
    let dir = scratch(tag);
    std::fs::write(dir.join("in.test"), script).unwrap();
    let mut args: Vec<String> = vec!["-in".into(), "in.test".into(), "-log".into(), "none".into()];
    for (n, v) in vars {
        args.extend(["-var".to_string(), n.to_string(), v.to_string()]);
    }
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(&args)
        .current_dir(&dir)
        .output()
        .expect("run lmp-rs");
    assert!(
        out.status.success(),
        "lmp-rs failed on {}:\n{}{}",
        tag,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// One row per frame of a custom dump holding a single atom: (step, columns by name).
struct Frame {
    step: i64,
    cols: Vec<(String, f64)>,
}

impl Frame {
    fn get(&self, c: &str) -> f64 {
        self.cols
            .iter()
            .find(|(n, _)| n == c)
            .unwrap_or_else(|| panic!("no column {}", c))
            .1
    }
}

fn read_single_atom_dump(path: &Path) -> Vec<Frame> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut frames = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].starts_with("ITEM: TIMESTEP") {
            let step: i64 = lines[i + 1].trim().parse().unwrap();
            let n: usize = lines[i + 3].trim().parse().unwrap();
            assert_eq!(n, 1, "expected a one-atom dump");
            let names = lines[i + 8].split_whitespace().skip(2);
            let vals = lines[i + 9]
                .split_whitespace()
                .map(|w| w.parse::<f64>().unwrap());
            frames.push(Frame {
                step,
                cols: names.map(String::from).zip(vals).collect(),
            });
            i += 10;
        } else {
            i += 1;
        }
    }
    frames
}

/// A fine sphere (d = 0.4 mm) at -v0 along x onto a frozen bed sphere (D = 4 mm), as the golden
/// `headon_frozen` case; `hertz/material 7e7 e 0.3` with `damping coeff_restitution`.
/// With a frozen partner meff = m_fine (spec §3). Only the fine is dumped, every step.
const HEADON: &str = "\
units           si
atom_style      sphere
atom_modify     map array sort 0 0.0
boundary        f f f
comm_modify     vel yes
region          box block -0.02 0.02 -0.02 0.02 -0.02 0.02 units box
create_box      2 box
create_atoms    1 single 0.0 0.0 0.0 units box
create_atoms    2 single 0.00221 0.0 0.0 units box
set             atom 1 diameter 0.004 density 2500.0
set             atom 2 diameter 0.0004 density 2500.0
set             atom 2 vx -${v0} vy 0.0 vz 0.0
pair_style      granular
pair_coeff      * * hertz/material 7e+07 ${e} 0.3 tangential mindlin NULL 1.0 0.3 damping coeff_restitution
group           bed id 1
group           fine id 2
fix             frz bed freeze
fix             1 fine nve/sphere
timestep        ${dt}
neighbor        0.001 bin
dump            d fine custom 1 fine.dump id x vx fx
dump_modify     d format float %.17g
run             ${steps}
";

const R_BED: f64 = 2e-3;
const R_FINE: f64 = 2e-4;
const RHO: f64 = 2500.0;
const E_MOD: f64 = 7e7;
const NU: f64 = 0.3;

fn sphere_mass(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r * RHO
}

/// I = int_0^1 dx / sqrt(1 - x^(5/2)) = (2/5) B(2/5, 1/2) = 1.47164: with x = 1 - u^2 the
/// integrand 2u / sqrt(1 - (1-u^2)^(5/2)) is smooth on [0, 1] (limit 2/sqrt(5/2) at u = 0);
/// composite Simpson.
fn hertz_duration_integral() -> f64 {
    let f = |u: f64| {
        if u == 0.0 {
            2.0 / 2.5f64.sqrt()
        } else {
            2.0 * u / (1.0 - (1.0 - u * u).powf(2.5)).sqrt()
        }
    };
    let n = 2000;
    let h = 1.0 / n as f64;
    let mut s = f(0.0) + f(1.0);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Hertz theory of an elastic head-on impact at speed v0 (Johnson, Contact Mechanics §11.4):
///   E* = 1/((1-nu^2)/E + (1-nu^2)/E),  R* = R1 R2/(R1+R2),  F = (4/3) E* sqrt(R*) delta^(3/2)
///   energy: (1/2) m* v0^2 = (8/15) E* sqrt(R*) delta_max^(5/2)
///     => delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5)
///   peak force  F_max = (4/3) E* sqrt(R*) delta_max^(3/2)
///   duration    t_c = 2 (delta_max/v0) * int_0^1 dx/sqrt(1 - x^(5/2)) = 2.94327 delta_max/v0
/// Here m* = m_fine (frozen partner), e = 1 so `coeff_restitution` gives zero damping (§5.1),
/// dt = 2e-8 s (~1100 steps in contact). Tolerances: peak force within 0.1 % (the sampled peak
/// is within 1e-6 of the theory); duration within 0.5 % (the measured duration, counted in steps
/// with a non-zero contact force, has a resolution of one step = 0.09 %).
#[test]
fn hertz_headon_peak_force_and_contact_duration() {
    let v0 = 1.0;
    let dt = 2e-8;
    let dir = run(
        "hertz",
        HEADON,
        &[
            ("v0", "1.0"),
            ("e", "1.0"),
            ("dt", "2e-08"),
            ("steps", "3000"),
        ],
    );
    let frames = read_single_atom_dump(&dir.join("fine.dump"));
    assert_eq!(frames.len(), 3001);

    let m = sphere_mass(R_FINE);
    let e_star = 1.0 / ((1.0 - NU * NU) / E_MOD + (1.0 - NU * NU) / E_MOD);
    let r_star = R_BED * R_FINE / (R_BED + R_FINE);
    let delta_max = (15.0 * m * v0 * v0 / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let f_max = 4.0 / 3.0 * e_star * r_star.sqrt() * delta_max.powf(1.5);
    let t_c = 2.0 * delta_max / v0 * hertz_duration_integral();

    let peak = frames.iter().map(|f| f.get("fx")).fold(0.0, f64::max);
    assert!(
        (peak / f_max - 1.0).abs() < 1e-3,
        "peak force {} vs Hertz {}",
        peak,
        f_max
    );
    let touching: Vec<i64> = frames
        .iter()
        .filter(|f| f.get("fx") != 0.0)
        .map(|f| f.step)
        .collect();
    let first = touching[0];
    let last = *touching.last().unwrap();
    assert_eq!(
        touching.len() as i64,
        last - first + 1,
        "contact must be one interval"
    );
    let measured = (last - first + 1) as f64 * dt;
    assert!(
        (measured / t_c - 1.0).abs() < 5e-3,
        "contact duration {} s vs Hertz {} s",
        measured,
        t_c
    );
    // elastic: the rebound speed equals v0 (no damping) to the integrator's accuracy
    let v_end = frames.last().unwrap().get("vx");
    assert!((v_end - v0).abs() < 1e-6, "elastic rebound {}", v_end);
}

/// `damping coeff_restitution` (spec §5.1): dampc = -sqrt(5) ln e / sqrt(pi^2 + ln^2 e), the
/// Hertz form. Measured e = rebound speed / impact speed of the fine on the frozen bed after the
/// contact has ended (dt = 2e-8 s). Tolerances: |e_meas - e| < 1e-3 and, to test the damping
/// strength itself at e close to 1, |ln e_meas / ln e - 1| < 2e-3 (lmp-rs and LAMMPS give
/// 0.09982, 0.49994, 0.900004, 0.9900009: the Hertz damping law reproduces e to < 0.1 % in
/// ln e). The hooke form of the prefactor (2 instead of sqrt(5)) changes ln e by ~ 10 % and fails.
#[test]
fn coeff_restitution_measured() {
    for e in [0.1, 0.5, 0.9, 0.99] {
        let es = format!("{}", e);
        let dir = run(
            &format!("rest{}", e),
            HEADON,
            &[
                ("v0", "1.0"),
                ("e", &es),
                ("dt", "2e-08"),
                ("steps", "3000"),
            ],
        );
        let frames = read_single_atom_dump(&dir.join("fine.dump"));
        let last = frames.last().unwrap();
        assert_eq!(
            last.get("fx"),
            0.0,
            "e = {}: contact still on at the end",
            e
        );
        // the contact must have happened and ended well before the end
        let last_touch = frames
            .iter()
            .rev()
            .find(|f| f.get("fx") != 0.0)
            .unwrap()
            .step;
        assert!(last_touch < 2900, "e = {}: contact until {}", e, last_touch);
        let e_meas = last.get("vx") / 1.0;
        assert!(
            (e_meas - e).abs() < 1e-3,
            "e = {}: measured restitution {}",
            e,
            e_meas
        );
        assert!(
            (e_meas.ln() / f64::ln(e) - 1.0).abs() < 2e-3,
            "e = {}: measured restitution {} (ln ratio {})",
            e,
            e_meas,
            e_meas.ln() / f64::ln(e)
        );
    }
}

/// Spec granular.md §14, `headon_frozen` (dt = 2e-7 s, e = 0.5, 300 steps): rebound speed
/// 0.499955998517509 m/s, e_meas = 0.49996; peak force 0.0106777 N at step 89. The rebound
/// is checked to 1e-12 (the golden value is printed to 15 digits), the peak to its 6 digits.
#[test]
fn coeff_restitution_spec_number() {
    let dir = run(
        "restspec",
        HEADON,
        &[
            ("v0", "1.0"),
            ("e", "0.5"),
            ("dt", "2e-07"),
            ("steps", "300"),
        ],
    );
    let frames = read_single_atom_dump(&dir.join("fine.dump"));
    let v = frames.last().unwrap().get("vx");
    assert!((v - 0.499955998517509).abs() < 1e-12, "rebound {}", v);
    assert_eq!(format!("{:.5}", v), "0.49996");
    let (step, peak) = frames
        .iter()
        .map(|f| (f.step, f.get("fx")))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert_eq!(step, 89);
    assert!((peak - 0.0106777).abs() < 5e-8, "peak {}", peak);
}

/// A solid sphere (d = 2 mm) resting on a `fix wall/gran` zplane under gravity, launched at
/// v0 = 0.5 m/s along x with no spin; friction mu = 0.5, no rolling resistance.
/// Theory (rigid sphere, Coulomb friction): while sliding, dv/dt = -mu g and
/// r dw/dt = (5/2) mu g; rolling (v = w r) starts at t* = 2 v0 / (7 mu g) = 0.02912 s, after
/// which v = 5/7 v0 for ever (angular momentum about the contact point, m v r + I w, is
/// conserved; I = 2/5 m r^2). The sphere starts at its Hertz equilibrium overlap
/// delta = (m g / ((4/3) E* sqrt(r)))^(2/3) so the normal force stays at m g.
/// Tolerances: sliding deceleration and spin-up rate within 1e-6 relative (measured 1e-9),
/// final v within 1e-6 of 5/7 v0 and w r within 1e-6 of v (measured ~1e-12), for both
/// history models (mindlin and linear_history).
#[test]
fn sliding_to_rolling_on_wall() {
    let script = "\
units           si
atom_style      sphere
atom_modify     map array sort 0 0.0
boundary        p p f
comm_modify     vel yes
region          box block 0 0.1 0 0.01 0 0.01 units box
create_box      1 box
create_atoms    1 single 0.005 0.005 ${z0} units box
set             atom 1 diameter 0.002 density 2500.0
set             atom 1 vx 0.5 vy 0.0 vz 0.0
pair_style      granular
pair_coeff      * * hertz/material 7e+07 0.5 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution
fix             1 all nve/sphere
fix             g all gravity 9.81 vector 0 0 -1
fix             w all wall/gran granular hertz/material 7e7 0.5 0.3 tangential ${tang} damping coeff_restitution zplane 0.0 NULL
timestep        1e-6
neighbor        0.001 bin
dump            d all custom 1000 roll.dump id z vx vz omegay
dump_modify     d format float %.17g
run             60000
";
    let (r, v0, mu, g, dt) = (1e-3, 0.5, 0.5, 9.81, 1e-6);
    let m = sphere_mass(r);
    let e_star = E_MOD / (2.0 * (1.0 - NU * NU));
    let delta = (m * g / (4.0 / 3.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    let z0 = format!("{:.17e}", r - delta);
    for (k, tang) in ["mindlin NULL 1.0 0.5", "linear_history 1e3 1.0 0.5"]
        .iter()
        .enumerate()
    {
        let dir = run(
            &format!("roll{}", k),
            script,
            &[("z0", &z0), ("tang", tang)],
        );
        let frames = read_single_atom_dump(&dir.join("roll.dump"));
        assert_eq!(frames.len(), 61);
        let at = |step: i64| frames.iter().find(|f| f.step == step).unwrap();
        let t_star = 2.0 * v0 / (7.0 * mu * g);
        // sliding phase: frames at 5 ms and 25 ms (t* = 29.1 ms)
        let (a, b) = (at(5000), at(25000));
        let span = (b.step - a.step) as f64 * dt;
        let decel = (a.get("vx") - b.get("vx")) / span;
        // rolling in +x on a floor means omega_y > 0 (contact-point velocity v - w_y r)
        let spin = (b.get("omegay") - a.get("omegay")) * r / span;
        assert!(
            (decel / (mu * g) - 1.0).abs() < 1e-6,
            "{}: sliding deceleration {} vs mu g {}",
            tang,
            decel,
            mu * g
        );
        assert!(
            (spin / (2.5 * mu * g) - 1.0).abs() < 1e-6,
            "{}: spin-up r dw/dt {} vs 5/2 mu g {}",
            tang,
            spin,
            2.5 * mu * g
        );
        // still sliding just before t*, rolling after
        let before = at(((t_star / dt) as i64 / 1000) * 1000);
        assert!(before.get("vx") - before.get("omegay") * r > 1e-4);
        let v_roll = 5.0 / 7.0 * v0;
        for f in frames.iter().filter(|f| f.step as f64 * dt > t_star + 2e-3) {
            let v = f.get("vx");
            assert!(
                (v / v_roll - 1.0).abs() < 1e-6,
                "{}: step {} v = {} vs 5/7 v0 = {}",
                tang,
                f.step,
                v,
                v_roll
            );
            let wr = f.get("omegay") * r;
            assert!(
                (wr / v - 1.0).abs() < 1e-6,
                "{}: step {} w r = {} vs v = {}",
                tang,
                f.step,
                wr,
                v
            );
            assert!(f.get("vz").abs() < 1e-9, "{}: vz {}", tang, f.get("vz"));
        }
    }
}

/// Free fall under `fix gravity 9.81 vector 0 0 -1` with `fix nve/sphere`, dt = 1e-4 s,
/// 2000 steps, sampled every 100. Velocity Verlet with a constant force is exact:
/// v(t) = v0 - g t, x(t) = x0 + v0 t - g t^2/2, so the only error is round-off accumulated
/// over the steps (measured <= 1.1e-13 m/s in v and 1.5e-14 m in x). Tolerance 1e-12 absolute
/// (v ~ 20 m/s, x ~ 1 m); an integrator off by half a step (e.g. drifting with v(n) instead of
/// v(n+1/2)) would be off by g dt t / 2 ~ 1e-4 m.
#[test]
fn free_fall_under_gravity() {
    let script = "\
units           si
atom_style      sphere
atom_modify     map array sort 0 0.0
boundary        f f f
comm_modify     vel yes
region          box block -1 1 -1 1 -10 10 units box
create_box      1 box
create_atoms    1 single 0.1 -0.2 0.3 units box
set             atom 1 diameter 0.002 density 2500.0
set             atom 1 vx 0.3 vy -0.2 vz 1.5
pair_style      granular
pair_coeff      * * hertz/material 7e+07 0.5 0.3 tangential mindlin NULL 1.0 0.5 damping coeff_restitution
fix             1 all nve/sphere
fix             g all gravity 9.81 vector 0 0 -1
timestep        1e-4
neighbor        0.1 bin
dump            d all custom 100 fall.dump id x y z vx vy vz
dump_modify     d format float %.17g
run             2000
";
    let dir = run("fall", script, &[]);
    let frames = read_single_atom_dump(&dir.join("fall.dump"));
    assert_eq!(frames.len(), 21);
    let (x0, v0, g, dt) = ([0.1, -0.2, 0.3], [0.3, -0.2, 1.5], [0.0, 0.0, -9.81], 1e-4);
    for f in &frames {
        let t = f.step as f64 * dt;
        for (d, (xc, vc)) in [("x", "vx"), ("y", "vy"), ("z", "vz")].iter().enumerate() {
            let x = x0[d] + v0[d] * t + 0.5 * g[d] * t * t;
            let v = v0[d] + g[d] * t;
            assert!(
                (f.get(xc) - x).abs() < 1e-12,
                "step {} {} = {} vs {}",
                f.step,
                xc,
                f.get(xc),
                x
            );
            assert!(
                (f.get(vc) - v).abs() < 1e-12,
                "step {} {} = {} vs {}",
                f.step,
                vc,
                f.get(vc),
                v
            );
        }
    }
}
