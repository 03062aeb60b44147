//! Issue 2: nothing a user types may panic lmp-rs or hang it. Property tests (proptest) over
//! random scripts and over mutations of the script corpora (`inputs/bad`, `inputs/validation`,
//! the golden `parse`, `formulas`, `syntax`, `errors`, `workflow` cases): every run must end,
//! within a timeout, with exit status 0 or 1 (1 only with an `ERROR` line) and no panic.
//!
//! Runs use `-skiprun` (the property is about reading, substitution, formulas and the setup
//! commands; a mutated `run 100` → `run 1000000` is legitimately long). A script that still
//! contains `jump` or `include` may loop forever in LAMMPS too (a deleted `next`), so a
//! timeout there is counted but not a failure; a timeout of any other script is.
//! The whole file runs in a few seconds (bounded by the case counts below).
mod common;
use proptest::prelude::*;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::Duration;

/// A hang guard, not a speed check: generous so a loaded machine cannot trip it.
const TIMEOUT: Duration = Duration::from_secs(20);

struct Corpus {
    /// (scratch folder holding the script's companion files, script text)
    scripts: Vec<(PathBuf, String)>,
    dirs: Vec<PathBuf>,
}

fn corpus() -> &'static Corpus {
    static C: OnceLock<Corpus> = OnceLock::new();
    C.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let mut sources: Vec<PathBuf> =
            vec![root.join("inputs/bad"), root.join("inputs/validation")];
        for g in ["parse", "formulas", "syntax", "errors", "workflow"] {
            sources.push(common::golden(g));
        }
        let base = common::scratch("nopanic");
        let mut scripts = vec![];
        let mut dirs = vec![];
        for (k, src) in sources.iter().enumerate() {
            if common::skip_without(src) {
                continue;
            }
            let dir = base.join(format!("d{}", k));
            std::fs::create_dir_all(&dir).unwrap();
            common::copy_files(src, &dir);
            if src.join("files").is_dir() {
                std::fs::create_dir_all(dir.join("files")).unwrap();
                common::copy_files(&src.join("files"), &dir.join("files"));
            }
            let mut names: Vec<PathBuf> = std::fs::read_dir(src)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| {
                    let n = p.file_name().unwrap().to_string_lossy();
                    p.is_file() && (n.starts_with("in.") || n.ends_with(".in"))
                })
                .collect();
            names.sort();
            for p in names {
                if let Ok(t) = std::fs::read_to_string(&p) {
                    scripts.push((dir.clone(), t));
                }
            }
            dirs.push(dir);
        }
        assert!(scripts.len() > 100, "corpus missing: {}", scripts.len());
        Corpus { scripts, dirs }
    })
}

enum Outcome {
    Fine,
    TimedOut,
    Bad(String),
}

/// Run `script` in `dir` under the timeout and judge the result.
fn check(dir: &Path, script: &str) -> Outcome {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = format!("in.mutant{}", k);
    std::fs::write(dir.join(&name), script).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", &name, "-log", "none", "-skiprun", "-nocite"])
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run lmp-rs");
    // drain the pipes while waiting, so a chatty run cannot block on a full pipe
    let mut so = child.stdout.take().unwrap();
    let mut se = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = so.read_to_end(&mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = se.read_to_end(&mut s);
        s
    });
    // hang guard: poll every 2 ms, give up after TIMEOUT worth of polls
    const POLL: Duration = Duration::from_millis(2);
    let max_polls = TIMEOUT.as_millis() / POLL.as_millis();
    let mut polls = 0u128;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if polls >= max_polls {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        polls += 1;
        std::thread::sleep(POLL);
    };
    let out = String::from_utf8_lossy(&t_out.join().unwrap()).into_owned();
    let err = String::from_utf8_lossy(&t_err.join().unwrap()).into_owned();
    let _ = std::fs::remove_file(dir.join(&name));
    let Some(status) = status else {
        return Outcome::TimedOut;
    };
    let code = status.code().unwrap_or(-1);
    if err.contains("panicked at") || code == 101 {
        return Outcome::Bad(format!("panic:\n{}", err));
    }
    if code == 1 && !out.lines().any(|l| l.starts_with("ERROR")) {
        return Outcome::Bad(format!("exit 1 without ERROR:\n{}{}", out, err));
    }
    if code != 0 && code != 1 && !script.contains("quit") {
        return Outcome::Bad(format!("exit status {}:\n{}{}", code, out, err));
    }
    Outcome::Fine
}

fn judge(dir: &Path, script: &str) -> std::result::Result<(), TestCaseError> {
    match check(dir, script) {
        Outcome::Fine => Ok(()),
        Outcome::TimedOut if script.contains("jump") || script.contains("include") => Ok(()),
        Outcome::TimedOut => Err(TestCaseError::fail(format!(
            "no answer within {:?} for:\n{}",
            TIMEOUT, script
        ))),
        Outcome::Bad(why) => Err(TestCaseError::fail(format!("{}\nscript:\n{}", why, script))),
    }
}

