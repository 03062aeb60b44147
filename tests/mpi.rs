//! The MPI build (`cargo test --release --features mpi --target-dir target/mpi`, issue 12):
//! LAMMPS's partitions over MPI ranks, started with the system MPI's `mpiexec`.
//!
//! - `mpiexec -np 2 lmp-rs -partition 2x1` on the golden sweep (`golden/formats/partition/`,
//!   made with `mpiexec -np 2 lmp -partition 2x1`): every file as LAMMPS's;
//! - `mpiexec -np 3 lmp-rs -partition 3x1` on seven short runs handed out by uloop
//!   (`tests/inputs/mpi3/`, made with `mpiexec -np 3 lmp -partition 3x1`): the same hand-out
//!   order, universe screen/log, partition logs/screens, per-case logs and counter file;
//! - errors: partition sizes that do not fit the ranks, an ERROR on one partition aborting the
//!   universe;
//! - one frozen-bed run spread over the ranks of a partition (`mpiexec -np 1|2|3 lmp-rs`,
//!   `-partition 2 1`): dumps, restart files and thermo byte-identical to one rank's and to the
//!   program started without mpiexec; a run the exact engine would take on several ranks is
//!   an ERROR; rank 0 alone writes (one screen, one log).
//!
//! The launcher: `$LMP_RS_MPIEXEC`, else `mpiexec.mpich`, else `mpiexec.openmpi` (with
//! `--oversubscribe` and its run-as-root switches), else `mpiexec` on the PATH; it must belong
//! to the MPI the binary was built against.
#![cfg(feature = "mpi")]
mod common;
use common::sweep::{assignment, compare, read, sweep_once};
use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// The launcher, and whether it is Open MPI's.
fn launcher() -> (PathBuf, bool) {
    let exe = std::env::var_os("LMP_RS_MPIEXEC")
        .map(PathBuf::from)
        .or_else(|| on_path("mpiexec.mpich"))
        .or_else(|| on_path("mpiexec.openmpi"))
        .or_else(|| on_path("mpiexec"))
        .expect("the MPI build's tests need mpiexec (LMP_RS_MPIEXEC, or the MPI's own on PATH)");
    let v = Command::new(&exe).arg("--version").output();
    let ompi = v
        .map(|o| String::from_utf8_lossy(&o.stdout).contains("Open MPI"))
        .unwrap_or(false);
    (exe, ompi)
}

