//! Issue 16: hostile and careless input whose reproducer is too big (or too odd) for a file in
//! `inputs/bad`: generated here. Each run must end with LAMMPS's answer or a clean ERROR —
//! never a panic, a stack overflow or a runaway allocation.
mod common;
use std::path::Path;

fn run(dir: &Path, name: &str, script: &str) -> common::RunOut {
    std::fs::write(dir.join(name), script).unwrap();
    let r = common::run_lmp(dir, &["-in", name, "-log", "none"]);
    assert!(
        !r.stderr.contains("panicked at") && !r.stderr.contains("overflowed its stack"),
        "{}: {}",
        name,
        r.stderr
    );
    r
}

fn error_line(r: &common::RunOut) -> String {
    r.stdout
        .lines()
        .find(|l| l.starts_with("ERROR"))
        .unwrap_or("")
        .to_string()
}

fn printed(r: &common::RunOut, key: &str) -> String {
    r.stdout
        .lines()
        .find_map(|l| l.strip_prefix(key))
        .unwrap_or_else(|| panic!("no '{}' line in\n{}", key, r.stdout))
        .to_string()
}

/// LAMMPS evaluates a 200,000-term sum, 10,000 nested parentheses and a 10,000-deep right
/// nesting; deeper nesting is an ERROR at the documented limit (LAMMPS itself crashes there).
#[test]
fn long_and_deep_formulas() {
    let dir = common::scratch("deepformula");
    let sum = vec!["1"; 200_000].join("+");
    let r = run(
        &dir,
        "sum.in",
        &format!("variable a equal {sum}\nprint \"a = ${{a}}\"\n"),
    );
    assert_eq!(printed(&r, "a = "), "200000");
    let pow = vec!["1"; 100_000].join("^");
    let r = run(
        &dir,
        "pow.in",
        &format!("variable a equal {pow}\nprint \"a = ${{a}}\"\n"),
    );
    assert_eq!(printed(&r, "a = "), "1");
    let n = 10_000;
    let nest = format!("{}1{}", "(".repeat(n), ")".repeat(n));
    let r = run(
        &dir,
        "paren.in",
        &format!("variable a equal {nest}\nprint \"a = ${{a}}\"\n"),
    );
    assert_eq!(printed(&r, "a = "), "1");
    let right = format!("{}1{}", "(1+".repeat(n), ")".repeat(n));
    let r = run(
        &dir,
        "right.in",
        &format!("variable a equal {right}\nprint \"a = ${{a}}\"\n"),
    );
    assert_eq!(printed(&r, "a = "), "10001");
    // an atom-style formula is the same tree, evaluated per atom
    let atoms = vec!["x"; 100_000].join("+");
    let r = run(
        &dir,
        "atom.in",
        &format!(
            "region b block 0 1 0 1 0 1\ncreate_box 1 b\ncreate_atoms 1 single 0.5 0.5 0.5\n\
             variable a atom {atoms}\ncompute s all reduce sum v_a\nthermo_style custom c_s\n\
             mass 1 1\nrun 0\nvariable r equal c_s\nprint \"r = ${{r}}\"\n"
        ),
    );
    assert_eq!(printed(&r, "r = "), "50000");

    let deep = "Variable formula nested too deeply (more than 10000 levels)";
    let n = 100_000;
    let nest = format!("{}1{}", "(".repeat(n), ")".repeat(n));
    for (name, f) in [
        ("paren2.in", nest.clone()),
        ("unary.in", format!("{}1", "-".repeat(n))),
        ("not.in", format!("{}1", "!".repeat(n))),
        (
            "func.in",
            format!("{}1{}", "sqrt(".repeat(n), ")".repeat(n)),
        ),
    ] {
        let r = run(
            &dir,
            name,
            &format!("variable a equal {f}\nprint \"a = ${{a}}\"\n"),
        );
        assert_eq!(r.code, 1, "{}", name);
        assert!(
            error_line(&r).contains(deep),
            "{}: {}",
            name,
            error_line(&r)
        );
    }
    let r = run(&dir, "imm.in", &format!("print \"$({nest})\"\n"));
    assert!(error_line(&r).contains(deep), "{}", error_line(&r));
    let r = run(
        &dir,
        "if.in",
        &format!("if \"{nest} > 0\" then \"print yes\"\n"),
    );
    assert!(
        error_line(&r).contains("If command Boolean nested too deeply"),
        "{}",
        error_line(&r)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Precisions past Rust's 65,535 (glibc takes them): LAMMPS's immediate variable keeps 255
/// characters of its 256-byte buffer, a format-style variable 63; thermo and dump lines are
/// written whole.
#[test]
fn huge_printf_precision() {
    let dir = common::scratch("hugeprec");
    let r = run(
        &dir,
        "p.in",
        "variable x equal 1.5\nprint \"v = $(v_x:%.70000f)\"\nvariable f format x %.70000e\n\
         print \"f = ${f}\"\n\
         region b block 0 1 0 1 0 1\ncreate_box 1 b\ncreate_atoms 1 single 0.5 0.5 0.5\nmass 1 1\n\
         thermo_modify format float %.70000f\ndump d all custom 1 p.dump id x\n\
         dump_modify d format float %.70000f\nrun 0\n",
    );
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert_eq!(printed(&r, "v = "), format!("1.5{}", "0".repeat(252)));
    assert_eq!(printed(&r, "f = "), format!("1.5{}", "0".repeat(60)));
    let dump = std::fs::read_to_string(dir.join("p.dump")).unwrap();
    let atom = dump.lines().last().unwrap();
    assert_eq!(atom, format!("1 0.5{}", "0".repeat(69_999)));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A multi-file dump (`*`) with `dump_modify units yes` starts every file with its units, as
/// LAMMPS 22 Jul 2025 writes them (the headers below are LAMMPS's, from this script); a single
/// file has them once.
#[test]
fn multi_file_dump_units_in_every_file() {
    let dir = common::scratch("multiunits");
    let r = run(
        &dir,
        "mu.in",
        "units si\natom_style sphere\nregion box block 0 0.1 0 0.1 0 0.1 units box\n\
         create_box 1 box\ncreate_atoms 1 random 4 1234 NULL\n\
         set type 1 diameter 0.001 density 1\n\
         dump d all atom 5 d.*.txt\ndump_modify d units yes time yes\n\
         dump c all custom 5 c.*.txt id x\ndump_modify c units yes\n\
         dump s all custom 5 s.txt id x\ndump_modify s units yes\nrun 10\n",
    );
    assert_eq!(r.code, 0, "{}", r.stdout);
    for step in [0, 5, 10] {
        let d = std::fs::read_to_string(dir.join(format!("d.{}.txt", step))).unwrap();
        let time = ["0", "5e-08", "1e-07"][step / 5];
        let want = format!(
            "ITEM: UNITS\nsi\nITEM: TIME\n{}\nITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n4\n",
            time, step
        );
        assert!(d.starts_with(&want), "d.{}.txt:\n{}", step, d);
        let c = std::fs::read_to_string(dir.join(format!("c.{}.txt", step))).unwrap();
        let want = format!("ITEM: UNITS\nsi\nITEM: TIMESTEP\n{}\n", step);
        assert!(c.starts_with(&want), "c.{}.txt:\n{}", step, c);
    }
    let s = std::fs::read_to_string(dir.join("s.txt")).unwrap();
    assert_eq!(s.matches("ITEM: UNITS").count(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Unbounded lines: `include`, `read_data`, `read_dump` and `lmp-rs dump summary` of
/// /dev/zero, and a small .gz data file whose one line is 200 MB, stop with an ERROR at the
/// 64 MiB line bound instead of growing a buffer (LAMMPS crashes or runs out of memory).
#[test]
fn unbounded_lines() {
    let dir = common::scratch("longlines");
    let head = "units si\natom_style sphere\n";
    let boxed = "region box block 0 1 0 1 0 1\ncreate_box 1 box\n";
    for (name, script, want) in [
        (
            "inc.in",
            format!("{head}include /dev/zero\n"),
            "Cannot read input script /dev/zero: line longer than 67108864 bytes",
        ),
        (
            "data.in",
            format!("{head}read_data /dev/zero\n"),
            "Error reading data file /dev/zero after line 0: line longer than 67108864 bytes",
        ),
        (
            "dump.in",
            format!("{head}{boxed}read_dump /dev/zero 0 x y z\n"),
            "line longer than 67108864 bytes",
        ),
    ] {
        let r = run(&dir, name, &script);
        assert_eq!(r.code, 1, "{}", name);
        assert!(
            error_line(&r).contains(want),
            "{}: {}",
            name,
            error_line(&r)
        );
    }
    {
        use std::io::Write;
        let f = std::fs::File::create(dir.join("big.data.gz")).unwrap();
        let mut g = flate2::write::GzEncoder::new(f, flate2::Compression::default());
        g.write_all(b"LAMMPS data\n\n1 atoms\n").unwrap();
        let chunk = vec![b'1'; 1 << 20];
        for _ in 0..200 {
            g.write_all(&chunk).unwrap();
        }
        g.finish().unwrap();
    }
    let r = run(&dir, "gz.in", &format!("{head}read_data big.data.gz\n"));
    assert!(
        error_line(&r).contains("after line 3: line longer than 67108864 bytes"),
        "{}",
        error_line(&r)
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["dump", "summary", "/dev/zero"])
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(text.contains("line longer than 67108864 bytes"), "{}", text);
    assert!(!text.contains("panicked"), "{}", text);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A UTF-8 byte-order mark and a Latin-1 comment, from a file and on standard input: LAMMPS
/// warns once ("Detected non-ASCII characters ...") and runs every line.
#[test]
fn bom_and_latin1_script() {
    let dir = common::scratch("bom");
    let script: &[u8] = b"\xef\xbb\xbfprint \"hello\"\n# caf\xe9 latin1\nprint \"after\"\n";
    std::fs::write(dir.join("bom.in"), script).unwrap();
    let warn = "WARNING: Detected non-ASCII characters in input. Will try to continue by replacing with ASCII equivalents where known.";
    let r = common::run_lmp(&dir, &["-in", "bom.in", "-log", "none"]);
    let stdin = {
        use std::io::Write;
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
            .args(["-log", "none"])
            .current_dir(&dir)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        c.stdin.take().unwrap().write_all(script).unwrap();
        let out = c.wait_with_output().unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    for out in [r.stdout, stdin] {
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(
            lines.iter().filter(|l| l.starts_with(warn)).count(),
            1,
            "{}",
            out
        );
        assert!(
            lines.contains(&"hello") && lines.contains(&"after"),
            "{}",
            out
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `pair_coeff 2 1` is `pair_coeff 1 2` (LAMMPS swaps two plain type numbers I > J);
/// with a wildcard it stays an error.
#[test]
fn pair_coeff_swapped_types() {
    let dir = common::scratch("paircoeffswap");
    let coeff = "hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5";
    let head = "units si\natom_style sphere\ncomm_modify vel yes\nregion box block 0 1 0 1 0 1\n\
                create_box 2 box\npair_style granular\n";
    let r = run(
        &dir,
        "ok.in",
        &format!(
            "{head}pair_coeff 2 1 {coeff}\npair_coeff 1 1 {coeff}\npair_coeff 2 2 {coeff}\nrun 0\n"
        ),
    );
    assert_eq!(r.code, 0, "{}", r.stdout);
    let r = run(&dir, "bad.in", &format!("{head}pair_coeff 2* 1 {coeff}\n"));
    assert!(error_line(&r).contains("Incorrect args for pair coefficients"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Restart fields taken on trust: every 4-byte position of a small restart file overwritten
/// with a huge int, a huge double (record lengths, NTYPES, tags, cutoffs) or NaN must give a
/// clean result (a run or an ERROR), never a panic or a runaway allocation.
#[test]
fn mutated_restart_fields() {
    let dir = common::scratch("restartfields");
    let r = run(
        &dir,
        "w.in",
        "units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\n\
         region box block 0 0.01 0 0.01 0 0.01 units box\ncreate_box 2 box\n\
         create_atoms 1 single 0.002 0.002 0.002 units box\n\
         create_atoms 2 single 0.0029 0.002 0.002 units box\n\
         set type * diameter 0.001 density 2500\npair_style granular\n\
         pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n\
         velocity all set 0.01 0 0\nfix 1 all nve/sphere\ntimestep 1e-6\nrun 5\n\
         write_restart base.restart\n",
    );
    assert_eq!(r.code, 0, "{}", r.stdout);
    let base = std::fs::read(dir.join("base.restart")).unwrap();
    std::fs::write(
        dir.join("r.in"),
        "read_restart m.restart\ncomm_modify vel yes\nfix 1 all nve/sphere\nrun 2\n",
    )
    .unwrap();
    let patterns: [&[u8]; 3] = [
        &i32::MAX.to_le_bytes(),
        &1.0e300f64.to_le_bytes(),
        &f64::NAN.to_le_bytes(),
    ];
    let mut failures = vec![];
    for off in (0..base.len()).step_by(4) {
        for p in patterns {
            if off + p.len() > base.len() {
                continue;
            }
            let mut m = base.clone();
            m[off..off + p.len()].copy_from_slice(p);
            std::fs::write(dir.join("m.restart"), &m).unwrap();
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
                .args(["-in", "r.in", "-log", "none", "-screen", "none"])
                .current_dir(&dir)
                .output()
                .unwrap();
            let code = out.status.code().unwrap_or(-1);
            let err = String::from_utf8_lossy(&out.stderr);
            if code != 0 && code != 1 || err.contains("panicked") {
                failures.push(format!(
                    "offset {} pattern {:?}: exit {} {}",
                    off, p, code, err
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `velocity ... set v_q` with an equal-style variable gives every atom its value (LAMMPS).
#[test]
fn velocity_set_equal_style() {
    let dir = common::scratch("velequal");
    let r = run(
        &dir,
        "v.in",
        "units si\natom_style sphere\natom_modify map array\nregion box block 0 1 0 1 0 1 units box\n\
         create_box 1 box\ncreate_atoms 1 single 0.5 0.5 0.5\ncreate_atoms 1 single 0.2 0.5 0.5\n\
         variable q equal 2.5\nvelocity all set v_q NULL NULL\nprint \"vx=$(vx[1]) $(vx[2])\"\n",
    );
    assert_eq!(printed(&r, "vx="), "2.5 2.5");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `rerun` with the default thermo style (its pe compute) runs as in LAMMPS, whose thermo
/// lines for this script are quoted; lmp-rs stopped with "Energy was not tallied".
#[test]
fn rerun_default_thermo() {
    let dir = common::scratch("rerunthermo");
    let head = "units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\n\
                region box block 0 0.01 0 0.01 0 0.01 units box\ncreate_box 1 box\n\
                create_atoms 1 random 20 5 NULL overlap 0.001 maxtry 100\n\
                set type 1 diameter 0.001 density 2500\npair_style granular\n\
                pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n";
    let r = run(
        &dir,
        "w.in",
        &format!(
            "{head}velocity all set 0.01 0 0\nfix 1 all nve/sphere\ntimestep 1e-6\n\
             dump d all custom 10 w.dump id type x y z vx vy vz\nrun 30\n"
        ),
    );
    assert_eq!(r.code, 0, "{}", r.stdout);
    let r = run(
        &dir,
        "r.in",
        &format!("{head}rerun w.dump dump x y z vx vy vz\n"),
    );
    assert_eq!(r.code, 0, "{}", r.stdout);
    let lines: Vec<&str> = r.stdout.lines().collect();
    let k = lines
        .iter()
        .position(|l| l.trim_start().starts_with("Step"))
        .unwrap();
    assert_eq!(
        lines[k + 1],
        "         0   3.3266725e+12  0              0              1.3089969e-09  0.00087266463"
    );
    assert_eq!(
        lines[k + 2],
        "        30   3.3266725e+12  0              0              1.3089969e-09  0.00087266463"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// bound() of an empty group is LAMMPS's BIG, 1e20 (xmin) and -1e20 (xmax).
#[test]
fn bound_of_empty_group() {
    let dir = common::scratch("emptybound");
    let r = run(
        &dir,
        "b.in",
        "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\ncreate_box 1 box\n\
         group e empty\nprint \"b=$(bound(e,xmin)) $(bound(e,xmax))\"\n",
    );
    assert_eq!(printed(&r, "b="), "1e+20 -1e+20");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two time-integrating fixes on one atom: LAMMPS's warning, where LAMMPS prints it (after the
/// pair mixing line, before the neighbor list info).
#[test]
fn time_integrated_twice_warning() {
    let dir = common::scratch("twiceint");
    let r = run(
        &dir,
        "t.in",
        "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\ncreate_box 1 box\n\
         create_atoms 1 single 0.5 0.5 0.5\nfix 1 all nve/sphere\nfix 2 all nve/sphere\n\
         pair_style granular\n\
         pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n\
         comm_modify vel yes\nset type 1 diameter 0.1 density 1\nrun 0\n",
    );
    let lines: Vec<&str> = r.stdout.lines().collect();
    let w = lines
        .iter()
        .position(|l| *l == "WARNING: One or more atoms are time integrated more than once")
        .unwrap_or_else(|| panic!("{}", r.stdout));
    assert!(lines[w + 1].starts_with("For more information see https://docs.lammps.org/err0032"));
    assert!(lines[w - 1].starts_with("Generated 0 of 0 mixed pair_coeff terms"));
    assert_eq!(lines[w + 2], "Neighbor list info ...");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wall_history_is_not_sized_by_the_largest_tag() {
    // one atom with ID 10^9 on a fix wall/gran wall: the wall's history lives in records by
    // tag (the dense table would need 10^9 of them); the run and its restart file complete
    let dir = common::scratch("hostile_walltag");
    std::fs::write(
        dir.join("data.bigtag"),
        "LAMMPS data file\n\n2 atoms\n1 atom types\n\n0 0.01 xlo xhi\n0 0.01 ylo yhi\n0 0.01 zlo zhi\n\n\
         Atoms # sphere\n\n1 1 0.001 2500 0.005 0.005 0.0004 0 0 0\n\
         1000000000 1 0.001 2500 0.003 0.005 0.0003 0 0 0\n",
    )
    .unwrap();
    let script = "units si\natom_style sphere\natom_modify map hash\nboundary p p f\n\
        comm_modify vel yes\nread_data data.bigtag\npair_style granular\n\
        pair_coeff * * hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3\n\
        fix n all nve/sphere\nfix g all gravity 9.81 vector 0 0 -1\n\
        fix w all wall/gran granular hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 zplane 0 NULL\n\
        timestep 1e-6\nthermo 100\nrun 300\nwrite_restart r.bin\nclear\nread_restart r.bin\n\
        fix w all wall/gran granular hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 zplane 0 NULL\n\
        fix n all nve/sphere\ntimestep 1e-6\nrun 10\n";
    let r = run(&dir, "in.walltag", script);
    assert_eq!(r.code, 0, "{}", r.stdout);
    assert!(r.stdout.contains("Total wall time"), "{}", r.stdout);
    assert!(std::fs::metadata(dir.join("r.bin")).unwrap().len() < 1 << 20);
}
