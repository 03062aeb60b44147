//! `run` and the velocity-Verlet loop (LAMMPS `Run` + `Verlet`), in LAMMPS's exact order
//! (spec granular.md §2): setup pass at the start of every run, then per step
//! initial_integrate → neighbor decide/rebuild (wrap only then) → clear forces → pre_force →
//! pair → post_force → final_integrate → end_of_step → output.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{self, FixRef};
use crate::neighbor::BuildInput;
use crate::{args, bail, err};
use std::time::Instant;

/// Per-hook fix lists, fixed for the duration of one run.
struct Hooks {
    initial: Vec<FixRef>,
    pre_force: Vec<FixRef>,
    pre_exchange: Vec<FixRef>,
    post_force: Vec<FixRef>,
    final_: Vec<FixRef>,
    end: Vec<FixRef>,
}

impl Hooks {
    fn new(lmp: &Lammps) -> Hooks {
        let pick = |bit: u32| -> Vec<FixRef> {
            lmp.modify
                .fixes
                .iter()
                .filter(|f| f.borrow().mask() & bit != 0)
                .cloned()
                .collect()
        };
        Hooks {
            initial: pick(modify::INITIAL_INTEGRATE),
            pre_force: pick(modify::PRE_FORCE),
            pre_exchange: pick(modify::PRE_EXCHANGE),
            // LAMMPS Modify::post_force: the dynamic groups' fixes first, then the others
            post_force: {
                let all = pick(modify::POST_FORCE);
                let (mut first, rest): (Vec<FixRef>, Vec<FixRef>) =
                    all.into_iter().partition(|f| f.borrow().post_force_group());
                first.extend(rest);
                first
            },
            final_: pick(modify::FINAL_INTEGRATE),
            end: pick(modify::END_OF_STEP),
        }
    }
}

/// Timers for the run summary table.
#[derive(Default, Clone, Copy)]
pub struct Timing {
    pub pair: f64,
    pub neigh: f64,
    pub comm: f64,
    pub output: f64,
    pub modify: f64,
    pub total: f64,
}

/// `run N [upto] [start S] [stop E] [pre yes|no] [post yes|no] [every M cmd ...]`.
pub struct RunArgs {
    pub nsteps: i64,
    pub start: Option<i64>,
    pub stop: Option<i64>,
    pub pre: bool,
    pub post: bool,
    pub every: Option<(i64, Vec<String>)>,
}

pub fn parse_run(lmp: &Lammps, words: &[String]) -> Result<RunArgs> {
    if words.is_empty() {
        bail!("Illegal run command: missing argument(s)");
    }
    let mut n = args::inumeric(&words[0])?;
    let mut upto = false;
    let mut start = None;
    let mut stop = None;
    let mut pre = true;
    let mut post = true;
    let mut every = None;
    let mut i = 1;
    while i < words.len() {
        let need = |k: usize| -> Result<&String> {
            words
                .get(i + k)
                .ok_or_else(|| err!("Illegal run {} command: missing argument", words[i]))
        };
        match words[i].as_str() {
            "upto" => {
                upto = true;
                i += 1;
            }
            "start" => {
                start = Some(args::inumeric(need(1)?)?);
                i += 2;
            }
            "stop" => {
                stop = Some(args::inumeric(need(1)?)?);
                i += 2;
            }
            "pre" => {
                pre = args::logical(need(1)?)?;
                i += 2;
            }
            "post" => {
                post = args::logical(need(1)?)?;
                i += 2;
            }
            "every" => {
                let m = args::inumeric(need(1)?)?;
                if m <= 0 {
                    bail!("Invalid run every argument: {}", m);
                }
                let cmds: Vec<String> = words[i + 2..].to_vec();
                let cmds = if cmds.len() == 1 && cmds[0] == "NULL" {
                    vec![]
                } else {
                    cmds
                };
                every = Some((m, cmds));
                i = words.len();
            }
            w => bail!("Unknown run keyword: {}", w),
        }
    }
    if upto {
        let target = n;
        // LAMMPS: also when more than 2^31-1 steps remain
        if target < lmp.update.ntimestep || target - lmp.update.ntimestep > i32::MAX as i64 {
            bail!(
                "Invalid run command upto value: {}. Must be >= {}",
                target,
                lmp.update.ntimestep
            );
        }
        n = target - lmp.update.ntimestep;
    }
    if n < 0 || n > i32::MAX as i64 {
        bail!("Invalid run command N value: {}", n);
    }
    if lmp.update.ntimestep.checked_add(n).is_none() {
        bail!("Too many timesteps");
    }
    if let Some(s) = start {
        if s > lmp.update.ntimestep {
            bail!("Run command start value is after start of run");
        }
    }
    if let Some(s) = stop {
        if s < lmp.update.ntimestep + n {
            bail!("Run command stop value is before end of run");
        }
    }
    Ok(RunArgs {
        nsteps: n,
        start,
        stop,
        pre,
        post,
        every,
    })
}

