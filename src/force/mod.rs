//! Pair styles and their force kernels.
pub mod granular;
