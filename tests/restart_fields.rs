//! Issue 16: every field of a restart file is checked when it is read. A file written by
//! lmp-rs is edited field by field (the header walked by its flags, the atom records found
//! by their coordinates) and each edit must give its own `ERROR` — LAMMPS's message where
//! LAMMPS checks the same thing (checked against LAMMPS 22 Jul 2025: atoms outside a
//! non-periodic box, duplicate, negative and too-big IDs), a named field otherwise — or run
//! as LAMMPS runs it (a 64-bit ID is read as LAMMPS's 32-bit tagint). Every truncation of
//! the file is an ERROR too.
mod common;
use std::path::Path;

const WRITE: &str = "units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\n\
    boundary p f p\nregion box block 0 0.01 0 0.01 0 0.01 units box\ncreate_box 2 box\n\
    create_atoms 1 single 0.0021 0.0032 0.0043 units box\n\
    create_atoms 2 single 0.0029 0.0032 0.0043 units box\n\
    set type * diameter 0.001 density 2500\npair_style granular\n\
    pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n\
    atom_modify sort 100 0.002\ncomm_modify cutoff 0.003\n\
    fix 1 all nve/sphere\ntimestep 1e-6\nrun 0\nwrite_restart base.restart\n";

const READ: &str = "read_restart m.restart\ncomm_modify vel yes\nfix 1 all nve/sphere\nrun 2\n";

fn lmp(dir: &Path, script: &str) -> common::RunOut {
    std::fs::write(dir.join("in.x"), script).unwrap();
    common::run_lmp(dir, &["-in", "in.x", "-log", "none", "-nocite"])
}

fn error_line(r: &common::RunOut) -> String {
    r.stdout
        .lines()
        .find(|l| l.starts_with("ERROR"))
        .unwrap_or("")
        .to_string()
}

/// Header payload kinds (LAMMPS's `write_restart` header, the flags lmp-rs writes).
#[derive(Clone, Copy, PartialEq, Debug)]
enum Kind {
    Int,
    Big,
    Dbl,
    Str,
    IntVec,
    DblVec,
    Style,
}

fn kind(flag: i32) -> Kind {
    use Kind::*;
    match flag {
        0 | 4 => Str,
        5 | 16 | 18 | 21 | 24 | 27 | 66..=69 | 71 => Big,
        8 | 14 => IntVec,
        31 | 32 | 36 | 37 | 49 | 74 => DblVec,
        15 => Style,
        33..=35 | 50 | 55 | 57 | 70 => Dbl,
        _ => Int,
    }
}

/// Offset of the value of header field `flag` (of its first element for a vector).
fn field(b: &[u8], flag: i32) -> usize {
    let i32_at = |o: usize| i32::from_le_bytes(b[o..o + 4].try_into().unwrap());
    let mut o = 16 + 8; // magic, endian, revision
    loop {
        let f = i32_at(o);
        o += 4;
        assert_ne!(f, -1, "flag {flag} not in the header");
        let k = kind(f);
        let value_at = match k {
            Kind::IntVec | Kind::DblVec => o + 4,
            _ => o,
        };
        if f == flag {
            return value_at;
        }
        o += match k {
            Kind::Int => 4,
            Kind::Big | Kind::Dbl => 8,
            Kind::Str => 4 + i32_at(o) as usize,
            Kind::IntVec => 4 + 4 * i32_at(o) as usize,
            Kind::DblVec => 4 + 8 * i32_at(o) as usize,
            Kind::Style => {
                let mut p = o + 4 + i32_at(o) as usize;
                let n = i32_at(p);
                p += 4;
                for _ in 0..n {
                    p += 4 + i32_at(p) as usize;
                }
                p - o
            }
        };
    }
}

/// Offset of the record (its length word) of the atom whose x is `x`.
fn record(b: &[u8], x: f64) -> usize {
    let pat = x.to_le_bytes();
    let at = b.windows(8).position(|w| w == pat).expect("atom record");
    at - 8
}

enum V {
    I(i32),
    B(i64),
    D(f64),
}

fn patched(base: &[u8], at: usize, v: V) -> Vec<u8> {
    let mut m = base.to_vec();
    match v {
        V::I(x) => m[at..at + 4].copy_from_slice(&x.to_le_bytes()),
        V::B(x) => m[at..at + 8].copy_from_slice(&x.to_le_bytes()),
        V::D(x) => m[at..at + 8].copy_from_slice(&x.to_le_bytes()),
    }
    m
}

