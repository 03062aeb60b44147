//! Pure per-atom physics shared by the exact engine's fixes and the frozen-bed engine.
//!
//! Room: arithmetic only, in LAMMPS's order (spec granular.md §9–§10). No `Lammps`, no
//! `Result`, no atom vectors: each function takes and returns plain numbers, so that the
//! exact engine (through its fixes) and the frozen-bed engine evaluate the same expressions.
//! The contact kernels themselves live in `crate::force::granular` (same rule).
pub mod integrate;
pub mod wall;

pub use integrate::{drift, kick, sphere_factors, sphere_factors_from};
pub use wall::{flat_wall_gap, gravity_force, virial_terms, viscous_force};
