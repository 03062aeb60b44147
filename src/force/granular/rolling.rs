//! Rolling sub-models (source only; no golden case exercises `sds`).
//!
//! Room: rolling resistance `sds k gamma mu` with a 3-slot history. Unlike the tangential
//! models, the history is worked on in a copy and only stored back when
//! `history_update` is set (as in LAMMPS).

use super::normal::{c, mix_geom};
use super::real::{k, when, Blend, Mask, Real};
use super::tangential::EPSILON;
use super::vec3::*;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RollingSpec {
    None,
    Sds {
        k: Option<f64>,
        gamma: Option<f64>,
        mu: Option<f64>,
    },
}

/// Derived rolling law with its coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RollingLaw {
    None,
    Sds { k: f64, gamma: f64, mu: f64 },
}

impl RollingSpec {
    /// LAMMPS's coefficient count of a rolling model: with [`RollingSpec::from_name`] and
    /// [`RollingSpec::coeffs`], the one names↔coefficients table for `pair_coeff`, restart
    /// writing and reading.
    pub fn num_coeffs(name: &str) -> Option<usize> {
        match name {
            "none" => Some(0),
            "sds" => Some(3),
            _ => None,
        }
    }

    /// The model of `name` with its coefficients (`None` is `NULL`).
    pub fn from_name(name: &str, co: &[Option<f64>]) -> Option<Self> {
        Some(match name {
            "none" => RollingSpec::None,
            "sds" => RollingSpec::Sds {
                k: co[0],
                gamma: co[1],
                mu: co[2],
            },
            _ => return None,
        })
    }

    /// The coefficients in LAMMPS's order (its restart `coeffs`).
    pub fn coeffs(&self) -> Vec<Option<f64>> {
        match *self {
            RollingSpec::None => vec![],
            RollingSpec::Sds { k, gamma, mu } => vec![k, gamma, mu],
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            RollingSpec::None => "none",
            RollingSpec::Sds { .. } => "sds",
        }
    }
    pub fn history_size(&self) -> usize {
        match self {
            RollingSpec::None => 0,
            RollingSpec::Sds { .. } => 3,
        }
    }
    pub fn mix(&self, o: &RollingSpec) -> RollingSpec {
        let g = |a: Option<f64>, b: Option<f64>| Some(mix_geom(c(a), c(b)));
        match (*self, *o) {
            (
                RollingSpec::Sds { k, gamma, mu },
                RollingSpec::Sds {
                    k: k2,
                    gamma: g2,
                    mu: m2,
                },
            ) => RollingSpec::Sds {
                k: g(k, k2),
                gamma: g(gamma, g2),
                mu: g(mu, m2),
            },
            _ => RollingSpec::None,
        }
    }
    pub fn derive(&self) -> Result<RollingLaw, String> {
        match *self {
            RollingSpec::None => Ok(RollingLaw::None),
            RollingSpec::Sds { k, gamma, mu } => {
                let (k, gamma, mu) = (c(k), c(gamma), c(mu));
                if k < 0.0 || mu < 0.0 || gamma < 0.0 {
                    return Err("Illegal SDS rolling model".into());
                }
                Ok(RollingLaw::Sds { k, gamma, mu })
            }
        }
    }
}

/// Rolling resistance force `fr` (the torque is `Reff*cross(n, fr)`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn rolling_force<T: Real>(
    kr: f64,
    gamma: f64,
    mu: f64,
    n: V3<T>,
    n_full: V3<T>,
    vrl: V3<T>,
    dt: f64,
    fncrit: T,
    sync: bool,
    history_update: bool,
    h: &mut [T],
) -> V3<T> {
    let frcrit = k::<T>(mu) * fncrit;
    let eps = k::<T>(EPSILON) * frcrit;
    let mut ht = [h[0], h[1], h[2]];
    if history_update {
        let frame = (dot(ht, n).abs() * k(kr)).gt(eps);
        ht = when!(frame, keep_length_projection(ht, n), ht);
        ht = add(ht, scale(k(dt), vrl));
        if sync {
            let frame = (dot(ht, n_full).abs() * k(kr)).gt(eps);
            ht = when!(frame, keep_length_projection(ht, n_full), ht);
        }
    }
    let (nk, ng) = (k::<T>(-kr), k::<T>(-gamma));
    let mut fr = [
        nk * ht[0] + ng * vrl[0],
        nk * ht[1] + ng * vrl[1],
        nk * ht[2] + ng * vrl[2],
    ];
    let magfr = len(fr);
    let over = magfr.gt(frcrit);
    if over.any() {
        let nz = len(ht).ne(k(0.0));
        let k_inv = k::<T>(1.0) / k(kr);
        let magfr_inv = k::<T>(1.0) / magfr;
        let hnew = add(
            scale(-frcrit * k_inv * magfr_inv, fr),
            scale(ng * k_inv, vrl),
        );
        let frs = scale(frcrit * magfr_inv, fr);
        ht = Blend::blend(over & nz, hnew, ht);
        fr = Blend::blend(over, Blend::blend(nz, frs, zero()), fr);
    }
    if history_update {
        h[0] = ht[0];
        h[1] = ht[1];
        h[2] = ht[2];
    }
    fr
}
