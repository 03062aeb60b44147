//! The classic granular styles: `pair_style gran/hooke`, `gran/hooke/history`,
//! `gran/hertz/history`, and the classic words of `fix wall/gran`.
//!
//! Room: two different things that LAMMPS 22Jul2025 keeps apart, both verified bitwise
//! against it: the pair kernels by two-sphere validation cases (inputs/validation/two_gran_*),
//! the wall path by the one-sphere cases inputs/validation/one_wall_*.in, replayed in this
//! module's tests with [`wall_contact`] (plus two_hooke_history_classic and
//! two_hertz_mindlin_classic for the same sub-models between two spheres).
//!
//! * **Pair styles** ([`ClassicPair`], [`pair_contact`]): LAMMPS evaluates `gran/hooke`,
//!   `gran/hooke/history` and `gran/hertz/history` with their own classes
//!   (PairGranHooke, PairGranHookeHistory, PairGranHertzHistory), not with the
//!   `GranularModel`. Their arithmetic differs from the sub-model mapping at round-off level
//!   and more: the normal force is built as a coefficient `ccel` times `dx` (no unit normal),
//!   the rotational contact velocity uses `wr/r` crossed with `dx`, the torque lever is the
//!   full radius,
//!   and the slip rebuild of the shear history uses `meff*gammat*vtr/kt`.
//! * **Walls** ([`classic_model`], [`wall_model`], [`wall_contact`]): `fix wall/gran hooke
//!   ...` in 22Jul2025 goes through `GranularModel::define_classic_model`, i.e. the
//!   granular kernel ([`super::compute_contact`]) with `hooke`+`mass_velocity`+
//!   `linear_nohistory`, `hooke`+`mass_velocity`+`linear_history_classic`, or
//!   `hertz`+`viscoelastic`+`mindlin_classic`. Note that 22Jul2025's
//!   `linear_history_classic` scales kt by the contact radius (see
//!   [`super::tangential::TangentialLaw::Classic`]), so a `fix wall/gran hooke/history` wall
//!   does NOT reproduce `pair_style gran/hooke/history` physics. That is LAMMPS's behaviour.
//!
//! Units: LAMMPS divides the hertz/history kn, kt by `force->nktv2p`; every units style
//! lmp-rs supports has nktv2p = 1, so that division is the identity and is left out.

use super::contact::{ContactInput, ContactOutput};
use super::damping::DampingSpec;
use super::model::ModelSpec;
use super::model::{ContactKind, GranularModel};
use super::normal::NormalSpec;
use super::rolling::RollingSpec;
use super::tangential::TangentialSpec;
use super::twisting::TwistingSpec;

fn num(w: &str) -> Result<f64, String> {
    crate::args::numeric(w).map_err(|e| e.msg)
}

