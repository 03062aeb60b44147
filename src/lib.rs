//! lmp-rs: the granular (DEM) subset of LAMMPS, reimplemented in Rust.
//!
//! Module tree (LAMMPS vocabulary): `input` reads scripts, `commands` holds the command
//! registry, `atom`/`domain`/`region`/`group`/`lattice` the system, `force` the pair styles,
//! `neighbor` the lists, `modify` fixes and computes, `output` thermo and dumps, `run` the
//! Verlet loop.
pub mod arginfo;
pub mod args;
pub mod atom;
pub mod commands;
pub mod console;
pub mod domain;
pub mod dump;
pub mod engine;
pub mod env;
pub mod error;
pub mod fmt;
pub mod force;
pub mod group;
pub mod input;
pub mod lammps;
pub mod lattice;
pub mod lineio;
pub mod math_eigen;
pub mod min;
pub mod modify;
pub mod neighbor;
pub mod output;
pub mod physics;
pub mod progress;
pub mod random;
pub mod region;
pub mod restart;
pub mod run;
pub mod session;
#[doc(hidden)]
pub mod testutil;
pub mod threads;
pub mod units;
pub mod universe;
