//! Normal sub-models: raw coefficients, derived stiffness, and the normal force (spec §4).
//!
//! Room: `hooke`, `hertz`, `hertz/material`. The damping coefficient `damp` is stored
//! here because LAMMPS reads it from the normal model (spec §1.1, §5.1).
use super::real::{k, Real};

/// `FOURTHIRDS` of LAMMPS; the same double as `4.0/3.0`.
pub const FOUR_THIRDS: f64 = 4.0 / 3.0;

/// Raw `pair_coeff` words of a normal model; `None` is `NULL`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalSpec {
    /// `hooke k damp`: Fn = k·δ.
    Hooke { k: Option<f64>, damp: Option<f64> },
    /// `hertz k damp`: Fn = k·a·δ.
    Hertz { k: Option<f64>, damp: Option<f64> },
    /// `hertz/material E damp nu`. `e_is_effective` marks a mixed I-J model whose `e` is
    /// already E* (spec §1.2): then kn = 4/3·E and the NULL-kt rule treats E* as E.
    HertzMaterial {
        e: Option<f64>,
        damp: Option<f64>,
        nu: Option<f64>,
        e_is_effective: bool,
    },
}

/// Derived normal law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalLaw {
    Hooke,
    Hertz,
}

/// NULL is stored as −1 by LAMMPS and then validated by each model (spec §1.1).
pub(crate) fn c(v: Option<f64>) -> f64 {
    v.unwrap_or(-1.0)
}

/// E* of two materials: `1/((1−ν1²)/E1 + (1−ν2²)/E2)`.
pub fn mix_stiffness_e(e1: f64, e2: f64, n1: f64, n2: f64) -> f64 {
    let f1 = (1.0 - n1 * n1) / e1;
    let f2 = (1.0 - n2 * n2) / e2;
    1.0 / (f1 + f2)
}

/// G* of two materials: `1/(2(2−ν1)(1+ν1)/E1 + 2(2−ν2)(1+ν2)/E2)`.
pub fn mix_stiffness_g(e1: f64, e2: f64, n1: f64, n2: f64) -> f64 {
    let f1 = 2.0 * (2.0 - n1) * (1.0 + n1) / e1;
    let f2 = 2.0 * (2.0 - n2) * (1.0 + n2) / e2;
    1.0 / (f1 + f2)
}

/// E* against a rigid wall: `E/(2(1−ν²))` (spec §4, §10).
pub fn mix_stiffness_e_wall(e: f64, nu: f64) -> f64 {
    e / (2.0 * (1.0 - nu * nu))
}

/// G* against a rigid wall: `E/(4(2−ν)(1+ν))` (spec §5.2).
pub fn mix_stiffness_g_wall(e: f64, nu: f64) -> f64 {
    e / (4.0 * (2.0 - nu) * (1.0 + nu))
}

/// `sqrt(a*b)`, LAMMPS's `mix_geom`.
pub fn mix_geom(a: f64, b: f64) -> f64 {
    (a * b).sqrt()
}

impl NormalSpec {
    /// LAMMPS's coefficient count of a normal model: with [`NormalSpec::from_name`] and
    /// [`NormalSpec::coeffs`], the one names↔coefficients table for `pair_coeff`, restart
    /// writing and reading. `dmt`, `jkr` and `mdr` are known by their counts only.
    pub fn num_coeffs(name: &str) -> Option<usize> {
        match name {
            "hooke" | "hertz" => Some(2),
            "hertz/material" => Some(3),
            "dmt" | "jkr" => Some(4),
            "mdr" => Some(6),
            _ => None,
        }
    }

    /// The model of `name` with its coefficients (`None` is `NULL`); `None` for a name lmp-rs
    /// does not implement.
    pub fn from_name(name: &str, co: &[Option<f64>]) -> Option<Self> {
        Some(match name {
            "hooke" => NormalSpec::Hooke {
                k: co[0],
                damp: co[1],
            },
            "hertz" => NormalSpec::Hertz {
                k: co[0],
                damp: co[1],
            },
            "hertz/material" => NormalSpec::HertzMaterial {
                e: co[0],
                damp: co[1],
                nu: co[2],
                e_is_effective: false,
            },
            _ => return None,
        })
    }