/// The sub-model mapping of LAMMPS's `GranularModel::define_classic_model` (used by
/// `fix wall/gran`; the classic pair styles use it only for their history layout).
/// `style` is `gran/hooke`, `gran/hooke/history` or `gran/hertz/history` (the `gran/`
/// prefix is optional); `args` are `Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]`.
/// Kt NULL = 2/7 Kn, gamma_t NULL = 0.5 gamma_n, dampflag 0 zeroes gamma_t.
pub fn classic_model(style: &str, args: &[&str]) -> Result<ModelSpec, String> {
    let name = style.strip_prefix("gran/").unwrap_or(style);
    if args.len() < 6 {
        return Err("Illegal pair_style command".into());
    }
    let kn = num(args[0])?;
    let kt = if args[1] == "NULL" {
        kn * 2.0 / 7.0
    } else {
        num(args[1])?
    };
    let gamman = num(args[2])?;
    let mut gammat = if args[3] == "NULL" {
        0.5 * gamman
    } else {
        num(args[3])?
    };
    let xmu = num(args[4])?;
    let dampflag: i64 = args[5].parse().map_err(|_| {
        format!(
            "Expected integer parameter instead of {} in input script or data file",
            args[5]
        )
    })?;
    if dampflag == 0 {
        gammat = 0.0;
    }
    let limit_damping = match &args[6..] {
        [] => false,
        ["limit_damping"] => true,
        _ => return Err("Illegal pair_style command".into()),
    };
    if kn < 0.0
        || kt < 0.0
        || gamman < 0.0
        || gammat < 0.0
        || !(0.0..=10000.0).contains(&xmu)
        || !(0..=1).contains(&dampflag)
    {
        return Err("Illegal classic gran model command".into());
    }
    let xt = Some(gammat / gamman);
    let (normal, tangential, damping) = match name {
        "hooke" => (
            NormalSpec::Hooke {
                k: Some(kn),
                damp: Some(gamman),
            },
            TangentialSpec::LinearNoHistory { xt, mu: Some(xmu) },
            DampingSpec::MassVelocity,
        ),
        "hooke/history" => (
            NormalSpec::Hooke {
                k: Some(kn),
                damp: Some(gamman),
            },
            TangentialSpec::LinearHistoryClassic {
                kt: Some(kt),
                xt,
                mu: Some(xmu),
            },
            DampingSpec::MassVelocity,
        ),
        "hertz/history" => (
            NormalSpec::Hertz {
                k: Some(kn),
                damp: Some(gamman),
            },
            TangentialSpec::MindlinClassic {
                kt: Some(kt),
                xt,
                mu: Some(xmu),
            },
            DampingSpec::Viscoelastic,
        ),
        _ => return Err("Invalid classic gran model".into()),
    };
    Ok(ModelSpec {
        normal,
        damping,
        tangential: Some(tangential),
        rolling: RollingSpec::None,
        twisting: TwistingSpec::None,
        limit_damping,
        synchronized_verlet: false,
        cutoff: None,
    })
}

/// `fix wall/gran <classic words> ...`: `words` start at the model name
/// (`hooke`, `hooke/history`, `hertz/history`) followed by `Kn Kt gamma_n gamma_t xmu
/// dampflag` and an optional `limit_damping`. Returns the model and the number of words
/// consumed; the wall geometry follows. Derive it with `ContactKind::Wall` and evaluate
/// each contact with [`wall_contact`].
pub fn wall_model(words: &[&str]) -> Result<(ModelSpec, usize), String> {
    // LAMMPS: `iarg + 6 >= narg` -> error, i.e. something must follow dampflag
    if words.len() < 8 {
        return Err("Insufficient arguments provided for classic gran model command".into());
    }
    let mut n = 7;
    let mut args: Vec<&str> = words[1..7].to_vec();
    if words[7] == "limit_damping" {
        args.push("limit_damping");
        n = 8;
    }
    let spec = classic_model(words[0], &args).map_err(|e| {
        if e == "Illegal pair_style command" {
            "Illegal classic gran model command".to_string()
        } else {
            e
        }
    })?;
    Ok((spec, n))
}

/// One particle-wall contact of a classic `fix wall/gran` model: the granular kernel with
/// the model from [`wall_model`] derived for `ContactKind::Wall`. `c.dx` = particle minus
/// wall point, `c.rj` = 0 for a flat wall, `c.vj` = wall velocity, `c.omegaj` = 0,
/// `c.meff` = the particle mass. `history` has `m.history_size()` values (0 for hooke,
/// 3 otherwise) and is zeroed when not touching.
pub fn wall_contact(
    m: &GranularModel,
    c: &ContactInput,
    history: &mut [f64],
) -> Option<ContactOutput> {
    debug_assert_eq!(m.kind, ContactKind::Wall);
    super::compute_contact(m, c, history)
}

/// Which classic pair style.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClassicStyle {
    /// `gran/hooke`: no shear history, tangential damping capped by Coulomb.
    Hooke,
    /// `gran/hooke/history`: linear spring-dashpot with 3 shear-history values.
    HookeHistory,
    /// `gran/hertz/history`: hooke/history scaled by sqrt(δ·Reff).
    HertzHistory,
}

