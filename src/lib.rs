//! lmp-rs: the granular (DEM) subset of LAMMPS, reimplemented in Rust.
pub mod error;
pub mod input;
