//! Normal damping sub-models (spec §5.1).
//!
//! Room: the damping prefactor `dpre`; the damping force is `(-dpre)*vnnr`, and `dpre` is
//! also the base of the tangential damping. `coeff_restitution` derives to the Tsuji form
//! with a coefficient computed once from e.

use super::normal::NormalLaw;
use super::real::{k, Real};

/// `damping <name>`; omitted means `Viscoelastic` (spec §1.1, §15.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingSpec {
    None,
    Velocity,
    MassVelocity,
    Viscoelastic,
    Tsuji,
    CoeffRestitution,
}

/// Derived damping law; the coefficient is stored beside it in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingLaw {
    None,
    Velocity,
    MassVelocity,
    Viscoelastic,
    /// `damp*sqrt(max(0, meff*Fn/δ))`: tsuji and coeff_restitution.
    Tsuji,
}

// The literals LAMMPS uses (spec §5.1); they round to the doubles below.
#[allow(clippy::excessive_precision)]
const ROOT_THREE_BY_TWO: f64 = 1.22474487139158894067;
#[allow(clippy::excessive_precision)]
const TWO_ROOT_FIVE_BY_SIX: f64 = 1.82574185835055380345;
/// Same double as LAMMPS's `MY_PI` literal.
const PI: f64 = std::f64::consts::PI;

/// LAMMPS's `MathSpecial::powint`: binary powering.
fn powint(x: f64, n: u32) -> f64 {
    if n == 0 {
        return 1.0;
    }
    if x == 0.0 {
        return 0.0;
    }
    let mut nn = n;
    let mut ww = x;
    let mut yy = 1.0;
    while nn != 0 {
        if nn & 1 == 1 {
            yy *= ww;
        }
        nn >>= 1;
        ww *= ww;
    }
    yy
}

impl DampingSpec {
    /// LAMMPS's coefficient count of a damping model (`mdr` is known by its count only);
    /// with [`DampingSpec::from_name`], the damping models' names table.
    pub fn num_coeffs(name: &str) -> Option<usize> {
        match name {
            "mdr" => Some(1),
            n => DampingSpec::from_name(n).map(|_| 0),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            DampingSpec::None => "none",
            DampingSpec::Velocity => "velocity",
            DampingSpec::MassVelocity => "mass_velocity",
            DampingSpec::Viscoelastic => "viscoelastic",
            DampingSpec::Tsuji => "tsuji",
            DampingSpec::CoeffRestitution => "coeff_restitution",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "none" => DampingSpec::None,
            "velocity" => DampingSpec::Velocity,
            "mass_velocity" => DampingSpec::MassVelocity,
            "viscoelastic" => DampingSpec::Viscoelastic,
            "tsuji" => DampingSpec::Tsuji,
            "coeff_restitution" => DampingSpec::CoeffRestitution,
            _ => return None,
        })
    }

    /// (law, coefficient) from the normal model's `damp` and law.
    pub fn derive(&self, damp: f64, normal: NormalLaw) -> (DampingLaw, f64) {
        match self {
            DampingSpec::None => (DampingLaw::None, 0.0),
            DampingSpec::Velocity => (DampingLaw::Velocity, damp),
            DampingSpec::MassVelocity => (DampingLaw::MassVelocity, damp),
            DampingSpec::Viscoelastic => (DampingLaw::Viscoelastic, damp),
            DampingSpec::Tsuji => {
                // Marshall (2009) eq. 53 polynomial in e. 22Jul2025 uses it as is; the
                // later develop branch multiplies by sqrt(2) (verified: two_tsuji_* cases
                // agree bitwise only without the factor).
                let cor = damp;
                let mut d = 1.2728 - 4.2783 * cor + 11.087 * (cor * cor);
                d += -22.348 * (cor * cor * cor) + 27.467 * powint(cor, 4);
                d += -18.022 * powint(cor, 5) + 4.8218 * powint(cor, 6);
                (DampingLaw::Tsuji, d)
            }
            DampingSpec::CoeffRestitution => {
                let l = damp.ln();
                let d = if normal == NormalLaw::Hooke {
                    // hooke branch: -2 ln e / sqrt(pi^2 + ln^2 e)  (source only)
                    -2.0 * l / (PI * PI + l * l).sqrt()
                } else {
                    // spec §5.1, verified
                    let d = (-ROOT_THREE_BY_TWO * TWO_ROOT_FIVE_BY_SIX) * l;
                    d / (PI * PI + l * l).sqrt()
                };
                (DampingLaw::Tsuji, d)
            }
        }
    }
}

/// The damping prefactor of one contact.
#[inline(always)]
pub fn damp_prefactor<T: Real>(
    law: DampingLaw,
    damp: f64,
    meff: T,
    a: T,
    fnormal: T,
    delta: T,
) -> T {
    let d = k::<T>(damp);
    match law {
        DampingLaw::None => k(0.0),
        DampingLaw::Velocity => d,
        DampingLaw::MassVelocity => d * meff,
        DampingLaw::Viscoelastic => d * meff * a,
        DampingLaw::Tsuji => {
            let z = k::<T>(0.0);
            let x = meff * fnormal / delta;
            // C's MAX(0, x) where delta > 0, else 0
            let q = T::select(delta.gt(z), T::select(z.gt(x), z, x), z);
            d * q.sqrt()
        }
    }
}
