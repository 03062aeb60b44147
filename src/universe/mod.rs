//! Partitions (LAMMPS `Universe`): `lmp-rs -partition 2x1 -in in.sweep` runs two independent
//! simulations ("worlds") side by side, each reading the same script, as
//! `mpiexec -np 2 lmp -partition 2x1 -in in.sweep` does (spec input-language.md §7.1).
//!
//! Room: this module owns where a world sits in the universe ([`Place`]), the universe screen
//! and log, the shared `next` counter of universe/uloop variables (the file
//! `tmp.lammps.variable` and its lock, as LAMMPS), and the driver that starts one thread per
//! world ([`run_partitions`]). What one world does is the caller's (`main.rs`).
//!
//! Two drivers start the worlds:
//! - [`run_partitions`] (every build; the MPI build started on one rank): every world is one
//!   thread of this process with its own `Lammps`, so a partition asking for several
//!   processes (`-partition 2x4`) runs on one, with a warning on the universe screen and log.
//!   The contact loop's own threads (rayon) are shared by all worlds.
//! - [`run_mpi`] (feature `mpi`, started by an MPI launcher on several ranks): LAMMPS's
//!   universe — `-partition` sizes must add up to the ranks, rank `r` runs the world its
//!   place in the list gives, every world on its own communicator ([`Place::world`]); without
//!   `-partition`, one world of every rank. A world of several ranks runs its script on each
//!   of them with the whole state replicated; its rank 0 alone writes files
//!   (`lineio::writes_files`), the frozen-bed engine spreads its runs over the ranks
//!   (`engine::frozen_bed::ranks`), and a run the exact engine would take there is an ERROR
//!   (`run::exact_on_one_rank`).
//!
//! [`comm`] holds the [`Comm`] trait both go through; [`mpi`] (feature `mpi`) its MPI
//! implementation. Without the feature, a start under an MPI launcher with several ranks
//! stops at once ([`refuse_launcher_without_mpi`]).
//!
//! Output, as LAMMPS lays it out:
//! - universe screen (stdout, or `-screen FILE`) and universe log (`log.lammps`, or `-log FILE`):
//!   `LAMMPS (...)`, `Running on N partitions of processors`, then `Increment via next: ...`
//!   lines and `print ... universe yes` text. Only world 0 holds the universe log; the other
//!   worlds write their `Increment` lines to stdout when `-screen` is not given (LAMMPS's
//!   universe ranks other than 0 have stdout as universe screen) and nowhere otherwise;
//!   `print ... universe yes` is written by world 0 only.
//! - per world: `screen.N` / `log.lammps.N` (`-screen F` gives `F.N`, `-log F` gives `F.N`,
//!   `-pscreen B` / `-plog B` give `B.N`, `none` gives none), starting with `LAMMPS (...)` and
//!   `Processor partition = N`.
//!
//! Without `-partition` there is one world and the universe streams are its screen and log
//! (so `print ... universe yes` prints its text twice and `next` of a uloop variable prints an
//! `Increment` line there, as LAMMPS does).
//!
//! Which world gets which value from `next` depends on timing, in LAMMPS too: each `next`
//! first waits a random fraction of a second (RanMars seeded with 12345 + universe rank + the
//! variable's current index, as LAMMPS), so for scripts whose runs take much less than that
//! the assignment is the one LAMMPS makes; otherwise only the set of values handed out is
//! deterministic.
pub mod comm;
#[cfg(feature = "mpi")]
pub mod mpi;

pub use comm::{Comm, SelfComm};

use crate::error::Result;
use crate::input::cmdline::Dest;
use crate::lammps::Lammps;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The counter file of universe/uloop variables.
pub const COUNTER_FILE: &str = "tmp.lammps.variable";
/// The name the counter file has while one world holds it.
pub const LOCK_FILE: &str = "tmp.lammps.variable.lock";

