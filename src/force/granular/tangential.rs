//! Tangential sub-models (spec §5.2 for Mindlin; others from LAMMPS's source).
//!
//! Room: raw specs, derivation of kt, and the per-contact tangential force with its
//! history update. History slots 0..3 (plus slot 3 = previous contact radius for the
//! rescale variants).

use super::normal::{c, mix_geom, mix_stiffness_g, mix_stiffness_g_wall, NormalSpec};
use super::real::{k, when, Blend, Mask, Real};
use super::vec3::*;

/// Frame-update threshold.
pub const EPSILON: f64 = 1e-10;

/// Which Mindlin variant (spec §5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MindlinVariant {
    Mindlin,
    Rescale,
    Force,
    RescaleForce,
}

impl MindlinVariant {
    /// "force form": history stores a force, not a displacement.
    pub fn force(self) -> bool {
        matches!(self, MindlinVariant::Force | MindlinVariant::RescaleForce)
    }
    /// history carries the previous contact radius in slot 3.
    pub fn rescale(self) -> bool {
        matches!(self, MindlinVariant::Rescale | MindlinVariant::RescaleForce)
    }
}

/// Raw `tangential <name> <coeffs>`; `None` is `NULL`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TangentialSpec {
    LinearNoHistory {
        xt: Option<f64>,
        mu: Option<f64>,
    },
    LinearHistory {
        kt: Option<f64>,
        xt: Option<f64>,
        mu: Option<f64>,
    },
    /// `linear_history_classic` (used by classic `hooke/history`).
    LinearHistoryClassic {
        kt: Option<f64>,
        xt: Option<f64>,
        mu: Option<f64>,
    },
    /// `mindlin_classic` (used by classic `hertz/history`): classic form with k·a.
    MindlinClassic {
        kt: Option<f64>,
        xt: Option<f64>,
        mu: Option<f64>,
    },
    Mindlin {
        variant: MindlinVariant,
        kt: Option<f64>,
        xt: Option<f64>,
        mu: Option<f64>,
    },
}

/// Derived tangential law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TangentialLaw {
    LinearNoHistory,
    LinearHistory,
    /// `linear_history_classic` / `mindlin_classic`: the pre-`granular` update order
    /// (increment, measure, project without rescaling), force stiffness k·a.
    Classic,
    Mindlin {
        force: bool,
        rescale: bool,
    },
}