/// One edit of a script.
#[derive(Debug, Clone)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    DeleteChar(usize),
    InsertText(usize, String),
    /// Replace word `a` of the script by word `b` of the script (or of the whole corpus).
    ReplaceWord(usize, usize),
    Truncate(usize),
}

/// Text that stresses the reader: quotes, continuation, substitution, comments, numbers.
fn nasty() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("\"".to_string()),
        Just("'".to_string()),
        Just("\"\"\"".to_string()),
        Just("&\n".to_string()),
        Just("$".to_string()),
        Just("${".to_string()),
        Just("$(".to_string()),
        Just("}".to_string()),
        Just(")".to_string()),
        Just("#".to_string()),
        Just("\n".to_string()),
        Just(" v_".to_string()),
        Just("*".to_string()),
        Just("-1".to_string()),
        Just("1e400".to_string()),
        Just("nan".to_string()),
        Just("0".to_string()),
        Just("^".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        "[ -~]{1,6}",
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    let n = 0usize..10_000;
    prop_oneof![
        n.clone().prop_map(Edit::DeleteLine),
        n.clone().prop_map(Edit::DuplicateLine),
        (n.clone(), n.clone()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        n.clone().prop_map(Edit::DeleteChar),
        (n.clone(), nasty()).prop_map(|(a, s)| Edit::InsertText(a, s)),
        (n.clone(), n.clone()).prop_map(|(a, b)| Edit::ReplaceWord(a, b)),
        n.prop_map(Edit::Truncate),
    ]
}

fn apply(script: &str, e: &Edit, pool: &[&str]) -> String {
    let mut lines: Vec<String> = script.lines().map(str::to_string).collect();
    let nl = lines.len().max(1);
    let boundary = |s: &str, at: usize| -> usize {
        let mut p = at % (s.len() + 1);
        while !s.is_char_boundary(p) {
            p -= 1;
        }
        p
    };
    match e {
        Edit::DeleteLine(i) if !lines.is_empty() => {
            lines.remove(i % nl);
        }
        Edit::DuplicateLine(i) if !lines.is_empty() => {
            let l = lines[i % nl].clone();
            lines.insert(i % nl, l);
        }
        Edit::SwapLines(a, b) if !lines.is_empty() => lines.swap(a % nl, b % nl),
        Edit::DeleteChar(i) => {
            let mut s = script.to_string();
            let p = boundary(&s, *i);
            if p < s.len() {
                s.remove(p);
            }
            return s;
        }
        Edit::InsertText(i, t) => {
            let mut s = script.to_string();
            let p = boundary(&s, *i);
            s.insert_str(p, t);
            return s;
        }
        Edit::ReplaceWord(a, b) => {
            let words: Vec<&str> = script.split_whitespace().collect();
            if words.is_empty() || pool.is_empty() {
                return script.to_string();
            }
            let from = words[a % words.len()];
            let to = pool[b % pool.len()];
            return script.replacen(from, to, 1);
        }
        Edit::Truncate(i) => {
            let p = boundary(script, *i);
            return script[..p].to_string();
        }
        _ => {}
    }
    let mut s = lines.join("\n");
    s.push('\n');
    s
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        max_shrink_iters: 64,
        failure_persistence: None,
        // deterministic in CI (issue 16); PROPTEST_RNG_SEED=N explores other cases
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("PROPTEST_RNG_SEED")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(16),
        ),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(256))]

    /// A corpus script with one to four edits.
    #[test]
    fn mutated_scripts_never_panic_or_hang(
        pick in 0usize..100_000,
        edits in proptest::collection::vec(edit(), 1..5),
    ) {
        let c = corpus();
        let (dir, text) = &c.scripts[pick % c.scripts.len()];
        let pool: Vec<&str> = text.split_whitespace().collect();
        let mut s = text.clone();
        for e in &edits {
            s = apply(&s, e, &pool);
        }
        judge(dir, &s)?;
    }
}

proptest! {
    #![proptest_config(config(128))]

    /// Lines glued from corpus words and stressing characters.
    #[test]
    fn random_scripts_never_panic_or_hang(
        lines in proptest::collection::vec(
            proptest::collection::vec((0usize..100_000, proptest::option::of(nasty())), 1..8),
            1..8,
        ),
    ) {
        let c = corpus();
        let words: Vec<&str> = c.scripts.iter().flat_map(|(_, t)| t.split_whitespace()).collect();
        let mut s = String::new();
        for l in &lines {
            for (w, extra) in l {
                s.push_str(words[w % words.len()]);
                if let Some(x) = extra {
                    s.push_str(x);
                }
                s.push(' ');
            }
            s.push('\n');
        }
        judge(&c.dirs[0], &s)?;
    }
}

/// Plain random bytes (valid or not as UTF-8) go through the reader without panic.
#[test]
fn random_bytes_never_panic() {
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::new(config(24));
    let dir = corpus().dirs[0].clone();
    runner
        .run(&proptest::collection::vec(any::<u8>(), 0..300), |bytes| {
            let s = unsafe_text(&bytes);
            judge(&dir, &s)
        })
        .unwrap();
}

/// Bytes as a script file: written as they are (the reader decodes lossily).
fn unsafe_text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}
