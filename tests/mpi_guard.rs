//! The build without MPI started by an MPI launcher as several ranks (issue 12) stops at once
//! with an ERROR that says to build with `--features mpi`, instead of running N copies of the
//! simulation that write the same files. Rank 0 reports; every rank ends with status 1.
#![cfg(not(feature = "mpi"))]
mod common;
use common::*;
use std::process::Command;

fn run_env(dir: &std::path::Path, env: &[(&str, &str)]) -> RunOut {
    let mut c = Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
    c.args(["-in", "in.hi", "-log", "none"]).current_dir(dir);
    for k in [
        "PMI_SIZE",
        "PMI_RANK",
        "OMPI_COMM_WORLD_SIZE",
        "OMPI_COMM_WORLD_RANK",
        "MPI_LOCALNRANKS",
        "PMIX_RANK",
        "MV2_COMM_WORLD_SIZE",
        "MV2_COMM_WORLD_RANK",
    ] {
        c.env_remove(k);
    }
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().unwrap();
    RunOut {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

const WANT: &str = "build it with `cargo build --release --features mpi`";

#[test]
fn launcher_ranks_without_mpi_stop() {
    let dir = scratch("mpi-guard");
    std::fs::write(dir.join("in.hi"), "print hi\n").unwrap();
    for env in [
        &[("PMI_SIZE", "2"), ("PMI_RANK", "0")][..],
        &[("OMPI_COMM_WORLD_SIZE", "3"), ("OMPI_COMM_WORLD_RANK", "0")][..],
        &[("MPI_LOCALNRANKS", "2")][..],
    ] {
        let r = run_env(&dir, env);
        assert_eq!(r.code, 1, "{:?}", env);
        let o = mask(&r.stdout, false);
        assert_eq!(o.len(), 1, "{:?}: {:?}", env, o);
        assert!(o[0].starts_with("ERROR: lmp-rs was started by an MPI launcher as "));
        assert!(o[0].contains(WANT), "{}", o[0]);
    }
    // ranks above 0 end quietly
    let r = run_env(&dir, &[("PMI_SIZE", "2"), ("PMI_RANK", "1")]);
    assert_eq!((r.code, r.stdout.as_str()), (1, ""));
    // one rank of a launcher is an ordinary start
    let r = run_env(&dir, &[("PMI_SIZE", "1"), ("PMI_RANK", "0")]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert!(r.stdout.contains("\nhi\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A real launcher: the venv's `mpiexec` (the `lammps[mpi]` wheel's MPICH), when there is one.
#[test]
fn real_mpiexec_without_mpi_stops() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mpiexec = root.join(".venv/bin/mpiexec");
    if !mpiexec.exists() {
        eprintln!("note: no .venv/bin/mpiexec; the launcher itself is not tried");
        return;
    }
    let dir = scratch("mpi-guard-real");
    std::fs::write(dir.join("in.hi"), "print hi\n").unwrap();
    let out = Command::new(&mpiexec)
        .args(["-np", "2", env!("CARGO_BIN_EXE_lmp-rs"), "-in", "in.hi"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_ne!(out.status.code(), Some(0));
    assert_eq!(stdout.matches(WANT).count(), 1, "{}", stdout);
    assert!(!stdout.contains("\nhi\n"), "{}", stdout);
    assert!(!dir.join("log.lammps").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