impl TangentialSpec {
    pub fn name(&self) -> &'static str {
        match self {
            TangentialSpec::LinearNoHistory { .. } => "linear_nohistory",
            TangentialSpec::LinearHistory { .. } => "linear_history",
            TangentialSpec::LinearHistoryClassic { .. } => "linear_history_classic",
            TangentialSpec::MindlinClassic { .. } => "mindlin_classic",
            TangentialSpec::Mindlin { variant, .. } => match variant {
                MindlinVariant::Mindlin => "mindlin",
                MindlinVariant::Rescale => "mindlin_rescale",
                MindlinVariant::Force => "mindlin/force",
                MindlinVariant::RescaleForce => "mindlin_rescale/force",
            },
        }
    }

    /// Number of coefficient words after the name.
    pub fn num_coeffs(name: &str) -> Option<usize> {
        Some(match name {
            "linear_nohistory" => 2,
            "linear_history"
            | "linear_history_classic"
            | "mindlin_classic"
            | "mindlin"
            | "mindlin_rescale"
            | "mindlin/force"
            | "mindlin_rescale/force" => 3,
            _ => return None,
        })
    }

    /// The coefficients in LAMMPS's order (its restart `coeffs`); with
    /// [`TangentialSpec::num_coeffs`] and [`TangentialSpec::from_name`], the one
    /// names↔coefficients table for `pair_coeff`, restart writing and reading.
    pub fn coeffs(&self) -> Vec<Option<f64>> {
        match *self {
            TangentialSpec::LinearNoHistory { xt, mu } => vec![xt, mu],
            TangentialSpec::LinearHistory { kt, xt, mu }
            | TangentialSpec::LinearHistoryClassic { kt, xt, mu }
            | TangentialSpec::MindlinClassic { kt, xt, mu }
            | TangentialSpec::Mindlin { kt, xt, mu, .. } => vec![kt, xt, mu],
        }
    }

    /// Builds the spec from a known name and its coefficients.
    pub fn from_name(name: &str, co: &[Option<f64>]) -> Option<Self> {
        let m = |variant| TangentialSpec::Mindlin {
            variant,
            kt: co[0],
            xt: co[1],
            mu: co[2],
        };
        Some(match name {
            "linear_nohistory" => TangentialSpec::LinearNoHistory {
                xt: co[0],
                mu: co[1],
            },
            "linear_history" => TangentialSpec::LinearHistory {
                kt: co[0],
                xt: co[1],
                mu: co[2],
            },
            "linear_history_classic" => TangentialSpec::LinearHistoryClassic {
                kt: co[0],
                xt: co[1],
                mu: co[2],
            },
            "mindlin_classic" => TangentialSpec::MindlinClassic {
                kt: co[0],
                xt: co[1],
                mu: co[2],
            },
            "mindlin" => m(MindlinVariant::Mindlin),
            "mindlin_rescale" => m(MindlinVariant::Rescale),
            "mindlin/force" => m(MindlinVariant::Force),
            "mindlin_rescale/force" => m(MindlinVariant::RescaleForce),
            _ => return None,
        })
    }

    /// LAMMPS lets only these be combined with `synchronized_verlet` (spec §1.1); the
    /// classic variants inherit the permission from `linear_history` in LAMMPS.
    pub fn allows_sync(&self) -> bool {
        !matches!(self, TangentialSpec::LinearNoHistory { .. })
    }

    /// History values used: 0, 3, or 4 (rescale variants).
    pub fn history_size(&self) -> usize {
        match self {
            TangentialSpec::LinearNoHistory { .. } => 0,
            TangentialSpec::Mindlin { variant, .. } if variant.rescale() => 4,
            _ => 3,
        }
    }

    /// Mixing (spec §1.2): geometric means; Mindlin kt stays NULL if either is NULL.
    pub fn mix(&self, o: &TangentialSpec) -> TangentialSpec {
        let g = |a: Option<f64>, b: Option<f64>| Some(mix_geom(c(a), c(b)));
        use TangentialSpec as T;
        match (*self, *o) {
            (T::LinearNoHistory { xt, mu }, T::LinearNoHistory { xt: x2, mu: m2 }) => {
                T::LinearNoHistory {
                    xt: g(xt, x2),
                    mu: g(mu, m2),
                }
            }
            (
                T::LinearHistory { kt, xt, mu },
                T::LinearHistory {
                    kt: k2,
                    xt: x2,
                    mu: m2,
                },
            ) => T::LinearHistory {
                kt: g(kt, k2),
                xt: g(xt, x2),
                mu: g(mu, m2),
            },
            (
                T::LinearHistoryClassic { kt, xt, mu },
                T::LinearHistoryClassic {
                    kt: k2,
                    xt: x2,
                    mu: m2,
                },
            ) => T::LinearHistoryClassic {
                kt: g(kt, k2),
                xt: g(xt, x2),
                mu: g(mu, m2),
            },
            (
                T::MindlinClassic { kt, xt, mu },
                T::MindlinClassic {
                    kt: k2,
                    xt: x2,
                    mu: m2,
                },
            ) => T::MindlinClassic {
                kt: g(kt, k2),
                xt: g(xt, x2),
                mu: g(mu, m2),
            },
            (
                T::Mindlin {
                    variant,
                    kt,
                    xt,
                    mu,
                },
                T::Mindlin {
                    kt: k2,
                    xt: x2,
                    mu: m2,
                    ..
                },
            ) => {
                let kt = if c(kt) == -1.0 || c(k2) == -1.0 {
                    None
                } else {
                    g(kt, k2)
                };
                T::Mindlin {
                    variant,
                    kt,
                    xt: g(xt, x2),
                    mu: g(mu, m2),
                }
            }
            _ => unreachable!("invariant: mix called on different tangential models"),
        }
    }

    /// (law, kt, xt, mu) after NULL resolution and LAMMPS's checks.
    pub fn derive(
        &self,
        normal: &NormalSpec,
        wall: bool,
    ) -> Result<(TangentialLaw, f64, f64, f64), String> {
        use TangentialSpec as T;
        let check = |k: f64, xt: f64, mu: f64, what: &str| {
            if k < 0.0 || xt < 0.0 || mu < 0.0 {
                Err(format!("Illegal {what} tangential model"))
            } else {
                Ok(())
            }
        };
        match *self {
            T::LinearNoHistory { xt, mu } => {
                check(0.0, c(xt), c(mu), "linear no history")?;
                Ok((TangentialLaw::LinearNoHistory, 0.0, c(xt), c(mu)))
            }
            T::LinearHistory { kt, xt, mu } => {
                check(c(kt), c(xt), c(mu), "linear")?;
                Ok((TangentialLaw::LinearHistory, c(kt), c(xt), c(mu)))
            }
            // LAMMPS 22Jul2025 flags BOTH classic variants as scaled by the contact
            // radius (k·a in the force, plain k in the slip rebuild), so
            // `linear_history_classic` (and `fix wall/gran hooke/history`) is not the
            // arithmetic of `pair_style gran/hooke/history`. Verified bitwise by the
            // two_hooke_history_classic case; the unscaled form fails it at the first step.
            T::LinearHistoryClassic { kt, xt, mu } | T::MindlinClassic { kt, xt, mu } => {
                check(c(kt), c(xt), c(mu), "linear")?;
                Ok((TangentialLaw::Classic, c(kt), c(xt), c(mu)))
            }
            T::Mindlin {
                variant,
                kt,
                xt,
                mu,
            } => {
                let mut k = c(kt);
                if k == -1.0 {
                    let Some((e, nu)) = normal.material() else {
                        return Err("Must either specify tangential stiffness or material \
                                    properties for normal model for the Mindlin tangential style"
                            .into());
                    };
                    // spec §5.2; for mixed pairs e is already E* (quirk, spec §1.2)
                    k = if wall {
                        8.0 * mix_stiffness_g_wall(e, nu)
                    } else {
                        8.0 * mix_stiffness_g(e, e, nu, nu)
                    };
                }
                check(k, c(xt), c(mu), "Mindlin")?;
                let law = TangentialLaw::Mindlin {
                    force: variant.force(),
                    rescale: variant.rescale(),
                };
                Ok((law, k, c(xt), c(mu)))
            }
        }
    }
}

