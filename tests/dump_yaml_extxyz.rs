//! `dump yaml` and `dump extxyz` against LAMMPS 22 Jul 2025's own files: the main granular
//! system of shared/golden/ecosystem/make_samples.py (its `in.gran`, the samples'
//! `dump.lammps.yaml` and `dump.extxyz` settings) must give the sample files byte for byte;
//! a `.gz` file name writes the same text gzip-compressed (LAMMPS pipes any style through
//! gzip). The triclinic and `thermo yes` variants are validation cases
//! (inputs/validation/dump_yaml_extxyz_*.in).
mod common;
use std::io::Read;
use std::path::PathBuf;

fn samples() -> PathBuf {
    let mut p = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    p.push("../../shared/golden/ecosystem/samples");
    if !p.exists() {
        p = PathBuf::from("/work/shared/golden/ecosystem/samples");
    }
    p
}

#[test]
fn gran_yaml_and_extxyz_match_lammps_samples() {
    let s = samples();
    let gran = std::fs::read_to_string(s.join("in.gran")).expect("samples/in.gran");
    let dir = common::scratch("dump_yaml_extxyz");
    // make_samples.py: dump dI all STYLE 1000 FILE COLS + dump_modify dI sort id MOD
    let input = format!(
        "{gran}
dump d12 all yaml 1000 dump.lammps.yaml id type x y z vx vy vz radius
dump_modify d12 sort id
dump d14 all extxyz 1000 dump.extxyz
dump_modify d14 sort id element C O
dump gz1 all yaml 1000 dump.lammps.yaml.gz id type x y z vx vy vz radius
dump_modify gz1 sort id
dump gz2 all extxyz 1000 dump.extxyz.gz
dump_modify gz2 sort id element C O
run 3000
"
    );
    std::fs::write(dir.join("in.s"), input).unwrap();
    let r = common::run_lmp(&dir, &["-in", "in.s", "-log", "log.s", "-screen", "none"]);
    assert_eq!(r.code, 0, "lmp-rs failed: {} {}", r.stdout, r.stderr);
    for name in ["dump.lammps.yaml", "dump.extxyz"] {
        let want = std::fs::read(s.join(name)).unwrap();
        let got = std::fs::read(dir.join(name)).unwrap();
        assert!(
            want == got,
            "{name} differs from LAMMPS's sample:\n--- LAMMPS\n{}\n--- lmp-rs\n{}",
            String::from_utf8_lossy(&want),
            String::from_utf8_lossy(&got)
        );
        let gz = std::fs::File::open(dir.join(format!("{name}.gz"))).unwrap();
        let mut text = Vec::new();
        flate2::read::GzDecoder::new(gz)
            .read_to_end(&mut text)
            .unwrap();
        assert!(text == want, "{name}.gz does not hold the same text");
    }
}

#[test]
fn extxyz_without_element_names_is_an_error_at_init() {
    let s = samples();
    let gran = std::fs::read_to_string(s.join("in.gran")).unwrap();
    let dir = common::scratch("dump_extxyz_noelem");
    std::fs::write(
        dir.join("in.s"),
        format!("{gran}\ndump e all extxyz 10 out.extxyz\nrun 10\n"),
    )
    .unwrap();
    let r = common::run_lmp(&dir, &["-in", "in.s", "-log", "log.s", "-screen", "none"]);
    assert_ne!(r.code, 0);
    let log = std::fs::read_to_string(dir.join("log.s")).unwrap();
    assert!(
        log.contains(
            "ERROR: Must use either type lables or dump_modify element with dump style extxyz"
        ),
        "{log}"
    );
}
