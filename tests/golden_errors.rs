//! Every error case of `shared/golden/formats/errors/`: lmp-rs must print the same ERROR and
//! WARNING texts (up to the source location, which names our own source), the same
//! `Last input line:` (and `^^^^` marker) where LAMMPS prints one and none where it does not,
//! the MPI abort line on stderr for `ERROR on proc 0`, and exit with the same status. The whole
//! screen and log are compared too, with the masking of `common::mask`.
mod common;
use common::*;

/// Cases that need a feature lmp-rs lacks, with the error we print instead. The test fails as
/// soon as such a case starts to agree (remove it here then) or stops with another error.
const GAPS: &[(&str, &str)] = &[
    // read_data lives in another branch
];

/// The lines that make up the error report: ERROR/WARNING lines (location masked), their
/// explanation-link lines, `Last input line:` and a marker line.
fn report_lines(masked: &[String]) -> Vec<String> {
    let mut out = vec![];
    let mut after_last = false;
    for l in masked {
        if after_last && l.trim_start().starts_with('^') {
            out.push(l.clone());
            after_last = false;
            continue;
        }
        after_last = false;
        if l.starts_with("ERROR") || l.starts_with("WARNING") || l.starts_with("For more") {
            out.push(l.clone());
        } else if l.starts_with("Last input line:") {
            out.push(l.clone());
            after_last = true;
        } else if l.starts_with("Abort(") {
            out.push(l.clone());
        }
    }
    out
}

#[test]
fn golden_error_cases() {
    let src = golden("errors");
    let mut names: Vec<String> = std::fs::read_dir(&src)
        .unwrap()
        .filter_map(|e| {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            n.strip_prefix("in.").map(str::to_string)
        })
        .collect();
    names.sort();
    assert!(names.len() >= 20, "golden error cases missing");
    let mut failures = vec![];
    let mut gaps_seen = vec![];
    for name in &names {
        let dir = scratch(&format!("err-{}", name));
        copy_files(&src, &dir);
        let log = format!("log.{}", name);
        let _ = std::fs::remove_file(dir.join(&log));
        let input = format!("in.{}", name);
        let r = run_lmp(&dir, &["-in", &input, "-log", &log]);
        let _ = std::fs::remove_dir_all(&dir);
        if r.stderr.contains("panicked at") || r.code == 101 {
            failures.push(format!("{}: panic:\n{}", name, r.stderr));
            continue;
        }
        let want_rc: i32 = std::fs::read_to_string(src.join(format!("rc.{}", name)))
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        let want_out = std::fs::read_to_string(src.join(format!("out.{}", name))).unwrap();
        let ours = mask(&format!("{}{}", r.stdout, r.stderr), false);
        let want = mask(&want_out, true);
        let same = r.code == want_rc
            && report_lines(&ours) == report_lines(&want)
            && first_difference(&ours, &want).is_none();
        if let Some((_, gap)) = GAPS.iter().find(|(n, _)| n == name) {
            gaps_seen.push(name.clone());
            if same {
                failures.push(format!(
                    "{}: now agrees with LAMMPS; remove it from GAPS",
                    name
                ));
            } else if !ours
                .iter()
                .any(|l| l.starts_with("ERROR") && l.contains(gap))
            {
                failures.push(format!(
                    "{}: expected the documented gap '{}', got:\n{}",
                    name,
                    gap,
                    ours.join("\n")
                ));
            } else {
                eprintln!(
                    "note: {}: not reached, lmp-rs lacks a feature: {}",
                    name, gap
                );
            }
            continue;
        }
        if r.code != want_rc {
            failures.push(format!(
                "{}: exit status {} (want {})",
                name, r.code, want_rc
            ));
        }
        let (mut a, b) = (report_lines(&ours), report_lines(&want));
        // lmp-rs deliberately names the data file and line of a malformed data file after
        // LAMMPS's text (issue 6); that one documented suffix is the only allowed difference
        for l in a.iter_mut() {
            if let Some(p) = l.find(" (data file ") {
                if l.ends_with(')') {
                    l.truncate(p);
                }
            }
        }
        if a != b {
            failures.push(format!(
                "{}: error report differs\n  want: {:#?}\n  got:  {:#?}",
                name, b, a
            ));
        }
        if let Some(d) = first_difference(&ours, &want) {
            failures.push(format!("{}: screen differs at {}", name, d));
        }
    }
    assert_eq!(gaps_seen.len(), GAPS.len(), "a GAPS entry names no case");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The logs of the cases that run (the log has the same report, without the stderr line).
#[test]
fn golden_error_logs() {
    let src = golden("errors");
    for name in [
        "badarg",
        "badformula",
        "div0",
        "lostatom",
        "nolabel",
        "nopair",
        "quit3",
        "thermo_undef",
        "toolate",
        "undef",
        "unknown",
    ] {
        let dir = scratch(&format!("errlog-{}", name));
        copy_files(&src, &dir);
        let log = format!("log.{}", name);
        let _ = std::fs::remove_file(dir.join(&log));
        let input = format!("in.{}", name);
        run_lmp(&dir, &["-in", &input, "-log", &log]);
        let ours = std::fs::read_to_string(dir.join(&log)).unwrap();
        let want = std::fs::read_to_string(src.join(&log)).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        if let Some(d) = first_difference(&mask(&ours, false), &mask(&want, true)) {
            panic!("{}: log differs at {}", name, d);
        }
    }
}
