//! Issues 16 and 18: dump frames reach the file whole; a thread pool the system refuses is an
//! ERROR; the terminal progress line appears only on a terminal and never in a log.
mod common;
use std::path::Path;
use std::process::{Command, Stdio};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_lmp-rs")
}

const SYSTEM: &str = "units si\natom_style sphere\ncomm_modify vel yes\nboundary p p p\n\
    region box block 0 0.01 0 0.01 0 0.01 units box\ncreate_box 1 box\n\
    create_atoms 1 random 60 4321 NULL overlap 0.0011 units box\n\
    set type 1 diameter 0.001 density 2500\npair_style granular\n\
    pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n\
    velocity all create 1e16 5 dist gaussian\nfix 1 all nve/sphere\ntimestep 1e-7\n";

/// Frames of a dump text: each must be whole (its NUMBER OF ATOMS rows present).
fn whole_frames(text: &str) -> Result<usize, String> {
    if !text.is_empty() && !text.ends_with('\n') {
        return Err("the file ends inside a line".into());
    }
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    let mut frames = 0;
    while i < lines.len() {
        if lines[i] != "ITEM: TIMESTEP" {
            return Err(format!(
                "line {}: '{}' where a frame starts",
                i + 1,
                lines[i]
            ));
        }
        let n: usize = lines
            .get(i + 3)
            .and_then(|l| l.parse().ok())
            .ok_or_else(|| format!("frame {frames}: no atom count"))?;
        let end = i + 9 + n;
        if end > lines.len() || !lines[i + 8].starts_with("ITEM: ATOMS") {
            return Err(format!("frame {frames} is cut short"));
        }
        i = end;
        frames += 1;
    }
    Ok(frames)
}

