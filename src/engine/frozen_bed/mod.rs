//! The frozen-bed engine: moving atoms that touch only frozen ones, each advanced on its own.
//!
//! A run qualifies when [`plan::plan`] accepts it. Setup (the neighbor build, the setup
//! forces, the fixes' setup, the first output) is the exact engine's. Then:
//! - the frozen atoms and their periodic images go into a static index ([`bed::Bed`]);
//! - each moving atom ("fine") keeps its own candidate frozen atoms, gathered again when it
//!   has moved more than the skin, and the history of the contacts it has, keyed by the
//!   frozen atom's tag ([`fines`]);
//! - blocks of fines advance together over a window of many steps, blocks spread over
//!   rayon's threads, with no barrier per step;
//! - outputs, `end_of_step` fixes and the end of the run are synchronisation points: the
//!   fines are written back into the atom arrays and the usual output code runs.
//!
//! **Exactness.** Positions are wrapped into the periodic box only on the exact engine's
//! neighbor-rebuild steps, which depend on all moving atoms (the first step on which any of
//! them has moved more than half the skin). The engine reproduces that schedule: each
//! window runs every fine to its end, recording its positions; the earliest trigger is the
//! step the exact engine rebuilds on, where positions are wrapped, the atoms sorted when
//! due, and the trigger references reset. Only the fines that rebuild changes (a wrap, a
//! pair whose list order changes) are replayed from the window start; the others keep
//! their trajectory, and the next trigger is found from the records. A fine's
//! arithmetic is then the exact engine's for that atom, except for the order in which three
//! or more simultaneous contacts are summed (here: ascending frozen-atom tag; there: the
//! neighbor list's order). Fines with at most two contacts at a time are bitwise identical
//! to the exact engine; the others agree to round-off and then statistically. The global
//! pair virial (pressure) is summed fine by fine, so it agrees to round-off. Thread count,
//! block and window size never change a result.
//!
//! At the end of a run the exact engine's neighbor state is rebuilt as it would be (the
//! list of the last rebuild, with every contact's history), so a later run, a restart file
//! or the run summary see what the exact engine would have left.
//!
//! **Ranks.** On a world of several MPI ranks every rank runs this driver on the whole,
//! identical state and advances only its share of the blocks ([`ranks`]); the ranks agree
//! where the threaded engine combines its blocks, so the rank count never changes a bit.
pub mod bed;
pub mod fines;
pub mod lanes;
pub mod plan;
pub mod ranks;

use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{self, FixRef};
use crate::run::Timing;
use bed::Bed;
use fines::{Fine, FineStatic, Overflow, RefreshLog, Stepper};
use lanes::{Comp, Span, LANES};
use plan::{Action, Plan};
use ranks::{Local, Ranks};
use rayon::prelude::*;
use std::time::Instant;

pub use plan::plan;

/// Window of steps (the positions of every step of a window are recorded: 24 bytes per
/// fine and step). The window length never changes a result; `LMP_RS_WINDOW` sets it
/// (tests).
const MAX_WINDOW: i64 = 512;

fn fixed_window() -> Option<i64> {
    static W: std::sync::OnceLock<Option<i64>> = std::sync::OnceLock::new();
    *W.get_or_init(|| {
        std::env::var("LMP_RS_WINDOW")
            .ok()
            .and_then(|v| v.parse().ok())
            .filter(|&w: &i64| w > 0)
    })
}

// `LMP_RS_ENGINE_STATS=1`: counters printed to stderr at the end of each run (fine-steps of
// the passes, of the replays, useful ones, windows, rebuilds; why fines were replayed: wrap,
// a refresh whose list order changed, a pair order changed; candidate refreshes, skin
// halvings, candidates gathered). Diagnostics only.
#[derive(Clone, Copy)]
pub(super) enum Stat {
    Pass,
    Replay,
    Useful,
    Windows,
    Rebuilds,
    Wrap,
    Refresh,
    Rep,
    Refreshes,
    Halvings,
    Cands,
    Contacts,
    Packets,
}
const STAT_NAMES: [&str; 13] = [
    "pass fine-steps",
    "replay",
    "useful",
    "windows",
    "rebuilds",
    "wrap",
    "refresh",
    "rep",
    "refreshes",
    "halvings",
    "cands",
    "contacts",
    "packets",
];
static STATS: [std::sync::atomic::AtomicI64; 13] =
    [const { std::sync::atomic::AtomicI64::new(0) }; 13];
fn stats_on() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("LMP_RS_ENGINE_STATS").is_some())
}
pub(super) fn stat_add(k: Stat, v: i64) {
    if stats_on() {
        STATS[k as usize].fetch_add(v, std::sync::atomic::Ordering::Relaxed);
    }
}
fn stats_print() {
    if stats_on() {
        let mut line = String::from("engine stats:");
        for (name, v) in STAT_NAMES.iter().zip(&STATS) {
            line.push_str(&format!(
                " {} {}",
                name,
                v.load(std::sync::atomic::Ordering::Relaxed)
            ));
        }
        eprintln!("{line}");
    }
}

/// `LMP_RS_RECORD=0|1`: windows never / always record positions (tests; the choice
/// never changes a result).
fn forced_record() -> Option<bool> {
    static R: std::sync::OnceLock<Option<bool>> = std::sync::OnceLock::new();
    *R.get_or_init(|| match std::env::var("LMP_RS_RECORD").ok().as_deref() {
        Some("0") => Some(false),
        Some("1") => Some(true),
        _ => None,
    })
}

/// What stays fixed during a run.
struct Ctx {
    plan: Plan,
    bed: Bed,
    st: FineStatic,
    models: Vec<Option<crate::force::granular::GranularModel>>,
    /// Per type pair, the first type pair with the same model (contacts of equal models
    /// share the kernel's lanes).
    same: Vec<u32>,
    nt1: usize,
    hsize: usize,
    dt: f64,
    skin: f64,
    triggersq: f64,
    rule: crate::neighbor::ghost_rule::GhostRule,
    transfer: Vec<f64>,
    /// Local atom index of each fine (changes with the atom sort).
    atom_of: Vec<usize>,
    classic: Option<crate::force::granular::ClassicPair>,
}

