//! The golden LAMMPS scripts of `shared/golden/formats`, run by lmp-rs; the log (and the
//! screen, where the golden set has it) compared line by line with LAMMPS's, with only the
//! timing-dependent fields masked (see `common::mask`).
//!
//! A script that needs something lmp-rs lacks stops with an error saying so; for those the
//! comparison covers every line printed before that error, and the test notes the gap. Any
//! other difference fails.
mod common;
use common::*;

struct Case {
    dir: &'static str,
    name: &'static str,
    args: &'static [&'static str],
    /// Golden file with the screen output (`screen.NAME` at top level, `out.NAME` below).
    screen: Option<&'static str>,
}

const CASES: &[Case] = &[
    Case {
        dir: ".",
        name: "thermo",
        args: &[],
        screen: Some("screen.thermo"),
    },
    Case {
        dir: ".",
        name: "dump_basic",
        args: &[],
        screen: Some("screen.dump_basic"),
    },
    Case {
        dir: ".",
        name: "dump_modify",
        args: &[],
        screen: Some("screen.dump_modify"),
    },
    Case {
        dir: ".",
        name: "read_data",
        args: &[],
        screen: Some("screen.read_data"),
    },
    Case {
        dir: ".",
        name: "read_dump",
        args: &[],
        screen: Some("screen.read_dump"),
    },
    Case {
        dir: ".",
        name: "triclinic",
        args: &[],
        screen: Some("screen.triclinic"),
    },
    Case {
        dir: "parse",
        name: "quoting",
        args: &[],
        screen: Some("out.quoting"),
    },
    Case {
        dir: "parse",
        name: "quoting2",
        args: &[],
        screen: Some("out.quoting2"),
    },
    Case {
        dir: "parse",
        name: "substitution",
        args: &[],
        screen: Some("out.substitution"),
    },
    Case {
        dir: "parse",
        name: "control",
        args: &["-var", "T", "500"],
        screen: Some("out.control"),
    },
    Case {
        dir: "formulas",
        name: "formulas",
        args: &[],
        screen: Some("out.formulas"),
    },
    Case {
        dir: "create",
        name: "create",
        args: &[],
        screen: Some("out.create"),
    },
    Case {
        dir: "create",
        name: "lattice",
        args: &[],
        screen: Some("out.lattice"),
    },
    Case {
        dir: "runopts",
        name: "runopts",
        args: &[],
        screen: Some("out.runopts"),
    },
    Case {
        dir: "syntax",
        name: "syntax",
        args: &[],
        screen: Some("out.syntax"),
    },
    Case {
        dir: "workflow",
        name: "workflow",
        args: &[],
        screen: Some("out.workflow"),
    },
    Case {
        dir: "growth",
        name: "grow_big_skin",
        args: &[],
        screen: Some("out.grow_big_skin"),
    },
    Case {
        dir: "growth",
        name: "grow_one_run",
        args: &[],
        screen: Some("out.grow_one_run"),
    },
    Case {
        dir: "growth",
        name: "grow_split_runs",
        args: &[],
        screen: Some("out.grow_split_runs"),
    },
    Case {
        dir: "adapt",
        name: "adapt",
        args: &[],
        screen: Some("out.adapt"),
    },
    Case {
        dir: "adapt",
        name: "adapt2",
        args: &[],
        screen: Some("out.adapt2"),
    },
];

/// Differences we know of, owned elsewhere, each pinned to the exact golden line and the exact
/// line lmp-rs prints today (so any change, the fix included, is noticed).
const KNOWN: &[(&str, &str, &str, &str)] = &[];

/// Known divergences owned elsewhere after which a golden run cannot be compared further:
/// (case, golden line, the exact line lmp-rs prints there today, why). Everything before that
/// line must agree; the pin is noticed as soon as either line changes.
const KNOWN_STOP: &[(&str, &str, &str, &str)] = &[];

/// The first differing line pair of `a` (ours) and `b` (golden) is a pinned KNOWN_STOP.
fn known_stop(case: &str, a: &[String], b: &[String]) -> Option<&'static str> {
    let k = (0..a.len().max(b.len())).find(|&k| a.get(k) != b.get(k))?;
    KNOWN_STOP
        .iter()
        .find(|(c, want, got, _)| {
            *c == case
                && b.get(k).map(String::as_str) == Some(*want)
                && a.get(k).map(String::as_str) == Some(*got)
        })
        .map(|x| x.3)
}

