//! The contact loop gives bitwise identical results for any number of threads (issue 4): the
//! same validation case run with 1 and with 2 rayon threads, the parallel path forced on for
//! this small system, must write byte-identical dumps.
use std::path::PathBuf;
use std::process::Command;

fn run(case: &str, threads: &str) -> Vec<u8> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!(
        "lmp-rs-threads-{}-{}-{}",
        std::process::id(),
        case,
        threads
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let src = root.join("inputs/validation").join(format!("{case}.in"));
    std::fs::copy(&src, dir.join("case.in")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args([
            "-in", "case.in", "-log", "none", "-screen", "none", "-nocite",
        ])
        .env("RAYON_NUM_THREADS", threads)
        .env("LMP_RS_PARALLEL_MIN_PAIRS", "1")
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{case} with {threads} threads failed");
    let dump = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("dump.")
        })
        .expect("the case writes a dump");
    let bytes = std::fs::read(&dump).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    bytes
}

#[test]
fn one_and_two_threads_write_identical_dumps() {
    for case in [
        "neigh_bin_newton_on",
        "neigh_multi_newton_off",
        "hertz_material_mindlin",
    ] {
        let a = run(case, "1");
        let b = run(case, "2");
        assert!(!a.is_empty());
        assert!(a == b, "{case}: dumps differ between 1 and 2 threads");
    }
}
