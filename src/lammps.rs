//! The `Lammps` instance: every part of one simulation, owned side by side.
//!
//! Room: holds the parts; behaviour lives in the modules that own each part. Commands are
//! functions of `&mut Lammps` (see `commands`), the run loop is `run::Verlet`.
use crate::atom::Atom;
use crate::console::Console;
use crate::domain::Domain;
use crate::force::pair::Pair;
use crate::group::Groups;
use crate::lattice::Lattice;
use crate::modify::Modify;
use crate::neighbor::Neighbor;
use crate::output::Output;
use crate::region::Region;
use crate::units::Units;

/// Time-stepping state (LAMMPS `Update`).
#[derive(Debug, Clone)]
pub struct Update {
    pub ntimestep: i64,
    pub dt: f64,
    pub dt_default: bool,
    /// Simulation time at step `atimestep` (time accumulates with the dt in force).
    pub atime: f64,
    pub atimestep: i64,
    pub firststep: i64,
    pub laststep: i64,
    pub beginstep: i64,
    pub endstep: i64,
    pub nsteps: i64,
    /// Inside `run` (between setup and the end of the last step).
    pub run_active: bool,
    /// At least one run (or run 0) has been set up since the box was made.
    pub first_run_done: bool,
    /// The last step whose forces tallied the global energy (LAMMPS `Update::eflag_global`;
    /// -1: none yet). Energy keywords in variables need it to be the current step.
    pub eflag_global: i64,
    /// `-skiprun`: every run is skipped.
    pub skiprun: bool,
    /// Whether the pair loop tallies the global virial on the current step (LAMMPS
    /// `vflag_global`; outside the Verlet loop always true).
    pub vflag: bool,
    /// Whether fixes compute their energy (fix gravity's `egrav`) on the current step when
    /// nothing names them ([`crate::force::vflag::fix_energy_due`]; outside the Verlet loop
    /// always true).
    pub eflag_fix: bool,
    /// The step whose forces last tallied the virial (-1: none yet).
    pub vflag_global: i64,
    /// What the commands so far could read during a run ([`crate::force::vflag`]).
    pub virial_readers: crate::force::vflag::VirialReaders,
    /// Atoms per group for temperature degrees of freedom, counted once per run setup
    /// (LAMMPS's `dof_compute` at setup: atoms inserted or lost during a run do not change
    /// it until the next run).
    pub dof_counts: std::cell::RefCell<std::collections::HashMap<u32, u64>>,
    /// `compute_modify` of temperature computes, by their group: (dynamic/dof, extra/dof).
    pub dof_settings: std::collections::HashMap<u32, (bool, f64)>,
}

impl Default for Update {
    fn default() -> Self {
        Update {
            ntimestep: 0,
            dt: 0.005,
            dt_default: true,
            atime: 0.0,
            atimestep: 0,
            firststep: 0,
            laststep: 0,
            beginstep: 0,
            endstep: 0,
            nsteps: 0,
            run_active: false,
            first_run_done: false,
            eflag_global: -1,
            skiprun: false,
            vflag: true,
            eflag_fix: true,
            vflag_global: -1,
            virial_readers: Default::default(),
            dof_counts: Default::default(),
            dof_settings: Default::default(),
        }
    }
}

impl Update {
    pub fn time(&self) -> f64 {
        self.atime + (self.ntimestep - self.atimestep) as f64 * self.dt
    }
}

/// `comm_modify` settings (accepted; a serial code has no communication to configure).
#[derive(Debug, Clone, Default)]
pub struct Comm {
    pub ghost_velocity: bool,
    pub cutghostuser: f64,
    pub mode_multi: bool,
    /// `comm_modify reduce/multi`: ghosts of a collection only as far as collections no
    /// larger than it need (newton on only).
    pub reduce_multi: bool,
    /// `comm_modify cutoff/multi`: per-collection user ghost cutoffs (-1 = unset), LAMMPS
    /// `cutusermulti`; dropped when the number of collections changes.
    pub cutusermulti: Option<Vec<f64>>,
    /// `processors Px Py Pz`: the user's processor grid, 0 for `*` (LAMMPS `user_procgrid`).
    pub user_procgrid: [usize; 3],
}