impl Ctx {
    fn stepper(&self) -> Stepper<'_> {
        Stepper {
            bed: &self.bed,
            st: &self.st,
            models: &self.models,
            same: &self.same,
            nt1: self.nt1,
            actions: &self.plan.actions,
            dt: self.dt,
            dtv: self.dt,
            skin: self.skin,
            triggersq: self.triggersq,
            hsize: self.hsize,
            rule: &self.rule,
            transfer: &self.transfer,
            atom_of: &self.atom_of,
            classic: self.classic.as_ref(),
        }
    }
}

/// The engine's state for one run.
struct Engine {
    ctx: Ctx,
    /// State at the start of the current window, and the window's result.
    cur: Vec<Fine>,
    work: Vec<Fine>,
    /// The exact engine's rebuild bookkeeping (LAMMPS `Neighbor::decide`).
    ago: i64,
    delay: i64,
    every: i64,
    check: bool,
    once: bool,
    vir: Vec<[f64; 6]>,
    /// Positions after each initial half of the current window, per block and step.
    rec: Vec<Comp>,
    /// Per fine: its candidate refreshes in the current window.
    rlog: Vec<RefreshLog>,
    /// The current window records positions (after its first rebuild, it always does).
    recorded: bool,
    /// The step of the last rebuild, and the steps between the last two.
    last_rebuild: Option<i64>,
    last_epoch: Option<i64>,
    /// The partition's ranks and this one's share of the blocks (all of them on one rank).
    ranks: Ranks,
}

fn local_error(l: Local) -> crate::error::LmpError {
    match l {
        Local::Overflow(o) => overflow_error(o),
        Local::Replay(tag) => crate::err!(
            "invariant: a replay reproduces the recorded position (atom {})",
            tag
        ),
        Local::Lost(n, lost) => crate::err!("Lost atoms: original {} current {}", n, n - lost),
    }
}

fn overflow_error(o: Overflow) -> crate::error::LmpError {
    if o.touching {
        crate::err!(
            "Frozen-bed engine: atom {} touches more than {} frozen atoms at once; use -engine exact",
            o.tag,
            fines::TCAP
        )
    } else {
        crate::err!(
            "Frozen-bed engine: atom {} has more than {} frozen atoms within contact distance; use -engine exact",
            o.tag,
            fines::CAP
        )
    }
}

impl Engine {
    fn new(lmp: &mut Lammps, plan: Plan) -> Result<Engine> {
        let pair = lmp.pair.as_ref().expect("plan needs a pair style");
        let (models, nt1, hsize) = (pair.models.clone(), pair.ntypes + 1, pair.hsize);
        let transfer = pair.transfer_factors();
        let skin = lmp.neighbor.skin;
        let reach = plan.rmax_mobile + plan.rmax_frozen + skin;
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let kinds: Vec<(usize, f64)> = (0..nlocal).map(|i| (a.type_[i], a.radius[i])).collect();
        let rule =
            lmp.neighbor
                .ghost_rule(lmp.newton_pair, a.ntypes, lmp.domain.dimension, &kinds)?;
        let mut coll = Vec::with_capacity(nlocal);
        for i in 0..nlocal {
            coll.push(rule.collection(a.radius[i], a.type_[i])?);
        }
        // classes of moving atoms by (type, mask), for the exclusions
        let mut classes: Vec<(usize, u32)> = vec![];
        let mut class_of = vec![0u32; nlocal];
        for i in 0..nlocal {
            if a.mask[i] & plan.mobile_bit == 0 {
                continue;
            }
            let key = (a.type_[i], a.mask[i]);
            let c = match classes.iter().position(|&k| k == key) {
                Some(c) => c,
                None => {
                    if classes.len() == 32 {
                        crate::bail!("Frozen-bed engine: more than 32 kinds of moving atoms (type and group combinations); use -engine exact");
                    }
                    classes.push(key);
                    classes.len() - 1
                }
            };
            class_of[i] = 1 << c;
        }
        let nb = &lmp.neighbor;
        let allow_of = |i: usize| -> u32 {
            let mut m = 0u32;
            for (c, &(t, mk)) in classes.iter().enumerate() {
                if !nb.excluded(t, a.type_[i], mk, a.mask[i]) {
                    m |= 1 << c;
                }
            }
            m
        };
        let bed = Bed::build(
            &lmp.atom,
            &lmp.domain,
            plan.freeze_bit,
            reach,
            2.0 * reach + skin,
            &|i| coll[i],
            &allow_of,
        );
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let dt = lmp.update.dt;
        let ftm2v = lmp.units.ftm2v;
        let mut st = FineStatic::default();
        let mut atom_of = vec![];
        let mut cur = vec![];
        let mut fine_of = vec![u32::MAX; nlocal];
        let xhold_ok = lmp.neighbor.xhold.len() == nlocal;
        for i in 0..nlocal {
            if a.mask[i] & plan.mobile_bit == 0 {
                continue;
            }
            fine_of[i] = cur.len() as u32;
            atom_of.push(i);
            st.tag.push(a.tag[i]);
            st.class.push(class_of[i]);
            st.coll.push(coll[i]);
            st.mask.push(a.mask[i]);
            st.type_.push(a.type_[i]);
            st.radius.push(a.radius[i]);
            st.rmass.push(a.rmass[i]);
            let (dtfm, dtirot) =
                crate::physics::sphere_factors(dt, ftm2v, plan.inertia, a.rmass[i], a.radius[i]);
            st.dtfm.push(dtfm);
            st.dtirotate.push(dtirot);
            let mut p = Fine::new(a.x[i], a.v[i], a.omega[i], a.f[i], a.torque[i]);
            p.image = a.image[i];
            p.skin = skin;
            if xhold_ok {
                p.xhold = lmp.neighbor.xhold[i];
            }
            cur.push(p);
        }
        // contact history from the exact engine's list (after the setup pass)
        let frozen = |i: usize| a.mask[i] & plan.freeze_bit != 0;
        let l = &lmp.neighbor.list;
        let gh = &lmp.neighbor.ghosts;
        if hsize > 0 && l.hsize == hsize && l.nlocal == nlocal && l.firstneigh.len() == nlocal + 1 {
            let owner = |j: usize| {
                if j < nlocal {
                    j
                } else {
                    gh.owner[j - nlocal] as usize
                }
            };
            for i in 0..nlocal {
                for k in l.range(i) {
                    if !l.touch[k] {
                        continue;
                    }
                    let jo = owner(l.pairs[k] as usize);
                    let h = &l.history[k * hsize..(k + 1) * hsize];
                    let ok = if fine_of[i] != u32::MAX && frozen(jo) {
                        cur[fine_of[i] as usize].set_contact(a.tag[jo], false, h)
                    } else if frozen(i) && fine_of[jo] != u32::MAX {
                        cur[fine_of[jo] as usize].set_contact(a.tag[i], true, h)
                    } else {
                        true
                    };
                    if !ok {
                        let t = if fine_of[i] != u32::MAX {
                            a.tag[i]
                        } else {
                            a.tag[jo]
                        };
                        return Err(overflow_error(Overflow {
                            tag: t,
                            touching: true,
                        }));
                    }
                }
            }
        }
        // wall histories from their fixes
        for (slot, &fx) in plan.walls.iter().enumerate() {
            let f = lmp.modify.fixes[fx].borrow();
            for (k, p) in cur.iter_mut().enumerate() {
                let h = f.pack_restart(st.tag[k]);
                let n = h.len().min(crate::force::granular::MAX_HISTORY);
                p.wall[slot][..n].copy_from_slice(&h[..n]);
                p.wall_live[slot] = h.iter().any(|&v| v != 0.0);
            }
        }
        let nb = &lmp.neighbor;
        let work = cur.clone();
        let ranks = Ranks::new(lmp.vars.place().world.clone(), cur.len(), LANES);
        Ok(Engine {
            ctx: Ctx {
                plan,
                bed,
                st,
                same: (0..models.len())
                    .map(|i| models.iter().position(|m| *m == models[i]).unwrap_or(i) as u32)
                    .collect(),
                models,
                nt1,
                hsize,
                dt,
                skin,
                triggersq: 0.25 * skin * skin,
                rule,
                transfer,
                atom_of,
                classic: pair.classic.clone(),
            },
            work,
            cur,
            ago: nb.ago,
            delay: nb.delay,
            every: nb.every.max(1),
            check: nb.check,
            once: nb.once,
            vir: vec![],
            rec: vec![],
            rlog: vec![],
            recorded: false,
            last_rebuild: None,
            last_epoch: None,
            ranks,
        })
    }

