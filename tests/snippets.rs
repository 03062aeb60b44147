//! Many tiny scripts per file (`inputs/snippets/NAME.txt`, cases introduced by `### name`),
//! each run by lmp-rs and compared with what the real LAMMPS printed
//! (`reference/snippets/NAME.out`, made by `tools/make_snippets.py`): the `XX ` result lines,
//! the `ERROR` lines without their source location, and `Last input line:`.
mod common;
use common::*;

fn cases(text: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = vec![];
    for line in text.lines() {
        if let Some(n) = line.strip_prefix("### ") {
            out.push((n.trim().to_string(), String::new()));
        } else if let Some(c) = out.last_mut() {
            c.1.push_str(line);
            c.1.push('\n');
        }
    }
    out
}

/// Strip a trailing ` (file:line)` source location.
fn strip_loc(l: &str) -> String {
    if l.ends_with(')') {
        if let Some(p) = l.rfind(" (") {
            let loc = &l[p + 2..l.len() - 1];
            if let Some((f, n)) = loc.rsplit_once(':') {
                if !f.contains(' ') && !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()) {
                    return l[..p].to_string();
                }
            }
        }
    }
    l.to_string()
}

fn kept(screen: &str) -> Vec<String> {
    let mut v = vec![];
    for l in screen.lines() {
        if l.starts_with("XX ") || l.starts_with("Last input line:") {
            v.push(l.trim_end().to_string());
        } else if l.starts_with("ERROR") {
            // an lmp-rs report may name the script location after ours
            let mut s = strip_loc(l.trim_end());
            s = strip_loc(&s);
            v.push(s);
        }
    }
    v
}

#[test]
fn snippets_against_lammps() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(root.join("inputs/snippets"))
        .unwrap()
        .filter_map(|e| {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            n.strip_suffix(".txt").map(str::to_string)
        })
        .collect();
    names.sort();
    assert!(!names.is_empty());
    let mut failures = vec![];
    for name in &names {
        let text =
            std::fs::read_to_string(root.join("inputs/snippets").join(format!("{}.txt", name)))
                .unwrap();
        let want = std::fs::read_to_string(
            root.join("reference/snippets")
                .join(format!("{}.out", name)),
        )
        .unwrap();
        let want: Vec<(String, String)> = cases(&want.replace("\n### ", "\n\n### "))
            .into_iter()
            .collect();
        let got_cases = cases(&text);
        assert_eq!(
            got_cases.iter().map(|c| &c.0).collect::<Vec<_>>(),
            want.iter().map(|c| &c.0).collect::<Vec<_>>(),
            "{}: reference out of date (tools/make_snippets.py {})",
            name,
            name
        );
        for ((case, body), (_, want_body)) in got_cases.iter().zip(&want) {
            let dir = scratch(&format!("snip-{}-{}", name, case));
            std::fs::write(dir.join("case.in"), body).unwrap();
            let r = run_lmp(&dir, &["-in", "case.in", "-log", "none", "-echo", "none"]);
            assert!(
                !r.stderr.contains("panicked at"),
                "{}/{}: lmp-rs panicked:\n{}",
                name,
                case,
                r.stderr
            );
            let got = kept(&format!("{}{}", r.stdout, r.stderr));
            let want_lines: Vec<String> = want_body
                .lines()
                .filter(|l| !l.is_empty())
                .map(str::to_string)
                .collect();
            if got != want_lines {
                failures.push(format!(
                    "{}/{}:\n  want: {:?}\n  got:  {:?}",
                    name, case, want_lines, got
                ));
            }
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
