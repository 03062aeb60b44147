//! `lmp-rs --version` and the first lines of `-h` (LAMMPS's banner line, then lmp-rs's
//! version); commands lmp-rs only refuses (`python`, `shell`) are not listed.
use std::process::Command;

fn run(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(args)
        .output()
        .expect("lmp-rs runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
    )
}

#[test]
fn version_and_help_banner() {
    let v = env!("CARGO_PKG_VERSION");
    for flag in ["--version", "-version"] {
        let (code, out) = run(&[flag]);
        assert_eq!(code, 0);
        assert_eq!(
            out,
            format!(
                "lmp-rs {} (LAMMPS 22 Jul 2025 - Update 4, granular subset)\n",
                v
            )
        );
    }
    let (code, out) = run(&["-h"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[1],
        "Large-scale Atomic/Molecular Massively Parallel Simulator - 22 Jul 2025 - Update 4"
    );
    assert!(lines[2].starts_with(&format!("lmp-rs {}: ", v)));
    assert!(out.contains("-version                    : lmp-rs: print the version"));
    let cmds = &out[out.find("* Command styles:").unwrap()..];
    let words: Vec<&str> = cmds.split_whitespace().collect();
    assert!(words.contains(&"include") && words.contains(&"run"));
    assert!(!words.contains(&"python") && !words.contains(&"shell"));
    assert_eq!(lmp_rs::session::VERSION, v);
}