    /// Whether the exact engine tests for a rebuild on step `t`, `ago0` steps after the
    /// last rebuild at step `s` (LAMMPS `Neighbor::decide`).
    fn eligible(&self, ago_t: i64) -> bool {
        !self.once && ago_t >= self.delay && ago_t % self.every == 0
    }

    /// Whether the exact engine tests for a rebuild on step `t`, given a reference step
    /// `r` with `ago_r` steps since the last rebuild there.
    fn eligible_at(&self, t: i64, r: i64, ago_r: i64) -> bool {
        self.check && self.eligible(ago_r + (t - r))
    }

    /// Advances every fine from step `s` to `end` (both after a complete step), reproducing
    /// the exact engine's rebuild steps. `tally`: the step whose virial is needed.
    ///
    /// Each window runs every fine to its end, recording each fine's position after every
    /// initial half and its first rebuild trigger. The earliest trigger `m` is the exact
    /// engine's rebuild step: the positions at `m` (from the records) are wrapped and
    /// sorted there as the exact engine does. A fine for which that rebuild changes
    /// nothing it computes — no wrap, the same list order of its pairs, no candidate
    /// refresh from `m` on — keeps its trajectory (only its trigger reference moves to its
    /// position at `m`); the others are replayed from their window-start copy to `m`, take
    /// the rebuild, and run again to the window's end. Then the next trigger is looked for
    /// from `m`, and so on. A window that does not record (rebuilds are rare) replays every
    /// fine to `m` and ends there.
    fn advance(
        &mut self,
        lmp: &mut Lammps,
        s0: i64,
        end: i64,
        tally: Option<i64>,
        timing: &mut Timing,
    ) -> Result<()> {
        let mut s = s0;
        while s < end {
            // the window: up to `window` steps, cut at a step the exact engine rebuilds on
            // whatever the atoms do (forced, or `check no`)
            let window = fixed_window().unwrap_or(MAX_WINDOW);
            let mut w_end = end.min(s + window);
            let mut rebuild_at_end = false;
            // a periodic restart step forces the rebuild (LAMMPS `Neighbor::decide`)
            let restart_at = crate::restart::output_next(lmp);
            for t in s + 1..=w_end {
                let ago_t = self.ago + (t - s);
                let forced = lmp.neighbor.forced_at(t) || restart_at == Some(t);
                if forced || (!self.check && self.eligible(ago_t)) {
                    w_end = t;
                    rebuild_at_end = true;
                    break;
                }
            }
            let t0 = Instant::now();
            let record = match forced_record() {
                Some(r) => r,
                // rebuilds come often (the last two within two windows): a replay of every
                // fine to each costs more than the records (24 bytes per fine and step)
                None => self.last_epoch.is_some_and(|e| e < 2 * MAX_WINDOW),
            };
            let passed = self.pass(s, w_end, rebuild_at_end, tally, record);
            let mut next = self.agree(passed)?;
            for c in self.cur.iter_mut() {
                c.base = s;
            }
            timing.pair += t0.elapsed().as_secs_f64();
            let nf = self.ranks.fines.len() as i64; // this rank's share
            stat_add(Stat::Pass, nf * (w_end - s));
            stat_add(Stat::Useful, nf * (w_end - s));
            stat_add(Stat::Windows, 1);
            let mut last_rb: Option<i64> = None;
            loop {
                let m = match next {
                    Some(m) => m,
                    None if rebuild_at_end => w_end,
                    None => break,
                };
                stat_add(Stat::Rebuilds, 1);
                let t2 = Instant::now();
                let forced =
                    lmp.neighbor.forced_at(m) || crate::restart::output_next(lmp) == Some(m);
                let ago_m = match last_rb {
                    Some(r) => m - r,
                    None => self.ago + (m - s),
                };
                if !forced && self.check && ago_m == self.delay.max(self.every) {
                    lmp.neighbor.ndanger += 1;
                }
                last_rb = Some(m);
                if rebuild_at_end && m == w_end {
                    // every fine stopped after the initial half of m
                    let mut local = self.rebuild_all(lmp, m)?;
                    timing.neigh += t2.elapsed().as_secs_f64();
                    let t3 = Instant::now();
                    if local.is_ok() {
                        local = self.finish_step(m, tally);
                    }
                    self.agree(local.map(|_| None))?;
                    timing.pair += t3.elapsed().as_secs_f64();
                    break;
                }
                if !self.recorded {
                    // nothing recorded: every fine back to the window start and up to the
                    // initial half of m, the rebuild, the rest of step m; the window ends there
                    let wlen = (w_end - s) as usize;
                    let own = self.ranks.fines.clone();
                    for p in self.work[own.clone()].iter_mut() {
                        p.mark = true;
                    }
                    stat_add(Stat::Replay, own.len() as i64 * (m - s));
                    let mut local = self.replay_marked(s, m, wlen, &[s]);
                    for p in self.work[own].iter_mut() {
                        p.mark = false;
                    }
                    if self.sort_due(lmp, m) && !self.ranks.alone() {
                        // the sort gathers every position: agree on the replays first
                        let l = std::mem::replace(&mut local, Ok(()));
                        self.agree(l.map(|_| None))?;
                    }
                    if local.is_ok() {
                        local = self.rebuild_all(lmp, m)?;
                    }
                    timing.neigh += t2.elapsed().as_secs_f64();
                    let t3 = Instant::now();
                    if local.is_ok() {
                        local = self.finish_step(m, tally);
                    }
                    self.agree(local.map(|_| None))?;
                    timing.pair += t3.elapsed().as_secs_f64();
                    stat_add(Stat::Useful, -(self.ranks.fines.len() as i64) * (w_end - m));
                    w_end = m;
                    break;
                }
                next = self.rebuild_within(lmp, s, m, w_end, rebuild_at_end, tally, timing)?;
                timing.neigh += t2.elapsed().as_secs_f64();
            }
            std::mem::swap(&mut self.cur, &mut self.work);
            if let Some(r) = last_rb {
                if let Some(p) = self.last_rebuild {
                    self.last_epoch = Some(r - p);
                }
                self.last_rebuild = Some(r);
            }
            self.ago = match last_rb {
                Some(r) => w_end - r,
                None => self.ago + (w_end - s),
            };
            s = w_end;
        }
        Ok(())
    }

