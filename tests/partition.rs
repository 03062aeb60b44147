//! Partitions and parameter sweeps (spec input-language.md §7.1): `lmp-rs -partition 2x1`
//! against the golden `mpiexec -np 2 lmp -partition 2x1 -in in.sweep` of LAMMPS
//! (`golden/formats/partition/`), one world's universe/uloop behaviour against LAMMPS's
//! (`tests/inputs/uloop_single.*`, made with the real LAMMPS), and the partition errors.
//!
//! Which partition gets which value from `next` depends on timing, in LAMMPS too. lmp-rs
//! waits the same random delays before each `next` as LAMMPS (RanMars seeded by rank and
//! index), which for this script's near-instant cases leave 250 ms or more between competing
//! `next`s, so the golden assignment comes out. The parts that do not depend on it (which
//! runs were done, the counter file, the start of each case's log, the universe and partition
//! headers, the set of values handed out) are always compared; the whole of every file is
//! compared byte for byte (after the usual masking) when the assignment is the golden one,
//! which is required to happen in one of three tries.
mod common;
use common::sweep::{compare, read, sweep_once};
use common::*;
use std::path::Path;

#[test]
fn golden_sweep_on_two_partitions() {
    assert!(
        (0..3).any(
            |k| sweep_once(&format!("partition-sweep{}", k), &|dir, args| run_lmp(
                dir, args
            ))
        ),
        "three tries never gave LAMMPS's assignment of cases to partitions"
    );
}

