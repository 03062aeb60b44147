//! `lmp-rs dump ...`: a small command-line tool over the dump library.
//!
//! Room: argument parsing and reporting only; every file operation goes through
//! [`DumpReader`] / [`DumpWriter`]. Errors print `ERROR: ...` and give a non-zero status;
//! nothing here panics on user input.

use super::{DumpKind, DumpReader, DumpWriter, Frame};
use crate::fmt::{fmt_g, shortest};
use std::collections::HashMap;
use std::io::Write;

const USAGE: &str = "\
usage: lmp-rs dump summary FILE
       lmp-rs dump select FILE [--frames a:b:s | --steps s1,s2,...] [--columns c1,c2,...] [-o OUT]
       lmp-rs dump convert FILE -o OUT[.gz]
       lmp-rs dump convert FILE -o OUT.xyz --xyz [--elements E1,E2,... | --elements 1:E1,3:E3,...]
       lmp-rs dump compare A B [--atol X] [--rtol Y] [--columns c1,c2,...]
exit status: 0 success (compare: equal), 1 compare: different, 2 error";

/// Runs the tool on `args` (without the program/subcommand name); returns the exit status.
pub fn run(args: &[String]) -> i32 {
    let mut out = std::io::stdout().lock();
    match dispatch(args, &mut out) {
        Ok(rc) => rc,
        Err(e) => {
            let _ = out.flush();
            println!("ERROR: {e}");
            2
        }
    }
}

/// Like [`run`] but writes the report to `out` (tests).
pub fn run_to(args: &[String], out: &mut dyn Write) -> i32 {
    match dispatch(args, out) {
        Ok(rc) => rc,
        Err(e) => {
            let _ = writeln!(out, "ERROR: {e}");
            2
        }
    }
}

struct Opts {
    pos: Vec<String>,
    flags: HashMap<String, String>,
    xyz: bool,
}

fn parse_opts(args: &[String]) -> Result<Opts, String> {
    let mut o = Opts {
        pos: Vec::new(),
        flags: HashMap::new(),
        xyz: false,
    };
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        match a.as_str() {
            "--xyz" => o.xyz = true,
            "-o" | "--frames" | "--steps" | "--columns" | "--atol" | "--rtol" | "--elements" => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| format!("Missing value after {a}"))?;
                o.flags.insert(a.clone(), v.clone());
                i += 1;
            }
            s if s.starts_with('-') && s.len() > 1 => {
                return Err(format!("Unknown option {s}\n{USAGE}"))
            }
            _ => o.pos.push(a.clone()),
        }
        i += 1;
    }
    Ok(o)
}

fn io<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn dispatch(args: &[String], out: &mut dyn Write) -> Result<i32, String> {
    let Some(cmd) = args.first() else {
        return Err(format!("Missing dump subcommand\n{USAGE}"));
    };
    let o = parse_opts(&args[1..])?;
    let need = |n: usize| -> Result<(), String> {
        if o.pos.len() != n {
            Err(format!("{cmd}: expected {n} file argument(s)\n{USAGE}"))
        } else {
            Ok(())
        }
    };
    match cmd.as_str() {
        "summary" => {
            need(1)?;
            summary(&o.pos[0], out)?;
            Ok(0)
        }
        "select" | "convert" => {
            need(1)?;
            select(&o, cmd == "convert", out)?;
            Ok(0)
        }
        "compare" => {
            need(2)?;
            compare(&o, out)
        }
        "help" | "-h" | "--help" => {
            writeln!(out, "{USAGE}").map_err(io)?;
            Ok(0)
        }
        _ => Err(format!("Unknown dump subcommand '{cmd}'\n{USAGE}")),
    }
}

