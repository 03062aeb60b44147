//! The LAMMPS input language: reading, substitution, word splitting, variables, formulas,
//! `if` Booleans and the command line. Dispatch glue is written by the lead.
pub(crate) mod cfmt;
pub mod cmdline;
pub mod env;
pub mod formula;
pub mod ifexpr;
pub mod reader;
pub mod subst;
pub mod variable;
pub mod words;
