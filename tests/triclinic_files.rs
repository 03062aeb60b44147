//! The golden triclinic script (`/work/shared/golden/formats/in.triclinic`) run by lmp-rs:
//! its dump and data files must equal LAMMPS's byte for byte.
use std::path::Path;

mod common;
use std::process::Command;

#[test]
fn triclinic_dump_and_data_files_match_lammps() {
    let golden = Path::new("/work/shared/golden/formats");
    if common::skip_without(&golden.join("in.triclinic")) {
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

/// Runs `script` with lmp-rs in a fresh scratch folder holding `files` copied from the
/// golden folders; returns the folder.
fn run_script(tag: &str, script: &str, files: &[&Path]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lmprs_tri_{}_{}", tag, std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for f in files {
        std::fs::copy(f, dir.join(f.file_name().unwrap())).unwrap();
    }
    std::fs::write(dir.join("in.test"), script).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", "in.test", "-log", "log.lammps"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "lmp-rs failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    dir
}

/// read_data of LAMMPS's triclinic data files (an `xy xz yz` header line) and write_data
/// back: the real LAMMPS reproduces both files byte for byte with these scripts (checked
/// with LAMMPS 22 Jul 2025), so lmp-rs must too.
#[test]
fn triclinic_read_data_write_data_round_trip() {
    let tri = Path::new("/work/shared/golden/formats/data.tri");
    let eco = Path::new("/work/shared/golden/ecosystem/samples/data.triclinic");
    if common::skip_without(tri) || common::skip_without(eco) {
        return;
    }
    let dir = run_script(
        "rd1",
        "units si\natom_style sphere\nboundary p p f\npair_style zero 0.001\n\
         read_data data.tri\nwrite_data data.out\n",
        &[tri],
    );
    assert!(std::fs::read(dir.join("data.out")).unwrap() == std::fs::read(tri).unwrap());
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap();
    assert!(log.contains(
        "  triclinic box = (0 0 0.004998) to (0.01 0.01 0.012002) with tilt (0.002 0 0.001)\n"
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let dir = run_script(
        "rd2",
        "units si\natom_style sphere\nboundary p p p\nread_data data.triclinic\n\
         reset_timestep 300\nwrite_data data.out\n",
        &[eco],
    );
    assert!(std::fs::read(dir.join("data.out")).unwrap() == std::fs::read(eco).unwrap());
    let _ = std::fs::remove_dir_all(&dir);
}

/// read_data add of a second file into a triclinic box: LAMMPS 22 Jul 2025's errors when the
/// files disagree in triclinic-ness or tilt, and the box union with shift otherwise.
#[test]
fn triclinic_read_data_add_checks() {
    let eco = Path::new("/work/shared/golden/ecosystem/samples/data.triclinic");
    let sph = Path::new("/work/shared/golden/formats/data.sphere");
    let tri = Path::new("/work/shared/golden/formats/data.tri");
    if common::skip_without(eco) || common::skip_without(sph) || common::skip_without(tri) {
        return;
    }
    let fails = |tag: &str, script: &str, want: &str| {
        let dir = std::env::temp_dir().join(format!("lmprs_tri_{}_{}", tag, std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for f in [eco, sph, tri] {
            std::fs::copy(f, dir.join(f.file_name().unwrap())).unwrap();
        }
        std::fs::write(dir.join("in.test"), script).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
            .args(["-in", "in.test", "-log", "none"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        assert!(text.contains(want), "{}: want {:?} in\n{}", tag, want, text);
        let _ = std::fs::remove_dir_all(&dir);
    };
    fails(
        "add1",
        "units si\natom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n\
         read_data data.triclinic add append\n",
        "ERROR: Read_data subsequent file cannot switch to restricted triclinic",
    );
    fails(
        "add2",
        "units si\natom_style sphere\nread_data data.triclinic\nread_data data.sphere add append\n",
        "ERROR: Read_data subsequent file cannot switch to orthogonal",
    );
    fails(
        "add3",
        "units si\natom_style sphere\npair_style zero 0.001\nread_data data.triclinic\n\
         read_data data.tri add append\n",
        "ERROR: Read_data subsequent file tilt factors must be same as first file",
    );
    // a large skew is only a warning in LAMMPS 22 Jul 2025
    fails(
        "skew",
        "units si\natom_style sphere\nregion b prism 0 0.01 0 0.01 0 0.01 0.006 0 0\n\
         create_box 1 b\n",
        "Created triclinic box = (0 0 0) to (0.01 0.01 0.01) with tilt (0.006 0 0)\n\
         WARNING: Triclinic box skew is large. LAMMPS will run inefficiently.",
    );
    // same tilt: the box grows to the union (LAMMPS's data.out6 of this script, checked)
    let dir = run_script(
        "add4",
        "units si\natom_style sphere\nboundary p p p\nread_data data.triclinic\n\
         read_data data.triclinic add append shift 0.001 0 0\nwrite_data data.out\n",
        &[eco],
    );
    let out = std::fs::read_to_string(dir.join("data.out")).unwrap();
    assert!(out.contains("\n-0.005 0.006 xlo xhi\n-0.002 0.008 ylo yhi\n0.001 0.011 zlo zhi\n0.002 0.001 0 xy xz yz\n"));
    assert!(out.contains(
        "\n5 1 0.001 2500 0.0016000000000000025 0.0003000000000000008 0.00284999999999998 0 0 0\n"
    ));
    assert!(out.contains(
        "\n8 1 0.001 2500 -0.001400000000000051 0.0012999999999999748 0.010349999999999852 0 0 0\n"
    ));
    let _ = std::fs::remove_dir_all(&dir);
}