/// Everything `init` does before a run: pair mixing and cutoffs, neighbor cutoff, fix init.
pub fn init(lmp: &mut Lammps) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Run command before simulation box is defined");
    }
    if lmp.neighbor.style == crate::neighbor::NeighStyle::Multi && lmp.pair.is_some() {
        crate::output::cite::cite(
            lmp.output.nocite,
            &mut lmp.output.cited,
            &mut lmp.console,
            "neighbor multi",
        );
    }
    for c in &lmp.modify.computes {
        c.clear_cache();
    }
    // the computes count their degrees of freedom again (ComputeTemp::init, dof_compute)
    lmp.update.dof_counts.borrow_mut().clear();
    // LAMMPS Neighbor::init
    if lmp.neighbor.page < 10 * lmp.neighbor.one {
        bail!("Neighbor page size must be >= 10x the one atom setting");
    }
    crate::restart::before_pair_init(lmp);
    crate::force::pair::init(lmp)?;
    crate::restart::after_pair_init(lmp);
    // Domain::init: fix deform sets remap v (and the box rates) in its init
    lmp.domain.deform_vremap = false;
    lmp.domain.deform_groupbit = 0;
    // Domain::init: every region's init (velocity differencing starts again)
    crate::region::init_all(&mut lmp.regions)?;
    lmp.output.neigh_bbox = Some(crate::output::runinfo::bbox(lmp));
    lmp.atom.check_mass()?;
    // LAMMPS Comm::init
    if lmp.comm.mode_multi && lmp.comm.reduce_multi && !lmp.newton_pair {
        bail!("Cannot use multi/reduce communication with Newton off");
    }
    if lmp.comm.reduce_multi && !lmp.comm.mode_multi {
        bail!("Cannot use multi/reduce communication without mode multi");
    }
    let fixes = lmp.modify.fixes.clone();
    for f in &fixes {
        f.borrow_mut().init(lmp)?;
    }
    // LAMMPS Modify::init: fixes that cannot act on a dynamic group
    for f in &fixes {
        let b = f.borrow();
        let g = b.base().groupbit.trailing_zeros() as usize;
        if lmp.groups.dynamic.get(g).copied().unwrap_or(false) && !b.dynamic_group_allow() {
            bail!(
                "Fix {} does not allow use with a dynamic group",
                b.base().style
            );
        }
    }
    // LAMMPS Modify::init: an atom in the groups of two time-integrating fixes
    let bits: Vec<u32> = fixes
        .iter()
        .filter(|f| {
            matches!(
                f.borrow().base().style.as_str(),
                "nve" | "nve/sphere" | "move"
            )
        })
        .map(|f| f.borrow().base().groupbit)
        .collect();
    if bits.len() > 1
        && lmp
            .atom
            .mask
            .iter()
            .any(|&m| bits.iter().filter(|&&b| m & b != 0).count() > 1)
    {
        crate::warning!(
            lmp.console,
            "One or more atoms are time integrated more than once"
        );
    }
    let computes = lmp.modify.computes.clone();
    for c in &computes {
        c.init(lmp)?;
    }
    crate::output::init(lmp)?;
    // Neighbor::init: the rebuild trigger follows the box when a fix changes it
    let d = &lmp.domain;
    let any_periodic = d.periodic[0] || d.periodic[1] || (d.dimension == 3 && d.periodic[2]);
    let box_change = lmp.modify.fixes.iter().any(|f| f.borrow().box_change());
    lmp.neighbor.boxcheck = box_change && any_periodic;
    // LAMMPS `Update::init` sets first_update: computes may be invoked from here on, e.g.
    // by variables that fix print evaluates during setup
    lmp.update.first_run_done = true;
    Ok(())
}

