//! Plain-data forms of what a fix does to a moving atom, declared by each fix
//! (`Fix::mobile_form`) and used by the frozen-bed engine, which applies them itself in fix
//! definition order with the same arithmetic (`crate::physics`).
use crate::force::granular::GranularModel;

#[derive(Debug, Clone)]
pub enum MobileForm {
    /// `fix nve/sphere`: velocity Verlet with this moment-of-inertia factor.
    Integrator { inertia: f64 },
    /// `fix freeze`: its group never moves and counts as infinitely heavy in contacts.
    Freeze,
    /// `fix gravity` with a constant acceleration.
    Gravity { acc: [f64; 3] },
    /// `fix viscous`: drag coefficient per atom type (index 0 unused).
    Viscous { gamma: Vec<f64> },
    /// `fix wall/gran` flat planes `lo`/`hi` normal to axis `dim`, not moving.
    FlatWall {
        model: GranularModel,
        dim: usize,
        lo: f64,
        hi: f64,
    },
    /// Acts only at its `end_of_step` steps, reading the state (print, ave/time, halt ...):
    /// those steps become synchronisation points.
    EndOfStep,
    /// No plain form: a run with this fix goes to the exact engine (the reason is logged).
    Unsupported(String),
}
