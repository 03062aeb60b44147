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
pub const PRE_EXCHANGE: u32 = 32;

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
    /// Run setup, before the setup's wrap and neighbor build (LAMMPS `setup_pre_exchange`;
    /// called for fixes with the PRE_EXCHANGE bit).
    fn setup_pre_exchange(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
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
    /// On reneighboring steps of a run, before the periodic wrap (LAMMPS `pre_exchange`).
    fn pre_exchange(&mut self, _lmp: &mut Lammps) -> Result<()> {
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
    /// Setup of a minimization (LAMMPS `min_setup`; most fixes do nothing then).
    fn min_setup(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
    }
    /// Force contribution during minimization (LAMMPS `min_post_force`).
    fn min_post_force(&mut self, _lmp: &mut Lammps) -> Result<()> {
        Ok(())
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
    /// Whether the global scalar is extensive (divided by the atom count in thermo with
    /// `thermo_modify norm yes`; LAMMPS `extscalar`).
    fn extscalar(&self) -> bool {
        false
    }
    /// Whether every element of the global vector is extensive (LAMMPS `extvector = 1`).
    fn extvector(&self) -> bool {
        false
    }
    /// Whether element `i` of the global vector (numbered as [`Fix::vector`] takes it) is
    /// extensive (LAMMPS `extvector`, or `extlist[i]` where it varies).
    fn extvector_at(&self, _i: usize) -> bool {
        self.extvector()
    }
    /// The fix has a global energy that `fix_modify ID energy yes` adds to the potential
    /// energy (LAMMPS `energy_global_flag`); its scalar is that energy.
    fn energy_global(&self) -> bool {
        false
    }
    /// `fix_modify ID energy yes` is in effect (LAMMPS `thermo_energy`).
    fn thermo_energy(&self) -> bool {
        false
    }
    /// `fix_modify ID energy yes|no`, for fixes with [`Fix::energy_global`].
    fn set_thermo_energy(&mut self, _on: bool) {}
    /// A dynamic group's fix (LAMMPS `FixGroup`): its post_force runs before every other
    /// fix's (LAMMPS `Modify::post_force`'s `list_post_force_group`).
    fn post_force_group(&self) -> bool {
        false
    }
    /// The fix may act on a dynamic group (LAMMPS `dynamic_group_allow`).
    fn dynamic_group_allow(&self) -> bool {
        false
    }
    /// Global array element, 1-based (`f_ID[i][j]`).
    fn array(&self, _lmp: &Lammps, _i: usize, _j: usize) -> Option<Result<f64>> {
        None
    }
    /// Global array size (rows, columns); rows `usize::MAX` when the row count varies
    /// (LAMMPS `size_array_rows_variable`: rows past the current count read as 0).
    fn array_size(&self) -> Option<(usize, usize)> {
        None
    }
    /// Per-atom output (`f_ID` / `f_ID[i]` in atom-style contexts).
    fn peratom(&self, _lmp: &Lammps, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
        None
    }
    /// Fix is time-dependent (reset_timestep refuses to run while it exists).
    fn time_depend(&self) -> bool {
        false
    }
    /// The fix changes the box during a run (LAMMPS `box_change`): the neighbor rebuild
    /// trigger then shrinks by the box motion (`Neighbor::boxcheck`).
    fn box_change(&self) -> bool {
        false
    }
    /// The fix keeps its frozen-group role for pair granular's effective mass (`fix freeze`).
    fn is_freeze(&self) -> bool {
        false
    }
    /// Doubles per atom this fix stores in restart files, plus one (LAMMPS
    /// `restart_peratom` / `size_restart`); 0 when it stores none.
    fn restart_peratom_size(&self) -> usize {
        0
    }
    /// The restart values of the atom with this tag (`restart_peratom_size() - 1` of them).
    fn pack_restart(&self, _tag: i64) -> Vec<f64> {
        vec![]
    }
    /// Restart values of the atom with this tag, when the fix is defined after read_restart.
    fn unpack_restart(&mut self, _tag: i64, _values: &[f64]) {}
    /// What the fix does to a moving atom as plain data, for the frozen-bed engine
    /// (`crate::engine::frozen_bed`); the default has no such form, so a run with the fix
    /// goes to the exact engine with this reason in the log.
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        crate::engine::forms::MobileForm::Unsupported(format!(
            "fix {} ({}) has no frozen-bed form",
            self.base().id,
            self.base().style
        ))
    }
    /// The frozen-bed engine wrote the atoms back at a synchronisation step: bring derived
    /// per-step values (fix gravity's energy) up to date as the fix's own step would have.
    fn frozen_bed_sync(&mut self, _lmp: &Lammps) {}
    /// LAMMPS `Fix::extract("radius", itype)`: the largest radius the fix gives atoms of
    /// type `itype` (fix pour's insertions), 0 when it gives none.
    fn extract_radius(&self, _itype: usize) -> f64 {
        0.0
    }
    /// The fix is a wall/gran wall (for `limit_damping` and history bookkeeping only).
    fn as_any(&self) -> &dyn std::any::Any;
}

pub trait Compute {
    /// ID, style and group of the compute.
    fn base(&self) -> &crate::modify::compute::Base;
    fn id(&self) -> &str {
        &self.base().id
    }
    fn style(&self) -> &str {
        &self.base().style
    }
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
    /// Whether the global vector is extensive (LAMMPS `extvector`).
    fn extvector(&self) -> bool {
        false
    }
    /// Forget cached values (LAMMPS `Modify::init` resets the `invoked_*` steps).
    fn clear_cache(&self) {}
    /// The step the global scalar was last evaluated on (LAMMPS `invoked_scalar`); only
    /// the per-timestep cache ([`Cached`]) knows it.
    fn invoked_scalar(&self) -> Option<i64> {
        None
    }
    /// The step the global vector was last evaluated on (LAMMPS `invoked_vector`).
    fn invoked_vector(&self) -> Option<i64> {
        None
    }
    /// LAMMPS `Compute::init`, at the start of every run (after the fixes' init).
    fn init(&self, _lmp: &Lammps) -> Result<()> {
        Ok(())
    }
    /// LAMMPS `Compute::setup`, in the run setup before the fixes' setup.
    fn setup(&self, _lmp: &Lammps) -> Result<()> {
        Ok(())
    }
    /// The concrete compute, for commands that drive a compute style directly
    /// (fix ave/chunk and compute chunk/atom).
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
    /// Temperature computes (LAMMPS `tempflag`): the group they use, for their degrees of
    /// freedom and the thermo_modify group warning.
    fn temperature_group(&self) -> Option<u32> {
        None
    }
    /// Pressure computes (LAMMPS `pressflag`): point them at another temperature compute
    /// (LAMMPS `reset_extra_compute_fix`). Returns false for other computes.
    fn reset_temperature(&self, _id: &str) -> bool {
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

/// LAMMPS's per-timestep invocation cache of a compute (`invoked_scalar`, `invoked_vector`,
/// `invoked_peratom`, `invoked_local`): a compute is evaluated at most once per timestep and
/// later requests on the same step see that value — even if a command changed the atoms in
/// between (LAMMPS shows such stale values too, e.g. after `fix adapt ... reset yes`).
pub struct Cached {
    inner: Rc<dyn Compute>,
    scalar: RefCell<Option<(i64, f64)>>,
    vector: RefCell<Option<(i64, Vec<f64>)>>,
    peratom: RefCell<Vec<(Option<usize>, i64, Vec<f64>)>>,
}

impl Cached {
    pub fn wrap(inner: Rc<dyn Compute>) -> Rc<dyn Compute> {
        Rc::new(Cached {
            inner,
            scalar: RefCell::new(None),
            vector: RefCell::new(None),
            peratom: RefCell::new(vec![]),
        })
    }
}

impl Compute for Cached {
    fn base(&self) -> &crate::modify::compute::Base {
        self.inner.base()
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        let ts = lmp.update.ntimestep;
        if let Some((s, v)) = *self.scalar.borrow() {
            if s == ts {
                return Some(Ok(v));
            }
        }
        let r = self.inner.scalar(lmp)?;
        if let Ok(v) = r {
            *self.scalar.borrow_mut() = Some((ts, v));
        }
        Some(r)
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        let ts = lmp.update.ntimestep;
        if let Some((s, v)) = self.vector.borrow().as_ref() {
            if *s == ts {
                return Some(Ok(v.clone()));
            }
        }
        let r = self.inner.vector(lmp)?;
        if let Ok(v) = &r {
            *self.vector.borrow_mut() = Some((ts, v.clone()));
        }
        Some(r)
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let ts = lmp.update.ntimestep;
        let n = lmp.atom.nlocal();
        if let Some((_, _, v)) = self
            .peratom
            .borrow()
            .iter()
            .find(|(c, s, v)| *c == col && *s == ts && v.len() == n)
        {
            return Some(Ok(v.clone()));
        }
        let r = self.inner.peratom(lmp, col)?;
        if let Ok(v) = &r {
            let mut p = self.peratom.borrow_mut();
            p.retain(|(c, s, _)| *s == ts && *c != col);
            p.push((col, ts, v.clone()));
        }
        Some(r)
    }
    fn peratom_cols(&self) -> usize {
        self.inner.peratom_cols()
    }
    fn local(&self, lmp: &Lammps) -> Option<Result<Vec<Vec<f64>>>> {
        self.inner.local(lmp)
    }
    fn extscalar(&self) -> bool {
        self.inner.extscalar()
    }
    fn extvector(&self) -> bool {
        self.inner.extvector()
    }
    fn init(&self, lmp: &Lammps) -> Result<()> {
        self.inner.init(lmp)
    }
    fn setup(&self, lmp: &Lammps) -> Result<()> {
        self.inner.setup(lmp)
    }
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        self.inner.as_any()
    }
    fn temperature_group(&self) -> Option<u32> {
        self.inner.temperature_group()
    }
    fn reset_temperature(&self, id: &str) -> bool {
        let done = self.inner.reset_temperature(id);
        if done {
            self.clear_cache();
        }
        done
    }
    fn invoked_scalar(&self) -> Option<i64> {
        self.scalar.borrow().as_ref().map(|(s, _)| *s)
    }
    fn invoked_vector(&self) -> Option<i64> {
        self.vector.borrow().as_ref().map(|(s, _)| *s)
    }
    fn clear_cache(&self) {
        *self.scalar.borrow_mut() = None;
        *self.vector.borrow_mut() = None;
        self.peratom.borrow_mut().clear();
    }
}