/// Where one world sits in the universe.
#[derive(Clone)]
pub struct Place {
    pub nworlds: usize,
    /// This world's number, 0-based (LAMMPS `universe->iworld`).
    pub iworld: usize,
    /// Universe rank of this world's process (LAMMPS `universe->me`).
    pub universe_rank: usize,
    /// Processes in the universe (all ranks of all worlds).
    pub universe_size: usize,
    /// `None`: a single world without `-partition`, whose universe streams are its console.
    streams: Option<Arc<Streams>>,
    /// The processes of this world (LAMMPS `world`): [`SelfComm`] but under MPI.
    pub world: Arc<dyn Comm>,
    /// All processes (LAMMPS `universe->uworld`): [`SelfComm`] but under MPI (threaded
    /// partitions are not a communicator: they share this process).
    pub universe: Arc<dyn Comm>,
}

impl Default for Place {
    fn default() -> Self {
        Place {
            nworlds: 1,
            iworld: 0,
            universe_rank: 0,
            universe_size: 1,
            streams: None,
            world: Arc::new(SelfComm),
            universe: Arc::new(SelfComm),
        }
    }
}

/// The universe screen and log of a partitioned run.
pub struct Streams {
    inner: Mutex<StreamsInner>,
    /// No `-screen` flag: worlds other than 0 write their universe lines to stdout.
    others_to_stdout: bool,
}

struct StreamsInner {
    screen: Option<Box<dyn Write + Send>>,
    log: Option<BufWriter<File>>,
}

impl Streams {
    /// Write `text` (newline included) where universe rank `rank` writes universe output;
    /// flushed at once, so lines of different worlds keep their order.
    fn write(&self, rank: usize, text: &str) {
        let mut g = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        if rank == 0 {
            if let Some(w) = g.screen.as_mut() {
                let _ = w.write_all(text.as_bytes());
                let _ = w.flush();
            }
            if let Some(w) = g.log.as_mut() {
                let _ = w.write_all(text.as_bytes());
                let _ = w.flush();
            }
        } else if self.others_to_stdout {
            let mut out = std::io::stdout().lock();
            let _ = out.write_all(text.as_bytes());
            let _ = out.flush();
        }
    }
}

impl Place {
    /// Started with `-partition` (LAMMPS `universe->existflag`).
    pub fn partitioned(&self) -> bool {
        self.streams.is_some()
    }

    /// Abort the whole universe after an error (LAMMPS's `MPI_Abort(universe, 1)` when there
    /// are partitions): under MPI, `MPI_Abort` (which prints MPICH's abort line); otherwise
    /// MPICH's line for this rank on stderr and exit status 1 for the process.
    pub fn abort_universe(&self) -> ! {
        let _ = std::io::stdout().flush();
        if self.universe.is_mpi() {
            self.universe.abort(1)
        }
        eprintln!("{}", abort_line(self.universe_rank));
        std::process::exit(1)
    }
}

/// End the process with `code`, finalising MPI first in the MPI build (every rank must call
/// this, or `abort`, to end).
pub fn finalize_and_exit(code: i32) -> ! {
    let _ = std::io::stdout().flush();
    #[cfg(feature = "mpi")]
    mpi::finalize();
    std::process::exit(code)
}

/// The build without MPI started by an MPI launcher as one of several ranks: the ERROR that
/// says how to build for MPI (printed by rank 0 only; every rank ends with status 1), instead of
/// N copies of one simulation writing the same files.
pub fn refuse_launcher_without_mpi() {
    if cfg!(feature = "mpi") {
        return;
    }
    let Some((size, rank)) = comm::launcher_ranks(&|k| std::env::var(k).ok()) else {
        return;
    };
    if rank == 0 {
        println!(
            "{}",
            crate::err!(
                "lmp-rs was started by an MPI launcher as {} ranks, but this build has no MPI: \
                 build it with `cargo build --release --features mpi` (README, MPI) and start \
                 that binary with mpiexec",
                size
            )
        );
    }
    let _ = std::io::stdout().flush();
    std::process::exit(1)
}

/// `print TEXT universe yes`: the text on the universe screen and log, from universe rank 0
/// only (called after the world's own screen/log got it).
pub fn print_universe(lmp: &mut Lammps, text: &str) {
    let place = lmp.vars.place().clone();
    if place.universe_rank != 0 {
        return;
    }
    match &place.streams {
        Some(s) => s.write(0, &format!("{}\n", text)),
        None => {
            lmp.console.print(text);
            lmp.console.print("\n");
        }
    }
}