/// Parameters of a classic pair style (`pair_style gran/... Kn Kt gamma_n gamma_t xmu
/// dampflag [limit_damping]`), after NULL resolution and dampflag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassicPair {
    pub style: ClassicStyle,
    pub kn: f64,
    pub kt: f64,
    pub gamman: f64,
    pub gammat: f64,
    pub xmu: f64,
    pub limit_damping: bool,
}

impl ClassicPair {
    /// LAMMPS's `PairGranHookeHistory::settings` (and the hertz override). `style` with or
    /// without the `gran/` prefix.
    pub fn parse(style: &str, args: &[&str]) -> Result<ClassicPair, String> {
        let style = match style.strip_prefix("gran/").unwrap_or(style) {
            "hooke" => ClassicStyle::Hooke,
            "hooke/history" => ClassicStyle::HookeHistory,
            "hertz/history" => ClassicStyle::HertzHistory,
            other => return Err(format!("Unrecognized pair style 'gran/{other}'")),
        };
        if args.len() != 6 && args.len() != 7 {
            return Err("Illegal pair_style command".into());
        }
        let kn = num(args[0])?;
        let kt = if args[1] == "NULL" {
            kn * 2.0 / 7.0
        } else {
            num(args[1])?
        };
        let gamman = num(args[2])?;
        let mut gammat = if args[3] == "NULL" {
            0.5 * gamman
        } else {
            num(args[3])?
        };
        let xmu = num(args[4])?;
        let dampflag: i64 = args[5].parse().map_err(|_| {
            format!(
                "Expected integer parameter instead of {} in input script or data file",
                args[5]
            )
        })?;
        if dampflag == 0 {
            gammat = 0.0;
        }
        let limit_damping = match args.get(6) {
            None => false,
            Some(&"limit_damping") => true,
            Some(_) => return Err("Illegal pair_style command".into()),
        };
        if kn < 0.0
            || kt < 0.0
            || gamman < 0.0
            || gammat < 0.0
            || xmu < 0.0
            || xmu > 10000.0
            || !(0..=1).contains(&dampflag)
        {
            return Err("Illegal pair_style command".into());
        }
        Ok(ClassicPair {
            style,
            kn,
            kt,
            gamman,
            gammat,
            xmu,
            limit_damping,
        })
    }

    /// Shear-history values per contact: 0 for `gran/hooke`, else 3. Transfer factor −1
    /// for all of them (LAMMPS's default `history[i][j] = -history[j][i]`).
    pub fn history_size(&self) -> usize {
        match self.style {
            ClassicStyle::Hooke => 0,
            _ => 3,
        }
    }
}

