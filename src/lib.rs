//! lmp-rs: the granular (DEM) subset of LAMMPS, reimplemented in Rust.
pub mod error;
pub mod force;
pub mod random;
#[doc(hidden)]
pub mod testutil;