/// Errors LAMMPS raises with `error->universe_one`: reported on the universe screen of the
/// rank (not on the world's screen and log), then the universe aborts.
pub fn is_universe_error(msg: &str) -> bool {
    msg == "Next command must list all universe and uloop variables"
}

/// Text on the universe streams of `place`'s rank (partitioned runs; nothing otherwise).
pub fn write_universe(place: &Place, text: &str) {
    if let Some(s) = &place.streams {
        s.write(place.universe_rank, text);
    }
}

/// MPICH's stderr line when universe rank `rank` calls MPI_Abort.
pub fn abort_line(rank: usize) -> String {
    format!(
        "Abort(1) on node {r} (rank {r} in comm 0): application called \
         MPI_Abort(MPI_COMM_WORLD, 1) - process {r}",
        r = rank
    )
}

/// Serialises the counter protocol between the worlds of this process (the file protocol
/// alone relies on `rename` being atomic, which LAMMPS notes it is not everywhere).
static COUNTER: Mutex<()> = Mutex::new(());

/// A universe/uloop variable was defined: universe rank 0 (re)starts the counter file at the
/// number of worlds (the first value no world has started with).
pub fn counter_start(place: &Place) -> Result<()> {
    if place.universe_rank != 0 {
        return Ok(());
    }
    let _g = COUNTER.lock().unwrap_or_else(|p| p.into_inner());
    std::fs::write(COUNTER_FILE, format!("{}\n", place.nworlds)).map_err(|e| {
        crate::err_one!(
            "Cannot open temporary file for world counter: {}",
            crate::input::reader::io_reason(&e)
        )
    })
}

/// C `atoi`: leading blanks, an optional sign, digits; 0 when there are none.
fn atoi(s: &str) -> i64 {
    let t = s.trim_start();
    let (neg, t) = match t.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let d: String = t.chars().take_while(|c| c.is_ascii_digit()).collect();
    let v: i64 = d.parse().unwrap_or(0);
    if neg {
        -v
    } else {
        v
    }
}

/// `next` of universe/uloop variables: take the next unused index (0-based) from the counter
/// file, waiting for the lock as LAMMPS does (a random delay below one second before each try).
/// `which` is the current index of the first variable named (part of the delay seed). The
/// `Increment via next: value K on partition P` line goes to the universe streams while the
/// lock is held, so the lines of all worlds come in counter order; for a single world the
/// line is returned for the caller to print on its console.
pub fn counter_next(place: &Place, which: usize) -> Result<(usize, Option<String>)> {
    let world = &place.world;
    if world.size() <= 1 {
        return counter_next_here(place, which);
    }
    // a world of several ranks: its rank 0 takes the value and tells the others (LAMMPS)
    let mut buf = vec![];
    let mut mine = None;
    if world.rank() == 0 {
        let r = counter_next_here(place, which);
        buf = match &r {
            Ok((n, _)) => [vec![0u8], (*n as u64).to_le_bytes().to_vec()].concat(),
            Err(e) => [vec![1u8], e.msg.as_bytes().to_vec()].concat(),
        };
        mine = Some(r);
    }
    world.bcast_bytes(0, &mut buf);
    if let Some(r) = mine {
        return r;
    }
    match buf.split_first() {
        Some((0, v)) if v.len() == 8 => {
            let n = u64::from_le_bytes(v.try_into().unwrap_or([0; 8]));
            Ok((n as usize, None))
        }
        Some((_, m)) => Err(crate::err_one!("{}", String::from_utf8_lossy(m))),
        None => Err(crate::err_one!(
            "invariant: world rank 0 sent the next index"
        )),
    }
}

