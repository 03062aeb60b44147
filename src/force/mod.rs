//! Pair styles and their force kernels.
pub mod granular;
pub mod pair;
pub mod vflag;