/// Per-contact inputs of the tangential models.
pub(crate) struct TangentialInput<T: Real> {
    /// Normal used for decomposition (half-step normal with sync).
    pub n: V3<T>,
    /// Full-step normal dx/r.
    pub n_full: V3<T>,
    pub vtr: V3<T>,
    pub dt: f64,
    /// Contact radius a.
    pub a: T,
    pub dpre: T,
    pub fncrit: T,
    pub sync: bool,
    pub history_update: bool,
}

/// Returns (fs, damp_t). `h` is the tangential part of the history.
#[inline(always)]
pub(crate) fn tangential_force<T: Real>(
    law: TangentialLaw,
    kt: f64,
    xt: f64,
    mu: f64,
    s: &TangentialInput<T>,
    h: &mut [T],
) -> (V3<T>, T) {
    let damp = k::<T>(xt) * s.dpre;
    match law {
        TangentialLaw::LinearNoHistory => {
            let z = k::<T>(0.0);
            let fscrit = k::<T>(mu) * s.fncrit;
            let vrel = len(s.vtr);
            let fsmag = damp * vrel;
            let lim = T::select(fscrit.lt(fsmag), fscrit, fsmag);
            let ft = T::select(vrel.ne(z), lim / vrel, z);
            (scale(-ft, s.vtr), damp)
        }
        TangentialLaw::LinearHistory => (linear_history(kt, mu, damp, s, h), damp),
        TangentialLaw::Classic => (classic(kt, mu, damp, s, h), damp),
        TangentialLaw::Mindlin { force, rescale } => {
            (mindlin(kt, mu, damp, force, rescale, s, h), damp)
        }
    }
}

#[inline(always)]
fn get3<T: Real>(h: &[T]) -> V3<T> {
    [h[0], h[1], h[2]]
}

#[inline(always)]
fn set3<T: Real>(h: &mut [T], v: V3<T>) {
    h[0] = v[0];
    h[1] = v[1];
    h[2] = v[2];
}

/// The slip rule shared by the history models: where `|fs| > fscrit`, the history `hv`
/// becomes `hh(fscrit/|fs|)` and the force `fs·fscrit/|fs|` — or, where the history is
/// zero (`nz` false), the whole tangential force is dropped (spec §15.6).
#[inline(always)]
fn slip<T: Real>(
    fs: V3<T>,
    hv: V3<T>,
    fscrit: T,
    nz: impl FnOnce(V3<T>) -> T::M,
    hh: impl FnOnce(T, V3<T>) -> V3<T>,
) -> (V3<T>, V3<T>) {
    let m = len(fs);
    let over = m.gt(fscrit);
    if !over.any() {
        return (fs, hv);
    }
    let nz = nz(hv);
    let inv = k::<T>(1.0) / m;
    let hnew = hh(inv, fs);
    let fsc = scale(fscrit * inv, fs);
    let hv = Blend::blend(over & nz, hnew, hv);
    let fs = Blend::blend(over, Blend::blend(nz, fsc, zero()), fs);
    (fs, hv)
}