/// Serial `comm->exchange`: atoms outside the box after the periodic wrap are lost, one
/// dimension after another (x, y, z), each hole filled by the current last atom. Outside a
/// periodic box too: `pbc` wraps by at most one period, so an atom that moved further between
/// rebuilds stays outside and is dropped (then "Lost atoms" at the next thermo output).
fn exchange_lost(atom: &mut crate::atom::Atom, lo: &[f64; 3], hi: &[f64; 3]) {
    for d in 0..3 {
        // LAMMPS's test: a NaN coordinate is not outside (binning then stops the run)
        let out = |x: &[f64; 3]| x[d] < lo[d] || x[d] >= hi[d];
        if !atom.x.iter().any(out) {
            continue;
        }
        let lost: Vec<bool> = atom.x.iter().map(out).collect();
        atom.delete_where(&lost);
    }
}

/// Neighbor rebuild including the periodic wrap, lost-atom removal and the spatial sort.
pub fn reneighbor(lmp: &mut Lammps, setup: bool) -> Result<()> {
    let atom = &mut lmp.atom;
    let tri = lmp.domain.triclinic;
    if tri {
        // Verlet: x2lamda, pbc, reset_box, exchange, sort and borders in lamda coordinates;
        // the neighbor build converts back (lamda2x) after making the ghosts
        lmp.domain.x2lamda_all(&mut atom.x);
        lmp.domain
            .pbc_vremap(&mut atom.x, &mut atom.image, &mut atom.v, &atom.mask, true);
        if lmp.domain.shrinkwrap_any() {
            lmp.domain.reset_box_lamda(&mut atom.x, &mut atom.image);
        }
        exchange_lost(atom, &[0.0; 3], &[1.0; 3]);
    } else {
        lmp.domain
            .pbc_vremap(&mut atom.x, &mut atom.image, &mut atom.v, &atom.mask, false);
        if lmp.domain.shrinkwrap_any() {
            lmp.domain.shrink_wrap(&atom.x);
        }
        let (lo, hi) = (lmp.domain.boxlo, lmp.domain.boxhi);
        exchange_lost(atom, &lo, &hi);
    }
    let ts = lmp.update.ntimestep;
    if atom.sortfreq > 0 && (setup || ts >= atom.nextsort) {
        crate::atom::sort(
            &mut lmp.atom,
            &lmp.domain,
            lmp.update.ntimestep,
            lmp.neighbor.cutneighmax,
        )?;
    }
    let (hsize, transfer) = match &lmp.pair {
        Some(p) => (p.history_size(), p.transfer_factors()),
        None => (0, vec![]),
    };
    let atom = &lmp.atom;
    let inp = build_input(
        &atom.x,
        atom,
        &lmp.domain,
        &lmp.units,
        lmp.newton_pair,
        &lmp.comm,
    );
    if lmp.pair.is_some() {
        lmp.neighbor.build(&inp, hsize, &transfer)?;
    } else {
        lmp.neighbor.ago = 0;
        lmp.neighbor.ncalls += 1;
    }
    if tri {
        lmp.domain.lamda2x_all(&mut lmp.atom.x);
    }
    if lmp.pair.is_none() {
        lmp.neighbor.xhold = lmp.atom.x.clone();
    }
    Ok(())
}

/// The neighbor build's view of the system, with positions `x` (the atoms' own, or those of
/// an earlier step for the frozen-bed engine's hand-back).
pub fn build_input<'a>(
    x: &'a [[f64; 3]],
    atom: &'a crate::atom::Atom,
    domain: &'a crate::domain::Domain,
    units: &crate::units::Units,
    newton: bool,
    comm: &'a crate::lammps::Comm,
) -> BuildInput<'a> {
    let tri = domain.triclinic;
    BuildInput {
        x,
        radius: &atom.radius,
        type_: &atom.type_,
        mask: &atom.mask,
        tag: &atom.tag,
        ntypes: atom.ntypes,
        boxlo: domain.boxlo,
        boxhi: domain.boxhi,
        prd: domain.prd,
        periodic: domain.periodic,
        dimension: domain.dimension,
        triclinic: domain.triclinic,
        tri_domain: if tri { Some(domain) } else { None },
        angstrom: match units.style {
            "si" => 1.0e-10,
            "cgs" => 1.0e-8,
            "micro" => 1.0e-4,
            "nano" => 0.1,
            _ => 1.0,
        },
        newton,
        cutghostuser: comm.cutghostuser,
        comm_multi: comm.mode_multi,
        multi_reduce: comm.reduce_multi,
        cutusermulti: comm.cutusermulti.as_deref(),
        beyond_contact: false,
    }
}

