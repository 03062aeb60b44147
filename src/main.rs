//! `lmp-rs`: run a LAMMPS input script (`lmp-rs -in in.script -var NAME VALUE ...`), or
//! `lmp-rs dump ...` for the dump-file tool.
use lmp_rs::error::{ErrorKind, LmpError, MPI_ABORT_LINE};
use lmp_rs::input::cmdline::{self, CmdLine, Dest};
use lmp_rs::input::Stop;
use lmp_rs::lammps::Lammps;
use lmp_rs::universe::WorldSpec;
use std::io::Write;
use std::time::Instant;

use lmp_rs::session::BANNER;

/// Styles dispatched by name outside the command and fix registries, as `-help` lists them.
/// `tests/golden_logs.rs` (`help_lists_the_styles`) checks that each one is accepted.
pub const ATOM_STYLES: &[&str] = &["sphere"];
pub const INTEGRATE_STYLES: &[&str] = &["verlet"];
pub const PAIR_STYLES: &[&str] = lmp_rs::force::pair::STYLES;
pub const REGION_STYLES: &[&str] = lmp_rs::region::STYLES;
pub const DUMP_STYLES: &[&str] = lmp_rs::output::dump::STYLES;

/// One `* X styles:` block of `-help`, laid out as LAMMPS does: names in 16-character
/// cells (32 or 48 for long names), lines of at most 80 characters.
fn style_block(title: &str, names: &[&str]) -> String {
    let mut names: Vec<&str> = names.to_vec();
    names.sort_unstable();
    names.dedup();
    let mut s = format!("* {}:\n\n", title);
    let mut pos = 0;
    for n in names {
        let cell = n.len().div_ceil(16).max(1) * 16;
        let cell = if cell == n.len() { cell + 16 } else { cell };
        if pos + cell > 80 && pos > 0 {
            s.push('\n');
            pos = 0;
        }
        s.push_str(&format!("{:<w$}", n, w = cell));
        pos += cell;
    }
    s.push_str("\n\n");
    s
}

fn help_text() -> String {
    let mut s = String::new();
    // LAMMPS's banner line, then which lmp-rs this is (in place of LAMMPS's git info)
    s.push_str("\nLarge-scale Atomic/Molecular Massively Parallel Simulator - ");
    s.push_str("22 Jul 2025 - Update 4\n");
    s.push_str(&format!(
        "lmp-rs {}: the granular (DEM) part of LAMMPS in Rust\n\n",
        env!("CARGO_PKG_VERSION")
    ));
    s.push_str("Usage example: lmp-rs -var t 300 -echo screen -in in.alloy\n\n");
    s.push_str("List of command-line options supported by this executable:\n\n");
    for (flag, what) in [
        ("-echo none/screen/log/both", "echoing of input script (-e)"),
        ("-help", "print this help message (-h)"),
        (
            "-in none/filename",
            "read input from file or stdin (default) (-i)",
        ),
        (
            "-kokkos on/off ...",
            "turn KOKKOS mode on or off (-k; lmp-rs has no KOKKOS: on is an ERROR)",
        ),
        ("-log none/filename", "where to send log output (-l)"),
        ("-cite", "select citation reminder style (-c)"),
        ("-nocite", "disable citation reminder (-nc)"),
        ("-nonbuf", "disable screen/logfile buffering (-nb)"),
        ("-package style ...", "invoke package command (-pk)"),
        ("-partition size1 size2 ...", "assign partition sizes (-p)"),
        ("-plog basename", "basename for partition logs (-pl)"),
        ("-pscreen basename", "basename for partition screens (-ps)"),
        ("-screen none/filename", "where to send screen output (-sc)"),
        ("-skiprun", "skip loops in run and minimize (-sr)"),
        (
            "-suffix gpu/intel/kk/opt/omp",
            "style suffix to apply (-sf)",
        ),
        ("-var varname value", "set index style variable (-v)"),
        ("-version", "lmp-rs: print the version and exit (--version)"),
        (
            "-twist-flip",
            "lmp-rs: reproduce LAMMPS's marshall twist-history flip (a defect)",
        ),
        (
            "-engine auto/exact/frozen_bed",
            "lmp-rs: which engine runs (default auto)",
        ),
        (
            "-progress yes/no",
            "lmp-rs: progress/ETA line of long runs on a terminal (default yes)",
        ),
    ] {
        s.push_str(&format!("{:<28}: {}\n", flag, what));
    }
    s.push_str("\nlmp-rs dump summary|select|convert|compare ...   : the dump-file tool\n\n");
    s.push_str("List of individual style options included in this executable\n\n");
    s.push_str(&style_block("Atom styles", ATOM_STYLES));
    s.push_str(&style_block("Integrate styles", INTEGRATE_STYLES));
    s.push_str(&style_block("Pair styles", PAIR_STYLES));
    let fixes: Vec<&str> = lmp_rs::modify::fix::FIX_STYLES
        .iter()
        .map(|f| f.name)
        .collect();
    s.push_str(&style_block("Fix styles", &fixes));
    s.push_str(&style_block(
        "Compute styles",
        &lmp_rs::modify::compute::style_names(),
    ));
    s.push_str(&style_block("Region styles", REGION_STYLES));
    s.push_str(&style_block("Dump styles", DUMP_STYLES));
    let mut cmds: Vec<&str> = lmp_rs::commands::COMMANDS.iter().map(|c| c.name).collect();
    // `python` and `shell` are recognised only to say that lmp-rs does not support them
    cmds.extend(
        lmp_rs::input::INPUT_COMMANDS
            .iter()
            .filter(|c| !matches!(**c, "python" | "shell")),
    );
    s.push_str(&style_block("Command styles", &cmds));
    s
}