    /// Runs every block of `work` over `span` (fines for which `live` is true), in
    /// parallel, recording positions from step `rec_first` into the window's records
    /// (`wlen` steps per block); with `fresh`, each block first starts again from `cur`
    /// (the window-start state), copied inside the parallel loop. Returns the earliest
    /// rebuild trigger.
    fn blocks_from(
        &mut self,
        span: &Span,
        live: &(dyn Fn(&Fine) -> bool + Sync),
        fresh: bool,
        wlen: usize,
        rec_first: i64,
    ) -> std::result::Result<Option<i64>, Local> {
        let stepper = self.ctx.stepper();
        let own = self.ranks.blocks.clone();
        let nf = self.work.len();
        let want_vir = span
            .tally
            .is_some_and(|t| t >= span.first && t <= span.last);
        if want_vir && self.vir.len() != nf {
            self.vir = vec![[0.0; 6]; nf];
        }
        let vir_all: &mut [[f64; 6]] = if want_vir { &mut self.vir } else { &mut [] };
        let nblocks = nf.div_ceil(LANES);
        let mut virs: Vec<&mut [[f64; 6]]> = if vir_all.is_empty() {
            (0..nblocks).map(|_| &mut [][..]).collect()
        } else {
            vir_all.chunks_mut(LANES).collect()
        };
        if self.rec.len() < nblocks * wlen {
            self.rec.resize(nblocks * wlen, [[0.0; LANES]; 3]);
        }
        if self.rlog.len() != nf {
            self.rlog = vec![RefreshLog::default(); nf];
        }
        let base = span.first - 1;
        let run_one = |b: usize,
                       w: &mut [Fine],
                       c: &[Fine],
                       v: &mut [[f64; 6]],
                       r: &mut [Comp],
                       lg: &mut [RefreshLog]| {
            if fresh {
                lg.iter_mut().for_each(|l| l.n = 0);
                w.clone_from_slice(c);
                for p in w.iter_mut() {
                    p.stopped = -1;
                    p.trig = -1;
                    p.refreshed_at = -1;
                    p.mark = false;
                    p.base = base;
                }
            }
            let blk = lanes::Block {
                work: w,
                k0: b * LANES,
                vir: v,
                rec: r,
                rec_first,
                log: lg,
            };
            lanes::run(&stepper, blk, span, live)
        };
        let cur = &self.cur;
        // wlen 0: nothing recorded
        let recs: Vec<&mut [Comp]> = if wlen == 0 {
            (0..nblocks).map(|_| &mut [][..]).collect()
        } else {
            self.rec[..nblocks * wlen].chunks_mut(wlen).collect()
        };
        let results: Vec<std::result::Result<Option<i64>, Overflow>> =
            if nblocks <= 1 || rayon::current_num_threads() == 1 {
                self.work
                    .chunks_mut(LANES)
                    .zip(cur.chunks(LANES))
                    .zip(virs.iter_mut())
                    .zip(recs)
                    .zip(self.rlog.chunks_mut(LANES))
                    .enumerate()
                    .filter(|(b, _)| own.contains(b))
                    .map(|(b, ((((w, c), v), r), lg))| run_one(b, w, c, v, r, lg))
                    .collect()
            } else {
                self.work
                    .par_chunks_mut(LANES)
                    .zip(cur.par_chunks(LANES))
                    .zip(virs.par_iter_mut())
                    .zip(recs.into_par_iter())
                    .zip(self.rlog.par_chunks_mut(LANES))
                    .enumerate()
                    .filter(|(b, _)| own.contains(b))
                    .map(|(b, ((((w, c), v), r), lg))| run_one(b, w, c, v, r, lg))
                    .collect()
            };
        let mut first: Option<i64> = None;
        for r in results {
            if let Some(t) = r? {
                first = Some(first.map_or(t, |f| f.min(t)));
            }
        }
        Ok(first)
    }

    /// Pass over all fines from `cur` (after step `s`) into `work`, up to `end` (every fine
    /// stops after the initial half of `end` when `stop_at_end`), recording positions and
    /// first triggers. Returns the earliest trigger.
    fn pass(
        &mut self,
        s: i64,
        end: i64,
        stop_at_end: bool,
        tally: Option<i64>,
        record: bool,
    ) -> std::result::Result<Option<i64>, Local> {
        let eligible: Vec<bool> = (s + 1..=end)
            .map(|t| self.eligible_at(t, s, self.ago))
            .collect();
        self.recorded = record;
        let span = Span {
            first: s + 1,
            last: end,
            eligible: &eligible,
            stop_at_last: stop_at_end,
            resume: false,
            tally,
        };
        let wlen = if record { (end - s) as usize } else { 0 };
        self.blocks_from(&span, &|_| true, true, wlen, s + 1)
    }