fn summary(path: &str, out: &mut dyn Write) -> Result<(), String> {
    let mut r = DumpReader::open(path).map_err(io)?;
    let mut n = 0usize;
    let (mut amin, mut amax) = (u64::MAX, 0u64);
    let (mut smin, mut smax) = (i64::MAX, i64::MIN);
    let mut first: Option<Frame> = None;
    let mut last_cols: Vec<String> = Vec::new();
    let mut cols_vary = false;
    // (frame index, timestep, box text) of every frame whose box or boundary differs from the
    // previous frame's
    let mut changes: Vec<(usize, i64, String)> = Vec::new();
    let mut last_box = String::new();
    for f in &mut r {
        let f = f.map_err(io)?;
        n += 1;
        let bt = box_text(&f);
        if n > 1 && bt != last_box {
            changes.push((n - 1, f.timestep, bt.clone()));
        }
        last_box = bt;
        amin = amin.min(f.natoms);
        amax = amax.max(f.natoms);
        smin = smin.min(f.timestep);
        smax = smax.max(f.timestep);
        if n > 1 && f.columns != last_cols {
            cols_vary = true;
        }
        last_cols = f.columns.clone();
        if first.is_none() {
            first = Some(Frame {
                values: Vec::new(),
                strings: Vec::new(),
                ..f
            });
        }
    }
    writeln!(out, "file: {path}").map_err(io)?;
    writeln!(out, "frames: {n}").map_err(io)?;
    let Some(f) = first else {
        return Ok(());
    };
    let kind = match &f.kind {
        DumpKind::Atom => "atom/custom".to_string(),
        DumpKind::Local { label } => format!("local ({label})"),
        DumpKind::Xyz => "xyz".to_string(),
    };
    writeln!(out, "kind: {kind}").map_err(io)?;
    if amin == amax {
        writeln!(out, "atoms: {amin}").map_err(io)?;
    } else {
        writeln!(out, "atoms: {amin} to {amax}").map_err(io)?;
    }
    writeln!(out, "timesteps: {smin} to {smax}").map_err(io)?;
    writeln!(
        out,
        "columns: {}{}",
        f.columns.join(" "),
        if cols_vary {
            " (first frame; columns vary)"
        } else {
            ""
        }
    )
    .map_err(io)?;
    writeln!(out, "box: {}", box_text(&f)).map_err(io)?;
    if changes.is_empty() {
        if n > 1 {
            writeln!(out, "box changes: none (all {n} frames have this box)").map_err(io)?;
        }
    } else {
        writeln!(
            out,
            "box changes: {} (frames whose box or boundary differs from the frame before)",
            changes.len()
        )
        .map_err(io)?;
        const SHOW: usize = 20;
        for (k, step, bt) in changes.iter().take(SHOW) {
            writeln!(out, "  frame {k} step {step}: {bt}").map_err(io)?;
        }
        if changes.len() > SHOW {
            let (k, step, bt) = changes.last().unwrap();
            writeln!(
                out,
                "  ... {} more; the last: frame {k} step {step}: {bt}",
                changes.len() - SHOW
            )
            .map_err(io)?;
        }
    }
    if let Some(u) = &f.units {
        writeln!(out, "units: {u}").map_err(io)?;
    }
    Ok(())
}

/// A frame's box in words: `(xlo ylo zlo) to (xhi yhi zhi) [tilt xy xz yz = ...] [boundary ...]`.
fn box_text(f: &Frame) -> String {
    let b = f.box_lo_hi();
    let mut s = format!(
        "({} {} {}) to ({} {} {})",
        fmt_g(b[0][0], 6),
        fmt_g(b[1][0], 6),
        fmt_g(b[2][0], 6),
        fmt_g(b[0][1], 6),
        fmt_g(b[1][1], 6),
        fmt_g(b[2][1], 6)
    );
    if let Some(t) = f.triclinic {
        s.push_str(&format!(
            " tilt xy xz yz = {} {} {}",
            fmt_g(t[0], 6),
            fmt_g(t[1], 6),
            fmt_g(t[2], 6)
        ));
    }
    if let Some(bd) = &f.boundary {
        s.push_str(&format!(" boundary {}", bd.join(" ")));
    }
    s
}