#[test]
fn each_field_is_checked() {
    let dir = common::scratch("restartcheck");
    let w = lmp(&dir, WRITE);
    assert_eq!(w.code, 0, "{}", w.stdout);
    let base = std::fs::read(dir.join("base.restart")).unwrap();
    // the unedited file reads and runs
    std::fs::write(dir.join("m.restart"), &base).unwrap();
    let r = lmp(&dir, READ);
    assert_eq!(r.code, 0, "{}", r.stdout);
    let a1 = record(&base, 0.0021);
    let a2 = record(&base, 0.0029);
    let f = |flag| field(&base, flag);
    // the pair section: the first type pair's (set 1, cutoff -1, model 0), and the first
    // coefficient of the hertz/material model (E = 1e6)
    let entry: Vec<u8> = [
        &1i32.to_le_bytes()[..],
        &(-1.0f64).to_le_bytes(),
        &0i32.to_le_bytes(),
    ]
    .concat();
    let cut = base
        .windows(16)
        .position(|w| w == entry.as_slice())
        .expect("pair entry")
        + 4;
    let emod = base
        .windows(8)
        .position(|w| w == 1e6f64.to_le_bytes())
        .expect("E");
    // (edit, what the ERROR line must contain; "" = runs as LAMMPS runs it)
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "ntimestep",
            patched(&base, f(5), V::B(-5)),
            "Invalid timestep -5 in restart file",
        ),
        (
            "dimension",
            patched(&base, f(6), V::I(7)),
            "Invalid dimension 7 in restart file",
        ),
        (
            "dimension -1",
            patched(&base, f(6), V::I(-1)),
            "Invalid dimension -1 in restart file",
        ),
        (
            "nprocs",
            patched(&base, f(7), V::I(1 << 30)),
            "Invalid number of processors",
        ),
        // z lower face 'f', upper still 'p'
        (
            "boundary",
            patched(&base, f(14) + 16, V::I(1)),
            "Both sides of boundary must be periodic",
        ),
        (
            "boundary code",
            patched(&base, f(14), V::I(9)),
            "Invalid flag in header section",
        ),
        (
            "natoms",
            patched(&base, f(16), V::B(-1)),
            "Invalid number of atoms -1 in restart file",
        ),
        (
            "natoms huge",
            patched(&base, f(16), V::B(1 << 40)),
            "Invalid number of atoms",
        ),
        (
            "natoms 3",
            patched(&base, f(16), V::B(3)),
            "Did not assign all restart atoms correctly",
        ),
        (
            "ntypes",
            patched(&base, f(17), V::I(0)),
            "Invalid number of atom types 0 in restart file",
        ),
        // the pair section holds one entry per type pair: misread with fewer types
        (
            "ntypes 1",
            patched(&base, f(17), V::I(1)),
            "Invalid flag in force field section of restart file",
        ),
        (
            "boxlo nan",
            patched(&base, f(31), V::D(f64::NAN)),
            "Box bounds are invalid or missing",
        ),
        (
            "boxhi inf",
            patched(&base, f(32) + 8, V::D(f64::INFINITY)),
            "Box bounds are invalid or missing",
        ),
        (
            "boxhi < boxlo",
            patched(&base, f(32) + 16, V::D(-1.0)),
            "Box bounds are invalid or missing",
        ),
        (
            "timestep",
            patched(&base, f(50), V::D(f64::INFINITY)),
            "Invalid timestep size inf in restart file",
        ),
        (
            "sortfreq",
            patched(&base, f(54), V::I(-3)),
            "Invalid atom sort frequency -3 in restart file",
        ),
        (
            "sortbin",
            patched(&base, f(55), V::D(-1.0)),
            "Invalid atom sort bin size -1 in restart file",
        ),
        (
            "sortbin nan",
            patched(&base, f(55), V::D(f64::NAN)),
            "Invalid atom sort bin size NaN",
        ),
        (
            "comm cutoff",
            patched(&base, f(57), V::D(f64::INFINITY)),
            "Invalid communication cutoff inf",
        ),
        (
            "comm cutoff <0",
            patched(&base, f(57), V::D(-2.0)),
            "Invalid communication cutoff -2",
        ),
        (
            "atime",
            patched(&base, f(70), V::D(f64::NAN)),
            "Invalid elapsed time NaN in restart file",
        ),
        (
            "atimestep",
            patched(&base, f(71), V::B(-1)),
            "Invalid timestep of the elapsed time -1",
        ),
        // atoms: y is non-periodic ('f'): outside the box the atom is on no process (LAMMPS)
        (
            "y outside",
            patched(&base, a2 + 16, V::D(0.02)),
            "Did not assign all restart atoms correctly",
        ),
        (
            "y at hi",
            patched(&base, a2 + 16, V::D(0.01)),
            "Did not assign all restart atoms correctly",
        ),
        (
            "y nan",
            patched(&base, a2 + 16, V::D(f64::NAN)),
            "Did not assign all restart atoms correctly",
        ),
        // x is periodic: infinite cannot be wrapped (LAMMPS hangs); outside is kept (LAMMPS)
        (
            "x inf",
            patched(&base, a2 + 8, V::D(f64::INFINITY)),
            "Did not assign all restart atoms correctly",
        ),
        ("x outside", patched(&base, a2 + 8, V::D(0.011)), ""),
        (
            "tag duplicate",
            patched(&base, a2 + 32, V::B(1)),
            "Duplicate atom IDs exist",
        ),
        (
            "tag too big",
            patched(&base, a2 + 32, V::B(i32::MAX as i64)),
            "One or more atom IDs are too big",
        ),
        (
            "tag negative",
            patched(&base, a2 + 32, V::B(-3)),
            "One or more Atom IDs are negative",
        ),
        (
            "tag zero",
            patched(&base, a1 + 32, V::B(0)),
            "One or more atom IDs are zero",
        ),
        // LAMMPS reads the ID as a 32-bit tagint: 5e9 is 705032704 there, and runs
        (
            "tag 64-bit",
            patched(&base, a2 + 32, V::B(5_000_000_000)),
            "",
        ),
        (
            "type",
            patched(&base, a2 + 40, V::B(3)),
            "Invalid atom type 3 in restart file",
        ),
        (
            "type 0",
            patched(&base, a2 + 40, V::B(0)),
            "Invalid atom type 0 in restart file",
        ),
        (
            "pair cutoff",
            patched(&base, cut, V::D(f64::INFINITY)),
            "Invalid pair cutoff inf in restart file",
        ),
        (
            "pair cutoff nan",
            patched(&base, cut, V::D(f64::NAN)),
            "Invalid pair cutoff NaN in restart file",
        ),
        (
            "model coefficient",
            patched(&base, emod, V::D(f64::NAN)),
            "Invalid coefficient NaN of the hertz/material model in restart file",
        ),
        (
            "record length",
            patched(&base, a1, V::D(1e300)),
            "Incomplete or corrupted LAMMPS restart file",
        ),
        (
            "record length short",
            patched(&base, a1, V::D(3.0)),
            "Incomplete or corrupted LAMMPS restart file",
        ),
    ];
    let mut failures = vec![];
    for (what, bytes, want) in &cases {
        std::fs::write(dir.join("m.restart"), bytes).unwrap();
        let r = lmp(&dir, READ);
        let e = error_line(&r);
        let ok = if want.is_empty() {
            r.code == 0
        } else {
            r.code == 1 && e.contains(want)
        };
        if !ok || r.stderr.contains("panicked") {
            failures.push(format!(
                "{what}: exit {} '{e}' (want '{want}')\n{}",
                r.code, r.stderr
            ));
        }
    }
    // LAMMPS prints the atoms it assigned before the count check
    std::fs::write(dir.join("m.restart"), patched(&base, a2 + 16, V::D(0.02))).unwrap();
    let r = lmp(&dir, READ);
    assert!(
        r.stdout.contains("  1 atoms\nERROR: Did not assign"),
        "{}",
        r.stdout
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every truncation of a restart file (at 8-byte steps, and each of the last 20 bytes) is an
/// ERROR.
#[test]
fn every_truncation_is_an_error() {
    let dir = common::scratch("restarttrunc");
    let w = lmp(&dir, WRITE);
    assert_eq!(w.code, 0, "{}", w.stdout);
    let base = std::fs::read(dir.join("base.restart")).unwrap();
    let mut cuts: Vec<usize> = (0..base.len()).step_by(8).collect();
    cuts.extend(base.len().saturating_sub(20)..base.len());
    std::fs::write(dir.join("in.r"), READ).unwrap();
    let mut failures = vec![];
    for n in cuts {
        std::fs::write(dir.join("m.restart"), &base[..n]).unwrap();
        let r = common::run_lmp(&dir, &["-in", "in.r", "-log", "none"]);
        let e = error_line(&r);
        if r.code != 1
            || !(e.contains("Incomplete or corrupted LAMMPS restart file")
                || e.contains("Invalid LAMMPS restart file"))
        {
            failures.push(format!("{n} bytes: exit {} '{e}' {}", r.code, r.stderr));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same ID check on a data file, with LAMMPS 22 Jul 2025's wording (checked against it).
#[test]
fn data_file_ids_too_big() {
    let dir = common::scratch("dataids");
    std::fs::write(
        dir.join("d.data"),
        "LAMMPS data file\n\n2 atoms\n1 atom types\n\n0 0.01 xlo xhi\n0 0.01 ylo yhi\n\
         0 0.01 zlo zhi\n\nAtoms # sphere\n\n2147483647 1 0.001 2500 0.002 0.002 0.002\n\
         2 1 0.001 2500 0.005 0.005 0.005\n",
    )
    .unwrap();
    let r = lmp(&dir, "units si\natom_style sphere\nread_data d.data\n");
    assert!(
        error_line(&r).starts_with("ERROR: One or more atom IDs are too big"),
        "{}",
        r.stdout
    );
    let _ = std::fs::remove_dir_all(&dir);
}
