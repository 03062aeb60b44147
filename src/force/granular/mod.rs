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
//! marshall twisting, limit_damping, synchronized_verlet, walls. The remaining
//! sub-models (hooke, hertz, velocity, mass_velocity, tsuji, linear_nohistory,
//! linear_history, the classic variants, rolling sds, twisting sds) follow LAMMPS's
//! source equations and are not verified by a run.

pub mod classic;
pub mod contact;
pub mod damping;
pub mod model;
pub mod normal;
pub mod rolling;
pub mod tangential;
pub mod twisting;
pub mod vec3;

pub use classic::classic_model;
pub use contact::{compute_contact, ContactInput, ContactOutput};
pub use model::{
    mix, parse_model, parse_pair_coeff, parse_wall_model, ContactKind, GranularModel,
    HistoryLayout, ModelSpec, MAX_HISTORY,
};