/// `--elements`: `E1,E2,...` (element of type 1, 2, ..., as LAMMPS's `dump_modify element`)
/// or `T:E,T:E,...` (explicit types). Returns type -> element.
fn parse_elements(s: &str) -> Result<HashMap<i64, String>, String> {
    let mut m = HashMap::new();
    for (k, item) in list(s).iter().enumerate() {
        let (t, e) = match item.split_once(':') {
            Some((t, e)) => (
                t.parse::<i64>()
                    .map_err(|_| format!("Invalid atom type '{t}' in --elements"))?,
                e,
            ),
            None => (k as i64 + 1, item.as_str()),
        };
        if e.is_empty() || e.contains(char::is_whitespace) {
            return Err(format!("Invalid element name '{e}' in --elements"));
        }
        if m.insert(t, e.to_string()).is_some() {
            return Err(format!("Atom type {t} given twice in --elements"));
        }
    }
    if m.is_empty() {
        return Err("--elements needs at least one element".to_string());
    }
    Ok(m)
}

/// `a:b:s` over 0-based frame indices, Python-slice style (b exclusive, parts optional).
fn parse_slice(s: &str) -> Result<(usize, usize, usize), String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() > 3 {
        return Err(format!("Invalid --frames '{s}' (expected a:b:s)"));
    }
    let num = |t: &str, d: usize| -> Result<usize, String> {
        if t.is_empty() {
            Ok(d)
        } else {
            t.parse()
                .map_err(|_| format!("Invalid --frames '{s}' (expected a:b:s)"))
        }
    };
    let a = num(parts[0], 0)?;
    let (b, st) = match parts.len() {
        1 => (a.saturating_add(1), 1),
        2 => (num(parts[1], usize::MAX)?, 1),
        _ => (num(parts[1], usize::MAX)?, num(parts[2], 1)?),
    };
    if st == 0 {
        return Err(format!("Invalid --frames '{s}': step 0"));
    }
    Ok((a, b, st))
}

fn list(s: &str) -> Vec<String> {
    s.split(',')
        .filter(|t| !t.is_empty())
        .map(str::to_string)
        .collect()
}

