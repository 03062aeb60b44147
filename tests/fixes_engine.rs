//! The fixes of `src/modify/fix/` through the whole engine (the `lmp-rs` binary):
//! golden wall/gran and langevin cases of `shared/golden/granular_cases.json` replayed bit for
//! bit, and LAMMPS 22Jul2025's error messages for bad fix commands.
use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lmp-rs-fixes-{}-{}", name, std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `script` in `dir`; returns (exit code, screen output).
fn run(dir: &Path, script: &str) -> (i32, String) {
    std::fs::write(dir.join("in.test"), script).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", "in.test", "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap();
    let mut s = String::from_utf8_lossy(&out.stdout).to_string();
    s.push_str(&String::from_utf8_lossy(&out.stderr));
    (out.status.code().unwrap_or(-1), s)
}

/// Frames of a text custom dump: step -> id -> column -> value.
fn read_dump(path: &Path) -> HashMap<i64, HashMap<i64, HashMap<String, f64>>> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut frames = HashMap::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].starts_with("ITEM: TIMESTEP") {
            let step: i64 = lines[i + 1].trim().parse().unwrap();
            let n: usize = lines[i + 3].trim().parse().unwrap();
            let cols: Vec<String> = lines[i + 8]
                .split_whitespace()
                .skip(2)
                .map(|s| s.to_string())
                .collect();
            let mut atoms = HashMap::new();
            for l in &lines[i + 9..i + 9 + n] {
                let vals: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
                let row: HashMap<String, f64> =
                    cols.iter().cloned().zip(vals.iter().copied()).collect();
                atoms.insert(row["id"] as i64, row);
            }
            frames.insert(step, atoms);
            i += 9 + n;
        } else {
            i += 1;
        }
    }
    frames
}

