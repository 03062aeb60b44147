//! The MPI build (`cargo test --release --features mpi --target-dir target/mpi`, issue 12):
//! LAMMPS's partitions over MPI ranks, started with the system MPI's `mpiexec`.
//!
//! - `mpiexec -np 2 lmp-rs -partition 2x1` on the golden sweep (`golden/formats/partition/`,
//!   made with `mpiexec -np 2 lmp -partition 2x1`): every file as LAMMPS's;
//! - `mpiexec -np 3 lmp-rs -partition 3x1` on seven short runs handed out by uloop
//!   (`tests/inputs/mpi3/`, made with `mpiexec -np 3 lmp -partition 3x1`): the same hand-out
//!   order, universe screen/log, partition logs/screens, per-case logs and counter file;
//! - errors: partition sizes that do not fit the ranks, several ranks in one partition (the
//!   exact engine runs one rank per partition), an ERROR on one partition aborting the universe.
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
        (
            3,
            &["-partition", "1", "2"][..],
            "ERROR: Partition 1 has 2 MPI ranks, but lmp-rs's exact engine runs each \
             partition on one rank: use -partition 3x1",
        ),
        (
            2,
            &[][..],
            "ERROR: lmp-rs runs each simulation on one MPI rank (the exact engine): 2 ranks \
             without -partition would be one world of 2 ranks; use -partition 2x1",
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