/// Drop the pinned known-difference line pairs of `case` from both sides.
fn drop_known(case: &str, a: &mut Vec<String>, b: &mut Vec<String>) -> Vec<String> {
    let mut notes = vec![];
    for (c, want, got, why) in KNOWN {
        if *c != case {
            continue;
        }
        if let Some(k) = b.iter().position(|l| l == want) {
            assert!(
                a.get(k).map(String::as_str) != Some(*want),
                "{}: known difference is fixed; remove it from KNOWN",
                case
            );
            if a.get(k).map(String::as_str) == Some(*got) {
                a.remove(k);
                b.remove(k);
                notes.push(why.to_string());
            }
        }
    }
    notes
}

enum Verdict {
    Same,
    /// Equal up to an error of ours that names a missing feature.
    Gap(String),
    Differ(String),
}

/// Compare our masked text with the golden one.
fn judge(case: &str, ours: &str, want: &str) -> Verdict {
    let mut a = mask(ours, false);
    let mut b = mask(want, true);
    for n in drop_known(case, &mut a, &mut b) {
        eprintln!("note: {}: known difference: {}", case, n);
    }
    if let Some(why) = known_stop(case, &a, &b) {
        return Verdict::Gap(format!("known divergence: {}", why));
    }
    match first_difference(&a, &b) {
        None => Verdict::Same,
        Some(d) => {
            // our run stopped on a missing feature: everything before must agree
            if let Some(k) = a.iter().position(|l| l.starts_with("ERROR")) {
                if is_unimplemented(&a[k]) && !b.get(k).is_some_and(|l| *l == a[k]) {
                    return match first_difference(&a[..k], &b[..k.min(b.len())]) {
                        None => Verdict::Gap(a[k].clone()),
                        Some(d) => Verdict::Differ(d),
                    };
                }
            }
            Verdict::Differ(d)
        }
    }
}