/// One pair contact of a classic pair style, in LAMMPS's arithmetic order. Uses
/// `c.dx` (xi − xj), velocities, spins, radii, `c.meff` (frozen partner rule applied by the
/// caller), `c.dt` and `c.history_update` (false at setup: no increment and no rotation;
/// the slip rebuild still writes the shear). Returns `None` and zeroes `shear` when not
/// touching. `shear.len()` must be [`ClassicPair::history_size`].
pub fn pair_contact(p: &ClassicPair, c: &ContactInput, shear: &mut [f64]) -> Option<ContactOutput> {
    let [delx, dely, delz] = c.dx;
    let (radi, radj) = (c.ri, c.rj);
    let rsq = delx * delx + dely * dely + delz * delz;
    let radsum = radi + radj;
    // written as LAMMPS's test so that NaN counts as not touching
    if !(rsq < radsum * radsum) {
        shear.iter_mut().for_each(|h| *h = 0.0);
        return None;
    }
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let del = c.dx;

    let vr = [c.vi[0] - c.vj[0], c.vi[1] - c.vj[1], c.vi[2] - c.vj[2]];
    let vnnr = vr[0] * delx + vr[1] * dely + vr[2] * delz;
    let vt = [
        vr[0] - delx * vnnr * rsqinv,
        vr[1] - dely * vnnr * rsqinv,
        vr[2] - delz * vnnr * rsqinv,
    ];
    let wr = [
        (radi * c.omegai[0] + radj * c.omegaj[0]) * rinv,
        (radi * c.omegai[1] + radj * c.omegaj[1]) * rinv,
        (radi * c.omegai[2] + radj * c.omegaj[2]) * rinv,
    ];
    let meff = c.meff;

    // normal force coefficient (force = ccel*dx)
    let damp = meff * p.gamman * vnnr * rsqinv;
    let mut ccel = p.kn * (radsum - r) * rinv - damp;
    let mut polyhertz = 1.0;
    if p.style == ClassicStyle::HertzHistory {
        polyhertz = ((radsum - r) * radi * radj / radsum).sqrt();
        ccel *= polyhertz;
    }
    if p.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }

    let vtr = [
        vt[0] - (delz * wr[1] - dely * wr[2]),
        vt[1] - (delx * wr[2] - delz * wr[0]),
        vt[2] - (dely * wr[0] - delx * wr[1]),
    ];
    let fnmax = p.xmu * (ccel * r).abs();

    let mut fs = [0.0; 3];
    match p.style {
        ClassicStyle::Hooke => {
            let vrel = (vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]).sqrt();
            let fsd = meff * p.gammat * vrel;
            let ft = if vrel != 0.0 {
                (if fnmax < fsd { fnmax } else { fsd }) / vrel
            } else {
                0.0
            };
            for k in 0..3 {
                fs[k] = -ft * vtr[k];
            }
        }
        ClassicStyle::HookeHistory | ClassicStyle::HertzHistory => {
            if c.history_update {
                for k in 0..3 {
                    shear[k] += vtr[k] * c.dt;
                }
            }
            let shrmag = (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]).sqrt();
            if c.history_update {
                let rsht = (shear[0] * delx + shear[1] * dely + shear[2] * delz) * rsqinv;
                for k in 0..3 {
                    shear[k] -= rsht * del[k];
                }
            }
            let mgt = meff * p.gammat;
            for k in 0..3 {
                let t = p.kt * shear[k] + mgt * vtr[k];
                fs[k] = if p.style == ClassicStyle::HertzHistory {
                    -polyhertz * t
                } else {
                    -t
                };
            }
            let fsmag = (fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]).sqrt();
            if fsmag > fnmax {
                if shrmag != 0.0 {
                    let ratio = fnmax / fsmag;
                    for k in 0..3 {
                        let d = mgt * vtr[k] / p.kt;
                        shear[k] = ratio * (shear[k] + d) - d;
                        fs[k] *= ratio;
                    }
                } else {
                    fs = [0.0; 3];
                }
            }
        }
    }

    let f = [
        delx * ccel + fs[0],
        dely * ccel + fs[1],
        delz * ccel + fs[2],
    ];
    let tor = [
        rinv * (dely * fs[2] - delz * fs[1]),
        rinv * (delz * fs[0] - delx * fs[2]),
        rinv * (delx * fs[1] - dely * fs[0]),
    ];
    Some(ContactOutput {
        f,
        torque_i: [-(radi * tor[0]), -(radi * tor[1]), -(radi * tor[2])],
        torque_j: [-(radj * tor[0]), -(radj * tor[1]), -(radj * tor[2])],
        fn_tot: ccel * r,
        fs,
        n: [delx * rinv, dely * rinv, delz * rinv],
        delta: radsum - r,
        // classic single(): fforce = ccel (normal force incl. damping, over r)
        fn_normal: ccel * r,
        fr: [0.0; 3],
        fr_mag: 0.0,
        twist: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dump::DumpReader;

    fn w(s: &str) -> Vec<&str> {
        s.split_whitespace().collect()
    }

    #[test]
    fn parse_matches_lammps_rules() {
        let p = ClassicPair::parse("gran/hooke/history", &w("2e5 NULL 50 NULL 0.5 1")).unwrap();
        assert_eq!(p.kt, 2e5 * 2.0 / 7.0);
        assert_eq!(p.gammat, 0.5 * 50.0);
        assert!(!p.limit_damping);
        assert_eq!(p.history_size(), 3);
        let p = ClassicPair::parse("gran/hooke", &w("2e5 1 50 9 0.5 0 limit_damping")).unwrap();
        assert_eq!(
            (p.gammat, p.limit_damping, p.history_size()),
            (0.0, true, 0)
        );
        let e = |s: &str, a: &str| ClassicPair::parse(s, &w(a)).unwrap_err();
        assert_eq!(
            e("gran/hertz/history", "1 1 1 1 0.5 1 foo"),
            "Illegal pair_style command"
        );
        assert_eq!(e("gran/hooke", "1 1 1 1 0.5"), "Illegal pair_style command");
        assert_eq!(
            e("gran/hooke", "1 1 1 1 0.5 2"),
            "Illegal pair_style command"
        );
        assert_eq!(
            e("gran/hooke", "1 1 1 1 -0.5 1"),
            "Illegal pair_style command"
        );
        assert!(e("gran/hooke", "1 x 1 1 0.5 1").starts_with("Expected floating point"));
        // the history layout of the mapping agrees with the pair kernel
        for s in ["gran/hooke", "gran/hooke/history", "gran/hertz/history"] {
            let a = w("2e5 NULL 50 NULL 0.5 1");
            let m = classic_model(s, &a).unwrap();
            let g = m.derive(ContactKind::Pair).unwrap();
            assert_eq!(
                g.history_size(),
                ClassicPair::parse(s, &a).unwrap().history_size()
            );
        }
    }

    #[test]
    fn wall_words() {
        let words = w("hooke/history 2000 NULL 50 NULL 0.3 1 limit_damping zplane 0 NULL");
        let (spec, n) = wall_model(&words).unwrap();
        assert_eq!((words[n], spec.limit_damping), ("zplane", true));
        let words = w("hertz/history 2000 NULL 50 NULL 0.3 1 yplane 0 NULL");
        assert_eq!(wall_model(&words).unwrap().1, 7);
        assert_eq!(
            wall_model(&w("hooke 1 1 1 1 0.3 1")).unwrap_err(),
            "Insufficient arguments provided for classic gran model command"
        );
        assert_eq!(
            wall_model(&w("hooke 1 1 1 1 0.3 3 zplane")).unwrap_err(),
            "Illegal classic gran model command"
        );
        assert_eq!(
            wall_model(&w("hookey 1 1 1 1 0.3 1 zplane")).unwrap_err(),
            "Invalid classic gran model"
        );
    }

    /// Replays the one-sphere wall cases (inputs/validation/one_wall_*.in: one sphere, fix
    /// nve/sphere, a classic `fix wall/gran` plane, `run 150` + `run 350`) with
    /// [`wall_contact`] and nve/sphere written out here, and requires the LAMMPS 22Jul2025
    /// reference dumps bit for bit. This pins the wall kernel for the `fix wall/gran` author.
    #[test]
    fn classic_walls_replay_lammps_bitwise() {
        let root = env!("CARGO_MANIFEST_DIR");
        // case, model words, wall axis, lo, hi
        let cases = [
            (
                "one_wall_hooke",
                "hooke 2000.0 NULL 50.0 NULL 0.3 1",
                1,
                0.0,
                1e20,
            ),
            (
                "one_wall_hooke_history",
                "hooke/history 2000.0 600.0 50.0 25.0 0.3 1",
                1,
                0.0,
                1e20,
            ),
            (
                "one_wall_hooke_history_limit",
                "hooke/history 2000.0 NULL 3000.0 NULL 0.3 1 limit_damping",
                2,
                -1e20,
                0.02,
            ),
            (
                "one_wall_hertz_history",
                "hertz/history 5e6 NULL 2e4 NULL 0.3 1",
                1,
                0.0,
                1e20,
            ),
        ];
        for (name, words, axis, lo, hi) in cases {
            let path = format!("{root}/reference/{name}/dump.{name}");
            let mut rd = DumpReader::open(&path).expect("reference dump");
            let mut frames = vec![];
            while let Some(f) = rd.next_frame().unwrap() {
                frames.push(f);
            }
            let mut ws = w(words);
            ws.push("yplane"); // any geometry word: wall_model stops there
            let (spec, _) = wall_model(&ws).unwrap();
            let m = spec.derive(ContactKind::Wall).unwrap();
            let mut hist = vec![0.0; m.history_size()];
            let col = |f: &crate::dump::Frame, n: &str| f.get(0, f.col(n).unwrap());
            let get3 =
                |f: &crate::dump::Frame, a: [&str; 3]| [col(f, a[0]), col(f, a[1]), col(f, a[2])];
            let f0 = &frames[0];
            let mut x = get3(f0, ["x", "y", "z"]);
            let mut v = get3(f0, ["vx", "vy", "vz"]);
            let mut om = get3(f0, ["omegax", "omegay", "omegaz"]);
            let r = 0.5 * 0.002;
            let mass = 4.0 * std::f64::consts::PI / 3.0 * r * r * r * 2500.0;
            let dt = 1e-6;
            let dtf = 0.5 * dt;
            let dtfrot = dtf / 0.4;
            let force = |x: [f64; 3], v: [f64; 3], om: [f64; 3], h: &mut [f64], upd: bool| {
                let mut dx = [0.0; 3];
                let (d1, d2) = (x[axis] - lo, hi - x[axis]);
                dx[axis] = if d1 < d2 { d1 } else { -d2 };
                let c = ContactInput {
                    dx,
                    vi: v,
                    vj: [0.0; 3],
                    omegai: om,
                    omegaj: [0.0; 3],
                    ri: r,
                    rj: 0.0,
                    meff: mass,
                    dt,
                    history_update: upd,
                };
                match wall_contact(&m, &c, h) {
                    Some(o) => (o.f, o.torque_i),
                    None => ([0.0; 3], [0.0; 3]),
                }
            };
            let (mut f, mut t) = force(x, v, om, &mut hist, false);
            let mut fi = 0;
            for step in 0..=500i64 {
                if step == 151 {
                    // setup of the second run (after the step-150 dump): forces again
                    // from the full-step v, no history increment
                    (f, t) = force(x, v, om, &mut hist, false);
                }
                if step > 0 {
                    let dtfm = dtf / mass;
                    let dtir = dtfrot / (r * r * mass);
                    for k in 0..3 {
                        v[k] += dtfm * f[k];
                        x[k] += dt * v[k];
                        om[k] += dtir * t[k];
                    }
                    (f, t) = force(x, v, om, &mut hist, true);
                    for k in 0..3 {
                        v[k] += dtfm * f[k];
                        om[k] += dtir * t[k];
                    }
                }
                if fi < frames.len() && frames[fi].timestep == step {
                    let fr = &frames[fi];
                    let want = [
                        get3(fr, ["x", "y", "z"]),
                        get3(fr, ["vx", "vy", "vz"]),
                        get3(fr, ["omegax", "omegay", "omegaz"]),
                        get3(fr, ["fx", "fy", "fz"]),
                        get3(fr, ["tqx", "tqy", "tqz"]),
                    ];
                    assert_eq!(want, [x, v, om, f, t], "{name} step {step}");
                    fi += 1;
                }
            }
            assert_eq!(fi, frames.len(), "{name}: every frame compared");
        }
    }
}
