//! The frozen-bed engine against the exact engine, and its invariances.
//!
//! The engine's contract (src/engine/frozen_bed/mod.rs): every moving atom that never
//! touched three or more frozen atoms at once has the same bits as in the exact engine
//! (which is bitwise with LAMMPS); thread count, window length and vector width never
//! change a result. These tests run the same scripts through both engines and compare the
//! dumps (at %.17g), the thermo output, the restart files and the run summary.
mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `script` (relative to the repository root) with lmp-rs in a fresh folder; returns
/// the folder and the screen.
fn run(tag: &str, script: &str, args: &[&str], envs: &[(&str, &str)]) -> (PathBuf, String) {
    let dir = common::scratch(&format!("frozen_bed_{tag}"));
    let inp = root().join(script);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
    cmd.arg("-in")
        .arg(&inp)
        .args(["-log", "log.lammps"])
        .args(args);
    cmd.env("LMP_RS_MULTI_CONTACT", dir.join("multi.txt"));
    for (k, v) in envs {
        cmd.env(k, v);
    }
    let out = cmd.current_dir(&dir).output().expect("run lmp-rs");
    let screen = String::from_utf8_lossy(&out.stdout).into_owned();
    std::fs::write(dir.join("stderr.txt"), &out.stderr).unwrap();
    assert!(
        out.status.success(),
        "{tag}: lmp-rs failed:\n{}\n{}",
        screen.lines().rev().take(15).collect::<Vec<_>>().join("\n"),
        String::from_utf8_lossy(&out.stderr)
    );
    (dir, screen)
}

/// Frames of a dump: step -> (atom id -> the whole line).
fn frames(path: &Path) -> BTreeMap<i64, BTreeMap<i64, String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let lines: Vec<&str> = text.lines().collect();
    let mut out = BTreeMap::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i] == "ITEM: TIMESTEP" {
            let step: i64 = lines[i + 1].trim().parse().unwrap();
            let n: usize = lines[i + 3].trim().parse().unwrap();
            let mut rows = BTreeMap::new();
            for l in &lines[i + 9..i + 9 + n] {
                let id: i64 = l.split_whitespace().next().unwrap().parse().unwrap();
                rows.insert(id, l.to_string());
            }
            out.insert(step, rows);
            i += 9 + n;
        } else {
            i += 1;
        }
    }
    out
}

/// The fines the engine reported as having touched three or more frozen atoms at once.
fn multi(dir: &Path) -> BTreeSet<i64> {
    std::fs::read_to_string(dir.join("multi.txt"))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.split_whitespace().nth(1)?.parse().ok())
        .collect()
}

/// Thermo rows (without timing columns such as CPULeft) and the run summary's neighbor
/// lines (not timings).
fn thermo(screen: &str) -> Vec<String> {
    let mut skip: Option<usize> = None;
    let mut out = vec![];
    for l in screen.lines() {
        let t = l.trim_start();
        if t.starts_with("Step") {
            skip = t
                .split_whitespace()
                .position(|w| w == "CPULeft" || w == "CPU");
            out.push(l.to_string());
        } else if t.starts_with(|c: char| c.is_ascii_digit()) && !t.contains("CPU use") {
            let w: Vec<&str> = t
                .split_whitespace()
                .enumerate()
                .filter(|(k, _)| Some(*k) != skip)
                .map(|(_, w)| w)
                .collect();
            out.push(w.join(" "));
        } else if l.starts_with("Total # of neighbors")
            || l.starts_with("Neighbor list builds")
            || l.starts_with("Dangerous builds")
        {
            out.push(l.to_string());
        }
    }
    out
}

/// Every frame of `a` and `b` identical for every atom outside `allowed`; returns how many
/// atom-frames were compared.
fn same_dumps(a: &Path, b: &Path, allowed: &BTreeSet<i64>) -> usize {
    let (fa, fb) = (frames(a), frames(b));
    assert_eq!(
        fa.keys().collect::<Vec<_>>(),
        fb.keys().collect::<Vec<_>>(),
        "frames"
    );
    let mut n = 0;
    for (step, ra) in &fa {
        let rb = &fb[step];
        assert_eq!(ra.len(), rb.len(), "atoms at step {step}");
        for (id, la) in ra {
            if allowed.contains(id) {
                continue;
            }
            assert_eq!(Some(la), rb.get(id), "atom {id} at step {step}");
            n += 1;
        }
    }
    n
}

const PERIODIC: &str = "tests/inputs/frozen_bed/in.periodic";

