//! Engines: who advances the atoms during a `run`.
//!
//! - the exact engine (`crate::run::verlet`): LAMMPS's Verlet loop in LAMMPS's order, every
//!   atom, every step, bitwise with LAMMPS;
//! - the frozen-bed engine ([`frozen_bed`]): for runs whose moving atoms touch only atoms
//!   that never move, each moving atom is advanced on its own (fused step, blocks of atoms
//!   over many steps between synchronisation points, threads over blocks).
//!
//! Room: an engine borrows the state it advances and never imports input or commands. The
//! choice between them ([`Choice`]) is made per run by [`frozen_bed::plan`].
pub mod forms;
pub mod frozen_bed;

/// Which engine runs a `run` (`-engine NAME` on the command line, `engine NAME` in a
/// script; lmp-rs extensions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Choice {
    /// The frozen-bed engine when the run qualifies, else the exact one.
    #[default]
    Auto,
    Exact,
    FrozenBed,
}

impl Choice {
    pub fn parse(s: &str) -> Option<Choice> {
        match s {
            "auto" => Some(Choice::Auto),
            "exact" => Some(Choice::Exact),
            "frozen_bed" | "frozen/bed" | "frozen-bed" | "fast" => Some(Choice::FrozenBed),
            _ => None,
        }
    }
}
