//! Dump library against LAMMPS's golden dumps: reading, byte-identical round trips, gzip,
//! error reporting, the dump tool, and a deterministic mutation fuzz (no panics).

use lmp_rs::dump::{cli, resolve_formats, DumpKind, DumpReader, DumpWriter, Frame};
use std::path::{Path, PathBuf};

mod common;

/// The shared folder: `$LMP_SHARED`, else `<crate>/../shared`, else `/work/shared`.
fn shared_dir() -> PathBuf {
    if let Ok(p) = std::env::var("LMP_SHARED") {
        return PathBuf::from(p);
    }
    let local = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared");
    if local.join("golden").is_dir() {
        return local;
    }
    PathBuf::from("/work/shared")
}

fn formats() -> PathBuf {
    shared_dir().join("golden/formats")
}

fn samples() -> PathBuf {
    shared_dir().join("golden/ecosystem/samples")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lmp_rs_dump_lib_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn read_all(path: &Path, keep: bool) -> Result<Vec<Frame>, lmp_rs::dump::DumpError> {
    DumpReader::open(path.to_str().unwrap())?
        .keep_text(keep)
        .collect()
}

fn rewrite(frames: &[Frame], use_raw: bool) -> Vec<u8> {
    let mut w = DumpWriter::in_memory();
    w.use_raw = use_raw;
    for f in frames {
        w.write_frame(f).unwrap();
    }
    w.into_bytes().unwrap()
}

/// Golden dumps LAMMPS wrote with default formats: re-rendering the parsed values must give
/// the same bytes (no raw text), proving `%g` of a parsed `%g` text is that text.
const DEFAULT_FORMAT_DUMPS: &[&str] = &[
    "dump.atom",
    "dump.custom",
    "dump.custom.gz.decompressed.txt",
    "dump.0.custom",
    "dump.10.custom",
    "dump.tri",
    "dump.tri.atom",
    "dump.tri_m",
    "dump.local",
    "dump.xyz",
    "dump.xyz_elem",
    "dump.sorted",
    "dump.sort_desc",
    "dump.sort_type",
    "dump.colname",
    "dump.atom_opts",
    "dump.after_read",
    "dump.00000.pad",
    "dump.00002.pad",
];

#[test]
fn golden_dumps_reprint_identically_from_values() {
    let dir = formats();
    if common::skip_without(&dir) {
        return;
    }
    for name in DEFAULT_FORMAT_DUMPS {
        let p = dir.join(name);
        let frames = read_all(&p, false).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!frames.is_empty(), "{name}");
        let want = std::fs::read(&p).unwrap();
        let got = rewrite(&frames, false);
        assert_eq!(
            String::from_utf8_lossy(&got),
            String::from_utf8_lossy(&want),
            "{name}"
        );
    }
}

#[test]
fn every_golden_dump_round_trips_with_raw_text() {
    let mut files = Vec::new();
    for dir in [formats(), formats().join("readdump_variants"), samples()] {
        let Ok(rd) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in rd.flatten() {
            let n = e.file_name().to_string_lossy().to_string();
            if (n.starts_with("dump.") || n.ends_with(".lammpstrj") || n.ends_with(".lammpstrj.gz"))
                && !n.ends_with(".yaml")
                && n != "dump.badspacing"
            {
                files.push(e.path());
            }
        }
    }
    if files.is_empty() && common::skip_without(&formats().join("dump.atom")) {
        return;
    }
    let mut checked = 0;
    for p in files {
        let name = p.display().to_string();
        if name.ends_with("dump.noheader") {
            // header no: rows only, not a dump file by itself.
            continue;
        }
        let frames = read_all(&p, true).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut want = std::fs::read(&p).unwrap();
        if name.ends_with(".gz") {
            use std::io::Read;
            let mut d = flate2::read::MultiGzDecoder::new(&want[..]);
            let mut v = Vec::new();
            d.read_to_end(&mut v).unwrap();
            want = v;
        }
        let got = rewrite(&frames, true);
        assert_eq!(
            String::from_utf8_lossy(&got),
            String::from_utf8_lossy(&want),
            "{name}"
        );
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} files checked");
}

