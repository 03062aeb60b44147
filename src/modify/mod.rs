//! Fixes and computes: the `Fix` and `Compute` traits, their registries, and the per-hook
//! call order (definition order, as LAMMPS's `Modify`).
//!
//! Room: owns the lists of fixes and computes. A fix hook receives the whole `Lammps`
//! (the fix itself is borrowed separately through its `RefCell`), so a fix may read any
//! state and write atom arrays; it must not add or remove fixes.
pub mod compute;
pub mod fix;

use crate::error::Result;
use crate::lammps::Lammps;
use std::cell::RefCell;
use std::rc::Rc;

pub const INITIAL_INTEGRATE: u32 = 1;
pub const POST_FORCE: u32 = 2;
pub const FINAL_INTEGRATE: u32 = 4;
pub const END_OF_STEP: u32 = 8;
pub const PRE_FORCE: u32 = 16;

/// Fields every fix has.
#[derive(Debug, Clone)]
pub struct FixBase {
    pub id: String,
    pub style: String,
    pub group: String,
    pub groupbit: u32,
}

pub trait Fix {
    fn base(&self) -> &FixBase;
    /// Which hooks this fix uses (bit set of the constants above).
    fn mask(&self) -> u32;
    fn init(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    /// Called once at the start of every run, after the setup force computation.
    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        if self.mask() & POST_FORCE != 0 {
            self.post_force(lmp)
        } else {
            Ok(())
        }
    }
    fn setup_pre_force(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    fn initial_integrate(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    fn pre_force(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    fn post_force(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    fn final_integrate(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    /// `end_of_step` is called on steps that are multiples of `nevery()`.
    fn end_of_step(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    fn nevery(&self) -> i64 {
        1
    }
    /// Steps between valid global outputs (LAMMPS `global_freq`): `f_ID` of a fix with
    /// `global_freq() = N` is current only on multiples of N (thermo checks this at init).
    fn global_freq(&self) -> i64 {
        1
    }
    fn post_run(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    /// Global scalar output (`f_ID`), if the fix has one.
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        None
    }
    /// Global vector element, 1-based (`f_ID[i]`).
    fn vector(&self, _lmp: &Lammps, _i: usize) -> Option<Result<f64>> {
        None
    }
    fn vector_len(&self) -> usize {
        0
    }
    /// Per-atom output (`f_ID` / `f_ID[i]` in atom-style contexts).
    fn peratom(&self, _lmp: &Lammps, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
        None
    }
    /// Fix is time-dependent (reset_timestep refuses to run while it exists).
    fn time_depend(&self) -> bool {
        false
    }
    /// The fix keeps its frozen-group role for pair granular's effective mass (`fix freeze`).
    fn is_freeze(&self) -> bool {
        false
    }
    /// The fix is a wall/gran wall (for `limit_damping` and history bookkeeping only).
    fn as_any(&self) -> &dyn std::any::Any;
}

pub trait Compute {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        None
    }
    /// Global vector, whole.
    fn vector(&self, _lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        None
    }
    /// Per-atom values in local order; `col` is 1-based for per-atom arrays.
    fn peratom(&self, _lmp: &Lammps, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
        None
    }
    fn peratom_cols(&self) -> usize {
        0
    }
    /// Local rows (compute pair/local).
    fn local(&self, _lmp: &Lammps) -> Option<Result<Vec<Vec<f64>>>> {
        None
    }
    /// Whether the scalar is extensive (divided by atoms with `thermo_modify norm yes`).
    fn extscalar(&self) -> bool {
        false
    }
}

pub type FixRef = Rc<RefCell<dyn Fix>>;
pub type ComputeRef = Rc<dyn Compute>;

#[derive(Default)]
pub struct Modify {
    pub fixes: Vec<FixRef>,
    pub computes: Vec<ComputeRef>,
    /// LAMMPS `timer->force_timeout()`: set by a fix (fix halt) to end the current run
    /// before its next step; while set, `run` commands are skipped. Cleared by the fix
    /// that wants later runs to proceed (`fix halt ... error continue`, in post_run).
    pub timeout: bool,
}

impl Modify {
    pub fn find_fix(&self, id: &str) -> Option<usize> {
        self.fixes.iter().position(|f| f.borrow().base().id == id)
    }
    pub fn find_compute(&self, id: &str) -> Option<usize> {
        self.computes.iter().position(|c| c.id() == id)
    }
}

/// Call one hook on every fix whose mask has `bit`, in definition order.
pub fn call_hook(
    lmp: &mut Lammps,
    bit: u32,
    f: fn(&mut dyn Fix, &mut Lammps) -> Result<()>,
) -> Result<()> {
    let list: Vec<FixRef> = lmp
        .modify
        .fixes
        .iter()
        .filter(|x| x.borrow().mask() & bit != 0)
        .cloned()
        .collect();
    for fx in list {
        let mut b = fx.borrow_mut();
        f(&mut *b, lmp)?;
    }
    Ok(())
}
