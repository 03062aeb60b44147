//! `-suffix`/`-sf`, `-package`/`-pk`, `-kokkos`/`-k` on the command line (issue 12): lmp-rs is
//! a LAMMPS without the GPU, INTEL, KOKKOS and OPENMP packages and gives LAMMPS's errors for
//! them (the texts below are those of LAMMPS 22 Jul 2025, checked against the venv's `lmp`;
//! that one has OPENMP, so it accepts `-sf omp` and `-pk omp N`). The `suffix` and `package`
//! commands are in the bad-input corpus (`inputs/bad/package_*.in`, `suffix_*.in`). And the run
//! summary reports the threads the contact loop really used.
mod common;
use common::*;

fn first_error(r: &RunOut) -> String {
    r.stdout
        .lines()
        .find(|l| l.starts_with("ERROR"))
        .map(|l| mask(l, false).join(""))
        .unwrap_or_default()
}

#[test]
fn missing_packages_are_errors() {
    let dir = scratch("accel");
    std::fs::write(dir.join("in.hi"), "print hi\n").unwrap();
    for (args, want, last) in [
        (
            &["-sf", "gpu"][..],
            "Using suffix gpu without GPU package installed",
            None,
        ),
        (
            &["-sf", "intel"][..],
            "Using suffix intel without INTEL package installed",
            None,
        ),
        (
            &["-sf", "kk"][..],
            "Using suffix kk without KOKKOS package enabled",
            None,
        ),
        (
            &["-suffix", "omp"][..],
            "Using suffix omp without OPENMP package installed",
            None,
        ),
        (
            &["-sf", "hybrid", "opt", "gpu"][..],
            "Package gpu command without GPU package installed",
            Some("package gpu 0"),
        ),
        (
            &["-pk", "gpu", "1"][..],
            "Package gpu command without GPU package installed",
            Some("package gpu 1"),
        ),
        (
            &["-package", "omp", "4"][..],
            "Package omp command without OPENMP package installed",
            Some("package omp 4"),
        ),
        (
            &["-pk", "kokkos", "neigh", "half"][..],
            "Package kokkos command without KOKKOS package enabled",
            Some("package kokkos neigh half"),
        ),
        (
            &["-pk", "foo"][..],
            "Unknown package keyword: foo",
            Some("package foo"),
        ),
        (
            &["-k", "on"][..],
            "Cannot use -kokkos on without KOKKOS installed",
            None,
        ),
        (
            &["-k", "on", "t", "4"][..],
            "Cannot use -kokkos on without KOKKOS installed",
            None,
        ),
        (&["-k", "maybe"][..], "Invalid command-line argument", None),
    ] {
        let mut a = vec!["-in", "in.hi", "-log", "none", "-nocite"];
        a.extend_from_slice(args);
        let r = run_lmp(&dir, &a);
        assert_eq!(r.code, 1, "{:?}: {}", args, r.stdout);
        assert_eq!(
            first_error(&r),
            format!("ERROR: {} (LOCATION)", want),
            "{:?}",
            args
        );
        assert!(!r.stdout.contains("\nhi\n"), "{:?}: the script ran", args);
        match last {
            Some(l) => assert!(
                r.stdout.contains(&format!("Last input line: {}\n", l)),
                "{:?}: {}",
                args,
                r.stdout
            ),
            None => assert!(!r.stdout.contains("Last input line"), "{:?}", args),
        }
    }
    // accepted, as LAMMPS: suffixes without a package check, -k off
    for args in [&["-sf", "opt"][..], &["-sf", "foo"][..], &["-k", "off"][..]] {
        let mut a = vec!["-in", "in.hi", "-log", "none", "-nocite"];
        a.extend_from_slice(args);
        let r = run_lmp(&dir, &a);
        assert_eq!(r.code, 0, "{:?}: {}", args, r.stdout);
        assert!(r.stdout.contains("\nhi\n"), "{:?}", args);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `N MPI tasks x M OpenMP threads` and `Loop time of T on N*M procs`: one task per world,
/// and the threads the contact loop used (rayon's, only above `LMP_RS_PARALLEL_MIN_PAIRS`
/// pairs): 1 for a small system by default (the golden logs' `1 x 1`), 2 when forced onto 2.
#[test]
fn run_summary_reports_threads_used() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = scratch("accel-threads");
    std::fs::copy(
        root.join("inputs/validation/neigh_bin_newton_on.in"),
        dir.join("case.in"),
    )
    .unwrap();
    let run = |threads: &str, min_pairs: &str| -> String {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
            .args(["-in", "case.in", "-log", "none", "-nocite"])
            .env("RAYON_NUM_THREADS", threads)
            .env("LMP_RS_PARALLEL_MIN_PAIRS", min_pairs)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let summary = |s: &str| -> (Vec<String>, Vec<String>) {
        let loops = s
            .lines()
            .filter_map(|l| l.strip_prefix("Loop time of "))
            .map(|l| l.split_once(" on ").unwrap().1.to_string())
            .collect();
        let cpu = s
            .lines()
            .filter_map(|l| l.split_once("% CPU use with ").map(|p| p.1.to_string()))
            .collect();
        (loops, cpu)
    };
    let (l1, c1) = summary(&run("2", "100000000"));
    assert!(!c1.is_empty());
    assert!(
        c1.iter().all(|c| c == "1 MPI tasks x 1 OpenMP threads"),
        "{:?}",
        c1
    );
    assert!(l1.iter().all(|l| l.starts_with("1 procs for ")), "{:?}", l1);
    let (l2, c2) = summary(&run("2", "1"));
    assert!(!c2.is_empty() && c2.len() == l2.len());
    assert!(
        c2.iter().all(|c| c == "1 MPI tasks x 2 OpenMP threads"),
        "{:?}",
        c2
    );
    assert!(l2.iter().all(|l| l.starts_with("2 procs for ")), "{:?}", l2);
    let (_, c3) = summary(&run("1", "1"));
    assert!(!c3.is_empty());
    assert!(
        c3.iter().all(|c| c == "1 MPI tasks x 1 OpenMP threads"),
        "{:?}",
        c3
    );
    let _ = std::fs::remove_dir_all(&dir);
}
