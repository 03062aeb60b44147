//! The golden parameter sweep over two partitions (`golden/formats/partition/`, made with
//! `mpiexec -np 2 lmp -partition 2x1 -in in.sweep`), shared by the threaded partitions
//! (`tests/partition.rs`) and the MPI build (`tests/mpi.rs`).
//!
//! Which partition gets which value from `next` depends on timing, in LAMMPS too. lmp-rs
//! waits the same random delays before each `next` as LAMMPS (RanMars seeded by rank and
//! index), which for this script's near-instant cases leave 250 ms or more between competing
//! `next`s, so the golden assignment comes out. The parts that do not depend on it are always
//! compared; the whole of every file when the assignment is the golden one.
use super::*;
use std::collections::BTreeMap;
use std::path::Path;

const FILES: &[&str] = &[
    "log.lammps",
    "log.lammps.0",
    "log.lammps.1",
    "screen.0",
    "screen.1",
    "log.run1",
    "log.run2",
    "log.run3",
    "log.run4",
    "log.run5",
    "tmp.lammps.variable",
];

pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("read {}: {}", p.display(), e))
}

/// Which partition ran each case (run number -> partition), from a universe screen: the first
/// cases are partition p's own (run p+1), the others come from the `Increment` lines.
pub fn assignment(stdout: &str, nworlds: usize, nruns: usize) -> BTreeMap<usize, usize> {
    let mut a: BTreeMap<usize, usize> = (0..nworlds).map(|p| (p + 1, p)).collect();
    for l in stdout.lines() {
        if let Some(rest) = l.strip_prefix("Increment via next: value ") {
            let (v, p) = rest.split_once(" on partition ").expect("increment line");
            let (v, p): (usize, usize) = (v.parse().unwrap(), p.parse().unwrap());
            assert!(a.insert(v, p).is_none(), "value {} handed out twice", v);
        }
    }
    a.retain(|&v, _| v <= nruns);
    a
}

pub fn compare(ours: &str, want: &str, what: &str) {
    let (o, w) = (mask(ours, false), mask(want, true));
    if let Some(d) = first_difference(&o, &w) {
        panic!("{} differs from LAMMPS's at {}", what, d);
    }
}

/// Run the golden sweep once (`launch` runs lmp-rs with these arguments in that folder:
/// threads, or `mpiexec -np 2`); check what is deterministic; return whether the assignment
/// was the golden one, and if so compare every file.
pub fn sweep_once(tag: &str, launch: &dyn Fn(&Path, &[&str]) -> RunOut) -> bool {
    let g = golden("partition");
    let dir = scratch(tag);
    std::fs::copy(g.join("in.sweep"), dir.join("in.sweep")).unwrap();
    let out = launch(&dir, &["-partition", "2x1", "-in", "in.sweep"]);
    assert_eq!(
        out.code, 0,
        "stdout:\n{}\nstderr:\n{}",
        out.stdout, out.stderr
    );
    assert!(out.stderr.is_empty(), "stderr: {}", out.stderr);
    // the set of runs done, and the counter: 2 starting values + 5 nexts
    for n in 1..=5 {
        assert!(
            dir.join(format!("log.run{}", n)).exists(),
            "log.run{} missing",
            n
        );
    }
    assert!(!dir.join("log.run6").exists());
    assert!(!dir.join("tmp.lammps.variable.lock").exists());
    assert_eq!(read(&dir.join("tmp.lammps.variable")), "7\n");
    let ours = assignment(&out.stdout, 2, 5);
    assert_eq!(ours.len(), 5, "every case ran once: {:?}", ours);
    let values: Vec<usize> = out
        .stdout
        .lines()
        .filter_map(|l| l.strip_prefix("Increment via next: value "))
        .map(|r| r.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(
        values,
        vec![3, 4, 5, 6, 7],
        "counter order on the universe screen"
    );
    // headers of the universe and of each partition
    let want_stdout = read(&g.join("stdout.txt"));
    for (ours_text, want) in [
        (out.stdout.clone(), want_stdout.clone()),
        (read(&dir.join("log.lammps")), read(&g.join("log.lammps"))),
    ] {
        compare(
            &ours_text.lines().take(2).collect::<Vec<_>>().join("\n"),
            &want.lines().take(2).collect::<Vec<_>>().join("\n"),
            "universe header",
        );
    }
    for p in 0..2 {
        for f in [format!("screen.{}", p), format!("log.lammps.{}", p)] {
            let o: Vec<String> = mask(&read(&dir.join(&f)), false);
            assert_eq!(o[1], format!("Processor partition = {}", p), "{}", f);
            assert_eq!(o[0], "LAMMPS (22 Jul 2025 - Update 4)", "{}", f);
        }
    }
    // each case's log starts with the same 5 lines whoever ran it
    for n in 1..=5 {
        let f = format!("log.run{}", n);
        let o = mask(&read(&dir.join(&f)), false);
        let w = mask(&read(&g.join(&f)), true);
        assert_eq!(o[..4], w[..4], "{}", f);
    }
    if ours != assignment(&want_stdout, 2, 5) {
        eprintln!("assignment {:?} is not LAMMPS's; retrying", ours);
        return false;
    }
    compare(&out.stdout, &want_stdout, "universe screen (stdout)");
    for f in FILES {
        compare(&read(&dir.join(f)), &read(&g.join(f)), f);
    }
    let _ = std::fs::remove_dir_all(&dir);
    true
}