#[test]
#[allow(clippy::type_complexity)]
fn user_formats_reproduce_lammps() {
    let dir = formats();
    if common::skip_without(&dir) {
        return;
    }
    let cases: &[(
        &str,
        Option<&str>,
        Option<&str>,
        Option<&str>,
        &[(usize, &str)],
    )] = &[
        (
            "dump.fmt_line",
            Some("%5d %3d %12.6e %12.6e %12.6e %10.3f %g"),
            None,
            None,
            &[],
        ),
        ("dump.fmt_float", None, Some("%6d"), Some("%20.15g"), &[]),
        (
            "dump.fmt_col",
            None,
            None,
            None,
            &[(3, "%10.4f"), (1, "%03d")],
        ),
    ];
    for (name, line, int, float, per) in cases {
        let p = dir.join(name);
        let frames = read_all(&p, false).unwrap();
        let per: Vec<(usize, String)> = per.iter().map(|(c, s)| (*c, s.to_string())).collect();
        let mut w = DumpWriter::in_memory();
        w.formats = resolve_formats(&frames[0].columns, *line, *int, *float, &per).unwrap();
        for f in &frames {
            w.write_frame(f).unwrap();
        }
        let got = w.into_bytes().unwrap();
        let want = std::fs::read(&p).unwrap();
        assert_eq!(
            String::from_utf8_lossy(&got),
            String::from_utf8_lossy(&want),
            "{name}"
        );
    }
}

#[test]
fn frame_contents() {
    let dir = formats();
    if common::skip_without(&dir) {
        return;
    }
    let f = &read_all(&dir.join("dump.tri"), false).unwrap()[0];
    assert_eq!(f.timestep, 0);
    assert_eq!(f.natoms, 2);
    assert_eq!(f.triclinic, Some([0.002, 0.0, 0.001]));
    assert_eq!(f.boundary.as_ref().unwrap()[2], "ss");
    let b = f.box_lo_hi();
    assert!((b[0][1] - 0.01).abs() < 1e-15 && (b[1][1] - 0.01).abs() < 1e-15);
    assert_eq!(f.columns.len(), 10);
    assert_eq!(f.get(1, f.col("z").unwrap()), 0.012);

    let l = &read_all(&dir.join("dump.local"), false).unwrap();
    assert_eq!(l[0].kind, DumpKind::local());
    assert_eq!(l[1].timestep, 10);
    assert!(l[0].get(0, 2).is_sign_negative());

    let u = &read_all(&dir.join("readdump_variants/dump.units_time"), false).unwrap()[0];
    assert_eq!(u.units.as_deref(), Some("si"));
    assert_eq!(u.time, Some(0.001));
    assert_eq!(u.timestep, 5000);

    let n = &read_all(&dir.join("readdump_variants/dump.noflags"), false).unwrap()[0];
    assert_eq!(n.boundary, None);
    let x = &read_all(&dir.join("dump.xyz_elem"), false).unwrap();
    assert_eq!(x.len(), 3);
    assert_eq!(x[2].timestep, 2);
    assert_eq!(x[0].str_column(0).unwrap().values, ["Si", "O", "Si"]);

    let h = &read_all(&dir.join("dump.handwritten"), false).unwrap();
    assert_eq!(h[0].bounds[2], [0.0, 0.02]);
    assert_eq!(h[0].get(0, h[0].col("vx").unwrap()), 0.00001);
}

#[test]
fn badspacing_is_rejected_like_lammps() {
    let p = formats().join("readdump_variants/dump.badspacing");
    if common::skip_without(&p) {
        return;
    }
    let e = read_all(&p, false).unwrap_err();
    let s = e.to_string();
    assert!(s.contains("incorrectly formatted"), "{s}");
    assert!(
        s.contains("dump.badspacing") && s.contains("line 1") && s.contains("frame 1"),
        "{s}"
    );
}

