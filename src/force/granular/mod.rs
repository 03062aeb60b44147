//! `pair_style granular` and the models shared with `fix wall/gran` (spec/granular.md).
//!
//! Room: parsing of model words ([`parse_model`], [`parse_pair_coeff`],
//! [`parse_wall_model`], [`classic_model`]), mixing ([`mix`]), derivation
//! ([`ModelSpec::derive`]) and the pure per-contact kernel ([`compute_contact`]).
//! Neighbor lists, history storage across rebuilds, and integration belong elsewhere;
//! this module only defines the per-contact history layout and transfer factors.
//!
//! Pipeline (STYLE.md): words → [`ModelSpec`] (raw, `None` = NULL) → [`mix`] for
//! I-J pairs never given → [`GranularModel`] (`Copy`, plain numbers) → [`compute_contact`].
//!
//! Verified bit-for-bit against LAMMPS 22Jul2025 (golden cases): hertz/material,
//! coeff_restitution and viscoelastic damping, all four Mindlin variants' code path,
//! marshall twisting, limit_damping, synchronized_verlet, walls. Verified bit-for-bit by
//! two-sphere validation cases (inputs/validation/two_*.in, one contact so summation order
//! cannot matter): hooke and hertz normals; velocity, mass_velocity, tsuji (no sqrt 2 in
//! 22Jul2025) and coeff_restitution with hooke damping; linear_nohistory, linear_history,
//! linear_history_classic and mindlin_classic tangential; rolling sds; twisting sds; the
//! classic pair styles gran/hooke, gran/hooke/history, gran/hertz/history ([`classic`],
//! their own kernels, not this pipeline).

pub mod classic;
pub mod contact;
pub mod damping;
pub mod model;
pub mod normal;
pub mod real;
pub mod rolling;
pub mod tangential;
pub mod twisting;
pub mod vec3;

#[cfg(test)]
mod tests;

pub use classic::{classic_model, ClassicPair, ClassicStyle};
pub use contact::{
    compute_contact, compute_contact_region, compute_contacts, ContactInput, ContactOutput,
};
pub use model::{
    mix, parse_model, parse_pair_coeff, parse_wall_model, ContactKind, GranularModel,
    HistoryLayout, ModelSpec, MAX_HISTORY,
};

/// The per-contact kernel of a pair style: LAMMPS's own classic arithmetic when `classic`
/// is set (`pair_style gran/hooke`, `gran/hooke/history`, `gran/hertz/history`), else the
/// granular model `m`. Same inputs, history record and output either way.
#[inline]
pub fn pair_contact(
    m: &GranularModel,
    classic: Option<&ClassicPair>,
    c: &ContactInput,
    history: &mut [f64],
) -> Option<ContactOutput> {
    match classic {
        Some(p) => classic::pair_contact(p, c, history),
        None => compute_contact(m, c, history),
    }
}
