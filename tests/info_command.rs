//! The `info` command against LAMMPS 22 Jul 2025: `tests/data/info.expected` is the real
//! LAMMPS's screen from `Info-Info...` on for `tests/data/info.in` (`lmp -in info.in
//! -screen S`), with the `Printed on` lines, the total wall time and the source locations of
//! warnings removed. The script avoids what `info` shows differently in lmp-rs (equal-style
//! variables' last values, pair granular's internal fix; see `src/commands/info.rs`).
mod common;
use std::path::PathBuf;

#[test]
fn info_matches_lammps() {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let dir = common::scratch("info_command");
    std::fs::copy(data.join("info.in"), dir.join("info.in")).unwrap();
    let r = common::run_lmp(&dir, &["-in", "info.in", "-log", "log.lammps"]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let start = r.stdout.find("\nInfo-Info").expect("info output") + 1;
    let got: Vec<String> = r.stdout[start..]
        .lines()
        .filter(|l| !l.starts_with("Printed on") && !l.starts_with("Total wall"))
        .map(|l| match l.find(" (src/") {
            Some(k) if l.starts_with("WARNING") => l[..k].to_string(),
            _ => l.to_string(),
        })
        .collect();
    let want: Vec<String> = std::fs::read_to_string(data.join("info.expected"))
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(got, want);
    // `out log`: the group listing goes to the log file only
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    assert!(log.contains("Group[ 2]:     up               (dynamic)"));
    assert_eq!(r.stdout.matches("Group information:").count(), 1);
}