fn wall_time(secs: u64) -> String {
    format!("{}:{:02}:{:02}", secs / 3600, (secs / 60) % 60, secs % 60)
}

/// Universe rank of this process (0 but in the MPI build under a launcher): errors before the
/// worlds exist are reported by rank 0 only, as LAMMPS's `error->universe_all`.
static UNIVERSE_RANK: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// An error before the console exists: stdout only, exit 1 (with MPICH's abort line for the
/// `error->one` kind).
fn early_exit(e: &LmpError) -> ! {
    if UNIVERSE_RANK.load(std::sync::atomic::Ordering::Relaxed) == 0 {
        println!("{}", e);
        let _ = std::io::stdout().flush();
        if e.kind == ErrorKind::One {
            eprintln!("{}", MPI_ABORT_LINE);
        }
    }
    exit(1)
}

/// End the process (MPI finalised first in the MPI build).
fn exit(code: i32) -> ! {
    lmp_rs::universe::finalize_and_exit(code)
}

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    if argv.first().map(|s| s.as_str()) == Some("dump") {
        std::process::exit(lmp_rs::dump::cli::run(&argv[1..]));
    }
    let start = Instant::now();
    // several ranks of an MPI launcher and no MPI in this build: stop here
    lmp_rs::universe::refuse_launcher_without_mpi();
    #[cfg(feature = "mpi")]
    let mpi_universe = {
        use lmp_rs::universe::Comm;
        let u = lmp_rs::universe::mpi::init();
        if let Some(u) = &u {
            UNIVERSE_RANK.store(u.rank(), std::sync::atomic::Ordering::Relaxed);
        }
        u.filter(|u| u.size() > 1)
    };
    let cl = match cmdline::parse(&argv) {
        Ok(c) => c,
        Err(e) => early_exit(&e),
    };
    if cl.version {
        println!(
            "lmp-rs {} (LAMMPS 22 Jul 2025 - Update 4, granular subset)",
            lmp_rs::session::VERSION
        );
        std::process::exit(0);
    }
    if cl.help {
        if UNIVERSE_RANK.load(std::sync::atomic::Ordering::Relaxed) == 0 {
            print!("{}", help_text());
        }
        exit(0);
    }
    let procs = match cl.worlds() {
        Ok(p) => p,
        Err(e) => early_exit(&e),
    };
    // the thread pool up front: a refused thread is an ERROR, not a panic at the first run
    if let Err(e) = lmp_rs::threads::init_pool() {
        early_exit(&e);
    }
    #[cfg(feature = "mpi")]
    if let Some(u) = mpi_universe {
        // LAMMPS's universe over MPI ranks: one world per partition
        let world = |spec: WorldSpec| run_world(&cl, start, Some(spec));
        match lmp_rs::universe::run_mpi(&cl, &procs, u, BANNER, &world) {
            Ok(code) => exit(code),
            Err(e) => early_exit(&e),
        }
    }
    if procs.is_empty() {
        if cl.pscreen != Dest::Default {
            early_exit(&lmp_rs::err!(
                "Can only use -pscreen with multiple partitions"
            ));
        }
        if cl.plog != Dest::Default {
            early_exit(&lmp_rs::err!("Can only use -plog with multiple partitions"));
        }
        // on a thread with the partitions' 64 MiB stack: formulas nest up to
        // MAX_FORMULA_DEPTH levels (the main thread's 8 MiB hold about 8,000)
        let code = std::thread::scope(|sc| {
            match std::thread::Builder::new()
                .name("world".into())
                .stack_size(64 << 20)
                .spawn_scoped(sc, || run_world(&cl, start, None))
            {
                Ok(h) => h.join().unwrap_or(101),
                Err(_) => run_world(&cl, start, None),
            }
        });
        exit(code);
    }
    if cl.input.is_none() {
        early_exit(&lmp_rs::err!(
            "Must use -in switch with multiple partitions"
        ));
    }
    let world = |spec: WorldSpec| run_world(&cl, start, Some(spec));
    match lmp_rs::universe::run_partitions(&cl, &procs, BANNER, &world) {
        Ok(code) => exit(code),
        Err(e) => early_exit(&e),
    }
}