#[test]
fn truncated_last_frame_is_an_error() {
    let p = formats().join("dump.custom");
    if common::skip_without(&p) {
        return;
    }
    let text = std::fs::read_to_string(&p).unwrap();
    let nlines = text.lines().count();
    // Cut after the first full frame plus one atom line of the second.
    let cut: String = text
        .lines()
        .take(nlines - 2)
        .map(|l| format!("{l}\n"))
        .collect();
    let mut r = DumpReader::from_bytes("cut.dump", cut.into_bytes());
    let mut ok = 0;
    let err = loop {
        match r.next_frame() {
            Ok(Some(_)) => ok += 1,
            Ok(None) => panic!("truncated frame silently dropped"),
            Err(e) => break e,
        }
    };
    assert_eq!(ok, 1);
    assert_eq!(err.frame, Some(2));
    assert!(err.msg.contains("truncated frame"), "{err}");
    assert_eq!(err.line, nlines - 2);
    // A cut inside the header is reported too.
    let cut: String = text.lines().take(3).map(|l| format!("{l}\n")).collect();
    let e = DumpReader::from_bytes("c2", cut.into_bytes())
        .next_frame()
        .unwrap_err();
    assert!(e.msg.contains("truncated frame"), "{e}");
}

#[test]
fn gz_round_trip_and_seek() {
    let p = formats().join("dump.custom");
    if common::skip_without(&p) {
        return;
    }
    let frames = read_all(&p, true).unwrap();
    let gz = tmp("rt.custom.gz");
    let mut w = DumpWriter::create(gz.to_str().unwrap()).unwrap();
    for f in &frames {
        w.write_frame(f).unwrap();
    }
    w.finish().unwrap();
    let back = read_all(&gz, true).unwrap();
    assert_eq!(back, frames);
    let mut r = DumpReader::open(gz.to_str().unwrap()).unwrap();
    let f = r.seek_timestep(frames[1].timestep).unwrap();
    assert_eq!(f.values, frames[1].values);
    assert!(r.seek_timestep(123456).is_err());
    let f0 = r.seek_timestep(frames[0].timestep).unwrap();
    assert_eq!(f0.timestep, frames[0].timestep);

    // Plain file: indexed random access, then continue streaming after the frame.
    let mut r = DumpReader::open(samples().join("dump.varN.lammpstrj").to_str().unwrap())
        .or_else(|_| DumpReader::open(p.to_str().unwrap()))
        .unwrap();
    let steps = r.timesteps().unwrap();
    assert!(!steps.is_empty());
    let last = *steps.last().unwrap();
    assert_eq!(r.seek_timestep(last).unwrap().timestep, last);
    assert!(r.next_frame().unwrap().is_none());
    assert_eq!(r.seek_timestep(steps[0]).unwrap().timestep, steps[0]);
    if steps.len() > 1 {
        assert_eq!(r.next_frame().unwrap().unwrap().timestep, steps[1]);
    }
    let e = r.seek_timestep(-42).unwrap_err();
    assert!(e.msg.contains("does not contain requested snapshot"));
}

#[test]
fn local_rows_keep_trailing_blank_and_triclinic_header() {
    let f = Frame {
        kind: DumpKind::local(),
        timestep: 3,
        natoms: 2,
        boundary: Some(["pp".into(), "pp".into(), "ff".into()]),
        bounds: [[0.0, 0.01], [0.0, 0.01], [0.0, 0.02]],
        columns: vec!["index".into(), "c_pl[1]".into()],
        values: vec![1.0, 0.003, 2.0, -0.0],
        ..Frame::default()
    };
    let s = String::from_utf8(rewrite(std::slice::from_ref(&f), false)).unwrap();
    assert!(
        s.ends_with("ITEM: ENTRIES index c_pl[1]\n1 0.003 \n2 -0 \n"),
        "{s}"
    );
    assert!(s.contains("ITEM: NUMBER OF ENTRIES\n2\n"));
    let t = Frame {
        kind: DumpKind::Atom,
        triclinic: Some([0.002, 0.0, 0.001]),
        boundary: None,
        units: Some("si".into()),
        time: Some(0.1 * 3.0),
        ..f
    };
    let s = String::from_utf8(rewrite(&[t.clone(), t], false)).unwrap();
    assert!(
        s.starts_with("ITEM: UNITS\nsi\nITEM: TIME\n0.3\nITEM: TIMESTEP\n3\n"),
        "{s}"
    );
    assert_eq!(s.matches("ITEM: UNITS").count(), 1);
    assert_eq!(s.matches("ITEM: TIME\n").count(), 2);
    assert!(s.contains(
        "ITEM: BOX BOUNDS xy xz yz\n0.0000000000000000e+00 1.0000000000000000e-02 2.0000000000000000e-03\n"
    ));
    assert!(s.contains("ITEM: ATOMS index c_pl[1]\n1 0.003\n2 -0\n"));
}