/// [`counter_next`] on this process (one rank of its world, or its rank 0).
fn counter_next_here(place: &Place, which: usize) -> Result<(usize, Option<String>)> {
    let seed = 12345 + place.universe_rank as i64 + which as i64;
    let mut rng = crate::random::RanMars::new(seed).map_err(|e| crate::err_one!("{}", e))?;
    let pause = |rng: &mut crate::random::RanMars| {
        let us = (1_000_000.0 * rng.uniform()) as u64;
        std::thread::sleep(Duration::from_micros(us));
    };
    'again: loop {
        pause(&mut rng);
        let guard = loop {
            let g = COUNTER.lock().unwrap_or_else(|p| p.into_inner());
            if std::fs::rename(COUNTER_FILE, LOCK_FILE).is_ok() {
                break g;
            }
            drop(g);
            pause(&mut rng);
        };
        let mut next: Option<i64> = None;
        for _ in 0..100 {
            match std::fs::read_to_string(LOCK_FILE) {
                Err(_) => {
                    drop(guard);
                    continue 'again;
                }
                Ok(s) if !s.is_empty() => {
                    next = Some(atoi(&s));
                    break;
                }
                Ok(_) => pause(&mut rng),
            }
        }
        let next = match next {
            Some(n) if n >= 0 => n as usize,
            _ => {
                return Err(crate::err_one!(
                    "Unexpected error while incrementing uloop style variable. Please contact \
                     the LAMMPS developers."
                ))
            }
        };
        std::fs::write(LOCK_FILE, format!("{}\n", next + 1)).map_err(|e| {
            crate::err_one!(
                "Cannot write {}: {}",
                LOCK_FILE,
                crate::input::reader::io_reason(&e)
            )
        })?;
        let line = format!(
            "Increment via next: value {} on partition {}",
            next + 1,
            place.iworld
        );
        let pending = match &place.streams {
            Some(s) => {
                s.write(place.universe_rank, &format!("{}\n", line));
                None
            }
            None => Some(line),
        };
        let _ = std::fs::rename(LOCK_FILE, COUNTER_FILE);
        drop(guard);
        return Ok((next, pending));
    }
}

/// What one world of a partitioned run gets from the driver.
pub struct WorldSpec {
    pub place: Place,
    /// Its screen file (`None`: no screen).
    pub screen: Option<String>,
    /// Its log file (`None`: no log).
    pub log: Option<String>,
}

/// Per-world file name: `-pX B` gives `B.N`, else `-X F` gives `F.N`, else `default.N`;
/// `none` in the deciding flag gives none.
fn world_file(part: &Dest, whole: &Dest, default: &str, iworld: usize) -> Option<String> {
    let base = match (part, whole) {
        (Dest::None, _) => return None,
        (Dest::File(b), _) => b.clone(),
        (Dest::Default, Dest::None) => return None,
        (Dest::Default, Dest::File(f)) => f.clone(),
        (Dest::Default, Dest::Default) => default.to_string(),
    };
    Some(format!("{}.{}", base, iworld))
}

/// The universe screen and log of a partitioned run, opened by universe rank 0 only
/// (`rank0 = false`: neither, and universe lines of this rank go to stdout without `-screen`).
fn open_streams(cl: &crate::input::cmdline::CmdLine, rank0: bool) -> Result<Arc<Streams>> {
    let mut screen: Option<Box<dyn Write + Send>> = None;
    let mut log = None;
    if rank0 {
        screen = match &cl.screen {
            Dest::Default => Some(Box::new(std::io::stdout())),
            Dest::None => None,
            Dest::File(f) => Some(Box::new(BufWriter::new(File::create(f).map_err(|e| {
                crate::err_one!(
                    "Cannot open universe screen file {}: {}",
                    f,
                    crate::input::reader::io_reason(&e)
                )
            })?))),
        };
        log = match &cl.log {
            Dest::None => None,
            Dest::Default => File::create("log.lammps").ok().map(BufWriter::new),
            Dest::File(f) => Some(BufWriter::new(File::create(f).map_err(|e| {
                crate::err_one!(
                    "Cannot open universe log file {}: {}",
                    f,
                    crate::input::reader::io_reason(&e)
                )
            })?)),
        };
    }
    Ok(Arc::new(Streams {
        inner: Mutex::new(StreamsInner { screen, log }),
        others_to_stdout: cl.screen == Dest::Default,
    }))
}

