//! Issue 2: errors name the script file and line of the command being executed, and mistyped
//! commands, styles and keywords get a `Did you mean` line after LAMMPS's report (whose first
//! line stays LAMMPS's text, up to the location).
mod common;
use common::*;

const BOX: &str = "atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n";

fn first_error(out: &str) -> String {
    out.lines()
        .find(|l| l.starts_with("ERROR"))
        .unwrap_or("")
        .to_string()
}

/// Run `script` as `in.t` (with `extra` files) and return (exit code, screen).
fn run(tag: &str, script: &str, extra: &[(&str, &str)]) -> (i32, String) {
    let dir = scratch(tag);
    std::fs::write(dir.join("in.t"), script).unwrap();
    for (n, t) in extra {
        std::fs::write(dir.join(n), t).unwrap();
    }
    let r = run_lmp(&dir, &["-in", "in.t", "-log", "log.t"]);
    let log = std::fs::read_to_string(dir.join("log.t")).unwrap_or_default();
    // screen and log carry the same report
    let tail = |s: &str| -> String {
        let p = s.find("ERROR").unwrap_or(s.len());
        s[p..].to_string()
    };
    assert_eq!(tail(&r.stdout), tail(&log), "screen and log differ");
    let _ = std::fs::remove_dir_all(&dir);
    (r.code, r.stdout)
}

#[test]
fn unknown_command_names_script_line_and_suggests() {
    let (code, out) = run("loc1", "units si\n\n# c\nfixx 1 all nve/sphere\n", &[]);
    assert_eq!(code, 1);
    let lines: Vec<&str> = out.lines().collect();
    let k = lines.iter().position(|l| l.starts_with("ERROR")).unwrap();
    assert_eq!(
        &lines[k..],
        [
            "ERROR: Unknown command: fixx 1 all nve/sphere (in.t:4)",
            "Last input line: fixx 1 all nve/sphere",
            "Did you mean 'fix'?",
        ]
    );
    // far from every command: no hint
    let (_, out) = run("loc2", "units si\nxyzzyq 1\n", &[]);
    assert!(!out.contains("Did you mean"), "{}", out);
    assert_eq!(
        first_error(&out),
        "ERROR: Unknown command: xyzzyq 1 (in.t:2)"
    );
}

#[test]
fn location_of_continued_included_and_nested_commands() {
    // a command continued with `&` is named by its first line
    let (_, out) = run(
        "loc3",
        "units si\nneigh_modify every 1 &\n  chek yes\n",
        &[],
    );
    assert_eq!(
        first_error(&out),
        "ERROR: Unknown neigh_modify keyword: chek (in.t:2)"
    );
    assert!(out.ends_with("Did you mean 'check'?\n"), "{}", out);
    // an included file names itself
    let (_, out) = run(
        "loc4",
        "units si\ninclude in.inc\n",
        &[("in.inc", "# x\nregion r blok 0 1 0 1 0 1\n")],
    );
    assert_eq!(
        first_error(&out),
        "ERROR: Unrecognized region style 'blok' (in.inc:2)"
    );
    assert!(out.contains("\nDid you mean 'block'?\n"), "{}", out);
    // a command run by `if` is named by the `if`
    let (_, out) = run(
        "loc5",
        "variable a equal 1\nif \"${a} > 0\" then &\n  \"fixx 1 all nve\"\n",
        &[],
    );
    assert_eq!(
        first_error(&out),
        "ERROR: Unknown command: fixx 1 all nve (in.t:2)"
    );
    // a label that is never found: the `jump` that looked for it
    let (_, out) = run("loc6", "units si\njump SELF nowhere\nunits si\n", &[]);
    assert_eq!(
        first_error(&out),
        "ERROR: Label wasn't found in input script (in.t:2)"
    );
}

#[test]
fn styles_get_suggestions() {
    for (cmd, want) in [
        ("fix 1 all nve/sphre", "Did you mean 'nve/sphere'?"),
        ("pair_style granulr", "Did you mean 'granular'?"),
        (
            "compute c all erotate/spere",
            "Did you mean 'erotate/sphere'?",
        ),
        ("dump d all cstom 1 dump.x", "Did you mean 'custom'?"),
        ("thermo_style custom step tmp", "Did you mean 'temp'?"),
        ("atom_modify sotr 0 0.0", "Did you mean 'sort'?"),
        ("run 0 uptoo", "Did you mean 'upto'?"),
    ] {
        let (code, out) = run("sty", &format!("{}{}\n", BOX, cmd), &[]);
        assert_eq!(code, 1, "{}", cmd);
        assert!(out.contains(&format!("\n{}\n", want)), "{}:\n{}", cmd, out);
        assert!(first_error(&out).ends_with(" (in.t:4)"), "{}", out);
    }
}

#[test]
fn errors_outside_the_script_keep_a_source_location() {
    let dir = scratch("loc7");
    let r = run_lmp(&dir, &["-bogus"]);
    let e = first_error(&r.stdout);
    assert!(
        e.starts_with("ERROR: Invalid command-line argument: -bogus (src/"),
        "{}",
        e
    );
    assert!(e.contains(".rs:"), "{}", e);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A script that includes itself: LAMMPS stops at 16 open scripts with an `error->one`
/// (checked against LAMMPS 22 Jul 2025: 16 `hi` lines, then this error, then MPI's abort line).
#[test]
fn self_include_stops_at_sixteen_levels() {
    let dir = scratch("selfinc");
    std::fs::write(dir.join("in.r"), "print hi\ninclude in.r\n").unwrap();
    let r = run_lmp(&dir, &["-in", "in.r", "-log", "none"]);
    assert_eq!(r.code, 1);
    assert_eq!(r.stdout.lines().filter(|l| *l == "hi").count(), 16);
    assert_eq!(
        first_error(&r.stdout),
        "ERROR on proc 0: Too many nested levels of input scripts (in.r:2)"
    );
    assert!(!r.stdout.contains("Last input line"));
    assert!(r.stderr.starts_with("Abort(1) on node 0"));
    let _ = std::fs::remove_dir_all(&dir);
}
