//! lmp-rs write_restart -> lmp-rs read_restart round trip (inputs/restart): continuing from
//! the restart file gives the same dump, bit for bit, as continuing in the writing process;
//! a restart written after reading one carries the same atoms and history forward.
mod common;
use std::path::{Path, PathBuf};

fn case() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("inputs/restart")
}

fn run(dir: &Path, script: &str, vars: &[(&str, &str)]) -> String {
    let mut args = vec!["-in", script, "-log", "log.lammps"];
    for (k, v) in vars {
        args.extend_from_slice(&["-var", k, v]);
    }
    let r = common::run_lmp(dir, &args);
    assert_eq!(
        r.code, 0,
        "{} {:?} failed:\n{}{}",
        script, vars, r.stdout, r.stderr
    );
    r.stdout
}

#[test]
fn continuing_from_own_restart_is_bitwise_the_same() {
    let d = common::scratch("restart-roundtrip");
    common::copy_files(&case(), &d);
    run(&d, "in.restart_gen", &[("tag", "g"), ("ncont", "200")]);
    let out = run(
        &d,
        "in.restart_cont",
        &[
            ("src", "g"),
            ("repair", "1"),
            ("ncont", "200"),
            ("tag", "c"),
        ],
    );
    for line in [
        "Reading restart file ...",
        "  restart file = 22 Jul 2025, LAMMPS = 22 Jul 2025",
        "  restoring atom style sphere from restart",
        "  orthogonal box = (0 0 0) to (0.00594 0.00594 0.01)",
        "  1 by 1 by 1 MPI processor grid",
        "  restoring pair style granular from restart",
        "  144 atoms",
        "Resetting peratom fix info from restart file:",
        "  fix style: wall/gran, fix ID: wall",
        "  fix style: NEIGH_HISTORY, fix ID: NEIGH_HISTORY_GRANULAR",
        "All restart file global fix info was re-assigned",
        "All restart file peratom fix info was re-assigned",
    ] {
        assert!(
            out.lines().any(|l| l == line),
            "missing {:?} in\n{}",
            line,
            out
        );
    }
    let g = std::fs::read_to_string(d.join("dump.g")).unwrap();
    let c = std::fs::read_to_string(d.join("dump.c")).unwrap();
    assert_eq!(g.matches("ITEM: TIMESTEP").count(), 5);
    assert!(
        g == c,
        "continuation from the restart file differs from the in-process run"
    );

    // the restart written at the end of the continuation reads back and runs on identically
    run(
        &d,
        "in.restart_cont",
        &[
            ("src", "c"),
            ("repair", "1"),
            ("ncont", "100"),
            ("tag", "c2"),
        ],
    );
    run(
        &d,
        "in.restart_cont",
        &[
            ("src", "c"),
            ("repair", "1"),
            ("ncont", "100"),
            ("tag", "c3"),
        ],
    );
    let c2 = std::fs::read(d.join("restart.c2")).unwrap();
    let c3 = std::fs::read(d.join("restart.c3")).unwrap();
    assert!(c2 == c3, "restart files of identical continuations differ");
}

#[test]
fn unused_fix_info_is_reported_and_periodic_restarts_are_written() {
    let d = common::scratch("restart-unused");
    common::copy_files(&case(), &d);
    run(&d, "in.restart_gen", &[("tag", "g"), ("nrun", "20")]);
    std::fs::write(
        d.join("in.partial"),
        "read_restart restart.g\nfix nve all nve/sphere\nrestart 5 r.*.bin\nrun 12\nrestart 0\nrun 5\n",
    )
    .unwrap();
    let out = run(&d, "in.partial", &[]);
    assert!(
        out.contains("Unused restart file peratom fix info:\n  fix style: wall/gran, fix ID: wall")
    );
    for s in [25, 30] {
        let f = d.join(format!("r.{}.bin", s));
        let b = std::fs::read(&f).unwrap_or_else(|_| panic!("{} not written", f.display()));
        assert!(b.starts_with(b"LammpS RestartT\0") && b.ends_with(b"LammpS RestartT\0"));
    }
    assert!(!d.join("r.35.bin").exists());
    // a periodic restart file is a valid restart file
    std::fs::write(d.join("in.again"), "read_restart r.*.bin\nrun 0\n").unwrap();
    let out = run(&d, "in.again", &[]);
    assert!(out.contains("  144 atoms"));
}