/// `LAMMPS (...)` and `Running on N partitions of processors` on the universe streams (and,
/// for the threaded partitions, the warning that worlds of several processes run on one).
fn universe_header(
    streams: &Streams,
    cl: &crate::input::cmdline::CmdLine,
    procs: &[usize],
    banner: &str,
    threaded: bool,
) {
    let nworlds = procs.len();
    streams.write(
        0,
        &format!(
            "{}\nRunning on {} partitions of processors\n",
            banner, nworlds
        ),
    );
    if threaded && procs.iter().any(|&n| n > 1) {
        streams.write(
            0,
            &format!(
                "WARNING: lmp-rs runs each partition on one process: -partition {} is run \
                 as {}x1 ({}:{})\n",
                cl.partition.join(" "),
                nworlds,
                file!(),
                line!()
            ),
        );
    }
}

/// Run the worlds of `-partition` (`procs` = processes each world asks for), one thread
/// each, with `world` running one of them and returning its exit status. Returns the exit
/// status of the whole run: the largest of the worlds'. Errors before any world starts
/// (a universe file that cannot be opened) are returned.
pub fn run_partitions(
    cl: &crate::input::cmdline::CmdLine,
    procs: &[usize],
    banner: &str,
    world: &(dyn Fn(WorldSpec) -> i32 + Sync),
) -> Result<i32> {
    let nworlds = procs.len();
    // one thread (64 MiB of stack) a partition: more than a machine gives would fail one by
    // one after the universe has started
    const MAX_PARTITIONS: usize = 1024;
    if nworlds > MAX_PARTITIONS {
        crate::bail!(
            "lmp-rs runs at most {} partitions (one thread each), -partition asks for {}",
            MAX_PARTITIONS,
            nworlds
        );
    }
    let streams = open_streams(cl, true)?;
    universe_header(&streams, cl, procs, banner, true);
    let specs: Vec<WorldSpec> = (0..nworlds)
        .map(|i| WorldSpec {
            place: Place {
                nworlds,
                iworld: i,
                universe_rank: i,
                universe_size: nworlds,
                streams: Some(streams.clone()),
                world: Arc::new(SelfComm),
                universe: Arc::new(SelfComm),
            },
            screen: world_file(&cl.pscreen, &cl.screen, "screen", i),
            log: world_file(&cl.plog, &cl.log, "log.lammps", i),
        })
        .collect();
    let codes: Vec<i32> = std::thread::scope(|sc| {
        let handles: Vec<_> = specs
            .into_iter()
            .map(|spec| {
                let i = spec.place.iworld;
                let h = std::thread::Builder::new()
                    .name(format!("partition-{}", i))
                    .stack_size(64 << 20)
                    .spawn_scoped(sc, move || world(spec));
                (i, h)
            })
            .collect();
        handles
            .into_iter()
            .map(|(i, h)| match h {
                Ok(h) => h.join().unwrap_or_else(|_| {
                    eprintln!("lmp-rs: partition {} stopped on an internal error", i);
                    101
                }),
                Err(e) => {
                    eprintln!("lmp-rs: cannot start partition {}: {}", i, e);
                    1
                }
            })
            .collect()
    });
    Ok(codes.into_iter().max().unwrap_or(0))
}

/// The world of each rank under MPI and the errors LAMMPS gives for `-partition` sizes that do
/// not fit the ranks: `procs` = ranks each world asks for (empty: no `-partition`, one world
/// of all ranks). Returns the world of universe rank `rank`. A world of several ranks runs
/// its script on every one of them; the frozen-bed engine spreads its runs over them, and
/// anything the exact engine would run there is an ERROR (`run::exact_on_one_rank`).
pub fn mpi_world_of(procs: &[usize], size: usize, rank: usize) -> Result<usize> {
    if procs.is_empty() {
        return Ok(0);
    }
    if procs.iter().sum::<usize>() != size {
        return Err(crate::err!(
            "Processor partitions do not match number of allocated processors"
        ));
    }
    let mut end = 0;
    for (i, &n) in procs.iter().enumerate() {
        end += n;
        if rank < end {
            return Ok(i);
        }
    }
    Err(crate::err!(
        "Processor partitions do not match number of allocated processors"
    ))
}