fn cli_run(args: &[&str]) -> (i32, String) {
    let a: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let mut out = Vec::new();
    let rc = cli::run_to(&a, &mut out);
    (rc, String::from_utf8_lossy(&out).to_string())
}

#[test]
fn dump_tool() {
    let p = formats().join("dump.custom");
    if common::skip_without(&p) {
        return;
    }
    let ps = p.to_str().unwrap();
    let (rc, s) = cli_run(&["summary", ps]);
    assert_eq!(rc, 0, "{s}");
    assert!(
        s.contains("frames: 2") && s.contains("atoms: 3") && s.contains("boundary pp pp ff"),
        "{s}"
    );

    let sel = tmp("sel.dump");
    let (rc, s) = cli_run(&[
        "select",
        ps,
        "--frames",
        "1:",
        "--columns",
        "id,x,vz",
        "-o",
        sel.to_str().unwrap(),
    ]);
    assert_eq!(rc, 0, "{s}");
    let f = read_all(&sel, false).unwrap();
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].columns, ["id", "x", "vz"]);

    let (rc, _) = cli_run(&["select", ps, "--steps", "999", "-o", sel.to_str().unwrap()]);
    assert_eq!(rc, 2);

    let gz = tmp("conv.gz");
    assert_eq!(cli_run(&["convert", ps, "-o", gz.to_str().unwrap()]).0, 0);
    let (rc, s) = cli_run(&["compare", ps, gz.to_str().unwrap()]);
    assert_eq!(rc, 0, "{s}");
    assert!(s.contains("dumps are equal"));

    let xyz = tmp("conv.xyz");
    assert_eq!(
        cli_run(&["convert", ps, "-o", xyz.to_str().unwrap(), "--xyz"]).0,
        0
    );
    let t = std::fs::read_to_string(&xyz).unwrap();
    let mut lines = t.lines();
    assert_eq!(lines.next(), Some("3"));
    let c = lines.next().unwrap();
    assert!(
        c.starts_with("Lattice=\"0.01 0 0 0 0.01 0 0 0 0.02\" Origin=\"0 0 0\" pbc=\"T T F\""),
        "{c}"
    );
    assert!(
        c.contains("Properties=species:S:1:pos:R:3:id:I:1:type:I:1:xu:R:1"),
        "{c}"
    );
    assert!(lines
        .next()
        .unwrap()
        .starts_with("X 0.0098 0.002 0.002 1 1 0.0098 "));
    let back = read_all(&xyz, false).unwrap();
    assert_eq!(back.len(), 2);
    assert_eq!(back[1].timestep, 10);

    // Different values: exit 1 with the first differing step / atom / column.
    let mut frames = read_all(&p, false).unwrap();
    let c = frames[1].col("vx").unwrap();
    let nc = frames[1].ncols();
    frames[1].values[nc + c] += 1e-3;
    let d = tmp("diff.dump");
    std::fs::write(&d, rewrite(&frames, false)).unwrap();
    let (rc, s) = cli_run(&["compare", ps, d.to_str().unwrap()]);
    assert_eq!(rc, 1, "{s}");
    assert!(
        s.contains("first difference: step 10: atom 3 column vx"),
        "{s}"
    );
    let (rc, s) = cli_run(&["compare", ps, d.to_str().unwrap(), "--atol", "0.01"]);
    assert_eq!(rc, 0, "{s}");
    let (rc, s) = cli_run(&["compare", ps, d.to_str().unwrap(), "--columns", "x,y"]);
    assert_eq!(rc, 0, "{s}");
    // different column sets are a difference (they were compared on the shared ones only)
    let mut renamed = read_all(&p, false).unwrap();
    for f in renamed.iter_mut() {
        for c in f.columns.iter_mut() {
            if c == "vz" {
                *c = "fz".into();
            }
        }
    }
    let r = tmp("renamed.dump");
    std::fs::write(&r, rewrite(&renamed, false)).unwrap();
    let (rc, s) = cli_run(&["compare", ps, r.to_str().unwrap()]);
    assert_eq!(rc, 1, "{s}");
    assert!(s.contains("columns '"), "{s}");

    let (u, ugz) = (
        samples().join("dump.unscaled.lammpstrj"),
        samples().join("dump.unscaled.lammpstrj.gz"),
    );
    if !common::skip_without(&ugz) {
        let (rc, s) = cli_run(&["compare", u.to_str().unwrap(), ugz.to_str().unwrap()]);
        assert_eq!(rc, 0, "{s}");
        let (rc, s) = cli_run(&[
            "summary",
            samples().join("dump.triclinic.lammpstrj").to_str().unwrap(),
        ]);
        assert_eq!(rc, 0, "{s}");
        assert!(s.contains("tilt xy xz yz"), "{s}");
    }
    assert_eq!(cli_run(&["summary", "/nonexistent/file"]).0, 2);
    assert_eq!(cli_run(&["bogus"]).0, 2);
    assert_eq!(cli_run(&[]).0, 2);
    let (rc, s) = cli_run(&[
        "summary",
        formats()
            .join("readdump_variants/dump.badspacing")
            .to_str()
            .unwrap(),
    ]);
    assert_eq!(rc, 2);
    assert!(s.starts_with("ERROR: "), "{s}");
}