    /// The coefficients in LAMMPS's order (its restart `coeffs`).
    pub fn coeffs(&self) -> Vec<Option<f64>> {
        match *self {
            NormalSpec::Hooke { k, damp } | NormalSpec::Hertz { k, damp } => vec![k, damp],
            NormalSpec::HertzMaterial { e, damp, nu, .. } => vec![e, damp, nu],
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            NormalSpec::Hooke { .. } => "hooke",
            NormalSpec::Hertz { .. } => "hertz",
            NormalSpec::HertzMaterial { .. } => "hertz/material",
        }
    }

    /// The `damp` coefficient (read by the damping model).
    pub fn damp(&self) -> f64 {
        match *self {
            NormalSpec::Hooke { damp, .. }
            | NormalSpec::Hertz { damp, .. }
            | NormalSpec::HertzMaterial { damp, .. } => c(damp),
        }
    }

    /// (E, ν) when the model carries material properties (used by Mindlin NULL kt).
    pub fn material(&self) -> Option<(f64, f64)> {
        match *self {
            NormalSpec::HertzMaterial { e, nu, .. } => Some((c(e), c(nu))),
            _ => None,
        }
    }

    /// LAMMPS's coefficient checks (`coeffs_to_local`).
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            NormalSpec::Hooke { k, damp } => {
                if c(k) < 0.0 || c(damp) < 0.0 {
                    return Err("Illegal Hooke normal model".into());
                }
            }
            NormalSpec::Hertz { k, damp } => {
                if c(k) < 0.0 || c(damp) < 0.0 {
                    return Err("Illegal Hertz normal model".into());
                }
            }
            NormalSpec::HertzMaterial { e, damp, .. } => {
                if c(e) < 0.0 || c(damp) < 0.0 {
                    return Err("Illegal Hertz material normal model".into());
                }
            }
        }
        Ok(())
    }

    /// Mixing rule for an I-J pair never given explicitly (spec §1.2). Both must be the
    /// same variant (checked by the caller).
    pub fn mix(&self, o: &NormalSpec) -> NormalSpec {
        let g = |a: Option<f64>, b: Option<f64>| Some(mix_geom(c(a), c(b)));
        match (*self, *o) {
            (NormalSpec::Hooke { k, damp }, NormalSpec::Hooke { k: k2, damp: d2 }) => {
                NormalSpec::Hooke {
                    k: g(k, k2),
                    damp: g(damp, d2),
                }
            }
            (NormalSpec::Hertz { k, damp }, NormalSpec::Hertz { k: k2, damp: d2 }) => {
                NormalSpec::Hertz {
                    k: g(k, k2),
                    damp: g(damp, d2),
                }
            }
            (
                NormalSpec::HertzMaterial { e, damp, nu, .. },
                NormalSpec::HertzMaterial {
                    e: e2,
                    damp: d2,
                    nu: n2,
                    ..
                },
            ) => NormalSpec::HertzMaterial {
                e: Some(mix_stiffness_e(c(e), c(e2), c(nu), c(n2))),
                damp: g(damp, d2),
                nu: g(nu, n2),
                e_is_effective: true,
            },
            _ => unreachable!("invariant: mix called on different normal models"),
        }
    }

    /// (law, kn) for a pair or a wall contact (spec §4).
    pub fn derive(&self, wall: bool) -> (NormalLaw, f64) {
        match *self {
            NormalSpec::Hooke { k, .. } => (NormalLaw::Hooke, c(k)),
            NormalSpec::Hertz { k, .. } => (NormalLaw::Hertz, c(k)),
            NormalSpec::HertzMaterial {
                e,
                nu,
                e_is_effective,
                ..
            } => {
                let (e, nu) = (c(e), c(nu));
                let kn = if e_is_effective {
                    FOUR_THIRDS * e
                } else if wall {
                    FOUR_THIRDS * mix_stiffness_e_wall(e, nu)
                } else {
                    FOUR_THIRDS * mix_stiffness_e(e, e, nu, nu)
                };
                (NormalLaw::Hertz, kn)
            }
        }
    }
}

/// Elastic normal force from overlap `delta` and contact radius `a`.
#[inline(always)]
pub fn normal_force<T: Real>(law: NormalLaw, kn: f64, a: T, delta: T) -> T {
    match law {
        NormalLaw::Hooke => k::<T>(kn) * delta,
        NormalLaw::Hertz => k::<T>(kn) * a * delta,
    }
}