/// `mpiexec -np N lmp-rs ARGS` in `dir`.
fn mpirun(dir: &Path, np: usize, args: &[&str]) -> RunOut {
    let (exe, ompi) = launcher();
    let mut c = Command::new(exe);
    c.arg("-np").arg(np.to_string());
    if ompi {
        c.arg("--oversubscribe")
            .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    }
    let out = c
        .arg(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("run mpiexec");
    RunOut {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn golden_sweep_over_two_ranks() {
    assert!(
        (0..3).any(
            |k| sweep_once(&format!("mpi-sweep{}", k), &|dir, args| mpirun(
                dir, 2, args
            ))
        ),
        "three tries never gave LAMMPS's assignment of cases to partitions"
    );
}

const MPI3_FILES: &[&str] = &[
    "log.lammps",
    "log.lammps.0",
    "log.lammps.1",
    "log.lammps.2",
    "screen.0",
    "screen.1",
    "screen.2",
    "log.case1",
    "log.case2",
    "log.case3",
    "log.case4",
    "log.case5",
    "log.case6",
    "log.case7",
    "tmp.lammps.variable",
];

fn three_ranks_once(tag: &str) -> bool {
    let g = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/inputs/mpi3");
    let dir = scratch(tag);
    std::fs::copy(g.join("in.uloop3"), dir.join("in.uloop3")).unwrap();
    let out = mpirun(
        &dir,
        3,
        &["-partition", "3x1", "-in", "in.uloop3", "-nocite"],
    );
    assert_eq!(out.code, 0, "{}\n{}", out.stdout, out.stderr);
    // deterministic whoever runs what: each case once, the counter, the headers
    let ours = assignment(&out.stdout, 3, 7);
    assert_eq!(ours.len(), 7, "every case ran once: {:?}", ours);
    assert_eq!(read(&dir.join("tmp.lammps.variable")), "10\n");
    assert!(!dir.join("tmp.lammps.variable.lock").exists());
    for p in 0..3 {
        for f in [format!("screen.{}", p), format!("log.lammps.{}", p)] {
            let o = mask(&read(&dir.join(&f)), false);
            assert_eq!(o[1], format!("Processor partition = {}", p), "{}", f);
        }
    }
    for k in 1..=7 {
        let log = read(&dir.join(format!("log.case{}", k)));
        assert!(log.contains("% CPU use with 1 MPI tasks x 1 OpenMP threads"));
        assert!(log.contains(" on 1 procs for 20 steps with 1 atoms"));
        assert!(log.contains(&format!("case {} x ", k)));
        assert!(log.contains(" world_size 1\n"));
    }
    let want_stdout = read(&g.join("stdout.txt"));
    if ours != assignment(&want_stdout, 3, 7) {
        eprintln!("assignment {:?} is not LAMMPS's; retrying", ours);
        return false;
    }
    compare(&out.stdout, &want_stdout, "universe screen (stdout)");
    for f in MPI3_FILES {
        compare(&read(&dir.join(f)), &read(&g.join(f)), f);
    }
    let _ = std::fs::remove_dir_all(&dir);
    true
}

#[test]
fn three_ranks_uloop_as_lammps() {
    assert!(
        (0..3).any(|k| three_ranks_once(&format!("mpi-three{}", k))),
        "three tries never gave LAMMPS's assignment of cases to partitions"
    );
}

/// Errors every rank finds alike are reported once (universe rank 0), exit status 1.
#[test]
fn partition_sizes_that_do_not_fit() {
    let dir = scratch("mpi-sizes");
    std::fs::write(dir.join("in.hi"), "print hi\n").unwrap();
    for (np, args, want) in [
        (
            3,
            &["-partition", "2x1"][..],
            "ERROR: Processor partitions do not match number of allocated processors",
        ),
        (
            2,
            &["-partition", "1", "2"][..],
            "ERROR: Processor partitions do not match number of allocated processors",
        ),
    ] {
        let mut a = vec!["-in", "in.hi"];
        a.extend_from_slice(args);
        let r = mpirun(&dir, np, &a);
        assert_eq!(r.code, 1, "{:?}: {}", args, r.stdout);
        let errors: Vec<&str> = r
            .stdout
            .lines()
            .filter(|l| l.starts_with("ERROR"))
            .collect();
        assert_eq!(errors.len(), 1, "{:?}: {}", args, r.stdout);
        assert!(errors[0].starts_with(want), "{:?}: {}", args, errors[0]);
        assert!(!r.stdout.contains("\nhi\n"));
        assert!(!dir.join("log.lammps").exists(), "{:?}", args);
    }
    let r = mpirun(&dir, 2, &["-partition", "2x1"]);
    assert_eq!(r.code, 1);
    assert!(r
        .stdout
        .starts_with("ERROR: Must use -in switch with multiple partitions"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An ERROR in one partition aborts the universe, as LAMMPS's `error->all` with several
/// partitions does (MPI_Abort): the partition's screen and log have the ERROR, MPI's abort line
/// is on stderr, the status is not 0.
#[test]
fn error_on_one_partition_aborts_the_universe() {
    let dir = scratch("mpi-error");
    std::fs::write(
        dir.join("in.e"),
        "variable p world 0 1\nif \"${p} == 1\" then \"foo_bad_command\"\n\
         label l\nvariable i loop 200000\nnext i\njump SELF l\nprint \"partition ${p} done\"\n",
    )
    .unwrap();
    let r = mpirun(&dir, 2, &["-partition", "2x1", "-in", "in.e"]);
    assert_ne!(r.code, 0, "{}", r.stdout);
    assert!(
        r.stderr
            .contains("application called MPI_Abort(MPI_COMM_WORLD, 1) - process 1"),
        "{}",
        r.stderr
    );
    for f in ["screen.1", "log.lammps.1"] {
        let s = mask(&read(&dir.join(f)), false);
        assert!(
            s.contains(&"ERROR: Unknown command: foo_bad_command (LOCATION)".to_string()),
            "{}: {:?}",
            f,
            s
        );
    }
    // -suffix needing a missing package: every partition stops before its script
    // (both ranks abort at once: which abort line gets out first is MPI's business)
    let r = mpirun(&dir, 2, &["-partition", "2x1", "-in", "in.e", "-sf", "gpu"]);
    assert_ne!(r.code, 0);
    let any = (0..2).any(|p| {
        std::fs::read_to_string(dir.join(format!("screen.{}", p)))
            .unwrap_or_default()
            .contains("ERROR: Using suffix gpu without GPU package installed")
    });
    assert!(any, "no partition reported the -sf gpu error");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `-partition 1 1 1` (a list of sizes) is three worlds of one rank, as `3x1`; a world
/// variable gives each its own value.
#[test]
fn partition_size_list() {
    let dir = scratch("mpi-list");
    std::fs::write(
        dir.join("in.w"),
        "variable w world a b c\nprint \"world ${w} rank $(extract_setting(universe_rank))\"\n",
    )
    .unwrap();
    let r = mpirun(&dir, 3, &["-partition", "1", "1", "1", "-in", "in.w"]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("Running on 3 partitions of processors"));
    for (p, w) in ["a", "b", "c"].iter().enumerate() {
        let s = read(&dir.join(format!("screen.{}", p)));
        assert!(s.contains(&format!("\nworld {} rank {}\n", w, p)), "{}", s);
        assert!(read(&dir.join(format!("log.lammps.{}", p))).contains("Processor partition"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// One rank: the MPI build runs as the build without MPI (threaded partitions included).
#[test]
fn one_rank_is_the_ordinary_program() {
    let dir = scratch("mpi-one");
    std::fs::write(dir.join("in.hi"), "print hi\n").unwrap();
    let r = mpirun(&dir, 1, &["-in", "in.hi", "-log", "none"]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert!(r.stdout.contains("\nhi\n"));
    let r = mpirun(&dir, 1, &["-partition", "2x1", "-in", "in.hi"]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert!(r.stdout.contains("Running on 2 partitions of processors"));
    for p in 0..2 {
        assert!(read(&dir.join(format!("screen.{}", p))).contains("\nhi\n"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `mpiexec -np N lmp-rs ARGS` in `dir` with extra environment.
fn mpirun_env(dir: &Path, np: usize, args: &[&str], envs: &[(&str, &str)]) -> RunOut {
    let (exe, ompi) = launcher();
    let mut c = Command::new(exe);
    c.arg("-np").arg(np.to_string());
    if ompi {
        c.arg("--oversubscribe")
            .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    }
    for (k, v) in envs {
        c.env(k, v);
    }
    let out = c
        .arg(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("run mpiexec");
    RunOut {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The frozen-bed test case (300 fines through the small bed in a periodic box: rebuilds
/// with wraps and sorts, a restart file every 1000 steps, a `pre no` continuation, dumps
/// sorted by id at %.17g every 250 steps, thermo every 500).
fn periodic_args(root: &Path) -> Vec<String> {
    vec![
        "-in".into(),
        root.join("tests/inputs/frozen_bed/in.periodic")
            .to_string_lossy()
            .into_owned(),
        "-var".into(),
        "bed".into(),
        root.join("inputs/data/bed_small.data")
            .to_string_lossy()
            .into_owned(),
        "-nocite".into(),
    ]
}

const PERIODIC_FILES: &[&str] = &[
    "dump.fines",
    "restart.1000.bin",
    "restart.2000.bin",
    "restart.3000.bin",
    "restart.4000.bin",
];

/// The thermo rows of a log (the lines after each `Step` header up to `Loop time`).
fn thermo_rows(log: &str) -> Vec<String> {
    let mut rows = vec![];
    let mut on = false;
    for l in log.lines() {
        if l.trim_start().starts_with("Step") {
            on = true;
        } else if l.starts_with("Loop time") {
            on = false;
        }
        if on {
            rows.push(l.to_string());
        }
    }
    rows
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {}", p.display(), e))
}

/// The program without mpiexec: the baseline every rank count must reproduce.
fn plain_run(dir: &Path, args: &[String], bin: &Path) {
    let out = Command::new(bin)
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("run lmp-rs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn frozen_bed_run_over_one_two_three_ranks_is_bitwise_one_rank() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let args = periodic_args(&root);
    let base = scratch("mpi-fb-plain");
    plain_run(&base, &args, Path::new(env!("CARGO_BIN_EXE_lmp-rs")));
    let base_log = read(&base.join("log.lammps"));
    assert!(
        base_log.contains("lmp-rs engine: frozen-bed"),
        "{}",
        base_log
    );
    let base_thermo = thermo_rows(&base_log);
    assert!(base_thermo.len() >= 8, "{:?}", base_thermo);
    // the build without MPI, when it is there (tools/test_all.sh builds it first)
    let plain_bin = root.join("target/release/lmp-rs");
    if plain_bin.is_file() {
        let d = scratch("mpi-fb-nompi");
        plain_run(&d, &args, &plain_bin);
        for f in PERIODIC_FILES {
            assert!(
                bytes(&d.join(f)) == bytes(&base.join(f)),
                "no-MPI build: {}",
                f
            );
        }
        assert_eq!(thermo_rows(&read(&d.join("log.lammps"))), base_thermo);
        let _ = std::fs::remove_dir_all(&d);
    }
    let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    // windows that never / always record positions, and short windows: both rebuild paths
    for (np, envs) in [
        (1, &[][..]),
        (2, &[][..]),
        (3, &[][..]),
        (2, &[("LMP_RS_RECORD", "0")][..]),
        (3, &[("LMP_RS_RECORD", "1"), ("LMP_RS_WINDOW", "37")][..]),
    ] {
        let dir = scratch(&format!("mpi-fb-{}-{}", np, envs.len()));
        let r = mpirun_env(&dir, np, &a, envs);
        assert_eq!(r.code, 0, "np {}: {}\n{}", np, r.stdout, r.stderr);
        for f in PERIODIC_FILES {
            assert!(
                bytes(&dir.join(f)) == bytes(&base.join(f)),
                "np {} {:?}: {} differs from one rank's",
                np,
                envs,
                f
            );
        }
        let log = read(&dir.join("log.lammps"));
        assert_eq!(thermo_rows(&log), base_thermo, "np {} {:?}", np, envs);
        assert_eq!(thermo_rows(&r.stdout), base_thermo, "np {} screen", np);
        // rank 0 alone writes: one banner on the screen; the log reports the real ranks
        assert_eq!(r.stdout.matches("LAMMPS (").count(), 1, "{}", r.stdout);
        assert!(
            log.contains(&format!(
                "% CPU use with {} MPI tasks x 1 OpenMP threads",
                np
            )),
            "{}",
            log
        );
        assert!(log.contains(&format!(" on {} procs for 3000 steps with 436 atoms", np)));
        let grid = log
            .lines()
            .find(|l| l.ends_with("MPI processor grid"))
            .expect("the processor grid line");
        let n: usize = grid
            .split_whitespace()
            .filter_map(|w| w.parse::<usize>().ok())
            .product();
        assert_eq!(n, np, "{}", grid);
        let _ = std::fs::remove_dir_all(&dir);
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// Partitions of several ranks: `-partition 2 1` on three ranks runs the frozen-bed case in
/// both worlds (world 0 over two ranks), each world's files as one rank's.
#[test]
fn frozen_bed_partition_of_two_ranks() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let base = scratch("mpi-fbp-plain");
    let mut args = periodic_args(&root);
    args.extend(["-var".into(), "steps".into(), "1200".into()]);
    plain_run(&base, &args, Path::new(env!("CARGO_BIN_EXE_lmp-rs")));
    let dir = scratch("mpi-fbp");
    // each world in its own folder (the script's files have fixed names)
    std::fs::create_dir_all(dir.join("w0")).unwrap();
    std::fs::create_dir_all(dir.join("w1")).unwrap();
    let script = format!(
        "variable w world w0 w1\nshell cd ${{w}}\ninclude {}\n",
        root.join("tests/inputs/frozen_bed/in.periodic").display()
    );
    std::fs::write(dir.join("in.two"), script).unwrap();
    let mut a = vec!["-partition", "2", "1", "-in", "in.two", "-nocite"];
    let bed = args[4].clone();
    a.extend(["-var", "bed", &bed, "-var", "steps", "1200"]);
    let r = mpirun_env(&dir, 3, &a, &[]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    for w in ["w0", "w1"] {
        for f in ["dump.fines", "restart.1000.bin", "restart.2000.bin"] {
            assert!(
                bytes(&dir.join(w).join(f)) == bytes(&base.join(f)),
                "{}/{} differs from one rank's",
                w,
                f
            );
        }
    }
    let log0 = read(&dir.join("log.lammps.0"));
    assert!(log0.contains("% CPU use with 2 MPI tasks"), "{}", log0);
    assert!(read(&dir.join("log.lammps.1")).contains("% CPU use with 1 MPI tasks"));
    assert_eq!(
        thermo_rows(&log0),
        thermo_rows(&read(&base.join("log.lammps")))
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&base);
}

/// Several ranks of one partition run only what the frozen-bed engine takes: a run it does
/// not take (here: no frozen atoms), `-engine exact`, or minimize is an ERROR on rank 0's
/// screen, once, naming why, and the ranks end with status 1.
#[test]
fn exact_engine_on_two_ranks_is_an_error() {
    let dir = scratch("mpi-exact");
    std::fs::write(
        dir.join("in.ex"),
        "units si\natom_style sphere\nregion b block 0 0.01 0 0.01 0 0.01\n\
         create_box 1 b\ncomm_modify vel yes\ncreate_atoms 1 random 20 123 NULL\nset type 1 diameter 0.001\n\
         pair_style granular\npair_coeff * * hooke 1e5 0 tangential linear_nohistory 0 0\n\
         fix 1 all nve/sphere\nprint \"before the run\"\nrun 10\nprint \"after the run\"\n",
    )
    .unwrap();
    let r = mpirun_env(&dir, 2, &["-in", "in.ex", "-nocite"], &[]);
    assert_eq!(r.code, 1, "{}\n{}", r.stdout, r.stderr);
    let errors: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| l.starts_with("ERROR"))
        .collect();
    assert_eq!(errors.len(), 1, "{}", r.stdout);
    assert!(
        errors[0].starts_with(
            "ERROR: lmp-rs runs the exact engine on one MPI rank per partition, and this \
             partition has 2 ranks: this run does not qualify for the frozen-bed engine: no \
             fix freeze; use -partition 2x1 ("
        ),
        "{}",
        errors[0]
    );
    assert!(!r.stdout.contains("after the run\n"));
    assert!(read(&dir.join("log.lammps")).contains(errors[0]));
    // the same script on one rank runs; rank 0 alone printed what came before the run
    let one = mpirun_env(&dir, 1, &["-in", "in.ex", "-nocite"], &[]);
    assert_eq!(one.code, 0, "{}", one.stdout);
    assert!(one.stdout.contains("after the run\n"));
    assert_eq!(
        r.stdout.matches("before the run").count(),
        one.stdout.matches("before the run").count()
    );
    // forcing the exact engine on a run the frozen-bed engine would take
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut args = periodic_args(&root);
    args.extend(["-engine".into(), "exact".into()]);
    let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let r = mpirun_env(&dir, 3, &a, &[]);
    assert_eq!(r.code, 1, "{}", r.stdout);
    assert!(
        r.stdout.contains(
            "ERROR: lmp-rs runs the exact engine on one MPI rank per partition, and this \
             partition has 3 ranks: the exact engine was requested (-engine exact); use \
             -partition 3x1"
        ),
        "{}",
        r.stdout
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A world of several ranks runs the script on each, rank 0 alone prints and writes:
/// `print` once on the screen and in the log, `print ... file` written once.
#[test]
fn several_ranks_of_one_world_print_once() {
    let dir = scratch("mpi-world2");
    std::fs::write(
        dir.join("in.p"),
        "print \"hello $(extract_setting(world_size))\" append p.txt\n",
    )
    .unwrap();
    let r = mpirun_env(&dir, 2, &["-in", "in.p"], &[]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    assert_eq!(r.stdout.matches("\nhello 2\n").count(), 1, "{}", r.stdout);
    assert_eq!(read(&dir.join("p.txt")), "hello 2\n");
    assert_eq!(
        read(&dir.join("log.lammps")).matches("\nhello 2\n").count(),
        1
    );
    // -partition 1 2: the second world's screen and log come from its rank 0 only
    let r = mpirun_env(&dir, 3, &["-partition", "1", "2", "-in", "in.p"], &[]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert_eq!(
        read(&dir.join("screen.1")).matches("\nhello 2\n").count(),
        1
    );
    assert_eq!(
        read(&dir.join("screen.0")).matches("\nhello 1\n").count(),
        1
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An ERROR found inside a frozen-bed run by the ranks together (here atoms lost through a
/// non-periodic floor, counted on each rank and summed) is the same on 1, 2 and 3 ranks,
/// reported once, and ends every rank.
#[test]
fn frozen_bed_error_is_the_same_on_any_rank_count() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = scratch("mpi-fb-lost");
    let script = read(&root.join("tests/inputs/frozen_bed/in.periodic"))
        .replace("boundary        p p p", "boundary        p p f")
        .replace(
            "velocity        fine create 1e-7 4321 dist gaussian",
            "velocity        fine set 0 0 -2",
        );
    assert!(script.contains("p p f") && script.contains("set 0 0 -2"));
    std::fs::write(dir.join("in.lost"), script).unwrap();
    let bed = root.join("inputs/data/bed_small.data");
    let bed = bed.to_string_lossy();
    let args = ["-in", "in.lost", "-var", "bed", &bed, "-log", "none"];
    let mut first: Option<String> = None;
    for np in 1..=3 {
        let r = mpirun_env(&dir, np, &args, &[]);
        assert_eq!(r.code, 1, "np {}: {}\n{}", np, r.stdout, r.stderr);
        assert!(
            r.stdout.contains("lmp-rs engine: frozen-bed"),
            "{}",
            r.stdout
        );
        let errors: Vec<&str> = r
            .stdout
            .lines()
            .filter(|l| l.starts_with("ERROR"))
            .collect();
        assert_eq!(errors.len(), 1, "np {}: {}", np, r.stdout);
        assert!(errors[0].starts_with("ERROR: Lost atoms: original 441 current "));
        match &first {
            None => first = Some(errors[0].to_string()),
            Some(f) => assert_eq!(errors[0], f, "np {}", np),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