/// xorshift64*: deterministic, no dependencies.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

#[test]
fn mutated_dumps_never_panic() {
    let dir = formats();
    let names = [
        "dump.custom",
        "dump.tri",
        "dump.local",
        "dump.xyz_elem",
        "dump.atom_opts",
        "dump.handwritten",
    ];
    let seeds: Vec<Vec<u8>> = names
        .iter()
        .filter_map(|n| std::fs::read(dir.join(n)).ok())
        .collect();
    if seeds.is_empty() {
        return;
    }
    let alphabet: &[u8] = b"ITEM: 0123456789.-+eE \n\txyzpf#nainf\xff";
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let mut errors = 0;
    let total = 4000;
    for it in 0..total {
        let mut b = seeds[it % seeds.len()].clone();
        let nmut = 1 + rng.below(4);
        for _ in 0..nmut {
            let len = b.len();
            match rng.below(6) {
                0 if len > 0 => {
                    let i = rng.below(len);
                    b[i] ^= 1 << rng.below(8);
                }
                1 if len > 0 => {
                    let i = rng.below(len);
                    b.remove(i);
                }
                2 => {
                    let i = rng.below(len + 1);
                    b.insert(i, alphabet[rng.below(alphabet.len())]);
                }
                3 if len > 0 => {
                    // Truncate at a random point (often mid-line).
                    b.truncate(rng.below(len));
                }
                4 if len > 0 => {
                    // Delete a whole line.
                    let i = rng.below(len);
                    let s = b[..i]
                        .iter()
                        .rposition(|&c| c == b'\n')
                        .map_or(0, |p| p + 1);
                    let e = b[i..]
                        .iter()
                        .position(|&c| c == b'\n')
                        .map_or(len, |p| i + p + 1);
                    b.drain(s..e);
                }
                _ if len > 0 => {
                    // Replace a number of atoms with a huge one.
                    let i = rng.below(len);
                    b.splice(i..i, b"99999999999".iter().copied());
                }
                _ => {}
            }
        }
        let res = std::panic::catch_unwind(|| {
            let mut r = DumpReader::from_bytes("fuzz", b.clone()).keep_text(true);
            let mut frames = Vec::new();
            let mut err = None;
            loop {
                match r.next_frame() {
                    Ok(Some(f)) => frames.push(f),
                    Ok(None) => break,
                    Err(e) => {
                        let _ = e.to_string();
                        err = Some(e);
                        break;
                    }
                }
            }
            // Whatever was read can be written again, with and without raw text.
            let _ = rewrite(&frames, true);
            let _ = rewrite(&frames, false);
            let mut r2 = DumpReader::from_bytes("fuzz", b.clone());
            let _ = r2.seek_timestep(10);
            err.is_some()
        });
        match res {
            Ok(true) => errors += 1,
            Ok(false) => {}
            Err(_) => panic!("reader panicked on mutation {it}"),
        }
    }
    // Most mutations must be detected as errors, not silently accepted.
    assert!(
        errors > total / 4,
        "only {errors} of {total} mutations rejected"
    );
}