fn select(o: &Opts, convert: bool, out: &mut dyn Write) -> Result<(), String> {
    let path = &o.pos[0];
    let outp = o.flags.get("-o");
    if convert && outp.is_none() {
        return Err(format!("convert needs -o OUT\n{USAGE}"));
    }
    let slice = o
        .flags
        .get("--frames")
        .map(|s| parse_slice(s))
        .transpose()?;
    let steps: Option<Vec<i64>> = o
        .flags
        .get("--steps")
        .map(|s| {
            list(s)
                .iter()
                .map(|t| {
                    t.parse::<i64>()
                        .map_err(|_| format!("Invalid timestep '{t}' in --steps"))
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?;
    let cols = o.flags.get("--columns").map(|s| list(s));
    let elements = match o.flags.get("--elements") {
        Some(e) if !o.xyz => return Err(format!("--elements {e} needs --xyz\n{USAGE}")),
        Some(e) => Some(parse_elements(e)?),
        None => None,
    };
    let mut r = DumpReader::open(path).map_err(io)?.keep_text(!o.xyz);
    let mut w = match outp {
        Some(p) => DumpWriter::create(p).map_err(|e| format!("Cannot open {p}: {e}"))?,
        None => DumpWriter::to_writer(Box::new(std::io::stdout())),
    };
    let mut found = vec![false; steps.as_ref().map_or(0, |s| s.len())];
    for (idx, f) in (&mut r).enumerate() {
        let mut f = f.map_err(io)?;
        if let Some((a, b, st)) = slice {
            if idx < a || idx >= b || !(idx - a).is_multiple_of(st) {
                continue;
            }
        }
        if let Some(s) = &steps {
            match s.iter().position(|&t| t == f.timestep) {
                Some(p) => found[p] = true,
                None => continue,
            }
        }
        if let Some(c) = &cols {
            f.select_columns(c)?;
        }
        if o.xyz {
            write_extxyz(&mut w, &f, elements.as_ref())?;
        } else {
            w.write_frame(&f).map_err(io)?;
        }
    }
    w.finish().map_err(io)?;
    if let Some(s) = &steps {
        if let Some(p) = found.iter().position(|x| !x) {
            return Err(format!(
                "Dump file {path} does not contain requested snapshot (timestep {})",
                s[p]
            ));
        }
    }
    let _ = out;
    Ok(())
}

/// Extended XYZ (readable by ase): Lattice, Origin, pbc, Timestep, Properties.
fn write_extxyz(
    w: &mut DumpWriter,
    f: &Frame,
    elements: Option<&HashMap<i64, String>>,
) -> Result<(), String> {
    let b = f.box_lo_hi();
    let l = [b[0][1] - b[0][0], b[1][1] - b[1][0], b[2][1] - b[2][0]];
    let [xy, xz, yz] = f.triclinic.unwrap_or([0.0; 3]);
    let lat = [l[0], 0.0, 0.0, xy, l[1], 0.0, xz, yz, l[2]];
    let pos = |names: [&str; 3]| {
        names
            .iter()
            .map(|n| f.col(n))
            .collect::<Option<Vec<usize>>>()
    };
    let (pc, scaled) = if let Some(p) = pos(["x", "y", "z"]) {
        (p, false)
    } else if let Some(p) = pos(["xu", "yu", "zu"]) {
        (p, false)
    } else if let Some(p) = pos(["xs", "ys", "zs"]) {
        (p, true)
    } else if let Some(p) = pos(["xsu", "ysu", "zsu"]) {
        (p, true)
    } else {
        return Err("Dump has no x y z (or xu/xs/xsu) columns to convert to XYZ".to_string());
    };
    // Species: the element column when there is one, else the --elements map of the type
    // column, else the dummy symbol X (types stay available as the `type` property).
    let species = f.col("element");
    let by_type: Option<(usize, &HashMap<i64, String>)> = match (species, elements) {
        (None, Some(m)) => Some((
            f.col("type").ok_or_else(|| {
                "--elements needs a type column in the dump (or an element column)".to_string()
            })?,
            m,
        )),
        _ => None,
    };
    let extra: Vec<usize> = (0..f.ncols())
        .filter(|c| !pc.contains(c) && Some(*c) != species && f.str_column(*c).is_none())
        .collect();
    let mut s = String::new();
    s.push_str(&format!("{}\n", f.natoms));
    s.push_str("Lattice=\"");
    s.push_str(
        &lat.iter()
            .map(|v| shortest(*v))
            .collect::<Vec<_>>()
            .join(" "),
    );
    s.push_str("\" Origin=\"");
    s.push_str(
        &[b[0][0], b[1][0], b[2][0]]
            .iter()
            .map(|v| shortest(*v))
            .collect::<Vec<_>>()
            .join(" "),
    );
    s.push('"');
    if let Some(bd) = &f.boundary {
        let t: Vec<&str> = bd
            .iter()
            .map(|c| if c.starts_with('p') { "T" } else { "F" })
            .collect();
        s.push_str(&format!(" pbc=\"{}\"", t.join(" ")));
    }
    s.push_str(&format!(" Timestep={}", f.timestep));
    if let Some(t) = f.time {
        s.push_str(&format!(" Time={}", shortest(t)));
    }
    s.push_str(" Properties=species:S:1:pos:R:3");
    for &c in &extra {
        let name = f.columns[c].replace([':', ' ', '"', '=', '[', ']'], "_");
        let ty = if super::is_int_column(&f.columns[c]) {
            "I"
        } else {
            "R"
        };
        s.push_str(&format!(":{name}:{ty}:1"));
    }
    s.push('\n');
    for i in 0..f.natoms as usize {
        match (species, by_type) {
            (Some(c), _) => match f.str_column(c).and_then(|sc| sc.values.get(i)) {
                Some(e) => s.push_str(e),
                None => s.push('X'),
            },
            (None, Some((tc, m))) => {
                let t = f.get(i, tc) as i64;
                match m.get(&t) {
                    Some(e) => s.push_str(e),
                    None => {
                        return Err(format!(
                            "Atom type {t} (step {}) has no element in --elements",
                            f.timestep
                        ))
                    }
                }
            }
            (None, None) => s.push('X'),
        }
        let mut p = [f.get(i, pc[0]), f.get(i, pc[1]), f.get(i, pc[2])];
        if scaled {
            p = [
                b[0][0] + p[0] * l[0] + p[1] * xy + p[2] * xz,
                b[1][0] + p[1] * l[1] + p[2] * yz,
                b[2][0] + p[2] * l[2],
            ];
        }
        for v in p {
            s.push(' ');
            s.push_str(&shortest(v));
        }
        for &c in &extra {
            s.push(' ');
            let v = f.get(i, c);
            if super::is_int_column(&f.columns[c]) {
                s.push_str(&(v as i64).to_string());
            } else {
                s.push_str(&shortest(v));
            }
        }
        s.push('\n');
    }
    let raw_frame = Frame {
        kind: DumpKind::Xyz,
        natoms: 0,
        ..Frame::default()
    };
    // Write the finished text through the writer's sink as one xyz "raw" frame.
    let mut fr = raw_frame;
    let (first, rest) = s.split_once('\n').unwrap_or((&s, ""));
    let (comment, rows) = rest.split_once('\n').unwrap_or((rest, ""));
    fr.natoms = first.parse().unwrap_or(0);
    fr.raw = Some(super::RawText {
        comment: Some(comment.to_string()),
        rows: rows.to_string(),
        ..Default::default()
    });
    w.write_frame(&fr).map_err(io)
}

#[derive(Default, Clone)]
struct ColStat {
    max: f64,
    sum: f64,
    n: u64,
}

fn compare(o: &Opts, out: &mut dyn Write) -> Result<i32, String> {
    let num = |k: &str, d: f64| -> Result<f64, String> {
        match o.flags.get(k) {
            Some(v) => v.parse().map_err(|_| format!("Invalid {k} '{v}'")),
            None => Ok(d),
        }
    };
    let atol = num("--atol", 0.0)?;
    let rtol = num("--rtol", 0.0)?;
    let only = o.flags.get("--columns").map(|s| list(s));
    let (pa, pb) = (&o.pos[0], &o.pos[1]);
    let mut ra = DumpReader::open(pa).map_err(io)?;
    let mut rb = DumpReader::open(pb).map_err(io)?;
    let mut first_diff: Option<String> = None;
    let mut stats: Vec<(String, ColStat)> = Vec::new();
    let mut nframes = 0usize;
    let note = |d: String, fd: &mut Option<String>| {
        if fd.is_none() {
            *fd = Some(d);
        }
    };
    loop {
        let fa = ra.next_frame().map_err(io)?;
        let fb = rb.next_frame().map_err(io)?;
        let (fa, fb) = match (fa, fb) {
            (None, None) => break,
            (Some(a), None) => {
                note(
                    format!("{pb} ends before timestep {} of {pa}", a.timestep),
                    &mut first_diff,
                );
                break;
            }
            (None, Some(b)) => {
                note(
                    format!("{pa} ends before timestep {} of {pb}", b.timestep),
                    &mut first_diff,
                );
                break;
            }
            (Some(a), Some(b)) => (a, b),
        };
        nframes += 1;
        if fa.timestep != fb.timestep {
            note(
                format!(
                    "frame {nframes}: timestep {} vs {}",
                    fa.timestep, fb.timestep
                ),
                &mut first_diff,
            );
            break;
        }
        let step = fa.timestep;
        if fa.natoms != fb.natoms {
            note(
                format!("step {step}: {} vs {} atoms", fa.natoms, fb.natoms),
                &mut first_diff,
            );
            continue;
        }
        let ba = fa.box_lo_hi();
        let bb = fb.box_lo_hi();
        for d in 0..3 {
            for k in 0..2 {
                if !close(ba[d][k], bb[d][k], atol, rtol) {
                    note(
                        format!(
                            "step {step}: box {} {} vs {}",
                            ["xlo xhi", "ylo yhi", "zlo zhi"][d],
                            fmt_g(ba[d][k], 17),
                            fmt_g(bb[d][k], 17)
                        ),
                        &mut first_diff,
                    );
                }
            }
        }
        if only.is_none() {
            // columns only one file has are a difference, not something to skip silently
            let mut sa: Vec<&String> = fa.columns.iter().collect();
            let mut sb: Vec<&String> = fb.columns.iter().collect();
            sa.sort();
            sb.sort();
            if sa != sb {
                note(
                    format!(
                        "step {step}: columns '{}' vs '{}'",
                        fa.columns.join(" "),
                        fb.columns.join(" ")
                    ),
                    &mut first_diff,
                );
            }
        }
        let cols: Vec<String> = match &only {
            Some(c) => c.clone(),
            None => fa
                .columns
                .iter()
                .filter(|c| fb.col(c).is_some() && c.as_str() != "id")
                .cloned()
                .collect(),
        };
        let mut pairs = Vec::new();
        for c in &cols {
            match (fa.col(c), fb.col(c)) {
                (Some(x), Some(y)) => pairs.push((c.clone(), x, y)),
                _ => return Err(format!("Column '{c}' is not in both dumps")),
            }
        }
        // Match rows by atom id when both have one, else by position.
        let rows_b: Vec<usize> = match (fa.col("id"), fb.col("id")) {
            (Some(ia), Some(ib)) => {
                let map: HashMap<i64, usize> = (0..fb.natoms as usize)
                    .map(|i| (fb.get(i, ib) as i64, i))
                    .collect();
                let mut v = Vec::with_capacity(fa.natoms as usize);
                for i in 0..fa.natoms as usize {
                    let id = fa.get(i, ia) as i64;
                    match map.get(&id) {
                        Some(&j) => v.push(j),
                        None => {
                            note(
                                format!("step {step}: atom id {id} missing in {pb}"),
                                &mut first_diff,
                            );
                            v.push(usize::MAX);
                        }
                    }
                }
                v
            }
            _ => (0..fa.natoms as usize).collect(),
        };
        let idc = fa.col("id");
        for (c, x, y) in &pairs {
            let st = match stats.iter_mut().position(|(n, _)| n == c) {
                Some(p) => &mut stats[p].1,
                None => {
                    stats.push((c.clone(), ColStat::default()));
                    &mut stats.last_mut().expect("just pushed").1
                }
            };
            for (i, &j) in rows_b.iter().enumerate() {
                if j == usize::MAX {
                    continue;
                }
                let (sa, sb) = (fa.str_column(*x), fb.str_column(*y));
                if sa.is_some() || sb.is_some() {
                    let wa = sa.and_then(|s| s.values.get(i));
                    let wb = sb.and_then(|s| s.values.get(j));
                    if wa != wb {
                        note(
                            format!(
                                "step {step}: row {} column {c}: {:?} vs {:?}",
                                i + 1,
                                wa,
                                wb
                            ),
                            &mut first_diff,
                        );
                    }
                    continue;
                }
                let (va, vb) = (fa.get(i, *x), fb.get(j, *y));
                let e = (va - vb).abs();
                if e.is_finite() {
                    st.max = st.max.max(e);
                    st.sum += e;
                    st.n += 1;
                }
                if !close(va, vb, atol, rtol) {
                    let who = match idc {
                        Some(ic) => format!("atom {}", fa.get(i, ic) as i64),
                        None => format!("row {}", i + 1),
                    };
                    note(
                        format!(
                            "step {step}: {who} column {c}: {} vs {}",
                            fmt_g(va, 17),
                            fmt_g(vb, 17)
                        ),
                        &mut first_diff,
                    );
                }
            }
        }
    }
    writeln!(out, "frames compared: {nframes}").map_err(io)?;
    for (c, s) in &stats {
        let mean = if s.n > 0 { s.sum / s.n as f64 } else { 0.0 };
        writeln!(
            out,
            "column {c}: max abs error {} mean abs error {}",
            fmt_g(s.max, 6),
            fmt_g(mean, 6)
        )
        .map_err(io)?;
    }
    match first_diff {
        None => {
            writeln!(
                out,
                "dumps are equal (atol {} rtol {})",
                fmt_g(atol, 6),
                fmt_g(rtol, 6)
            )
            .map_err(io)?;
            Ok(0)
        }
        Some(d) => {
            writeln!(out, "first difference: {d}").map_err(io)?;
            writeln!(out, "dumps differ").map_err(io)?;
            Ok(1)
        }
    }
}

fn close(a: f64, b: f64, atol: f64, rtol: f64) -> bool {
    if a.is_nan() || b.is_nan() {
        return a.is_nan() && b.is_nan();
    }
    a == b || (a - b).abs() <= atol + rtol * b.abs()
}
