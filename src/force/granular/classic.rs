//! Classic pair styles `gran/hooke`, `gran/hooke/history`, `gran/hertz/history` mapped onto
//! granular sub-models the way LAMMPS's `GranularModel::define_classic_model` maps them.
//!
//! Room: argument parsing and the mapping only. Caveat: LAMMPS's own `pair_style gran/*`
//! classes evaluate with separate code; this mapping reproduces the physics of those
//! styles (and LAMMPS's classic `fix wall/gran hooke ...`), not necessarily their last bit.

use super::damping::DampingSpec;
use super::model::ModelSpec;
use super::normal::NormalSpec;
use super::rolling::RollingSpec;
use super::tangential::TangentialSpec;
use super::twisting::TwistingSpec;

fn num(w: &str) -> Result<f64, String> {
    w.parse::<f64>().map_err(|_| {
        format!("Expected floating point parameter instead of {w} in input script or data file")
    })
}

/// `style` is `gran/hooke`, `gran/hooke/history` or `gran/hertz/history` (the `gran/`
/// prefix is optional); `args` are `Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]`.
/// Kt NULL = 2/7 Kn, gamma_t NULL = 0.5 gamma_n, dampflag 0 zeroes gamma_t; SI units
/// (nktv2p = 1).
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