/// A dump written here (no shared files): `summary` lists every frame whose box or boundary
/// changes, and `convert --xyz --elements` names the species by type.
#[test]
fn dump_tool_box_changes_and_elements() {
    let frame = |step: i64, bd: &str, zhi: &str| {
        format!(
            "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS {bd}\n0 0.02\n0 0.02\n-0.024 {zhi}\n\
             ITEM: ATOMS id type x y z\n1 1 0.001 0.002 0.003\n2 2 0.004 0.005 0.006\n3 4 0.007 0.008 0.009\n"
        )
    };
    let text = [
        frame(0, "pp pp ff", "0.0328"),
        frame(100, "pp pp ff", "0.0328"),
        frame(200, "pp pp pp", "0.02"),
        frame(300, "pp pp pp", "0.02"),
    ]
    .concat();
    let p = tmp("boxchange.dump");
    std::fs::write(&p, text).unwrap();
    let ps = p.to_str().unwrap();
    let (rc, s) = cli_run(&["summary", ps]);
    assert_eq!(rc, 0, "{s}");
    assert!(
        s.contains("box: (0 0 -0.024) to (0.02 0.02 0.0328) boundary pp pp ff"),
        "{s}"
    );
    assert!(s.contains("box changes: 1 "), "{s}");
    assert!(
        s.contains("  frame 2 step 200: (0 0 -0.024) to (0.02 0.02 0.02) boundary pp pp pp"),
        "{s}"
    );
    let one = tmp("onebox.dump");
    std::fs::write(
        &one,
        [
            frame(0, "pp pp ff", "0.0328"),
            frame(5, "pp pp ff", "0.0328"),
        ]
        .concat(),
    )
    .unwrap();
    let (_, s) = cli_run(&["summary", one.to_str().unwrap()]);
    assert!(
        s.contains("box changes: none (all 2 frames have this box)"),
        "{s}"
    );

    let xyz = tmp("elements.xyz");
    let xs = xyz.to_str().unwrap();
    let (rc, s) = cli_run(&[
        "convert",
        ps,
        "-o",
        xs,
        "--xyz",
        "--elements",
        "1:Si,2:O,4:Fe",
    ]);
    assert_eq!(rc, 0, "{s}");
    let t = std::fs::read_to_string(&xyz).unwrap();
    let rows: Vec<&str> = t.lines().skip(2).take(3).collect();
    assert!(
        rows[0].starts_with("Si 0.001 ") && rows[1].starts_with("O ") && rows[2].starts_with("Fe "),
        "{t}"
    );
    // positional form: the element of type 1, 2, 3, 4 (LAMMPS's dump_modify element order)
    let (rc, _) = cli_run(&["convert", ps, "-o", xs, "--xyz", "--elements", "C,N,O,Cu"]);
    assert_eq!(rc, 0);
    let t = std::fs::read_to_string(&xyz).unwrap();
    assert_eq!(
        t.lines()
            .skip(2)
            .take(3)
            .map(|l| l.split(' ').next().unwrap())
            .collect::<Vec<_>>(),
        ["C", "N", "Cu"]
    );
    let (rc, s) = cli_run(&["convert", ps, "-o", xs, "--xyz", "--elements", "Si,O"]);
    assert_eq!(rc, 2);
    assert!(
        s.contains("Atom type 4 (step 0) has no element in --elements"),
        "{s}"
    );
    let (rc, s) = cli_run(&["convert", ps, "-o", xs, "--elements", "Si"]);
    assert_eq!(rc, 2);
    assert!(s.contains("needs --xyz"), "{s}");
    let (rc, s) = cli_run(&["convert", ps, "-o", xs, "--xyz", "--elements", "1:Si,1:O"]);
    assert_eq!(rc, 2);
    assert!(s.contains("Atom type 1 given twice"), "{s}");
}