    /// The exact engine's rebuild at step `m` inside the window `s..w_end` (every fine has
    /// run the whole window): positions at `m` from the records, wrapped and sorted; the
    /// fines the rebuild changes replayed and run again. Returns the next trigger after `m`.
    /// Over several ranks each rank wraps, marks, replays and scans its own fines (the
    /// positions of all are gathered only when the atoms are sorted at `m`), and the next
    /// trigger (or the first failure) is agreed at the end: one collective.
    #[allow(clippy::too_many_arguments)]
    fn rebuild_within(
        &mut self,
        lmp: &mut Lammps,
        s: i64,
        m: i64,
        w_end: i64,
        stop_end: bool,
        tally: Option<i64>,
        timing: &mut Timing,
    ) -> Result<Option<i64>> {
        let nf = self.work.len();
        let wlen = (w_end - s) as usize;
        let at = |rec: &[Comp], f: usize, t: i64| -> [f64; 3] {
            let r = &rec[(f / LANES) * wlen + (t - s - 1) as usize];
            let j = f % LANES;
            [r[0][j], r[1][j], r[2][j]]
        };
        debug_assert!(self.recorded, "rebuild_within reads the window's records");
        let (rec, work) = (&self.rec, &self.work);
        let (xm, ims) = self.positions(lmp, m, &|f| (at(rec, f, m), work[f].image));
        let (wx, wim, lost) = self.wrap_sort(lmp, m, xm.clone(), ims)?;
        if lost.is_err() {
            return self.agree(lost.map(|_| None));
        }
        // which fines the rebuild changes
        let stepper = self.ctx.stepper();
        let own = self.ranks.fines.clone();
        let mut nmarked = 0usize;
        let mut bases: Vec<i64> = vec![];
        for (f, p) in self.work.iter_mut().enumerate() {
            if !own.contains(&f) {
                p.mark = false;
                continue;
            }
            p.xhold = xm[f];
            // the list order of every candidate set used from m on, from the rebuild's
            // reference (a refresh from m on assumed the old one)
            let lg = &self.rlog[f];
            let c2 = p.refreshed_at >= m
                && (lg.n as usize > fines::RLOG
                    || lg.e[..lg.n as usize].iter().any(|e| {
                        e.t >= m && stepper.reps_of(f, xm[f], &e.cand[..e.ncand as usize]) != e.rep
                    }));
            let (c1, c3) = (wx[f] != xm[f], stepper.reps(f, p) != p.rep);
            if stats_on() {
                stat_add(Stat::Wrap, c1 as i64);
                stat_add(Stat::Refresh, c2 as i64);
                stat_add(Stat::Rep, c3 as i64);
            }
            let changed = c1 || c2 || c3;
            p.mark = changed;
            if changed {
                nmarked += 1;
                if !bases.contains(&self.cur[f].base) {
                    bases.push(self.cur[f].base);
                }
            }
        }
        stat_add(Stat::Replay, nmarked as i64 * (w_end - s));
        let t1 = Instant::now();
        let mut local: std::result::Result<(), Local> = Ok(());
        if nmarked > 0 {
            bases.sort_unstable();
            local = self.replay_marked(s, m, wlen, &bases);
            // the rebuild, for them; the new window-start copy is there
            let stepper = self.ctx.stepper();
            for (f, p) in self.work.iter_mut().enumerate() {
                if !p.mark || local.is_err() {
                    continue;
                }
                if p.x != xm[f] {
                    local = Err(Local::Replay(self.ctx.st.tag[f]));
                    continue;
                }
                if wx[f] != p.x {
                    p.refresh = true;
                }
                p.x = wx[f];
                p.image = wim[f];
                p.xhold = wx[f];
                p.rep = stepper.reps(f, p);
                p.stopped = -1;
                p.trig = -1;
                p.base = m;
                self.cur[f] = p.clone();
            }
            if local.is_ok() {
                // the rest of the window from m, recorded
                let eligible: Vec<bool> = (m..=w_end).map(|t| self.eligible_at(t, m, 0)).collect();
                let span = Span {
                    first: m,
                    last: w_end,
                    eligible: &eligible,
                    stop_at_last: stop_end,
                    resume: true,
                    tally,
                };
                local = self
                    .blocks_from(&span, &|p: &Fine| p.mark, false, wlen, s + 1)
                    .map(|_| ());
            }
        }
        timing.pair += t1.elapsed().as_secs_f64();
        if let Err(e) = local {
            return self.agree(Err(e));
        }
        // the next trigger of the others, from the records (block by block)
        let last = if stop_end { w_end - 1 } else { w_end };
        let elig: Vec<bool> = (m + 1..=last).map(|t| self.eligible_at(t, m, 0)).collect();
        let trsq = self.ctx.triggersq;
        let scan = |(w, r): (&mut [Fine], &[Comp])| -> Option<i64> {
            let mut xh = [[0.0; LANES]; 3];
            let mut search = 0u32;
            for (j, p) in w.iter().enumerate() {
                if !p.mark {
                    for d in 0..3 {
                        xh[d][j] = p.xhold[d];
                    }
                    search |= 1 << j;
                }
            }
            let found = lanes::first_triggers(r, s + 1, &xh, search, m + 1, last, &elig, trsq);
            let mut next: Option<i64> = None;
            for (j, p) in w.iter_mut().enumerate() {
                if !p.mark {
                    p.trig = found[j];
                }
                p.mark = false;
                if p.trig > m {
                    next = Some(next.map_or(p.trig, |n: i64| n.min(p.trig)));
                }
            }
            next
        };
        let nblocks = nf.div_ceil(LANES);
        let ob = self.ranks.blocks.clone();
        let recs = &self.rec[..nblocks * wlen];
        let next = if nblocks <= 1 || rayon::current_num_threads() == 1 {
            self.work
                .chunks_mut(LANES)
                .zip(recs.chunks(wlen))
                .enumerate()
                .filter(|(b, _)| ob.contains(b))
                .map(|(_, wr)| scan(wr))
                .min_by_key(|n| n.unwrap_or(i64::MAX))
                .flatten()
        } else {
            self.work
                .par_chunks_mut(LANES)
                .zip(recs.par_chunks(wlen))
                .enumerate()
                .filter(|(b, _)| ob.contains(b))
                .map(|(_, wr)| scan(wr))
                .min_by_key(|n| n.unwrap_or(i64::MAX))
                .flatten()
        };
        self.agree(Ok(next))
    }