fn run_hook(
    list: &[FixRef],
    lmp: &mut Lammps,
    f: fn(&mut dyn modify::Fix, &mut Lammps) -> Result<()>,
) -> Result<()> {
    for fx in list {
        let mut b = fx.borrow_mut();
        f(&mut *b, lmp)?;
    }
    Ok(())
}

/// The setup pass of `Verlet::setup`.
pub fn setup(lmp: &mut Lammps) -> Result<()> {
    // the setup force computation tallies energy (Verlet::setup's ev_set)
    lmp.update.eflag_global = lmp.update.ntimestep;
    lmp.console.screen(&format!(
        "Setting up Verlet run ...\n  Unit style    : {}\n  Current step  : {}\n  Time step     : {}\n",
        lmp.units.style,
        lmp.update.ntimestep,
        crate::fmt::fmt_g(lmp.update.dt, 6)
    ));
    // atoms outside every integrator's group keep their positions during the run
    begin_run(lmp, Moving::Integrated);
    let pre: Vec<FixRef> = lmp
        .modify
        .fixes
        .iter()
        .filter(|f| f.borrow().mask() & modify::PRE_EXCHANGE != 0)
        .cloned()
        .collect();
    run_hook(&pre, lmp, |f, l| f.setup_pre_exchange(l))?;
    reneighbor(lmp, true)?;
    lmp.neighbor.ncalls = 0;
    lmp.neighbor.ndanger = 0;
    lmp.atom.clear_forces();
    let fixes = lmp.modify.fixes.clone();
    for f in &fixes {
        let mut b = f.borrow_mut();
        if b.mask() & modify::PRE_FORCE != 0 {
            b.setup_pre_force(lmp)?;
        }
    }
    crate::force::pair::compute(lmp, false)?;
    let computes = lmp.modify.computes.clone();
    for c in &computes {
        c.setup(lmp)?;
    }
    for f in &fixes {
        f.borrow_mut().setup(lmp)?;
    }
    crate::output::setup(lmp)?;
    Ok(())
}

/// Up to `n` steps of the Verlet loop; returns the number of steps done (fewer when a fix
/// forced a timeout, `Modify::timeout`, as LAMMPS's `timer->check_timeout`).
pub fn verlet(lmp: &mut Lammps, n: i64, timing: &mut Timing) -> Result<i64> {
    let vir_every = crate::force::vflag::every_step(lmp);
    let r = verlet_steps(lmp, n, timing, vir_every);
    // outside the loop (setup, minimize, rerun) every force computation tallies the virial
    lmp.update.vflag = true;
    lmp.update.eflag_fix = true;
    r
}

fn verlet_steps(lmp: &mut Lammps, n: i64, timing: &mut Timing, vir_every: bool) -> Result<i64> {
    let hooks = Hooks::new(lmp);
    let t_start = Instant::now();
    let mut done = 0;
    for _ in 0..n {
        if lmp.modify.timeout {
            break;
        }
        done += 1;
        lmp.update.ntimestep += 1;
        // LAMMPS tallies energy (Integrate::ev_set) on the steps thermo output needs it
        let thermo_step = lmp.update.ntimestep == lmp.output.next_thermo;
        if thermo_step {
            lmp.update.eflag_global = lmp.update.ntimestep;
        }
        // the virial likewise, and on every step when something else may read a pressure
        lmp.update.vflag = vir_every || thermo_step;
        lmp.update.eflag_fix = thermo_step;
        let t0 = Instant::now();
        run_hook(&hooks.initial, lmp, |f, l| f.initial_integrate(l))?;
        let t1 = Instant::now();
        timing.modify += (t1 - t0).as_secs_f64();
        let ts = lmp.update.ntimestep;
        // LAMMPS `Neighbor::decide`: a periodic restart step forces the rebuild (restart_check),
        // like a fix's next_reneighbor, before `ago` is counted
        let restart_step = crate::restart::output_next(lmp) == Some(ts);
        if lmp.neighbor.forced_at(ts) || restart_step || lmp.neighbor.decide(&lmp.atom.x) {
            run_hook(&hooks.pre_exchange, lmp, |f, l| f.pre_exchange(l))?;
            reneighbor(lmp, false)?;
            timing.neigh += t1.elapsed().as_secs_f64();
        }
        lmp.atom.clear_forces();
        let t2 = Instant::now();
        run_hook(&hooks.pre_force, lmp, |f, l| f.pre_force(l))?;
        crate::force::pair::compute(lmp, true)?;
        let t3 = Instant::now();
        timing.pair += (t3 - t2).as_secs_f64();
        run_hook(&hooks.post_force, lmp, |f, l| f.post_force(l))?;
        run_hook(&hooks.final_, lmp, |f, l| f.final_integrate(l))?;
        let ts = lmp.update.ntimestep;
        for fx in &hooks.end {
            let every = fx.borrow().nevery();
            if every > 0 && ts % every == 0 {
                fx.borrow_mut().end_of_step(lmp)?;
            }
        }
        let t4 = Instant::now();
        timing.modify += (t4 - t3).as_secs_f64();
        if ts == lmp.output.next {
            crate::output::write(lmp)?;
            timing.output += t4.elapsed().as_secs_f64();
        }
        crate::progress::tick(
            &mut lmp.console.progress,
            lmp.update.firststep,
            lmp.update.laststep,
            lmp.update.ntimestep,
        );
    }
    timing.total += t_start.elapsed().as_secs_f64();
    Ok(done)
}