#[test]
fn periodic_bed_same_bits_as_exact_engine() {
    let (de, se) = run("per_exact", PERIODIC, &["-engine", "exact"], &[]);
    let (df, sf) = run("per_fast", PERIODIC, &[], &[]);
    assert!(se.contains("lmp-rs engine: exact (requested)"));
    assert!(
        sf.contains("lmp-rs engine: frozen-bed (293 moving atoms, 143 frozen; fixes frz freeze, integf nve/sphere, gravf gravity, visc viscous)"),
        "{}",
        sf.lines().filter(|l| l.contains("engine")).collect::<Vec<_>>().join("\n")
    );
    let allowed = multi(&df);
    let n = same_dumps(&de.join("dump.fines"), &df.join("dump.fines"), &allowed);
    assert!(n > 293 * 10, "compared {n} atom-frames");
    assert!(
        allowed.len() < 30,
        "{} fines with 3+ contacts",
        allowed.len()
    );
    // thermo (ke, press: the virial is summed fine by fine, equal at its print precision
    // here) and the neighbor summary lines
    assert_eq!(thermo(&se), thermo(&sf));
    // restart files written during the run: byte for byte
    for step in [1000, 2000, 3000, 4000] {
        let name = format!("restart.{step}.bin");
        let a = std::fs::read(de.join(&name)).unwrap();
        let b = std::fs::read(df.join(&name)).unwrap();
        assert!(a == b, "{name} differs");
    }
}

const SPINFREE: &str = "tests/inputs/frozen_bed/in.spinfree";

/// Gravity the only post-force fix (the engine keeps a contact-free block's forces and
/// skips its spin kicks while no torque acts), spins starting at -0.0, fines hitting the
/// bed: the same bits as the exact engine, -0.0 spins included.
#[test]
fn gravity_only_fines_with_negative_zero_spins_same_bits() {
    let (de, _) = run("spin_exact", SPINFREE, &["-engine", "exact"], &[]);
    let (df, sf) = run("spin_fast", SPINFREE, &[], &[("LMP_RS_ENGINE_STATS", "1")]);
    assert!(
        sf.contains("lmp-rs engine: frozen-bed (291 moving atoms, 143 frozen; fixes frz freeze, integf nve/sphere, gravf gravity)"),
        "{}",
        sf.lines().filter(|l| l.contains("engine")).collect::<Vec<_>>().join("\n")
    );
    let stats = std::fs::read_to_string(df.join("stderr.txt")).unwrap();
    let contacts: i64 = stats
        .split_whitespace()
        .skip_while(|w| *w != "contacts")
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no contact count in {stats}"));
    assert!(
        contacts > 1000,
        "{contacts} contacts: torques must come and go"
    );
    let allowed = multi(&df);
    let n = same_dumps(&de.join("dump.fines"), &df.join("dump.fines"), &allowed);
    assert!(n > 291 * 90, "compared {n} atom-frames");
    let first = frames(&df.join("dump.fines"));
    let step0 = first.values().next().unwrap();
    assert!(
        step0
            .values()
            .all(|l| l.split_whitespace().nth(7) == Some("-0")),
        "the spins start at -0.0"
    );
}

#[test]
fn threads_windows_and_vector_width_change_nothing() {
    let (base, _) = run(
        "inv_base",
        PERIODIC,
        &["-var", "steps", "1500"],
        &[("RAYON_NUM_THREADS", "1")],
    );
    let want = std::fs::read(base.join("dump.fines")).unwrap();
    for (tag, envs) in [
        ("inv_t2", vec![("RAYON_NUM_THREADS", "2")]),
        ("inv_w1", vec![("LMP_RS_WINDOW", "1")]),
        ("inv_w7", vec![("LMP_RS_WINDOW", "7")]),
        ("inv_w999", vec![("LMP_RS_WINDOW", "999")]),
        ("inv_simd0", vec![("LMP_RS_SIMD", "0")]),
        ("inv_simd1", vec![("LMP_RS_SIMD", "1")]),
        // windows that never / always record positions (replay all, or only the changed)
        ("inv_rec0", vec![("LMP_RS_RECORD", "0")]),
        ("inv_rec1", vec![("LMP_RS_RECORD", "1")]),
        (
            "inv_rec0_w7",
            vec![("LMP_RS_RECORD", "0"), ("LMP_RS_WINDOW", "7")],
        ),
    ] {
        let (d, _) = run(tag, PERIODIC, &["-var", "steps", "1500"], &envs);
        let got = std::fs::read(d.join("dump.fines")).unwrap();
        assert!(got == want, "{tag}: dump differs from the one-thread run");
    }
}

