//! The only door from the input language to the simulation: formulas, substitution and
//! variables see the outside world through [`Env`], which the engine implements.
//!
//! Every method has a default that reports the missing piece as an error (never a silent 0),
//! so a partial engine compiles and fails loudly. Errors returned here are passed through
//! unchanged, so the engine writes them with LAMMPS's wording.
use crate::err;
use crate::error::Result;

/// Timestep bookkeeping (LAMMPS `Update`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    pub ntimestep: i64,
    /// Start/end step of the current run, or of the last one between runs; with
    /// `run N start S stop E` these are S and E (used by ramp/vdisplace/swiggle/cwiggle).
    pub beginstep: i64,
    pub endstep: i64,
    pub firststep: i64,
    pub laststep: i64,
    pub dt: f64,
    pub atime: f64,
    pub atimestep: i64,
    /// A run/minimize is executing (LAMMPS `update->whichflag != 0`). Between runs `ramp(a,b)` is `a`.
    pub run_active: bool,
    pub box_exists: bool,
}

/// LAMMPS's error for a fix output read off its `global_freq` steps during a run (the
/// formula evaluator prefixes the variable name).
pub const FIX_NOT_CURRENT: &str = "Fix in variable not computed at a compatible time";

/// Whether a `c_`/`f_` reference names a compute or a fix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Provider {
    Compute,
    Fix,
}

impl Provider {
    pub fn word(self) -> &'static str {
        match self {
            Provider::Compute => "compute",
            Provider::Fix => "fix",
        }
    }
}

/// What a compute or fix can deliver (LAMMPS `scalar_flag`, `vector_flag`, `array_flag`,
/// `peratom_flag` + `size_peratom_cols`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Provides {
    pub scalar: bool,
    /// Global vector: length.
    pub vector: Option<usize>,
    /// Global array: (rows, columns).
    pub array: Option<(usize, usize)>,
    /// Per-atom data: `Some(0)` a per-atom vector, `Some(n)` an n-column per-atom array.
    pub peratom: Option<usize>,
}

/// Group functions of §5.4, validated by the formula evaluator before the call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GroupFn {
    Count,
    Mass,
    Charge,
    Xcm,
    Vcm,
    Fcm,
    Bound,
    Gyration,
    Ke,
    Angmom,
    Torque,
    Inertia,
    Omega,
}

impl GroupFn {
    pub fn from_name(s: &str) -> Option<GroupFn> {
        use GroupFn::*;
        Some(match s {
            "count" => Count,
            "mass" => Mass,
            "charge" => Charge,
            "xcm" => Xcm,
            "vcm" => Vcm,
            "fcm" => Fcm,
            "bound" => Bound,
            "gyration" => Gyration,
            "ke" => Ke,
            "angmom" => Angmom,
            "torque" => Torque,
            "inertia" => Inertia,
            "omega" => Omega,
            _ => return None,
        })
    }
}

/// The simulation as seen by formulas. See each method for the exact contract.
pub trait Env {
    /// Current step bookkeeping.
    fn step_info(&self) -> StepInfo {
        StepInfo::default()
    }

    /// Thermo keyword `word` (any `thermo_style custom` keyword: step, time, dt, atoms, vol, lx,
    /// xlo, ..., ke, temp, press, pe, cpu, elapsed ...). `None`: not a thermo keyword (the
    /// evaluator then reports "Invalid thermo keyword 'X' in variable formula"). The engine
    /// reports keyword-specific errors, e.g. "Thermo keyword ke in variable requires thermo to
    /// use/init temperature". The "box exists" check is done by the evaluator from `step_info`.
    fn thermo_keyword(&self, word: &str) -> Option<Result<f64>> {
        let _ = word;
        None
    }

    /// Whether the atom style stores the per-atom vector `name` (`radius` is sphere-only).
    /// Per-atom vector names usable bare in atom-style formulas and as `name[I]` in equal style:
    /// `id mass type mol radius q x y z vx vy vz fx fy fz` (engine may add more).
    fn atom_vector_allocated(&self, _name: &str) -> bool {
        true
    }
    fn is_atom_vector(&self, name: &str) -> bool {
        matches!(
            name,
            "id" | "mass"
                | "type"
                | "mol"
                | "radius"
                | "q"
                | "x"
                | "y"
                | "z"
                | "vx"
                | "vy"
                | "vz"
                | "fx"
                | "fy"
                | "fz"
        )
    }

    /// Local index of the atom with global ID `id`. The engine reports "Indexed per-atom vector
    /// in variable formula without atom map" and "Variable atom ID is too large"; an ID that
    /// is in range but absent gives `Ok(None)` (LAMMPS then uses 0 for the value).
    fn atom_index(&self, id: i64) -> Result<Option<usize>> {
        let _ = id;
        Err(err!(
            "Indexed per-atom vector in variable formula without atom map"
        ))
    }

    /// Per-atom vector `name` (one value per local atom, local order; mass is per-atom rmass
    /// for sphere atoms or the per-type mass otherwise).
    fn atom_vector(&self, name: &str) -> Result<Vec<f64>> {
        Err(err!(
            "Atom vector {} in variable formula is not available yet",
            name
        ))
    }

    /// Number of local atoms (length of every per-atom vector).
    fn nlocal(&self) -> usize {
        0
    }