/// An ERROR in a world of several MPI ranks (each runs the same script on the same state).
/// One that every rank raises (LAMMPS's `error->all`): rank 0 reports it, the ranks meet,
/// and end with status 1 (with partitions, the universe aborts, as LAMMPS's). One that a
/// single rank may raise alone (`error->one`, e.g. a file that only rank 0 writes): rank 0
/// reports it and aborts every rank; another rank first gives rank 0 time to do that (if it
/// failed too), then reports it as its own and aborts.
fn world_error(lmp: &mut Lammps, e: &LmpError, place: &lmp_rs::universe::Place) -> i32 {
    let rank = place.world.rank();
    if rank == 0 {
        lmp.console.print(&e.report(&lmp.last_line));
        lmp.console.flush();
        let _ = std::io::stdout().flush();
    }
    if e.kind != ErrorKind::One {
        place.world.barrier();
        if place.partitioned() {
            place.abort_universe();
        }
        return 1;
    }
    if rank != 0 {
        std::thread::sleep(std::time::Duration::from_secs(2));
        println!(
            "{}",
            e.to_string()
                .replacen("ERROR on proc 0:", &format!("ERROR on proc {}:", rank), 1)
        );
    }
    place.abort_universe()
}

/// Open a screen or log file of a world: the error LAMMPS reports (an `error->one`).
fn open_for(what: &str, path: &str) -> Result<std::fs::File, LmpError> {
    std::fs::File::create(path).map_err(|e| {
        lmp_rs::err_one!(
            "Cannot open {} {}: {}",
            what,
            path,
            lmp_rs::input::reader::io_reason(&e)
        )
    })
}

