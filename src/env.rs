//! The bridge between formulas (`input`) and the simulation: variable values that engine
//! code needs (fix gravity's `v_g`, thermo's `v_x`, dump columns `v_a`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::bail;

/// Value of an equal-style variable (as `v_name` sees it).
pub fn equal_variable(_lmp: &Lammps, name: &str) -> Result<f64> {
    bail!("Variable {} is not defined (variables not yet connected)", name)
}

/// Per-atom values of an atom-style variable.
pub fn atom_variable(_lmp: &Lammps, name: &str) -> Result<Vec<f64>> {
    bail!("Variable {} is not defined (variables not yet connected)", name)
}
