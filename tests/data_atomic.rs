//! `atom_style atomic` data files against LAMMPS's golden `data.atomic`
//! (shared/golden/ecosystem/samples, written by make_samples.py's `atomic_data()`), byte for
//! byte: the same script written by lmp-rs, and the golden file read and written back.
use std::path::{Path, PathBuf};
use std::process::Command;

fn golden() -> PathBuf {
    lmp_rs::testutil::shared_dir().join("golden/ecosystem/samples/data.atomic")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "lmp_rs_data_atomic_{}_{}",
        std::process::id(),
        name
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(dir: &Path, script: &str) -> String {
    std::fs::write(dir.join("in.test"), script).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", "in.test", "-log", "none"])
        .current_dir(dir)
        .output()
        .expect("run lmp-rs");
    let s =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && !s.contains("ERROR"),
        "lmp-rs failed:\n{s}"
    );
    s
}

fn assert_same(got: &Path, want: &Path) {
    let g = std::fs::read_to_string(got).unwrap();
    let w = std::fs::read_to_string(want).unwrap();
    assert_eq!(g, w, "{} differs from {}", got.display(), want.display());
}

/// make_samples.py `atomic_data()`, run by lmp-rs.
#[test]
fn write_data_atomic_matches_golden() {
    let d = scratch("write");
    run(
        &d,
        "units lj
atom_style atomic
region box block 0 4 0 4 0 4
create_box 2 box
create_atoms 1 single 0.5 0.5 0.5
create_atoms 2 single 1.5 1.5 1.5
create_atoms 1 single 3.9 2.0 2.0
mass * 1.0
velocity all set 0.1 0.2 0.3
write_data data.atomic
",
    );
    assert_same(&d.join("data.atomic"), &golden());
}

/// The golden file read (default atom style, no atom_style command) and written back; the
/// masses and velocities it carries are in place (the run after it needs them).
#[test]
fn read_data_atomic_round_trip() {
    let d = scratch("read");
    std::fs::copy(golden(), d.join("data.golden")).unwrap();
    let out = run(
        &d,
        "atom_modify map array
read_data data.golden
write_data data.again
variable m equal mass[2]
variable v equal vz[3]
print \"mass2 ${m} vz3 ${v}\"
fix 1 all nve
run 0
",
    );
    assert_same(&d.join("data.again"), &golden());
    assert!(out.contains("  3 atoms\n"), "{out}");
    assert!(out.contains("  3 velocities\n"), "{out}");
    assert!(out.contains("mass2 1 vz3 0.3"), "{out}");
}