fn golden_case(name: &str) -> Value {
    let p = lmp_rs::testutil::granular_cases_path();
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    doc["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap()
        .clone()
}

/// Runs the golden input of `name` and compares every dumped value with the golden output.
fn replay_golden(name: &str) {
    let case = golden_case(name);
    let dir = scratch(name);
    let (rc, out) = run(&dir, case["input"].as_str().unwrap());
    assert_eq!(rc, 0, "{name}: {out}");
    let frames = read_dump(&dir.join(format!("{name}.dump")));
    let cols = [
        ("x", ["x", "y", "z"]),
        ("v", ["vx", "vy", "vz"]),
        ("omega", ["omegax", "omegay", "omegaz"]),
        ("f", ["fx", "fy", "fz"]),
        ("torque", ["tqx", "tqy", "tqz"]),
    ];
    let mut n = 0;
    for (step, atoms) in case["output"].as_object().unwrap() {
        let step: i64 = step.parse().unwrap();
        let frame = frames
            .get(&step)
            .unwrap_or_else(|| panic!("{name}: no dump at step {step}"));
        for a in atoms.as_array().unwrap() {
            let id = a["id"].as_i64().unwrap();
            for (key, names) in cols {
                for k in 0..3 {
                    let want = a[key][k].as_f64().unwrap();
                    let got = frame[&id][names[k]];
                    assert_eq!(
                        want.to_bits(),
                        got.to_bits(),
                        "{name} step {step} atom {id} {}: golden {want:e} lmp-rs {got:e}",
                        names[k]
                    );
                    n += 1;
                }
            }
        }
    }
    assert!(n > 0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn golden_single_step_wall() {
    replay_golden("single_step_wall");
}

#[test]
fn golden_wall_drop() {
    replay_golden("wall_drop");
}

#[test]
fn golden_langevin_omega_zero_scale() {
    replay_golden("langevin_omega_zero_scale");
}

const BASE: &str = "units si
atom_style sphere
atom_modify map array sort 0 0.0
comm_modify vel yes
boundary p p f
region box block 0 0.01 0 0.01 0 0.01 units box
create_box 1 box
create_atoms 1 single 0.003 0.005 0.008 units box
create_atoms 1 single 0.007 0.005 0.005 units box
set type 1 diameter 0.001 density 2500
pair_style granular
pair_coeff * * hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 damping coeff_restitution
fix 1 all nve/sphere
timestep 1e-5
variable z1 equal z[1]
";

/// LAMMPS 22Jul2025's messages (established by running it) for bad fix commands; the
/// command is followed by `run 10`.
#[test]
fn fix_error_messages() {
    let cases: &[(&str, &str)] = &[
        ("fix avt all ave/time 10 5 100 c_nope", "Compute ID nope for fix ave/time does not exist"),
        ("fix avt all ave/time 10 5 100 v_nope", "Variable name nope for fix ave/time does not exist"),
        ("fix avt all ave/time 10 5 100 f_nope", "Fix ID nope for fix ave/time does not exist"),
        ("fix avt all ave/time 10 11 100 v_z1", "Inconsistent fix ave/time nevery/nrepeat/nfreq values"),
        ("fix avt all ave/time 10 5 95 v_z1", "Inconsistent fix ave/time nevery/nrepeat/nfreq values"),
        ("fix avt all ave/time 10 5 100 v_z1 overwrite", "Fix ave/time overwrite keyword requires ave running setting"),
        ("fix avt all ave/time 10 5 100 v_z1\nreset_timestep 10", "Cannot reset timestep with time-dependent fix ave/time defined"),
        ("fix l all langevin 1 1 0.1 0", "Illegal fix langevin command"),
        ("fix l all langevin 1 1 0.1 900000001", "ERROR on proc 0: Invalid seed for Marsaglia random # generator"),
        ("fix l all langevin 1 1 0 5", "Fix langevin period must be > 0.0"),
        ("fix l all langevin 1 1 0.1 5 angmom 3", "Fix langevin angmom requires atom style ellipsoid"),
        ("fix l all langevin 1 1 0.1 5 gjf vhalf", "fix langevin gjf vhalf is not supported by lmp-rs"),
        ("fix l all langevin v_nope 1 0.1 5", "Variable name nope for fix langevin does not exist"),
        ("fix l all langevin 1 1 0.1 5 scale 3 1.0", "Illegal fix langevin command"),
        ("fix l all langevin 1 1 0.1 5 zero maybe", "Expected boolean parameter instead of 'maybe' in input script or data file"),
        ("fix l all langevin 1 1 0.1 5 bogus", "Illegal fix langevin command"),
        ("fix v all viscous 1 scale 2 1", "Illegal fix viscous command"),
        ("fix w all wall/gran granular hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 xplane 0 NULL", "Cannot use wall in periodic dimension"),
        ("fix w all wall/gran granular hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 zplane 0 NULL bogus", "Illegal fix wall/gran command"),
        ("fix w all wall/gran granular hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1.0 0.3", "Illegal fix wall/gran command"),
        ("fix w all wall/gran granular hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 zplane 0 NULL shear z 1", "Invalid shear direction for fix wall/gran"),
        ("fix h all halt 10 v_z1 << 3", "Invalid fix halt operator <<"),
        ("fix h all halt 0 v_z1 < 3", "Illegal fix halt command: nevery must be > 0"),
        ("fix h all halt 10 v_nope < 3", "Could not find fix halt variable name nope"),
        ("fix p all print 0 hi", "Illegal fix print nevery value 0; must be > 0"),
        ("fix p all print 10 hi bogus", "Unknown fix print keyword: bogus"),
        ("fix a all adapt 10 atom diameter v_z1 bogus", "Unknown fix adapt keyword bogus"),
        ("fix a all adapt 10 atom diameter 0.3", "Argument must be variable not 0.3"),
        ("fix a all adapt 10 atom diameter v_z1", "Fix adapt changes atom radii but atom_style sphere is not dynamic"),
    ];
    let dir = scratch("errors");
    for (cmd, msg) in cases {
        let (rc, out) = run(&dir, &format!("{BASE}{cmd}\nrun 10\n"));
        assert_ne!(rc, 0, "{cmd}: expected an error\n{out}");
        let line = out
            .lines()
            .find(|l| l.starts_with("ERROR"))
            .unwrap_or_else(|| panic!("{cmd}: no ERROR line in\n{out}"));
        assert!(line.contains(msg), "{cmd}:\n  got  {line}\n  want {msg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `fix halt ... error hard` is an error carrying LAMMPS's message; `error continue` lets the
/// next run proceed and `error soft` skips it (LAMMPS prints nothing for a skipped run).
#[test]
fn fix_halt_modes() {
    let dir = scratch("halt");
    let (rc, out) = run(
        &dir,
        &format!("{BASE}fix g all gravity 9.81 vector 0 0 -1\nfix h all halt 10 v_z1 < 0.0079 error hard\nrun 500\n"),
    );
    assert_ne!(rc, 0);
    assert!(out.contains(
        "ERROR: Fix halt condition for fix-id h met on step 460 with value 0.007896210200000019"
    ), "{out}");
    for (mode, loops) in [("continue", 2), ("soft", 1)] {
        let (rc, out) = run(
            &dir,
            &format!("{BASE}fix g all gravity 9.81 vector 0 0 -1\nfix h all halt 10 v_z1 < 0.0079 error {mode} message no\nrun 500\nrun 20\n"),
        );
        assert_eq!(rc, 0, "{out}");
        assert!(!out.contains("Fix halt condition"), "{out}");
        assert!(out.contains("Loop time of"), "{out}");
        assert!(out.contains("for 460 steps"), "{out}");
        assert_eq!(out.matches("Loop time of").count(), loops, "{mode}: {out}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
