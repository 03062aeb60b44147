//! The golden triclinic script (`/work/shared/golden/formats/in.triclinic`) run by lmp-rs:
//! its dump and data files must equal LAMMPS's byte for byte.
use std::path::Path;
use std::process::Command;

#[test]
fn triclinic_dump_and_data_files_match_lammps() {
    let golden = Path::new("/work/shared/golden/formats");
    if !golden.join("in.triclinic").exists() {
        eprintln!("golden files not available; skipped");
        return;
    }
    let dir = std::env::temp_dir().join(format!("lmprs_tri_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let st = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args([
            "-in",
            golden.join("in.triclinic").to_str().unwrap(),
            "-log",
            "none",
            "-screen",
            "none",
        ])
        .current_dir(&dir)
        .status()
        .unwrap();
    assert!(st.success());
    for f in [
        "dump.tri",
        "dump.tri.atom",
        "dump.tri_m",
        "data.tri",
        "data.tri_m",
    ] {
        let ours = std::fs::read(dir.join(f)).unwrap_or_default();
        let want = std::fs::read(golden.join(f)).unwrap();
        assert!(ours == want, "{} differs from LAMMPS", f);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