    /// The ranks agree on their local results (see [`ranks::Ranks::agree`]).
    fn agree(&self, local: std::result::Result<Option<i64>, Local>) -> Result<Option<i64>> {
        self.ranks.agree(local).map_err(local_error)
    }

    /// Position and image of every fine at the rebuild of step `m` (`of(f)`: fine `f`'s):
    /// gathered from the ranks when the atoms are sorted there, else this rank's values
    /// (only its own fines' are used).
    #[allow(clippy::type_complexity)]
    fn positions(
        &self,
        lmp: &Lammps,
        m: i64,
        of: &dyn Fn(usize) -> ([f64; 3], [i32; 3]),
    ) -> (Vec<[f64; 3]>, Vec<[i32; 3]>) {
        let nf = self.work.len();
        if !self.sort_due(lmp, m) || self.ranks.alone() {
            return (0..nf).map(of).unzip();
        }
        let all = self.ranks.all_fines(nf, 6, &|f, out| {
            let (x, im) = of(f);
            out.extend(x);
            out.extend(im.map(f64::from));
        });
        let xs = all.chunks(6).map(|c| [c[0], c[1], c[2]]).collect();
        let ims = all
            .chunks(6)
            .map(|c| [c[3] as i32, c[4] as i32, c[5] as i32])
            .collect();
        (xs, ims)
    }

    /// The marked fines back to their window-start copies (at step `Fine::base`, one of
    /// `bases`), then up to the initial half of step `m`.
    fn replay_marked(
        &mut self,
        s: i64,
        m: i64,
        wlen: usize,
        bases: &[i64],
    ) -> std::result::Result<(), Local> {
        for (f, (p, c)) in self.work.iter_mut().zip(&self.cur).enumerate() {
            if p.mark {
                *p = c.clone();
                p.mark = true;
                p.stopped = -1;
                self.rlog[f].n = 0;
            }
        }
        for &b in bases {
            let (first, resume) = if b == s { (s + 1, false) } else { (b, true) };
            let eligible = vec![false; (m - first + 1) as usize];
            let span = Span {
                first,
                last: m,
                eligible: &eligible,
                stop_at_last: true,
                resume,
                tally: None,
            };
            let rec = if self.recorded { wlen } else { 0 };
            self.blocks_from(&span, &|p: &Fine| p.mark && p.base == b, false, rec, s + 1)?;
        }
        Ok(())
    }

    /// The rest of step `m` for every fine (after the rebuild).
    fn finish_step(&mut self, m: i64, tally: Option<i64>) -> std::result::Result<(), Local> {
        let eligible = [false];
        let span = Span {
            first: m,
            last: m,
            eligible: &eligible,
            stop_at_last: false,
            resume: true,
            tally,
        };
        self.blocks_from(&span, &|_| true, false, 0, i64::MAX)?;
        for p in self.work.iter_mut() {
            p.stopped = -1;
        }
        Ok(())
    }

    /// The exact engine's reneighboring at step `m` when every fine stopped after its
    /// initial half there: wrap, sort, trigger references reset, pair orders.
    fn rebuild_all(&mut self, lmp: &mut Lammps, m: i64) -> Result<std::result::Result<(), Local>> {
        let work = &self.work;
        let (xs, ims) = self.positions(lmp, m, &|f| (work[f].x, work[f].image));
        let (xs, ims, lost) = self.wrap_sort(lmp, m, xs, ims)?;
        if lost.is_err() {
            return Ok(lost);
        }
        let own = self.ranks.fines.clone();
        for (f, (p, (x, im))) in self
            .work
            .iter_mut()
            .zip(xs.into_iter().zip(ims))
            .enumerate()
        {
            if !own.contains(&f) {
                continue;
            }
            if x != p.x {
                p.refresh = true;
            }
            p.x = x;
            p.image = im;
            p.xhold = x;
        }
        // the list's order of each pair follows the new build (positions, local order)
        let stepper = self.ctx.stepper();
        for (k, p) in self.work.iter_mut().enumerate() {
            if own.contains(&k) {
                p.rep = stepper.reps(k, p);
            }
        }
        Ok(Ok(()))
    }

    /// The exact engine's reneighboring at step `m`, for what it does to atoms: the
    /// periodic wrap of the fines at positions `xs` (images `ims`), the lost-atom check,
    /// the spatial sort when due. Returns the wrapped positions and images.
    #[allow(clippy::type_complexity)]
    fn wrap_sort(
        &mut self,
        lmp: &mut Lammps,
        m: i64,
        mut xs: Vec<[f64; 3]>,
        mut ims: Vec<[i32; 3]>,
    ) -> Result<(Vec<[f64; 3]>, Vec<[i32; 3]>, std::result::Result<(), Local>)> {
        lmp.neighbor.ncalls += 1;
        lmp.domain.pbc(&mut xs, &mut ims);
        // an atom still outside after the wrap (beyond a non-periodic face, or more than a
        // period away) is lost, as in the exact engine's exchange; over several ranks each
        // counts its own fines and the ranks agree later, unless the positions are gathered
        // for the sort
        let gathered = self.sort_due(lmp, m);
        let own = if gathered {
            0..xs.len()
        } else {
            self.ranks.fines.clone()
        };
        let lost = xs[own].iter().filter(|x| !lmp.domain.inside(x)).count();
        if lost > 0 {
            let n = lmp.atom.natoms_total;
            if gathered || self.ranks.alone() {
                crate::bail!("Lost atoms: original {} current {}", n, n - lost as u64);
            }
            return Ok((xs, ims, Err(Local::Lost(n, lost as u64))));
        }
        let a = &mut lmp.atom;
        if a.sortfreq > 0 && m >= a.nextsort {
            for (k, (x, im)) in xs.iter().zip(&ims).enumerate() {
                a.x[self.ctx.atom_of[k]] = *x;
                a.image[self.ctx.atom_of[k]] = *im;
            }
            let keep = lmp.update.ntimestep;
            lmp.update.ntimestep = m;
            let sorted = crate::atom::sort(
                &mut lmp.atom,
                &lmp.domain,
                lmp.update.ntimestep,
                lmp.neighbor.cutneighmax,
            );
            lmp.update.ntimestep = keep;
            sorted?;
            let a = &lmp.atom;
            for (k, t) in self.ctx.st.tag.iter().enumerate() {
                self.ctx.atom_of[k] = a
                    .map(*t)
                    .ok_or_else(|| crate::err!("invariant: a moving atom's tag is mapped"))?;
            }
            for (img, t) in self.ctx.bed.tag.iter().enumerate() {
                self.ctx.bed.owner[img] = a
                    .map(*t)
                    .ok_or_else(|| crate::err!("invariant: a frozen atom's tag is mapped"))?
                    as u32;
            }
        }
        Ok((xs, ims, Ok(())))
    }

