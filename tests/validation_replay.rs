//! Replays every case in `inputs/validation/` through the lmp-rs binary and compares its
//! outputs with the real LAMMPS's, as committed in `reference/<case>/` by
//! `tools/make_reference.py` — no Python or LAMMPS needed.
//!
//! Exact cases compare every dump value bitwise and other text outputs (print files) byte for
//! byte; tol cases use the header's atol/rtol. Stat cases (long chaotic runs) are compared
//! statistically by `tools/validate.py`; here they must only run to completion. Cases listed in
//! `inputs/validation/PASSING` must agree; the others are reported and do not fail the test.
use lmp_rs::dump::DumpReader;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Case {
    name: String,
    mode: String,
    atol: f64,
    rtol: f64,
    vars: Vec<(String, String)>,
    lmprs_args: Vec<String>,
}

fn parse_header(path: &Path) -> Case {
    let text = std::fs::read_to_string(path).expect("read case");
    let name = path.file_stem().unwrap().to_string_lossy().to_string();
    let mut c = Case {
        name,
        mode: "exact".into(),
        atol: 0.0,
        rtol: 0.0,
        vars: vec![],
        lmprs_args: vec![],
    };
    let mut tol_given = (false, false);
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("# validate:") else {
            continue;
        };
        for kv in rest.split_whitespace() {
            let Some((k, v)) = kv.split_once('=') else {
                continue;
            };
            match k {
                "mode" => c.mode = v.to_string(),
                "vars" => {
                    for item in v.split(',').filter(|x| !x.is_empty()) {
                        let (n, val) = item.split_once(':').expect("vars=NAME:VALUE");
                        c.vars.push((n.to_string(), val.to_string()));
                    }
                }
                "lmprs_args" => {
                    c.lmprs_args = v
                        .split(',')
                        .filter(|x| !x.is_empty())
                        .map(String::from)
                        .collect()
                }
                "atol" => {
                    c.atol = v.parse().expect("atol");
                    tol_given.0 = true
                }
                "rtol" => {
                    c.rtol = v.parse().expect("rtol");
                    tol_given.1 = true
                }
                _ => {}
            }
        }
    }
    if c.mode == "tol" {
        if !tol_given.0 {
            c.atol = 1e-12;
        }
        if !tol_given.1 {
            c.rtol = 1e-9;
        }
    }
    c
}

/// Frames of a dump keyed by timestep, each a map id -> row.
fn read_dump(path: &Path) -> Result<Vec<(i64, Vec<String>, HashMap<i64, Vec<f64>>)>, String> {
    let mut r = DumpReader::open(path.to_str().unwrap()).map_err(|e| e.to_string())?;
    let mut out = vec![];
    while let Some(f) = r.next_frame().map_err(|e| e.to_string())? {
        let idc = f.col("id");
        let mut rows = HashMap::new();
        for i in 0..f.natoms as usize {
            let key = match idc {
                Some(c) => f.get(i, c) as i64,
                None => i as i64,
            };
            rows.insert(key, f.row(i).to_vec());
        }
        out.push((f.timestep, f.columns.clone(), rows));
    }
    Ok(out)
}

fn compare_dumps(a: &Path, b: &Path, atol: f64, rtol: f64) -> Result<(), String> {
    let fa = read_dump(a)?;
    let fb = read_dump(b)?;
    if fa.len() != fb.len() {
        return Err(format!(
            "{}: {} frames vs {} in LAMMPS",
            a.display(),
            fb.len(),
            fa.len()
        ));
    }
    for ((ta, ca, ra), (tb, cb, rb)) in fa.iter().zip(fb.iter()) {
        if ta != tb || ca != cb || ra.len() != rb.len() {
            return Err(format!(
                "{}: frame layout differs at step {} / {}",
                a.display(),
                ta,
                tb
            ));
        }
        for (id, va) in ra {
            let vb = rb
                .get(id)
                .ok_or_else(|| format!("atom {} missing at step {}", id, ta))?;
            for (k, (x, y)) in va.iter().zip(vb.iter()).enumerate() {
                let ok = if atol == 0.0 && rtol == 0.0 {
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())
                } else {
                    (x - y).abs() <= atol + rtol * x.abs().max(y.abs())
                };
                if !ok {
                    return Err(format!(
                        "{}: step {} atom {} column {}: LAMMPS {:e} lmp-rs {:e}",
                        a.file_name().unwrap().to_string_lossy(),
                        ta,
                        id,
                        ca[k],
                        x,
                        y
                    ));
                }
            }
        }
    }
    Ok(())
}

fn run_case(root: &Path, case: &Case) -> Result<(), String> {
    let dir = std::env::temp_dir().join(format!(
        "lmp-rs-replay-{}-{}",
        std::process::id(),
        case.name
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    for e in std::fs::read_dir(root.join("inputs/validation")).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let input = format!("{}.in", case.name);
    let mut args: Vec<&str> = vec![
        "-in",
        &input,
        "-log",
        "log.lammps",
        "-screen",
        "none",
        "-nocite",
    ];
    for (n, v) in &case.vars {
        args.extend(["-var", n.as_str(), v.as_str()]);
    }
    args.extend(case.lmprs_args.iter().map(|s| s.as_str()));
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(&args)
        .current_dir(&dir)
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
        let tail: Vec<&str> = log.lines().rev().take(3).collect();
        return Err(format!("lmp-rs failed ({}): {:?}", out.status, tail));
    }
    if case.mode == "stat" {
        return Ok(());
    }
    let refdir = root.join("reference").join(&case.name);
    for e in std::fs::read_dir(&refdir).map_err(|e| e.to_string())? {
        let p = e.unwrap().path();
        let fname = p.file_name().unwrap().to_string_lossy().to_string();
        if fname == "meta.json" || fname == "log.lammps" {
            continue;
        }
        let mine = dir.join(&fname);
        if !mine.exists() {
            return Err(format!("lmp-rs did not write {}", fname));
        }
        if fname.starts_with("dump") {
            compare_dumps(&p, &mine, case.atol, case.rtol)?;
        } else if case.mode == "exact" {
            let a = std::fs::read(&p).unwrap();
            let b = std::fs::read(&mine).unwrap();
            if a != b {
                return Err(format!("{} differs byte-wise from LAMMPS's", fname));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}

#[test]
fn validation_cases_against_reference() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let passing: Vec<String> = std::fs::read_to_string(root.join("inputs/validation/PASSING"))
        .unwrap_or_default()
        .lines()
        .map(|l| l.split('#').next().unwrap().trim().to_string())
        .filter(|l| !l.is_empty())
        .collect();
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root.join("inputs/validation"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().map(|x| x == "in").unwrap_or(false))
        .collect();
    cases.sort();
    assert!(
        cases.len() >= 25,
        "issue 5 asks for at least 25 validation cases"
    );
    let mut failures = vec![];
    for p in &cases {
        let c = parse_header(p);
        match run_case(&root, &c) {
            Ok(()) => println!("agree    {} ({})", c.name, c.mode),
            Err(e) => {
                let required = passing.contains(&c.name);
                println!(
                    "{} {} ({}): {}",
                    if required { "FAIL    " } else { "pending " },
                    c.name,
                    c.mode,
                    e
                );
                if required {
                    failures.push(c.name.clone());
                }
            }
        }
    }
    for name in &passing {
        assert!(
            cases
                .iter()
                .any(|p| p.file_stem().unwrap().to_string_lossy() == *name),
            "PASSING lists unknown case {}",
            name
        );
    }
    assert!(
        failures.is_empty(),
        "required validation cases disagree with LAMMPS: {:?}",
        failures
    );
}