pub struct Lammps {
    pub console: Console,
    pub units: Units,
    pub newton_pair: bool,
    pub atom: Atom,
    pub domain: Domain,
    pub lattice: Lattice,
    pub groups: Groups,
    pub regions: Vec<Region>,
    pub update: Update,
    pub pair: Option<Pair>,
    pub neighbor: Neighbor,
    pub comm: Comm,
    pub modify: Modify,
    pub output: Output,
    /// Variables survive `clear`.
    pub vars: crate::input::variable::Variables,
    /// The script reader (file stack, label search); survives `clear`.
    pub reader: crate::input::reader::ScriptReader,
    /// Which engine runs a `run` (`-engine`, the `engine` command).
    pub engine: crate::engine::Choice,
    /// `-twist-flip`: reproduce LAMMPS's Marshall twist-history sign flip (a defect).
    pub compat_twist_flip: bool,
    /// The command being executed, for `Last input line:` in error messages.
    pub last_line: String,
    /// The non-ASCII warning was given (LAMMPS warns once).
    pub utf8_warned: bool,
    /// Fix data left by `read_restart`, and the periodic `restart` settings.
    pub restart: crate::restart::RestartState,
    /// `min_style` / `min_modify` settings.
    pub min: crate::min::MinParams,
    /// `suffix` / `-suffix` state (survives `clear`, as in LAMMPS).
    pub accel: crate::input::accel::Accel,
}

impl Default for Lammps {
    fn default() -> Self {
        Self::new()
    }
}

impl Lammps {
    pub fn new() -> Self {
        let units = Units::default();
        let mut lmp = Lammps {
            console: Console::default(),
            units,
            newton_pair: true,
            atom: Atom::default(),
            domain: Domain::default(),
            lattice: Lattice::default(),
            groups: Groups::default(),
            regions: vec![],
            update: Update::default(),
            pair: None,
            neighbor: Neighbor::default(),
            comm: Comm::default(),
            modify: Modify::default(),
            output: Output::default(),
            vars: crate::input::variable::Variables::new(),
            reader: crate::input::reader::ScriptReader::new(),
            engine: Default::default(),
            compat_twist_flip: false,
            last_line: String::new(),
            utf8_warned: false,
            restart: Default::default(),
            min: crate::min::MinParams::default(),
            accel: Default::default(),
        };
        lmp.vars.set_rng_factory(|seed| {
            Box::new(MarsRng(
                crate::random::RanMars::new(seed as i64)
                    .unwrap_or_else(|_| crate::random::RanMars::new(1).expect("seed 1 is valid")),
            ))
        });
        crate::output::create_default_computes(&mut lmp)
            .expect("the default thermo computes are valid commands");
        lmp.update.dt = units.dt;
        lmp.neighbor.skin = units.skin;
        lmp
    }

    /// `clear`: everything back to defaults except the console (and, in the caller,
    /// variables and input state).
    pub fn clear(&mut self) {
        crate::output::dump::close_all(self);
        let console = std::mem::take(&mut self.console);
        let vars = std::mem::take(&mut self.vars);
        let reader = std::mem::take(&mut self.reader);
        let skiprun = self.update.skiprun;
        // variables survive `clear`, and so does what they could read
        let readers = std::mem::take(&mut self.update.virial_readers);
        let flip = self.compat_twist_flip;
        let engine = self.engine;
        let accel = std::mem::take(&mut self.accel);
        *self = Lammps::new();
        self.accel = accel;
        self.compat_twist_flip = flip;
        self.engine = engine;
        self.console = console;
        self.vars = vars;
        self.reader = reader;
        self.update.skiprun = skiprun;
        self.update.virial_readers = readers;
    }

    pub fn find_region(&self, id: &str) -> Option<&Region> {
        self.regions.iter().find(|r| r.id == id)
    }
}

/// RanMars behind the formula evaluator's generator trait (`random()`, `normal()`).
struct MarsRng(crate::random::RanMars);

impl crate::input::variable::Rng for MarsRng {
    fn uniform(&mut self) -> f64 {
        self.0.uniform()
    }
    fn gaussian(&mut self) -> f64 {
        self.0.gaussian()
    }
}