#[test]
fn percolation_job_same_bits_as_exact_engine() {
    // the default job's protocol, shortened: entry phase with the wall and the open z
    // boundary, parked fines, the switch to a periodic box with the halo excluded
    let args = [
        "-var",
        "bed",
        "inputs/data/bed_small.data",
        "-var",
        "nfine",
        "60",
        "-var",
        "tend",
        "0.17",
        "-var",
        "tentry",
        "0.15",
        "-var",
        "analyze",
        "no",
        "-var",
        "tdump",
        "0.002",
        "-var",
        "dumpfmt",
        "%.17g",
    ];
    let abs: Vec<String> = args
        .iter()
        .map(|a| {
            if a.ends_with(".data") {
                root().join(a).display().to_string()
            } else {
                a.to_string()
            }
        })
        .collect();
    let abs: Vec<&str> = abs.iter().map(|s| s.as_str()).collect();
    let mut ex = abs.clone();
    ex.extend(["-engine", "exact"]);
    let (de, se) = run("perc_exact", "inputs/in.percolate", &ex, &[]);
    let (df, sf) = run("perc_fast", "inputs/in.percolate", &abs, &[]);
    assert!(sf.contains("lmp-rs engine: frozen-bed"));
    // some fines entered the bed before the switch (the rest are parked)
    let active = sf
        .lines()
        .find_map(|l| {
            l.strip_prefix("ENTRY: ")?
                .split_whitespace()
                .next()?
                .parse::<usize>()
                .ok()
        })
        .expect("the ENTRY line");
    assert!(active >= 10, "only {active} fines entered");
    let allowed = multi(&df);
    let n = same_dumps(&de.join("dump.fines"), &df.join("dump.fines"), &allowed);
    assert!(n > 60 * 60, "compared {n} atom-frames");
    assert_eq!(thermo(&se), thermo(&sf));
    // windows that never record positions (every fine replayed to each rebuild step), and
    // short windows that always do: the same bits; and the run did rebuild inside windows
    for (tag, envs) in [
        ("perc_rec0", vec![("LMP_RS_RECORD", "0")]),
        (
            "perc_rec1",
            vec![("LMP_RS_RECORD", "1"), ("LMP_RS_WINDOW", "37")],
        ),
    ] {
        let mut envs = envs;
        envs.push(("LMP_RS_ENGINE_STATS", "1"));
        let (d, s) = run(tag, "inputs/in.percolate", &abs, &envs);
        let got = std::fs::read(d.join("dump.fines")).unwrap();
        let want = std::fs::read(df.join("dump.fines")).unwrap();
        assert!(got == want, "{tag}: dump differs");
        assert_eq!(thermo(&s), thermo(&sf), "{tag}");
        // "engine stats: ... rebuilds N ..." (one line per run): rebuilds inside windows
        let stats = std::fs::read_to_string(d.join("stderr.txt")).unwrap();
        let rebuilds: i64 = stats
            .lines()
            .filter_map(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                let k = w.iter().position(|&x| x == "rebuilds")?;
                w.get(k + 1)?.parse::<i64>().ok()
            })
            .sum();
        assert!(rebuilds > 20, "{tag}: {rebuilds} rebuilds\n{stats}");
    }
}

#[test]
fn runs_that_do_not_qualify_say_why_and_forcing_is_an_error() {
    let dir = common::scratch("frozen_bed_reasons");
    let script = "units si\natom_style sphere\natom_modify map array\nboundary p p p\n\
        comm_modify vel yes\nregion b block 0 0.01 0 0.01 0 0.01\ncreate_box 2 b\n\
        create_atoms 1 single 0.005 0.005 0.005\ncreate_atoms 2 single 0.005 0.005 0.0075\n\
        set type 1 diameter 0.004\nset type 2 diameter 0.0005\nset type 2 density 2500\n\
        set type 1 density 2500\npair_style granular\n\
        pair_coeff * * hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3\n\
        group bed type 1\ngroup fine type 2\nneigh_modify exclude type 2 2\nfix f bed freeze\nfix n fine nve/sphere\n\
        fix l fine langevin 0 0 1 48279\ntimestep 1e-7\nrun 10\n";
    std::fs::write(dir.join("in.reason"), script).unwrap();
    let r = common::run_lmp(&dir, &["-in", "in.reason", "-log", "none"]);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert!(
        r.stdout.contains("lmp-rs engine: exact (frozen-bed engine not used: fix l (langevin) has no frozen-bed form)"),
        "{}",
        r.stdout
    );
    let r = common::run_lmp(
        &dir,
        &["-in", "in.reason", "-log", "none", "-engine", "frozen_bed"],
    );
    assert_ne!(r.code, 0);
    assert!(
        r.stdout.contains("ERROR: The frozen-bed engine cannot take this run: fix l (langevin) has no frozen-bed form"),
        "{}",
        r.stdout
    );
    // the script command does the same as the switch
    let forced = script.replace("run 10", "engine frozen_bed\nrun 10");
    std::fs::write(dir.join("in.forced"), forced).unwrap();
    let r = common::run_lmp(&dir, &["-in", "in.forced", "-log", "none"]);
    assert_ne!(r.code, 0);
    assert!(r
        .stdout
        .contains("ERROR: The frozen-bed engine cannot take this run"));
    let r = common::run_lmp(&dir, &["-in", "in.reason", "-engine", "bogus"]);
    assert_ne!(r.code, 0);
    assert!(
        r.stdout
            .contains("ERROR: Invalid command-line argument: -engine bogus"),
        "{}",
        r.stdout
    );
}
