//! Shared by the log/screen comparison tests: running the `lmp-rs` binary on a script in a
//! scratch folder, and the narrow masking of what changes from run to run in a LAMMPS log
//! (timings, memory, our source locations) so that everything else can be compared exactly.
#![allow(dead_code)]
use std::path::{Path, PathBuf};
use std::process::Command;

pub mod sweep;

/// `shared/golden/formats/REL`.
pub fn golden(rel: &str) -> PathBuf {
    lmp_rs::testutil::shared_dir()
        .join("golden/formats")
        .join(rel)
}

/// A fresh scratch folder under the target directory.
pub fn scratch(tag: &str) -> PathBuf {
    let mut p = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    p.push(format!("lmp-rs-{}-{}", tag, std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// Copy the plain files of `from` into `to` (inputs, data files, included scripts).
pub fn copy_files(from: &Path, to: &Path) {
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

pub struct RunOut {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `lmp-rs ARGS` in `dir`.
pub fn run_lmp(dir: &Path, args: &[&str]) -> RunOut {
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run lmp-rs");
    RunOut {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Lines the OpenMP build of the reference LAMMPS prints and a non-OpenMP LAMMPS (and
/// lmp-rs) does not (spec formats.md §5.1).
fn openmp_only(l: &str) -> bool {
    l == "  using 1 OpenMP thread(s) per MPI task"
        || l == "OMP_NUM_THREADS environment is not set. Defaulting to 1 thread."
}

const TIME_COLUMNS: &[&str] = &["CPU", "T/CPU", "S/CPU", "CPULeft"];

/// Strip a trailing source location `(file:line)` of an ERROR/WARNING report: LAMMPS names
/// its C++ source, lmp-rs its Rust source.
fn strip_location(l: &str) -> String {
    let reports = l.starts_with("ERROR") || l.starts_with("WARNING") || l.starts_with("For more");
    if reports && l.ends_with(')') {
        if let Some(p) = l.rfind(" (") {
            let loc = &l[p + 2..l.len() - 1];
            if let Some((file, line)) = loc.rsplit_once(':') {
                if !file.contains(' ')
                    && !line.is_empty()
                    && line.chars().all(|c| c.is_ascii_digit())
                {
                    return format!("{} (LOCATION)", &l[..p]);
                }
            }
        }
    }
    l.to_string()
}

fn replace_after(l: &str, prefix: &str, what: &str) -> Option<String> {
    l.strip_prefix(prefix)
        .map(|_| format!("{}{}", prefix, what))
}

/// Mask one log/screen text. Masked, and only these: the banner suffix, OpenMP lines (golden
/// side only), source locations of reports, `Loop time` value, `% CPU use` value, timing-table
/// numbers, memory numbers, `Performance:` numbers, `X CPU = N seconds` values of setup commands, the multi-style
/// `CPU = ... (sec)` value, the thermo CPU, T/CPU, S/CPU and CPULeft columns (as tokens; the
/// row length is kept), the `Total wall time` value, and the ` (data file F, line N)` that
/// lmp-rs adds to an ERROR about a malformed data file.
pub fn mask(text: &str, golden: bool) -> Vec<String> {
    let mut out = vec![];
    let mut time_cols: Vec<usize> = vec![];
    for raw in text.lines() {
        if golden && openmp_only(raw) {
            continue;
        }
        // lmp-rs's one line per frozen-bed-shaped run saying which engine runs it (README,
        // "Differences from LAMMPS"); LAMMPS has no such line
        if !golden && raw.starts_with("lmp-rs engine: ") {
            continue;
        }
        let mut l = strip_location(raw);
        if l.starts_with("ERROR") && l.ends_with(')') {
            if let Some(p) = l.find(" (data file ") {
                l.truncate(p);
            }
        }
        if l.starts_with("LAMMPS (22 Jul 2025 - Update 4)") {
            l = "LAMMPS (22 Jul 2025 - Update 4)".into();
        }
        if let Some(rest) = l.strip_prefix("Loop time of ") {
            if let Some(p) = rest.find(" on ") {
                l = format!("Loop time of TIME{}", &rest[p..]);
            }
        }
        if let Some(p) = l.find("% CPU use with") {
            if l[..p].parse::<f64>().is_ok() {
                l = format!("PCT{}", &l[p..]);
            }
        }
        for sec in ["Pair", "Neigh", "Comm", "Output", "Modify", "Other"] {
            if l.starts_with(sec) && l[sec.len()..].trim_start().starts_with('|') {
                l = format!("{} | TIMES", sec);
            }
        }
        if let Some(m) = replace_after(&l, "Per MPI rank memory allocation (min/avg/max) = ", "MEM")
        {
            l = m;
        }
        if let Some(m) = replace_after(&l, "Performance: ", "RATES") {
            l = m;
        }
        if let Some(m) = replace_after(&l, "Total wall time: ", "WALL") {
            l = m;
        }
        if l.starts_with("  ") && l.ends_with(" seconds") && l.contains(" CPU = ") {
            let p = l.find(" CPU = ").unwrap();
            l = format!("{} CPU = SECONDS", &l[..p]);
        }
        if l.starts_with("------------ Step ") {
            if let (Some(a), Some(b)) = (l.find("CPU = "), l.find(" (sec)")) {
                l = format!("{}CPU = SECS{}", &l[..a], &l[b..]);
            }
        }
        // thermo table: a header line starting with Step, then rows whose first token is the
        // step number
        let toks: Vec<&str> = l.split_whitespace().collect();
        if toks.first() == Some(&"Step") && !l.contains('=') {
            time_cols = toks
                .iter()
                .enumerate()
                .filter(|(_, t)| TIME_COLUMNS.contains(t))
                .map(|(k, _)| k)
                .collect();
        } else if !time_cols.is_empty()
            && toks.first().map(|t| t.parse::<i64>().is_ok()) == Some(true)
        {
            let masked: Vec<String> = toks
                .iter()
                .enumerate()
                .map(|(k, t)| {
                    if time_cols.contains(&k) {
                        "TIME".to_string()
                    } else {
                        t.to_string()
                    }
                })
                .collect();
            l = format!("{} [{} chars]", masked.join(" "), l.len());
        } else {
            time_cols.clear();
        }
        out.push(l);
    }
    out
}

/// First difference of two masked texts, with context, or None when equal.
pub fn first_difference(ours: &[String], want: &[String]) -> Option<String> {
    let n = ours.len().max(want.len());
    for k in 0..n {
        let a = ours.get(k);
        let b = want.get(k);
        if a != b {
            let lo = k.saturating_sub(3);
            let ctx: Vec<String> = (lo..k).map(|i| format!("    {}", want[i])).collect();
            return Some(format!(
                "line {}:\n{}\n  want: {:?}\n  got:  {:?}",
                k + 1,
                ctx.join("\n"),
                b,
                a
            ));
        }
    }
    None
}

/// An error that says lmp-rs lacks a feature (not a wrong answer): the comparison of a golden
/// run then covers everything printed before it.
pub fn is_unimplemented(error_line: &str) -> bool {
    error_line.contains("not yet implemented in lmp-rs")
        || error_line.contains("not supported by lmp-rs")
        || error_line.contains("lmp-rs needs")
        || (error_line.starts_with("ERROR: Unrecognized ") && error_line.contains(" style '"))
        || error_line.starts_with("ERROR: Unknown command: ")
}

/// `true` (skip the test) when a shared golden file or folder is missing on a developer's
/// machine, with a note on stderr; under CI (env `CI` = `true`/`1`) a missing file fails the
/// test loudly instead, so a checkout without `../shared` cannot pass by skipping.
pub fn skip_without(path: &Path) -> bool {
    if path.exists() {
        return false;
    }
    let ci = std::env::var("CI")
        .map(|v| matches!(v.to_ascii_lowercase().as_str(), "true" | "1" | "yes"))
        .unwrap_or(false);
    if ci {
        panic!(
            "shared golden data missing: {} (CI=true: the golden tests need ../shared or LMP_SHARED)",
            path.display()
        );
    }
    eprintln!(
        "skipping: shared golden data missing: {} (under CI=true this fails)",
        path.display()
    );
    true
}