/// Run this rank's world of an MPI universe of several ranks (`universe`, from
/// [`mpi::init`]): LAMMPS's `-partition` across processes. Universe rank 0 holds the universe
/// screen and log; each world has its own communicator (split by world number). `world` runs
/// the world and returns its exit status, which is returned after the universe barrier
/// LAMMPS's `main` ends with. Errors that every rank finds alike (sizes that do not fit) are
/// returned, for rank 0 to report.
#[cfg(feature = "mpi")]
pub fn run_mpi(
    cl: &crate::input::cmdline::CmdLine,
    procs: &[usize],
    universe: mpi::MpiComm,
    banner: &str,
    world: &dyn Fn(WorldSpec) -> i32,
) -> Result<i32> {
    let (rank, size) = (universe.rank(), universe.size());
    let iworld = mpi_world_of(procs, size, rank)?;
    if procs.is_empty() {
        // one world of every rank, without partitions: its screen and log are rank 0's
        if cl.input.is_none() {
            return Err(crate::err!(
                "lmp-rs on several MPI ranks reads its input script with -in"
            ));
        }
        let universe: Arc<dyn Comm> = Arc::new(universe);
        let spec = WorldSpec {
            place: Place {
                nworlds: 1,
                iworld: 0,
                universe_rank: rank,
                universe_size: size,
                streams: None,
                world: universe.clone(),
                universe: universe.clone(),
            },
            screen: None,
            log: None,
        };
        let code = world(spec);
        universe.barrier();
        return Ok(code);
    }
    if cl.input.is_none() {
        return Err(crate::err!("Must use -in switch with multiple partitions"));
    }
    let nworlds = procs.len();
    let wcomm = universe.split(iworld);
    let streams = match open_streams(cl, rank == 0) {
        Ok(s) => s,
        Err(e) => {
            // error->one on universe rank 0: it reports, the universe aborts
            println!("{}", e);
            universe.abort(1)
        }
    };
    universe_header(&streams, cl, procs, banner, false);
    let universe: Arc<dyn Comm> = Arc::new(universe);
    let spec = WorldSpec {
        place: Place {
            nworlds,
            iworld,
            universe_rank: rank,
            universe_size: size,
            streams: Some(streams),
            world: Arc::new(wcomm),
            universe: universe.clone(),
        },
        screen: world_file(&cl.pscreen, &cl.screen, "screen", iworld),
        log: world_file(&cl.plog, &cl.log, "log.lammps", iworld),
    };
    let code = world(spec);
    universe.barrier();
    Ok(code)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_files() {
        let (d, n, f) = (Dest::Default, Dest::None, |s: &str| Dest::File(s.into()));
        assert_eq!(world_file(&d, &d, "screen", 1).as_deref(), Some("screen.1"));
        assert_eq!(world_file(&d, &n, "screen", 1), None);
        assert_eq!(
            world_file(&d, &f("out"), "screen", 0).as_deref(),
            Some("out.0")
        );
        assert_eq!(world_file(&f("p"), &n, "screen", 2).as_deref(), Some("p.2"));
        assert_eq!(world_file(&n, &f("out"), "screen", 0), None);
    }

    #[test]
    fn mpi_worlds() {
        assert_eq!(mpi_world_of(&[], 1, 0).unwrap(), 0);
        assert_eq!(mpi_world_of(&[], 2, 1).unwrap(), 0);
        assert_eq!(mpi_world_of(&[1, 1, 1], 3, 2).unwrap(), 2);
        assert_eq!(mpi_world_of(&[1, 1], 2, 0).unwrap(), 0);
        assert_eq!(
            mpi_world_of(&[1, 1], 3, 0).unwrap_err().msg,
            "Processor partitions do not match number of allocated processors"
        );
        assert_eq!(mpi_world_of(&[1, 2], 3, 2).unwrap(), 1);
        assert_eq!(mpi_world_of(&[2, 2], 4, 1).unwrap(), 0);
    }

    #[test]
    fn c_atoi() {
        assert_eq!(atoi("7\n"), 7);
        assert_eq!(atoi("  12abc"), 12);
        assert_eq!(atoi(""), 0);
        assert_eq!(atoi("-3"), -3);
    }
}
