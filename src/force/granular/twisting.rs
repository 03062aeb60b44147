//! Twisting sub-models (spec §6 for Marshall; `sds` from LAMMPS's source).
//!
//! Room: the twisting torque magnitude Mt (applied as `Mt*n` to i and `-Mt*n` to j) and
//! its one history value. Marshall's history slot is the first of its 3 slots, i.e. index
//! 3 for mindlin/mindlin/force and 4 for the rescale variants when no rolling model
//! is present (spec §6, §7.2).

use super::normal::{c, mix_geom};
use super::real::{k, Mask, Real};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwistingSpec {
    None,
    Marshall,
    Sds {
        k: Option<f64>,
        damp: Option<f64>,
        mu: Option<f64>,
    },
}

/// Derived twisting law; Marshall takes kt, mu and damp_t from the tangential model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwistingLaw {
    None,
    Marshall { kt_tang: f64, mu_tang: f64 },
    Sds { k: f64, damp: f64, mu: f64 },
}

impl TwistingSpec {
    /// LAMMPS's coefficient count of a twisting model: with [`TwistingSpec::from_name`] and
    /// [`TwistingSpec::coeffs`], the one names↔coefficients table for `pair_coeff`, restart
    /// writing and reading.
    pub fn num_coeffs(name: &str) -> Option<usize> {
        match name {
            "none" | "marshall" => Some(0),
            "sds" => Some(3),
            _ => None,
        }
    }

    /// The model of `name` with its coefficients (`None` is `NULL`).
    pub fn from_name(name: &str, co: &[Option<f64>]) -> Option<Self> {
        Some(match name {
            "none" => TwistingSpec::None,
            "marshall" => TwistingSpec::Marshall,
            "sds" => TwistingSpec::Sds {
                k: co[0],
                damp: co[1],
                mu: co[2],
            },
            _ => return None,
        })
    }

    /// The coefficients in LAMMPS's order (its restart `coeffs`).
    pub fn coeffs(&self) -> Vec<Option<f64>> {
        match *self {
            TwistingSpec::None | TwistingSpec::Marshall => vec![],
            TwistingSpec::Sds { k, damp, mu } => vec![k, damp, mu],
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            TwistingSpec::None => "none",
            TwistingSpec::Marshall => "marshall",
            TwistingSpec::Sds { .. } => "sds",
        }
    }
    pub fn history_size(&self) -> usize {
        match self {
            TwistingSpec::None => 0,
            _ => 3,
        }
    }
    pub fn mix(&self, o: &TwistingSpec) -> TwistingSpec {
        let g = |a: Option<f64>, b: Option<f64>| Some(mix_geom(c(a), c(b)));
        match (*self, *o) {
            (
                TwistingSpec::Sds { k, damp, mu },
                TwistingSpec::Sds {
                    k: k2,
                    damp: d2,
                    mu: m2,
                },
            ) => TwistingSpec::Sds {
                k: g(k, k2),
                damp: g(damp, d2),
                mu: g(mu, m2),
            },
            (s, _) => s,
        }
    }
    pub fn derive(&self, kt_tang: f64, mu_tang: f64) -> Result<TwistingLaw, String> {
        match *self {
            TwistingSpec::None => Ok(TwistingLaw::None),
            TwistingSpec::Marshall => Ok(TwistingLaw::Marshall { kt_tang, mu_tang }),
            TwistingSpec::Sds { k, damp, mu } => {
                let (k, damp, mu) = (c(k), c(damp), c(mu));
                if k < 0.0 || mu < 0.0 || damp < 0.0 {
                    return Err("Illegal SDS twisting model".into());
                }
                Ok(TwistingLaw::Sds { k, damp, mu })
            }
        }
    }
}

/// Shared core of both models (Marshall 2009 eqs. 30, 34, 44): returns Mt.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn twist_core<T: Real>(
    kk: T,
    damp: T,
    mu: T,
    magtwist: T,
    dt: f64,
    fncrit: T,
    history_update: bool,
    ht: &mut T,
) -> T {
    if history_update {
        *ht = *ht + magtwist * k(dt);
    }
    let mt = (-kk) * *ht - damp * magtwist;
    let z = k::<T>(0.0);
    let sg = T::select(
        magtwist.gt(z),
        k(1.0),
        T::select(magtwist.lt(z), k(-1.0), z),
    );
    let mc = mu * fncrit;
    let over = mt.abs().gt(mc);
    if !over.any() {
        return mt;
    }
    *ht = T::select(over, (mc * sg - damp * magtwist) / kk, *ht);
    T::select(over, (-mc) * sg, mt)
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn twisting_torque<T: Real>(
    law: TwistingLaw,
    magtwist: T,
    dt: f64,
    a: T,
    fncrit: T,
    damp_t: T,
    history_update: bool,
    ht: &mut T,
) -> T {
    match law {
        TwistingLaw::None => k(0.0),
        TwistingLaw::Marshall { kt_tang, mu_tang } => {
            let kk = k::<T>(0.5 * kt_tang) * a * a;
            let dmp = k::<T>(0.5) * damp_t * a * a;
            let mut_ = k::<T>((2.0 / 3.0) * mu_tang) * a;
            twist_core(kk, dmp, mut_, magtwist, dt, fncrit, history_update, ht)
        }
        TwistingLaw::Sds { k: kk, damp, mu } => twist_core(
            k(kk),
            k(damp),
            k(mu),
            magtwist,
            dt,
            fncrit,
            history_update,
            ht,
        ),
    }
}