/// A file size limit hit in the middle of a frame: the ERROR, and the file cut back to the
/// last whole frame (the limit is a byte count no frame boundary falls on).
#[test]
fn dump_frames_are_whole_when_a_write_fails() {
    let dir = common::scratch("dumpwhole");
    let script = format!("{SYSTEM}dump d all custom 1 out.dump id type x y z vx vy vz\nrun 40\n");
    std::fs::write(dir.join("in.d"), &script).unwrap();
    // the same run unlimited: the frames the limited run must reproduce as a prefix
    let full = common::run_lmp(&dir, &["-in", "in.d", "-log", "none"]);
    assert_eq!(full.code, 0, "{}", full.stdout);
    let all = std::fs::read_to_string(dir.join("out.dump")).unwrap();
    assert_eq!(whole_frames(&all), Ok(41));
    assert!(
        all.len() > 20_000,
        "frames too small for the test: {}",
        all.len()
    );
    // 16 KiB: RLIMIT_FSIZE, SIGXFSZ ignored so that the write fails with EFBIG
    let out = Command::new("bash")
        .args([
            "-c",
            &format!(
                "trap '' XFSZ; ulimit -f 16; exec {} -in in.d -log none",
                bin()
            ),
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("ERROR on proc 0: Error writing dump file out.dump"),
        "{stdout}"
    );
    let cut = std::fs::read_to_string(dir.join("out.dump")).unwrap();
    assert!(cut.len() <= 16 * 1024 && cut.len() > 0, "{}", cut.len());
    let n = whole_frames(&cut).unwrap_or_else(|e| panic!("{e}"));
    assert!(n >= 1);
    assert!(all.starts_with(&cut), "not a prefix of the full dump");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run killed (SIGKILL) while it writes a frame every step leaves only whole frames.
#[test]
fn dump_frames_are_whole_when_killed() {
    let dir = common::scratch("dumpkill");
    let script =
        format!("{SYSTEM}dump d all custom 50 out.dump id type x y z vx vy vz\nrun 100000000\n");
    std::fs::write(dir.join("in.k"), &script).unwrap();
    for wait_ms in [300u64, 700] {
        let mut child = Command::new(bin())
            .args(["-in", "in.k", "-log", "none", "-screen", "none"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .spawn()
            .unwrap();
        // wait until frames are being written (at most 3000 polls of 20 ms), then a little more
        for _ in 0..3000 {
            if std::fs::metadata(dir.join("out.dump")).map_or(0, |m| m.len()) >= 10_000 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        std::thread::sleep(std::time::Duration::from_millis(wait_ms));
        child.kill().unwrap();
        child.wait().unwrap();
        let text = std::fs::read_to_string(dir.join("out.dump")).unwrap();
        let n = whole_frames(&text).unwrap_or_else(|e| panic!("after {wait_ms} ms: {e}"));
        assert!(n > 1);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The system refuses the threads: an ERROR line and exit status 1, not a panic. Refused
/// here by asking std for 200 TB thread stacks (`RUST_MIN_STACK`, the default stack size of
/// the threads rayon spawns; more than the 128 TB of a process's address space, so every
/// spawn fails whatever the overcommit setting). A memory limit (`prlimit --as`) is no good
/// trigger: a thread that did spawn may then fail inside std's start-up, which aborts.
#[test]
fn thread_pool_refused_is_an_error() {
    let dir = common::scratch("pool");
    std::fs::write(dir.join("in.p"), format!("{SYSTEM}run 1\n")).unwrap();
    let out = Command::new(bin())
        .args(["-in", "in.p", "-log", "none"])
        .env("RAYON_NUM_THREADS", "4")
        .env("RUST_MIN_STACK", "200000000000000")
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stdout}{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stdout.starts_with(
            "ERROR: Could not create the thread pool (4 threads, RAYON_NUM_THREADS=4): "
        ),
        "{stdout}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Run lmp-rs on a pseudo-terminal (util-linux `script`); returns what the terminal showed.
fn on_terminal(dir: &Path, args: &str, env: &[(&str, &str)]) -> Option<String> {
    if Command::new("script").arg("--version").output().is_err() {
        return None;
    }
    let mut c = Command::new("script");
    c.args(["-qfec", &format!("{} {}", bin(), args), "/dev/null"])
        .current_dir(dir)
        .stdin(Stdio::null())
        .env("LMP_RS_PROGRESS_DELAY", "0");
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn progress_line_only_on_a_terminal() {
    let dir = common::scratch("progress");
    std::fs::write(dir.join("in.g"), format!("{SYSTEM}thermo 500\nrun 3000\n")).unwrap();
    let Some(tty) = on_terminal(&dir, "-in in.g -log log.t", &[]) else {
        eprintln!("no `script` (util-linux): the terminal half of progress_line_only_on_a_terminal not run");
        return;
    };
    assert!(tty.contains("\r[lmp-rs] step "), "{tty}");
    assert!(tty.contains("/3000 "), "{tty}");
    assert!(tty.contains(" ETA "), "{tty}");
    // erased before the next screen text
    assert!(tty.contains("\x1b[K\r\x1b[K"), "{tty:?}");
    // never in the log
    let log = std::fs::read_to_string(dir.join("log.t")).unwrap();
    assert!(
        !log.contains("[lmp-rs] step") && !log.contains('\x1b'),
        "{log}"
    );
    assert!(log.contains("Loop time of"));
    // off by switch or environment
    let off = on_terminal(&dir, "-in in.g -log none -progress no", &[]).unwrap();
    assert!(
        !off.contains("[lmp-rs] step") && off.contains("Loop time of"),
        "{off}"
    );
    let off = on_terminal(&dir, "-in in.g -log none", &[("LMP_RS_PROGRESS", "off")]).unwrap();
    assert!(
        !off.contains("[lmp-rs] step") && off.contains("Loop time of"),
        "{off}"
    );
    // a screen file is no terminal
    let _ = on_terminal(&dir, "-in in.g -log none -screen screen.t", &[]).unwrap();
    let screen = std::fs::read_to_string(dir.join("screen.t")).unwrap();
    assert!(!screen.contains("[lmp-rs] step") && screen.contains("Loop time of"));
    // piped standard output: none
    let piped = Command::new(bin())
        .args(["-in", "in.g", "-log", "none"])
        .env("LMP_RS_PROGRESS_DELAY", "0")
        .current_dir(&dir)
        .output()
        .unwrap();
    let piped = String::from_utf8_lossy(&piped.stdout);
    assert!(
        !piped.contains("[lmp-rs]") && !piped.contains('\x1b') && piped.contains("Loop time of")
    );
    assert_eq!(
        Command::new(bin())
            .args(["-progress", "maybe"])
            .output()
            .unwrap()
            .status
            .code(),
        Some(1)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