/// Which engine takes the run about to start: the frozen-bed plan, or `None` for the exact
/// engine. The log says which in one line when the run has the frozen-bed shape (one
/// nve/sphere, a fix freeze, integrated pairs excluded: `plan::shaped`) or uses that engine.
fn engine_plan(lmp: &mut Lammps) -> Result<Option<crate::engine::frozen_bed::plan::Plan>> {
    use crate::engine::Choice;
    let choice = lmp.engine;
    let shaped = crate::engine::frozen_bed::plan::shaped(lmp);
    if choice == Choice::Exact {
        exact_on_one_rank(lmp, "the exact engine was requested (-engine exact)")?;
        if shaped {
            lmp.console.println("lmp-rs engine: exact (requested)");
        }
        return Ok(None);
    }
    match crate::engine::frozen_bed::plan(lmp) {
        Ok(plan) => {
            lmp.console.println(&format!(
                "lmp-rs engine: frozen-bed ({} moving atoms, {} frozen; fixes {})",
                plan.nmobile,
                plan.nfrozen,
                plan.described.join(", ")
            ));
            Ok(Some(plan))
        }
        Err(why) => {
            if choice == Choice::FrozenBed {
                bail!("The frozen-bed engine cannot take this run: {}", why);
            }
            exact_on_one_rank(
                lmp,
                &format!("this run does not qualify for the frozen-bed engine: {why}"),
            )?;
            if shaped {
                lmp.console.println(&format!(
                    "lmp-rs engine: exact (frozen-bed engine not used: {why})"
                ));
            }
            Ok(None)
        }
    }
}

/// The whole `run` command (LAMMPS `Run::command`). `every_cb` executes the commands of
/// `run ... every M cmd ...` through the input parser.
pub fn run_command(
    lmp: &mut Lammps,
    words: &[String],
    every_cb: &mut dyn FnMut(&mut Lammps, &[String]) -> Result<()>,
) -> Result<()> {
    // a forced timeout (fix halt) makes LAMMPS ignore further run commands
    if lmp.modify.timeout && lmp.domain.box_exist && !words.is_empty() {
        return Ok(());
    }
    let ra = parse_run(lmp, words)?;
    if lmp.update.skiprun {
        // LAMMPS's -skiprun is `timer timeout 0`: the run ends before it starts, silently
        return Ok(());
    }
    let (nevery, cmds) = match &ra.every {
        Some((m, c)) => (*m, c.clone()),
        None => (0, vec![]),
    };
    let mut nleft = ra.nsteps;
    let mut iter = 0;
    let mut plan;
    while nleft > 0 || iter == 0 {
        if lmp.modify.timeout {
            break;
        }
        let n = if nevery > 0 {
            nleft.min(nevery)
        } else {
            ra.nsteps
        };
        let u = &mut lmp.update;
        u.nsteps = n;
        u.firststep = u.ntimestep;
        u.laststep = u.ntimestep + n;
        u.beginstep = ra.start.unwrap_or(u.firststep);
        u.endstep = ra.stop.unwrap_or(u.laststep);
        if ra.pre || !lmp.update.first_run_done || (nevery > 0 && iter == 0) {
            // Verlet::init's warning: only for runs, not write_data's or rerun's init
            crate::output::runinfo::init_warnings(lmp);
            init(lmp)?;
            plan = engine_plan(lmp)?;
            setup(lmp)?;
        } else {
            plan = engine_plan(lmp)?;
            lmp.update.run_active = true;
            crate::output::setup(lmp)?;
        }
        let mut timing = Timing::default();
        let r = match plan.take() {
            Some(plan) => {
                let r = crate::engine::frozen_bed::run(lmp, plan, n, &mut timing);
                lmp.update.vflag = true;
                lmp.update.eflag_fix = true;
                r
            }
            None => verlet(lmp, n, &mut timing),
        };
        lmp.update.run_active = false;
        let done = r?;
        lmp.update.nsteps = done;
        // Verlet::cleanup
        post_run(lmp)?;
        let u = &mut lmp.update;
        u.atime += (u.ntimestep - u.atimestep) as f64 * u.dt;
        u.atimestep = u.ntimestep;
        let full = if nevery > 0 {
            ra.post || nleft <= n
        } else {
            ra.post
        };
        crate::output::finish(lmp, done, &timing, full)?;
        if nevery > 0 && !cmds.is_empty() {
            every_cb(lmp, &cmds)?;
        }
        if nevery == 0 {
            break;
        }
        nleft -= n;
        iter += 1;
    }
    end_run(lmp);
    Ok(())
}