    /// The exact engine sorts the atoms at the rebuild of step `m`: the one rebuild that
    /// needs every fine's position on every rank (gathered; on other rebuilds each rank
    /// wraps its own fines).
    fn sort_due(&self, lmp: &Lammps, m: i64) -> bool {
        lmp.atom.sortfreq > 0 && m >= lmp.atom.nextsort
    }

    /// Every rank's own fines' state into the other ranks' copies (nothing on one rank):
    /// what the atom arrays and the wall fixes get at a synchronisation; `full` adds what
    /// `materialize` and `report_multi` read (trigger references, contact histories,
    /// multi-contact counts), at the end of a run and before a restart file. The other
    /// ranks' fines are never advanced here, so their copies only carry these values.
    fn replicate(&mut self, full: bool) {
        if self.ranks.alone() {
            return;
        }
        const H: usize = crate::force::granular::MAX_HISTORY;
        let nw = self.ctx.plan.walls.len();
        let per = 18 + nw * H + if full { 5 + fines::TCAP * (2 + H) } else { 0 };
        let cur = &self.cur;
        let all = self.ranks.all_fines(cur.len(), per, &|f, out| {
            let p = &cur[f];
            for a in [p.x, p.v, p.omega, p.f, p.torque] {
                out.extend(a);
            }
            out.extend(p.image.map(f64::from));
            for w in &p.wall[..nw] {
                out.extend(w);
            }
            if full {
                out.extend(p.xhold);
                out.push(f64::from(p.multi));
                out.push(f64::from(p.ntouch));
                for c in &p.touch {
                    out.push(c.tag as f64);
                    out.push(f64::from(u8::from(c.under_bed)));
                    out.extend(c.hist);
                }
            }
        });
        let own = self.ranks.fines.clone();
        for (f, (p, v)) in self.cur.iter_mut().zip(all.chunks(per)).enumerate() {
            if own.contains(&f) {
                continue;
            }
            let v3 = |k: usize| [v[k], v[k + 1], v[k + 2]];
            (p.x, p.v, p.omega, p.f, p.torque) = (v3(0), v3(3), v3(6), v3(9), v3(12));
            p.image = [v[15] as i32, v[16] as i32, v[17] as i32];
            let mut k = 18;
            for w in p.wall[..nw].iter_mut() {
                w.copy_from_slice(&v[k..k + H]);
                k += H;
            }
            if full {
                p.xhold = v3(k);
                p.multi = v[k + 3] as u32;
                p.ntouch = v[k + 4] as u8;
                k += 5;
                for c in p.touch.iter_mut() {
                    c.tag = v[k] as i64;
                    c.under_bed = v[k + 1] != 0.0;
                    c.hist.copy_from_slice(&v[k + 2..k + 2 + H]);
                    k += 2 + H;
                }
            }
        }
    }

    /// The pair virial of the tally step: the fines' terms summed in fine order (gathered
    /// from the ranks), as one rank sums them.
    fn virial(&self) -> [f64; 6] {
        let vir = &self.vir;
        let nf = self.work.len();
        let all = self.ranks.all_fines(nf, 6, &|f, out| {
            out.extend(vir.get(f).copied().unwrap_or([0.0; 6]))
        });
        let mut sum = [0.0; 6];
        for v in all.chunks(6) {
            for k in 0..6 {
                sum[k] += v[k];
            }
        }
        sum
    }

    /// With `LMP_RS_MULTI_CONTACT=FILE`: appends `tag steps` for every fine that touched
    /// three or more frozen atoms at once during the run (steps: how many such steps), the
    /// fines whose results may differ from the exact engine's (see the module doc).
    fn report_multi(&self, ts: i64) {
        let Ok(path) = std::env::var("LMP_RS_MULTI_CONTACT") else {
            return;
        };
        if !crate::lineio::writes_files() {
            return;
        }
        let mut s = String::new();
        for (k, p) in self.cur.iter().enumerate() {
            if p.multi > 0 {
                s.push_str(&format!("{} {} {}\n", ts, self.ctx.st.tag[k], p.multi));
            }
        }
        use std::io::Write;
        if let Ok(mut f) = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
        {
            let _ = f.write_all(s.as_bytes());
        }
    }

    /// The fines' state into the atom arrays, the walls' histories into their fixes.
    fn write_back(&self, lmp: &mut Lammps) {
        let a = &mut lmp.atom;
        for (k, p) in self.cur.iter().enumerate() {
            let i = self.ctx.atom_of[k];
            a.x[i] = p.x;
            a.v[i] = p.v;
            a.omega[i] = p.omega;
            a.f[i] = p.f;
            a.torque[i] = p.torque;
            a.image[i] = p.image;
        }
        for (slot, &fx) in self.ctx.plan.walls.iter().enumerate() {
            let mut f = lmp.modify.fixes[fx].borrow_mut();
            let hs = self.hsize_wall(slot);
            for (k, p) in self.cur.iter().enumerate() {
                f.unpack_restart(self.ctx.st.tag[k], &p.wall[slot][..hs]);
            }
        }
    }

    fn hsize_wall(&self, slot: usize) -> usize {
        for a in &self.ctx.plan.actions {
            if let Action::Wall { slot: s, model, .. } = a {
                if *s == slot {
                    return model.history_size();
                }
            }
        }
        0
    }