/// Run one world: the whole program without `-partition` (`spec` = None), one partition's
/// thread with it. Returns the exit status.
fn run_world(cl: &CmdLine, start: Instant, spec: Option<WorldSpec>) -> i32 {
    // one world of several MPI ranks without -partition: the program's own screen and log,
    // written by its rank 0 (as every file: the other ranks write none)
    let (spec, solo) = match spec {
        Some(s) if !s.place.partitioned() => (None, Some(s.place)),
        s => (s, None),
    };
    let world_rank = spec
        .as_ref()
        .map(|s| &s.place)
        .or(solo.as_ref())
        .map_or(0, |p| p.world.rank());
    lmp_rs::lineio::set_writes_files(world_rank == 0);
    let mut lmp = Lammps::new();
    if let Some(place) = &solo {
        lmp.vars.set_place(place.clone());
    }
    let partition = spec.as_ref().map(|s| s.place.iworld);
    // an error of one world before its script runs: error->one, the universe aborts
    let world_fail = |e: &LmpError, place: &lmp_rs::universe::Place| -> ! {
        println!("{}", e);
        place.abort_universe()
    };
    if let Some(spec) = &spec {
        // a partition's screen and log come first, then its input (LAMMPS's order)
        lmp.vars.set_place(spec.place.clone());
        lmp.console.screen = None;
        if let Some(f) = spec.screen.as_ref().filter(|_| world_rank == 0) {
            match open_for("screen file", f) {
                Ok(h) => lmp.console.screen = Some(Box::new(std::io::BufWriter::new(h))),
                Err(e) => world_fail(&e, &spec.place),
            }
        }
        if let Some(f) = &spec.log {
            if let Err(e) = lmp.console.open_log(f, false) {
                world_fail(
                    &lmp_rs::err_one!(
                        "Cannot open logfile {}: {}",
                        f,
                        lmp_rs::input::reader::io_reason(&e)
                    ),
                    &spec.place,
                );
            }
        }
    }
    // the input script is opened first: LAMMPS reports a missing one before the banner
    let opened = match cl.input.as_deref() {
        Some("none") => Ok(()),
        Some(f) => lmp.reader.push_file(f),
        None => {
            lmp.reader.push_stdin();
            Ok(())
        }
    };
    if let Err(e) = opened {
        if let Some(spec) = &spec {
            // LAMMPS's error->one: the world reports it, then the whole universe aborts
            lmp.console.print(&e.report(""));
            lmp.console.flush();
            world_fail(&e, &spec.place);
        }
        early_exit(&e);
    }
    if spec.is_none() {
        match &cl.screen {
            Dest::None => lmp.console.screen = None,
            Dest::File(f) => match open_for("screen file", f) {
                Ok(h) => lmp.console.screen = Some(Box::new(std::io::BufWriter::new(h))),
                Err(e) => early_exit(&e),
            },
            Dest::Default => {}
        }
        if world_rank != 0 {
            lmp.console.screen = None;
        }
        let log = match &cl.log {
            Dest::None => None,
            Dest::File(f) => Some(f.clone()),
            Dest::Default => Some("log.lammps".to_string()),
        };
        if let Some(l) = log {
            if let Err(e) = lmp.console.open_log(&l, false) {
                early_exit(&lmp_rs::err_one!(
                    "Cannot open logfile {}: {}",
                    l,
                    lmp_rs::input::reader::io_reason(&e)
                ));
            }
        }
    }
    cl.apply_settings(&mut lmp);
    if spec.is_none() {
        // the progress line: only on the program's own screen (standard output)
        lmp.console.progress = lmp_rs::progress::Progress::for_program(
            cl.screen == Dest::Default && cl.progress && world_rank == 0,
        );
    }
    lmp.console.println(BANNER);
    if let Some(p) = partition {
        lmp.console.println(&format!("Processor partition = {}", p));
    }
    if cl.skiprun {
        // LAMMPS implements -skiprun as this timer command, echoed and acknowledged
        lmp.console.echo("timer timeout 0 every 1");
        lmp.console
            .println("New timer settings: style=normal  mode=nosync  timeout=00:00:00");
    }
    let mut result = Ok(());
    for (name, values) in &cl.vars {
        if let Err(e) = lmp.vars.define_index(name, values) {
            result = Err(Stop::Error(e));
            break;
        }
    }
    if result.is_ok() {
        // -suffix and -package, checked as LAMMPS's post_create does
        if let Err(e) = lmp_rs::input::accel::post_create(&mut lmp, &cl.suffix, &cl.packages) {
            result = Err(Stop::Error(e));
        }
    }
    if result.is_ok() {
        result = lmp.file();
    }
    lmp_rs::output::dump::close_all(&mut lmp);
    let code = match result {
        Ok(()) => {
            lmp.console.println(&format!(
                "Total wall time: {}",
                wall_time(start.elapsed().as_secs())
            ));
            0
        }
        Err(Stop::Quit(n)) => n,
        Err(Stop::Error(e)) => {
            if let Some(place) = spec.as_ref().map(|s| &s.place).or(solo.as_ref()) {
                if place.world.size() > 1 {
                    return world_error(&mut lmp, &e, place);
                }
            }
            if let Some(spec) = &spec {
                // with partitions LAMMPS aborts the whole universe on any error
                let rank = spec.place.universe_rank;
                if lmp_rs::universe::is_universe_error(&e.msg) {
                    let text = e.to_string().replacen(
                        "ERROR on proc 0:",
                        &format!("ERROR on proc {}:", rank),
                        1,
                    );
                    lmp_rs::universe::write_universe(&spec.place, &format!("{}\n", text));
                } else {
                    lmp.console.print(&e.report(&lmp.last_line));
                }
                lmp.console.flush();
                spec.place.abort_universe();
            }
            let report = e.report(&lmp.last_line);
            lmp.console.print(&report);
            lmp.console.flush();
            let _ = std::io::stdout().flush();
            if e.kind == ErrorKind::One {
                eprintln!("{}", MPI_ABORT_LINE);
            }
            1
        }
    };
    lmp.console.flush();
    code
}