// The run lifecycle the drivers share: `run` (here), `minimize` (min.rs) and `rerun`
// (commands/rerun.rs) begin their setup with `begin_run`, call the fixes' `post_run` with
// `post_run` and end with `end_run`, so what a run sets and restores (the active flag,
// which atoms may move, the clock's run bounds) is written once, beside `init`.

/// Which atoms may move during a run: the neighbor list tracks only them
/// (`neighbor.mobile_bits`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Moving {
    /// A run: the atoms in the group of a time integrator (a fix with initial_integrate);
    /// the others keep their positions for the whole run.
    Integrated,
    /// Minimization and rerun: every atom.
    All,
}

/// The group bits of the atoms that may move.
pub fn mobile_bits(lmp: &Lammps, moving: Moving) -> u32 {
    match moving {
        Moving::Integrated => lmp
            .modify
            .fixes
            .iter()
            .filter(|f| f.borrow().mask() & modify::INITIAL_INTEGRATE != 0)
            .fold(0, |m, f| m | f.borrow().base().groupbit),
        Moving::All => u32::MAX,
    }
}

/// The exact engine (and minimize, rerun) runs a simulation on one MPI rank: on a world of
/// several ranks (`mpiexec -np 2 lmp-rs` without `-partition`) only the frozen-bed engine
/// spreads a run over them, so anything else is this ERROR, before its setup (every rank
/// finds it alike). `why`: what the exact engine would have run.
pub fn exact_on_one_rank(lmp: &Lammps, why: &str) -> Result<()> {
    let place = lmp.vars.place();
    let n = place.world.size();
    if n > 1 {
        bail!(
            "lmp-rs runs the exact engine on one MPI rank per partition, and this partition \
             has {} ranks: {}; use -partition {}x1",
            n,
            why,
            place.universe_size
        );
    }
    Ok(())
}

/// The start of a driver's setup: the run is active and the moving atoms are known.
pub fn begin_run(lmp: &mut Lammps, moving: Moving) {
    lmp.update.run_active = true;
    lmp.neighbor.mobile_bits = mobile_bits(lmp, moving);
}

/// The fixes' `post_run`, in definition order (LAMMPS `Modify::post_run` from each
/// driver's cleanup).
pub fn post_run(lmp: &mut Lammps) -> Result<()> {
    let fixes = lmp.modify.fixes.clone();
    for f in fixes {
        f.borrow_mut().post_run(lmp)?;
    }
    Ok(())
}

/// The end of a driver: no run is active, the clock's run bounds are cleared, and outside
/// a run (rerun, delete_atoms overlap ...) every atom may have moved.
pub fn end_run(lmp: &mut Lammps) {
    lmp.update.run_active = false;
    let u = &mut lmp.update;
    u.firststep = 0;
    u.laststep = 0;
    u.beginstep = 0;
    u.endstep = 0;
    lmp.neighbor.mobile_bits = mobile_bits(lmp, Moving::All);
}