    /// Group function `func` over `group`, optionally restricted to atoms also in `region`.
    /// `arg` is the dimension `x|y|z` (xcm vcm fcm angmom torque omega), the extent
    /// `xmin|xmax|ymin|ymax|zmin|zmax` (bound) or the component `xx|yy|zz|xy|yz|xz` (inertia);
    /// `None` for count, mass, charge, gyration, ke. Must return what LAMMPS's Group returns:
    /// count: number of atoms; mass: sum of masses; charge: sum of q; xcm: mass-weighted centre
    /// of mass using unwrapped coordinates (image flags); vcm: mass-weighted mean velocity; fcm:
    /// sum of forces (not weighted); bound: min/max of atom centres; gyration: sqrt(sum
    /// m|x_unwrap-xcm|^2 / M) (0 if M = 0); ke: sum 1/2 m v^2 times the units' mvv2e; angmom:
    /// sum m (x_unwrap - xcm) × v; torque: sum (x_unwrap - xcm) × f; inertia: the inertia tensor
    /// about xcm (xx = sum m (dy²+dz²), xy = -sum m dx dy, ...); omega: angular velocity of the
    /// group as a rigid body, I⁻¹·L with I and L about xcm (LAMMPS's 3x3 inverse, 0 where the
    /// determinant is ~0). Errors: "Group X in variable formula does not exist" (evaluator
    /// checks via `is_defined("group", X)` first), region not found is reported by the engine.
    fn group_function(
        &self,
        func: GroupFn,
        group: &str,
        arg: Option<&str>,
        region: Option<&str>,
    ) -> Result<f64> {
        let _ = (group, arg, region);
        Err(err!(
            "Group function {:?} in variable formula is not available yet",
            func
        ))
    }

    /// Per-local-atom membership of `group` (for gmask/grmask and atom-style evaluation).
    fn group_mask(&self, group: &str) -> Result<Vec<bool>> {
        Err(err!("Group {} in variable formula does not exist", group))
    }

    /// Per-local-atom "inside region" flags (for rmask/grmask). Region lookup errors:
    /// "Region {} in variable formula does not exist".
    fn region_mask(&self, region: &str) -> Result<Vec<bool>> {
        Err(err!("Region {} in variable formula does not exist", region))
    }

    /// What compute/fix `id` provides; `None`: no such ID (evaluator reports
    /// "Invalid compute ID 'X' in variable formula" / "Invalid fix ID ...").
    fn provides(&self, kind: Provider, id: &str) -> Option<Provides> {
        let _ = (kind, id);
        None
    }

    /// Global scalar. The engine checks currency ("Variable formula compute cannot be invoked
    /// before initialization by a run", "Fix in variable not computed at a compatible time").
    fn scalar(&self, kind: Provider, id: &str) -> Result<f64> {
        Err(err!("{} {} scalar is not available yet", kind.word(), id))
    }

    /// Element `i` (1-based) of the global vector.
    fn vector_element(&self, kind: Provider, id: &str, i: usize) -> Result<f64> {
        let _ = i;
        Err(err!("{} {} vector is not available yet", kind.word(), id))
    }

    /// Element (`i`, `j`) (1-based) of the global array.
    fn array_element(&self, kind: Provider, id: &str, i: usize, j: usize) -> Result<f64> {
        let _ = (i, j);
        Err(err!("{} {} array is not available yet", kind.word(), id))
    }

    /// Whole global vector (`col = None`) or array column `col` (1-based) — for sum() etc.
    fn global_vector(&self, kind: Provider, id: &str, col: Option<usize>) -> Result<Vec<f64>> {
        let _ = col;
        Err(err!("{} {} vector is not available yet", kind.word(), id))
    }

    /// Per-atom vector (`col = None`) or column `col` (1-based) of a per-atom array, local order.
    fn peratom(&self, kind: Provider, id: &str, col: Option<usize>) -> Result<Vec<f64>> {
        let _ = col;
        Err(err!(
            "{} {} per-atom data is not available yet",
            kind.word(),
            id
        ))
    }

    /// `is_defined(category, id)`: category is compute, dump, fix, group, region, variable
    /// (variable is answered by the evaluator itself).
    fn is_defined(&self, category: &str, id: &str) -> Result<bool> {
        let _ = id;
        Err(err!(
            "Invalid is_defined() argument in variable formula: {}",
            category
        ))
    }

    /// `is_active(category, name)`: e.g. ("package","omp"), ("newton","pair"), ("pair","single").
    fn is_active(&self, category: &str, name: &str) -> Result<bool> {
        let _ = name;
        Err(err!(
            "Invalid is_active() argument in variable formula: {}",
            category
        ))
    }

    /// `is_available(category, name)`: e.g. ("command","run"), ("pair_style","granular").
    fn is_available(&self, category: &str, name: &str) -> Result<bool> {
        let _ = name;
        Err(err!(
            "Invalid is_available() argument in variable formula: {}",
            category
        ))
    }

    /// `extract_setting(name)`: world_rank, universe_rank, world_size, nthreads, dimension ...
    fn extract_setting(&self, name: &str) -> Option<f64> {
        match name {
            "world_rank" | "universe_rank" => Some(0.0),
            "world_size" | "universe_size" | "nthreads" => Some(1.0),
            _ => None,
        }
    }
}

/// An environment with no simulation (before `create_box`, or for unit tests).
#[derive(Debug, Default, Clone)]
pub struct NoSim;

impl Env for NoSim {}
