//! Fixes the frozen-bed engine does not model send a run with the frozen-bed shape (one
//! nve/sphere, a fix freeze, integrated pairs excluded) to the exact engine, with the reason
//! in the log line (README "Threads and engines"). One run per fix added for issue 14.
mod common;

const SHAPE: &str = "units si\natom_style sphere\natom_modify map array\nboundary p p p\n\
    comm_modify vel yes\nregion b block 0 0.01 0 0.01 0 0.01\ncreate_box 2 b\n\
    create_atoms 1 single 0.005 0.005 0.005\ncreate_atoms 2 single 0.005 0.005 0.0075\n\
    set type 1 diameter 0.004\nset type 2 diameter 0.0005\nset type 2 density 2500\n\
    set type 1 density 2500\npair_style granular\n\
    pair_coeff * * hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3\n\
    group bed type 1\ngroup fine type 2\nneigh_modify exclude type 2 2\nfix f bed freeze\n\
    fix n fine nve/sphere\n";

#[test]
fn new_fixes_fall_back_to_the_exact_engine_with_a_reason() {
    let dir = common::scratch("frozen_bed_fallback");
    let cases = [
        ("x fine setforce NULL NULL 0.0", "setforce"),
        ("x fine addforce 0 0 -1e-6", "addforce"),
        ("x fine aveforce NULL NULL 0.0", "aveforce"),
        ("x fine momentum 5 linear 1 1 1", "momentum"),
        ("x all balance 5 1.1 shift xyz 5 1.1", "balance"),
        (
            "g fine gravity 9.81 vector 0 0 -1\nfix x fine pour 1 2 123 region b diam one 0.0005",
            "pour",
        ),
        (
            "x fine wall/gran/region hooke 1000 NULL 10 NULL 0.5 0 region b",
            "wall/gran/region",
        ),
    ];
    for (fix, style) in cases {
        let script = format!("{SHAPE}fix {fix}\ntimestep 1e-7\nrun 10\n");
        std::fs::write(dir.join("in.fallback"), script).unwrap();
        let r = common::run_lmp(&dir, &["-in", "in.fallback", "-log", "none"]);
        assert_eq!(r.code, 0, "{}", r.stdout);
        let want = format!(
            "lmp-rs engine: exact (frozen-bed engine not used: fix x ({style}) has no frozen-bed form)"
        );
        assert!(r.stdout.contains(&want), "{style}: {}", r.stdout);
    }
    // a second time integrator (fix move) takes the run out of the frozen-bed shape: no
    // engine line, and the exact engine runs
    let script = format!("{SHAPE}fix x bed move linear 0 0 0\ntimestep 1e-7\nrun 10\n");
    std::fs::write(dir.join("in.fallback"), script).unwrap();
    let r = common::run_lmp(&dir, &["-in", "in.fallback", "-log", "none"]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert!(
        !r.stdout.contains("lmp-rs engine: frozen-bed"),
        "{}",
        r.stdout
    );
    let r = common::run_lmp(
        &dir,
        &[
            "-in",
            "in.fallback",
            "-log",
            "none",
            "-engine",
            "frozen_bed",
        ],
    );
    assert_ne!(r.code, 0, "{}", r.stdout);
}