#[test]
fn golden_logs_and_screens() {
    let mut failures = vec![];
    let mut full = vec![];
    for c in CASES {
        let src = golden(c.dir);
        let dir = scratch(&format!("log-{}-{}", c.dir.replace('.', "top"), c.name));
        copy_files(&src, &dir);
        let log = format!("log.{}", c.name);
        let _ = std::fs::remove_file(dir.join(&log));
        let input = format!("in.{}", c.name);
        let mut args = vec!["-in", input.as_str(), "-log", log.as_str()];
        args.extend_from_slice(c.args);
        let r = run_lmp(&dir, &args);
        assert!(
            !r.stderr.contains("panicked at") && r.code != 101,
            "{}: lmp-rs panicked:\n{}",
            c.name,
            r.stderr
        );
        let ours_log = std::fs::read_to_string(dir.join(&log)).unwrap_or_default();
        let want_log = std::fs::read_to_string(src.join(&log)).unwrap();
        let mut texts = vec![("log", ours_log, want_log)];
        if let Some(s) = c.screen {
            let want = std::fs::read_to_string(src.join(s)).unwrap();
            texts.push(("screen", format!("{}{}", r.stdout, r.stderr), want));
        }
        let mut all_same = true;
        for (what, ours, want) in texts {
            match judge(c.name, &ours, &want) {
                Verdict::Same => {}
                Verdict::Gap(e) => {
                    all_same = false;
                    eprintln!(
                        "note: {}/{} {}: agrees up to a missing feature: {}",
                        c.dir, c.name, what, e
                    );
                }
                Verdict::Differ(d) => {
                    all_same = false;
                    failures.push(format!("{}/{} {}: {}", c.dir, c.name, what, d));
                }
            }
        }
        if all_same {
            full.push(format!("{}/{}", c.dir, c.name));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    eprintln!("golden scripts that agree completely: {}", full.join(" "));
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // the ones that run completely today must keep doing so
    for must in [
        "./thermo",
        "parse/substitution",
        "parse/control",
        "create/lattice",
        "runopts/runopts",
        "./triclinic",
    ] {
        assert!(full.iter().any(|f| f == must), "{} no longer agrees", must);
    }
}

/// The files `runopts/in.runopts` writes (fix print, fix ave/time, fix ave/chunk) equal
/// LAMMPS's byte for byte: they follow delete_atoms overlap, the velocity commands, the wall
/// and gravity through every run option.
#[test]
fn runopts_files_are_lammps_byte_for_byte() {
    let src = golden("runopts");
    let dir = scratch("runopts-files");
    copy_files(&src, &dir);
    for f in ["fixprint.txt", "avetime.txt", "avechunk.txt"] {
        let _ = std::fs::remove_file(dir.join(f));
    }
    let r = run_lmp(&dir, &["-in", "in.runopts", "-log", "log.ours"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    for f in ["fixprint.txt", "avetime.txt", "avechunk.txt"] {
        let ours = std::fs::read_to_string(dir.join(f)).unwrap_or_default();
        let want = std::fs::read_to_string(src.join(f)).unwrap();
        assert!(
            ours == want,
            "{}:\n--- ours\n{}\n--- LAMMPS\n{}",
            f,
            ours,
            want
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn masking_is_narrow() {
    // a changed value outside the masked fields is still a difference
    let want = "Loop time of 0.1 on 1 procs for 10 steps with 3 atoms\n";
    let ours = "Loop time of 0.2 on 1 procs for 10 steps with 4 atoms\n";
    assert!(first_difference(&mask(ours, false), &mask(want, true)).is_some());
    let want =
        "   Step          CPU           Temp     \n         0   0              1.5          \n";
    let ours =
        "   Step          CPU           Temp     \n         0   0.0001         1.5          \n";
    assert!(first_difference(&mask(ours, false), &mask(want, true)).is_none());
    let ours =
        "   Step          CPU           Temp     \n         0   0.0001         1.6          \n";
    assert!(first_difference(&mask(ours, false), &mask(want, true)).is_some());
    // the engine line is dropped on lmp-rs's side only
    let want = "lmp-rs engine: exact (requested)\nx\n";
    assert!(first_difference(&mask("x\n", false), &mask(want, true)).is_some());
    assert!(first_difference(&mask(want, false), &mask("x\n", true)).is_none());
    let want = "WARNING: x y (src/src/a.cpp:12)\n";
    let ours = "WARNING: x z (src/b.rs:3)\n";
    assert!(first_difference(&mask(ours, false), &mask(want, true)).is_some());
}

/// Our own scripts `inputs/logs/*.in` (first line `# args: FLAGS`), whose LAMMPS outputs are
/// kept in `reference/logs/CASE/` (every log file the run writes and `screen.CASE`). Regenerate
/// with `OMP_NUM_THREADS=1 lmp -in CASE.in -log log.CASE FLAGS > screen.CASE 2>&1` in a scratch
/// folder holding only CASE.in, using LAMMPS 22 Jul 2025 (see reference/logs/README.md).
#[test]
fn own_scripts_against_lammps() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut cases: Vec<String> = std::fs::read_dir(root.join("inputs/logs"))
        .unwrap()
        .filter_map(|e| {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            n.strip_suffix(".in").map(str::to_string)
        })
        .collect();
    cases.sort();
    assert!(cases.len() >= 4);
    let mut failures = vec![];
    for case in &cases {
        let script_name = format!("{}.in", case);
        let script = std::fs::read_to_string(root.join("inputs/logs").join(&script_name)).unwrap();
        let flags: Vec<String> = script
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# args:"))
            .unwrap_or("")
            .split_whitespace()
            .map(str::to_string)
            .collect();
        let dir = scratch(&format!("own-{}", case));
        std::fs::write(dir.join(&script_name), &script).unwrap();
        let log = format!("log.{}", case);
        let mut args = vec!["-in", script_name.as_str(), "-log", log.as_str()];
        args.extend(flags.iter().map(String::as_str));
        let r = run_lmp(&dir, &args);
        let refdir = root.join("reference/logs").join(case);
        for e in std::fs::read_dir(&refdir).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let want = std::fs::read_to_string(&p).unwrap();
            let ours = if name.starts_with("screen.") {
                format!("{}{}", r.stdout, r.stderr)
            } else {
                std::fs::read_to_string(dir.join(&name)).unwrap_or_default()
            };
            if let Some(d) = first_difference(&mask(&ours, false), &mask(&want, true)) {
                failures.push(format!("{}/{}: {}", case, name, d));
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

fn write(dir: &std::path::Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

const BOX: &str = "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\n\
                   create_box 1 box\ncreate_atoms 1 single 0.5 0.5 0.5 units box\n";

/// `-help` lists every style of every kind, each listed style is known to its command, and
/// every command of the registries is listed.
#[test]
fn help_lists_the_styles() {
    let dir = scratch("help");
    let r = run_lmp(&dir, &["-help"]);
    assert_eq!(r.code, 0);
    let section = |title: &str| -> Vec<String> {
        let start = r.stdout.find(&format!("* {}:", title)).unwrap_or_else(|| {
            panic!("no section {}", title);
        });
        r.stdout[start..]
            .lines()
            .skip(2)
            .take_while(|l| !l.is_empty())
            .flat_map(|l| l.split_whitespace().map(str::to_string).collect::<Vec<_>>())
            .collect()
    };
    for f in lmp_rs::modify::fix::FIX_STYLES {
        assert!(
            section("Fix styles").contains(&f.name.to_string()),
            "{}",
            f.name
        );
    }
    for c in lmp_rs::commands::COMMANDS {
        assert!(
            section("Command styles").contains(&c.name.to_string()),
            "{}",
            c.name
        );
    }
    // each style of the lists that are not registries is accepted by its command: the command
    // may complain about its arguments, never about the style
    let kinds = [
        ("Pair styles", "pair_style {}\n"),
        ("Compute styles", "compute c all {}\n"),
        ("Region styles", "region r {} 0 1 0 1 0 1 units box\n"),
        ("Dump styles", "dump d all {} 1 dump.x\n"),
        ("Fix styles", "fix f all {}\n"),
    ];
    for (title, cmd) in kinds {
        for style in section(title) {
            write(
                &dir,
                "in.s",
                &format!("{}{}", BOX, cmd.replace("{}", &style)),
            );
            let r = run_lmp(&dir, &["-in", "in.s", "-log", "none"]);
            let err = r
                .stdout
                .lines()
                .find(|l| l.starts_with("ERROR"))
                .unwrap_or("");
            // (a style whose arguments the fixed text does not fill reads a keyword where
            // LAMMPS does: "Unknown region command argument")
            assert!(
                !err.contains("Unrecognized")
                    && !(err.contains("Unknown") && !err.contains("command argument")),
                "{} {}: {}",
                title,
                style,
                err
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `-screen none`, `-log none`, the default `log.lammps`, `-nonbuf`, input from stdin, a missing
/// input file and an unknown flag, as LAMMPS handles them.
#[test]
fn command_line_flags() {
    let dir = scratch("flags");
    write(&dir, "in.a", "print hello\n");
    // default log file, banner first, wall time last
    let r = run_lmp(&dir, &["-in", "in.a"]);
    assert_eq!(r.code, 0);
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    assert!(log.starts_with("LAMMPS (22 Jul 2025 - Update 4)"));
    assert!(log.contains("\nprint hello\nhello\n"));
    assert!(log
        .trim_end()
        .lines()
        .last()
        .unwrap()
        .starts_with("Total wall time: "));
    assert!(
        !r.stdout.contains("print hello"),
        "echo goes to the log only"
    );
    // -screen none: nothing on stdout, the log complete
    std::fs::remove_file(dir.join("log.lammps")).unwrap();
    let r = run_lmp(&dir, &["-in", "in.a", "-screen", "none", "-nonbuf"]);
    assert_eq!((r.code, r.stdout.as_str()), (0, ""));
    assert!(std::fs::read_to_string(dir.join("log.lammps"))
        .unwrap()
        .contains("hello"));
    // -log none: no log file
    std::fs::remove_file(dir.join("log.lammps")).unwrap();
    let r = run_lmp(&dir, &["-in", "in.a", "-log", "none", "-echo", "screen"]);
    assert!(r.stdout.contains("print hello\nhello\n"));
    assert!(!dir.join("log.lammps").exists());
    // script on standard input
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-log", "none"])
        .current_dir(&dir)
        .stdin(std::fs::File::open(dir.join("in.a")).unwrap())
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("\nhello\n"));
    // a missing input file: reported before the banner, error->one style, MPI abort line
    let r = run_lmp(&dir, &["-in", "nofile.in", "-log", "none"]);
    assert_eq!(r.code, 1);
    assert_eq!(
        r.stdout.lines().next().unwrap().split(" (").next().unwrap(),
        "ERROR on proc 0: Cannot open input script nofile.in: No such file or directory"
    );
    assert!(r
        .stderr
        .starts_with("Abort(1) on node 0 (rank 0 in comm 0)"));
    // an unknown flag
    let r = run_lmp(&dir, &["-bogus"]);
    assert_eq!(r.code, 1);
    assert!(r
        .stdout
        .starts_with("ERROR: Invalid command-line argument: -bogus ("));
    // an error: the log holds the report too, and no wall time
    write(&dir, "in.b", &format!("{}foo 1\n", BOX));
    let r = run_lmp(&dir, &["-in", "in.b", "-log", "log.b"]);
    assert_eq!(r.code, 1);
    let log = std::fs::read_to_string(dir.join("log.b")).unwrap();
    assert!(log.contains("ERROR: Unknown command: foo 1 ("));
    assert!(log.ends_with("Last input line: foo 1\n"));
    assert!(!log.contains("Total wall time"));
    let _ = std::fs::remove_dir_all(&dir);
}