/// The history models' update (spec §5.2): with `history_update`, the history `hv` is
/// turned into the contact's plane when its normal part is big — `|hv·n|` (times `stiff`,
/// the history's stiffness, unless it stores a force) above `EPSILON·fscrit` — then
/// incremented by `inc`, and with `sync` turned again into the full-step normal's plane.
/// Returns the history and the velocity the damping acts on (`vtr`, turned as well where
/// that last turn happened).
#[inline(always)]
fn update_history<T: Real>(
    mut hv: V3<T>,
    inc: V3<T>,
    stiff: Option<T>,
    fscrit: T,
    s: &TangentialInput<T>,
) -> (V3<T>, V3<T>) {
    let eps = k::<T>(EPSILON) * fscrit;
    let big = |hv: V3<T>, m: V3<T>| {
        let r = dot(hv, m).abs();
        match stiff {
            Some(ks) => (r * ks).gt(eps),
            None => r.gt(eps),
        }
    };
    let mut frame = T::M::from(false);
    if s.history_update {
        frame = big(hv, s.n);
        hv = when!(frame, keep_length_projection(hv, s.n), hv);
        hv = add(hv, inc);
        if s.sync {
            frame = big(hv, s.n_full);
            hv = when!(frame, keep_length_projection(hv, s.n_full), hv);
        }
    }
    let vd = if s.sync {
        when!(frame, keep_length_projection(s.vtr, s.n_full), s.vtr)
    } else {
        s.vtr
    };
    (hv, vd)
}

/// spec §5.2, in the 22Jul2025 form (slip branch rebuilt from the unrotated vtr).
#[inline(always)]
fn mindlin<T: Real>(
    kt: f64,
    mu: f64,
    damp: T,
    force: bool,
    rescale: bool,
    s: &TangentialInput<T>,
    h: &mut [T],
) -> V3<T> {
    let fscrit = s.fncrit * k(mu);
    let ks = k::<T>(kt) * s.a;
    if rescale {
        // shrink on unloading; applied even at setup (spec §5.2)
        let shrink = s.a.lt(h[3]);
        if shrink.any() {
            let f = s.a / h[3];
            for v in h.iter_mut().take(3) {
                *v = T::select(shrink, *v * f, *v);
            }
        }
    }
    let inc = if force {
        scale((-ks) * k(s.dt), s.vtr)
    } else {
        scale(k(s.dt), s.vtr)
    };
    let (hv, vd) = update_history(get3(h), inc, (!force).then_some(ks), fscrit, s);
    if rescale && s.history_update {
        h[3] = s.a;
    }
    let mut fs = scale(-damp, vd);
    fs = if force {
        add(fs, hv)
    } else {
        sub(fs, scale(ks, hv))
    };
    let (fs, hv) = slip(
        fs,
        hv,
        fscrit,
        |hv| len(hv).ne(k(0.0)),
        |inv, fs| {
            let hh = add(scale(fscrit * inv, fs), scale(damp, s.vtr));
            if force {
                hh
            } else {
                scale(k::<T>(-1.0) / ks, hh)
            }
        },
    );
    set3(h, hv);
    fs
}

/// `linear_history`: Mindlin's update without the contact-radius scaling
/// (source only; force assembled as `(-k)*H - damp*vtr`).
#[inline(always)]
fn linear_history<T: Real>(
    kl: f64,
    mu: f64,
    damp: T,
    s: &TangentialInput<T>,
    h: &mut [T],
) -> V3<T> {
    let fscrit = s.fncrit * k(mu);
    let inc = scale(k(s.dt), s.vtr);
    let (hv, vd) = update_history(get3(h), inc, Some(k(kl)), fscrit, s);
    let mut fs = scale(k(-kl), hv);
    fs = sub(fs, scale(damp, vd));
    let (fs, hv) = slip(
        fs,
        hv,
        fscrit,
        |hv| len(hv).ne(k(0.0)),
        |inv, fs| {
            let hh = add(scale(fscrit * inv, fs), scale(damp, s.vtr));
            scale(k::<T>(-1.0) / k(kl), hh)
        },
    );
    set3(h, hv);
    fs
}

/// Classic order (verified bitwise, two_hooke_history_classic and
/// two_hertz_mindlin_classic): increment, measure |H|, project without rescaling; the
/// force uses k·a but the slip branch rebuilds H with the unscaled k, as 22Jul2025 does.
#[inline(always)]
fn classic<T: Real>(kl: f64, mu: f64, damp: T, s: &TangentialInput<T>, h: &mut [T]) -> V3<T> {
    let fscrit = s.fncrit * k(mu);
    let mut hv = get3(h);
    if s.history_update {
        hv = add(hv, scale(k(s.dt), s.vtr));
    }
    let shrmag = len(hv);
    if s.history_update {
        let rsht = dot(hv, s.n);
        hv = sub(hv, scale(rsht, s.n));
    }
    let mut fs = scale(k::<T>(-kl) * s.a, hv);
    fs = sub(fs, scale(damp, s.vtr));
    let (fs, hv) = slip(
        fs,
        hv,
        fscrit,
        |_| shrmag.ne(k(0.0)),
        |inv, fs| {
            let hh = add(scale(fscrit * inv, fs), scale(damp, s.vtr));
            scale(k::<T>(-1.0) / k(kl), hh)
        },
    );
    set3(h, hv);
    fs
}