/// One world: uloop/universe/world variables, `print ... universe yes` (printed twice, as
/// LAMMPS's universe screen and log are the world's), `Increment via next` lines,
/// `partition yes|no`, `extract_setting(universe_rank|universe_size|world_rank)`.
#[test]
fn one_world_uloop_as_lammps() {
    let inputs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/inputs");
    let dir = scratch("partition-single");
    std::fs::copy(inputs.join("uloop_single.in"), dir.join("uloop_single.in")).unwrap();
    let out = run_lmp(&dir, &["-in", "uloop_single.in"]);
    assert_eq!(out.code, 0, "{}", out.stdout);
    compare(
        &out.stdout,
        &read(&inputs.join("uloop_single.lammps.screen")),
        "screen",
    );
    compare(
        &read(&dir.join("log.lammps")),
        &read(&inputs.join("uloop_single.lammps.log")),
        "log.lammps",
    );
    assert_eq!(read(&dir.join("tmp.lammps.variable")), "4\n");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `-partition 1` is a partitioned run of one world, as in LAMMPS: universe header on stdout
/// and log.lammps, the world's output in screen.0 and log.lammps.0; `-plog`/`-pscreen` name
/// the partition files.
#[test]
fn one_partition_and_file_names() {
    let dir = scratch("partition-files");
    std::fs::write(dir.join("in.p"), "print \"hello\"\n").unwrap();
    let out = run_lmp(&dir, &["-partition", "1", "-in", "in.p"]);
    assert_eq!(out.code, 0);
    let o = mask(&out.stdout, false);
    assert_eq!(
        o,
        vec![
            "LAMMPS (22 Jul 2025 - Update 4)",
            "Running on 1 partitions of processors"
        ]
    );
    let s = mask(&read(&dir.join("screen.0")), false);
    assert_eq!(
        s,
        vec![
            "LAMMPS (22 Jul 2025 - Update 4)",
            "Processor partition = 0",
            "hello",
            "Total wall time: WALL"
        ]
    );
    let l = mask(&read(&dir.join("log.lammps.0")), false);
    assert_eq!(l[2], "print \"hello\"");
    let out = run_lmp(
        &dir,
        &[
            "-p", "2x1", "-in", "in.p", "-plog", "pl", "-pscreen", "none", "-log", "ulog",
        ],
    );
    assert_eq!(out.code, 0);
    for p in 0..2 {
        assert!(dir.join(format!("pl.{}", p)).exists());
    }
    assert!(!dir.join("screen.1").exists());
    assert!(dir.join("ulog").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The masked screen of a partition that reported an error (both worlds run into the same
/// error; the first to report it aborts the process, as MPI_Abort does, so the other's
/// screen may have been cut short).
fn error_screen(dir: &Path) -> Vec<String> {
    for p in 0..2 {
        let Ok(text) = std::fs::read_to_string(dir.join(format!("screen.{}", p))) else {
            continue;
        };
        let s = mask(&text, false);
        if s.iter().any(|l| l.starts_with("ERROR")) {
            return s;
        }
    }
    panic!("no partition screen has an ERROR line");
}

/// Errors with partitions, as LAMMPS prints them (checked with mpiexec -np 2 lmp).
#[test]
fn partition_errors() {
    let dir = scratch("partition-errors");
    let cases: &[(&str, &str, &str)] = &[
        (
            "variable w world a b c\n",
            "ERROR: World variable count 3 doesn't match # of partitions 2",
            "                                      ^",
        ),
        (
            "variable u uloop 1\n",
            "ERROR: Universe/uloop variable count 1 < # of partitions 2",
            "                                  ^",
        ),
        (
            "variable p universe a\n",
            "ERROR: Universe/uloop variable count 1 < # of partitions 2",
            "                                     ^",
        ),
        (
            "variable p universe a b c\nvariable q uloop 4\n",
            "ERROR: All universe/uloop variables must have same # of values",
            "",
        ),
    ];
    for (script, want, marker) in cases {
        for p in 0..2 {
            let _ = std::fs::remove_file(dir.join(format!("screen.{}", p)));
        }
        std::fs::write(dir.join("in.e"), script).unwrap();
        let out = run_lmp(&dir, &["-partition", "2x1", "-in", "in.e"]);
        assert_eq!(out.code, 1, "{}", script);
        assert!(out.stderr.contains("application called MPI_Abort"));
        let s = error_screen(&dir);
        let k = s.iter().position(|l| l.starts_with("ERROR")).expect(want);
        assert_eq!(s[k], format!("{} (LOCATION)", want), "{}", script);
        if !marker.is_empty() {
            assert_eq!(s[k + 2], *marker, "{}", script);
        }
    }
    // `next` must name every universe/uloop variable: an error of the universe screen
    std::fs::write(
        dir.join("in.e"),
        "variable p universe a b c\nvariable q uloop 3\nnext q\n",
    )
    .unwrap();
    let out = run_lmp(&dir, &["-partition", "2x1", "-in", "in.e"]);
    assert_eq!(out.code, 1);
    let o = mask(&out.stdout, false);
    assert!(
        o.iter().any(|l| l.starts_with(
            "ERROR on proc 0: Next command must list all universe and uloop variables"
        ) || l.starts_with(
            "ERROR on proc 1: Next command must list all universe and uloop variables"
        )),
        "{}",
        out.stdout
    );
    // command line
    for (args, want) in [
        (
            vec!["-partition", "2x1"],
            "ERROR: Must use -in switch with multiple partitions",
        ),
        (
            vec!["-plog", "x", "-in", "in.e"],
            "ERROR: Can only use -plog with multiple partitions",
        ),
        (
            vec!["-pscreen", "x", "-in", "in.e"],
            "ERROR: Can only use -pscreen with multiple partitions",
        ),
        (
            vec!["-partition", "x2", "-in", "in.e"],
            "ERROR: Invalid partition string 'x2'",
        ),
    ] {
        let out = run_lmp(&dir, &args);
        assert_eq!(out.code, 1, "{:?}", args);
        let o = mask(&out.stdout, false);
        assert_eq!(o[0], format!("{} (LOCATION)", want), "{:?}", args);
    }
    // `partition yes N` outside 1..nworlds
    for p in 0..2 {
        let _ = std::fs::remove_file(dir.join(format!("screen.{}", p)));
    }
    std::fs::write(dir.join("in.e"), "partition yes 3 print x\n").unwrap();
    let out = run_lmp(&dir, &["-partition", "2x1", "-in", "in.e"]);
    assert_eq!(out.code, 1);
    let s = error_screen(&dir);
    assert!(s.contains(&"ERROR: Numeric index 3 is out of bounds (1-2)".to_string()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// More partitions than lmp-rs runs as threads: one ERROR line before anything starts (once,
/// every thread that could not start printed a note to stderr and no ERROR appeared).
#[test]
fn too_many_partitions() {
    let dir = scratch("partition-many");
    std::fs::write(dir.join("in.p"), "print hi\n").unwrap();
    let out = run_lmp(&dir, &["-partition", "100000x1", "-in", "in.p"]);
    assert_eq!(out.code, 1);
    assert!(
        out.stdout.starts_with(
            "ERROR: lmp-rs runs at most 1024 partitions (one thread each), -partition asks for 100000"
        ),
        "{}",
        out.stdout
    );
    assert!(!dir.join("log.lammps").exists());
}