    /// The exact engine's neighbor state, as it would be now: the list of the last rebuild
    /// (built again from the positions of that step), every contact's history and touch
    /// flag, ghosts at the current positions, and the rebuild counters.
    fn materialize(&self, lmp: &mut Lammps) -> Result<()> {
        let (ncalls, ndanger) = (lmp.neighbor.ncalls, lmp.neighbor.ndanger);
        let (hsize, transfer) = match &lmp.pair {
            Some(p) => (p.history_size(), p.transfer_factors()),
            None => return Ok(()),
        };
        let mut xb = lmp.atom.x.clone();
        for (k, p) in self.cur.iter().enumerate() {
            xb[self.ctx.atom_of[k]] = p.xhold;
        }
        {
            let inp = crate::run::build_input(
                &xb,
                &lmp.atom,
                &lmp.domain,
                &lmp.units,
                lmp.newton_pair,
                &lmp.comm,
            );
            let nb = &mut lmp.neighbor;
            // the history is filled below: nothing to carry over
            let hs_keep = nb.list.hsize;
            nb.list.hsize = usize::MAX;
            let r = nb.build(&inp, hsize, &transfer);
            if r.is_err() {
                nb.list.hsize = hs_keep;
            }
            r?;
        }
        let nlocal = lmp.atom.nlocal();
        let mut fine_of = vec![u32::MAX; nlocal];
        for (k, &i) in self.ctx.atom_of.iter().enumerate() {
            fine_of[i] = k as u32;
        }
        let a = &lmp.atom;
        let fb = self.ctx.plan.freeze_bit;
        let nb = &mut lmp.neighbor;
        let gh = &nb.ghosts;
        let l = &mut nb.list;
        for i in 0..nlocal {
            for k in l.range(i) {
                let j = l.pairs[k] as usize;
                let jo = if j < nlocal {
                    j
                } else {
                    gh.owner[j - nlocal] as usize
                };
                let rec = &mut l.history[k * hsize..(k + 1) * hsize];
                let (found, flip) = if fine_of[i] != u32::MAX && a.mask[jo] & fb != 0 {
                    (self.cur[fine_of[i] as usize].contact(a.tag[jo]), false)
                } else if a.mask[i] & fb != 0 && fine_of[jo] != u32::MAX {
                    (self.cur[fine_of[jo] as usize].contact(a.tag[i]), true)
                } else {
                    (None, false)
                };
                match found {
                    Some(c) => {
                        // the list's order of the pair: turn the record if held the other way
                        let turn = c.under_bed != flip;
                        for m in 0..hsize {
                            rec[m] = if turn {
                                c.hist[m] * transfer.get(m).copied().unwrap_or(-1.0)
                            } else {
                                c.hist[m]
                            };
                        }
                        l.touch[k] = true;
                    }
                    None => {
                        rec.iter_mut().for_each(|v| *v = 0.0);
                        l.touch[k] = false;
                    }
                }
            }
        }
        nb.ghosts.forward(&lmp.atom.x);
        nb.ncalls = ncalls;
        nb.ndanger = ndanger;
        nb.ago = self.ago;
        Ok(())
    }
}

/// The next step on which something outside the fines needs the state: an output, an
/// `end_of_step` fix, the end of the run.
fn next_sync(lmp: &Lammps, end_fixes: &[FixRef], ts: i64, end: i64) -> i64 {
    let mut s = end;
    if lmp.output.next > ts {
        s = s.min(lmp.output.next);
    }
    for f in end_fixes {
        let every = f.borrow().nevery();
        if every > 0 {
            s = s.min((ts / every) * every + every);
        }
    }
    s.max(ts + 1)
}

/// Runs up to `n` steps with the frozen-bed engine (after the exact engine's setup);
/// returns the number of steps done (fewer when a fix halted the run).
pub fn run(lmp: &mut Lammps, plan: Plan, n: i64, timing: &mut Timing) -> Result<i64> {
    let t_start = Instant::now();
    let mut eng = Engine::new(lmp, plan)?;
    let end_fixes: Vec<FixRef> = lmp
        .modify
        .fixes
        .iter()
        .filter(|f| f.borrow().mask() & modify::END_OF_STEP != 0)
        .cloned()
        .collect();
    let start = lmp.update.ntimestep;
    let end = start + n;
    let mut ts = start;
    let result = (|| -> Result<()> {
        while ts < end {
            if lmp.modify.timeout {
                break;
            }
            let sync = next_sync(lmp, &end_fixes, ts, end);
            let thermo_step = sync == lmp.output.next_thermo;
            let vir_due = thermo_step || crate::force::vflag::every_step(lmp);
            eng.advance(lmp, ts, sync, vir_due.then_some(sync), timing)?;
            ts = sync;
            let t0 = Instant::now();
            lmp.update.ntimestep = sync;
            if thermo_step {
                lmp.update.eflag_global = sync;
            }
            lmp.update.vflag = vir_due;
            lmp.update.eflag_fix = thermo_step;
            let restart_due = sync == lmp.output.next && {
                let p = &lmp.restart.periodic;
                p.every > 0 && p.next == sync
            };
            eng.replicate(restart_due);
            eng.write_back(lmp);
            if vir_due {
                let vir = eng.virial();
                if let Some(p) = lmp.pair.as_mut() {
                    p.virial = vir;
                }
                lmp.update.vflag_global = sync;
            }
            lmp.neighbor.ago = eng.ago;
            let fixes = lmp.modify.fixes.clone();
            for f in &fixes {
                f.borrow_mut().frozen_bed_sync(lmp);
            }
            for fx in &end_fixes {
                let every = fx.borrow().nevery();
                if every > 0 && sync % every == 0 {
                    fx.borrow_mut().end_of_step(lmp)?;
                }
            }
            let t1 = Instant::now();
            timing.modify += (t1 - t0).as_secs_f64();
            if sync == lmp.output.next {
                if restart_due {
                    eng.materialize(lmp)?;
                }
                crate::output::write(lmp)?;
                timing.output += t1.elapsed().as_secs_f64();
            }
            crate::progress::tick(
                &mut lmp.console.progress,
                lmp.update.firststep,
                lmp.update.laststep,
                lmp.update.ntimestep,
            );
        }
        Ok(())
    })();
    let t_end = Instant::now();
    eng.replicate(true);
    eng.write_back(lmp);
    eng.report_multi(ts);
    stats_print();
    let m = eng.materialize(lmp);
    timing.neigh += t_end.elapsed().as_secs_f64();
    timing.total += t_start.elapsed().as_secs_f64();
    result?;
    m?;
    Ok(ts - start)
}
