//! Dump writer shared by the `dump` command and the dump tool.
//!
//! Room: renders [`Frame`]s exactly as LAMMPS lays them out (formats.md §2.1–2.5): header
//! items, `%-1.16e` box lines, per-column value formats, local-dump trailing blanks, xyz
//! frames; plain or gzip output. Knows nothing about atoms or timing of snapshots.
//! [`Layout::Yaml`] and [`Layout::ExtXyz`] render the same frames as LAMMPS's `dump yaml`
//! and `dump extxyz` (EXTRA-DUMP package) lay them out.

use super::{is_int_column, DumpKind, Frame};
use crate::fmt::{self as cfmt, CFormat};
use flate2::write::GzEncoder;
use flate2::Compression;
use std::fs::File;
use std::io::{BufWriter, Write};

/// How one column's values are rendered.
#[derive(Clone, Debug, PartialEq)]
pub enum ColFormat {
    /// `%d` of the value truncated to an integer.
    Int,
    /// `%g`.
    Float,
    /// A user format from `dump_modify format`.
    User(CFormat),
}

/// Column formats by LAMMPS precedence: per-column (`format N fmt`, 1-based) > `format int`
/// / `format float` > the words of `format line` > default (`%d` for [`is_int_column`]
/// names, `%g` otherwise).
pub fn resolve_formats(
    columns: &[String],
    line: Option<&str>,
    int: Option<&str>,
    float: Option<&str>,
    per_column: &[(usize, String)],
) -> Result<Vec<ColFormat>, String> {
    let line_fmts = match line {
        Some(l) => CFormat::split_line(l)?,
        None => Vec::new(),
    };
    let int = int.map(CFormat::parse).transpose()?;
    let float = float.map(CFormat::parse).transpose()?;
    let mut out = Vec::with_capacity(columns.len());
    for (i, name) in columns.iter().enumerate() {
        let is_int = is_int_column(name);
        let mut f = if is_int {
            ColFormat::Int
        } else {
            ColFormat::Float
        };
        if let Some(lf) = line_fmts.get(i) {
            f = ColFormat::User(lf.clone());
        }
        match (&int, &float, is_int) {
            (Some(fi), _, true) => f = ColFormat::User(fi.clone()),
            (_, Some(ff), false) => f = ColFormat::User(ff.clone()),
            _ => {}
        }
        if let Some((_, s)) = per_column.iter().rev().find(|(c, _)| *c == i + 1) {
            f = ColFormat::User(CFormat::parse(s)?);
        }
        out.push(f);
    }
    for (c, _) in per_column {
        if *c == 0 || *c > columns.len() {
            return Err(format!("Invalid column {c} in dump_modify format"));
        }
    }
    Ok(out)
}

/// Which file layout [`DumpWriter::write_frame`] produces.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum Layout {
    /// The native text dump (`ITEM:` headers), or plain xyz for [`DumpKind::Xyz`] frames.
    #[default]
    Native,
    /// `dump yaml`: one YAML document per snapshot (`---` ... `...`), numbers with the
    /// per-column formats, box and thermo data with {fmt}'s shortest round trip.
    Yaml,
    /// `dump extxyz`: count line, a `key=value` comment line ([`ExtXyzHeader`]), rows of the
    /// element word then the numbers.
    ExtXyz,
}

/// The thermo block of a `dump yaml ... thermo yes` snapshot: keywords and their values.
#[derive(Clone, Debug, PartialEq)]
pub enum ThermoValue {
    Int(i64),
    Float(f64),
}

/// The comment-line data of one `dump extxyz` snapshot (besides the timestep).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ExtXyzHeader {
    /// `Time=` (`%.6f`), unless `dump_modify time no`.
    pub time: Option<f64>,
    /// `pbc="T T F"`.
    pub pbc: [bool; 3],
    /// `Lattice=` (`%g` each): the edge vectors a, b, c as rows, i.e.
    /// `xprd 0 0 xy yprd 0 xz yz zprd`.
    pub lattice: [f64; 9],
    /// `Potential_energy=`, `Temperature=` ({fmt} `{}`), present when the thermo's compute
    /// was invoked on this step.
    pub potential_energy: Option<f64>,
    pub temperature: Option<f64>,
    /// The thermo pressure tensor `pxx pyy pzz pxy pxz pyz`, written as the 3x3 `Stress=`.
    pub stress: Option<[f64; 6]>,
    /// `Properties=` (e.g. `species:S:1:pos:R:3:vel:R:3:forces:R:3`).
    pub properties: String,
    /// `dump_modify format line`: one format for the whole row (element word first).
    pub line: Option<CFormat>,
}

enum Sink {
    Plain(BufWriter<File>),
    Gz(GzEncoder<BufWriter<File>>),
    Mem(Vec<u8>),
    Dyn(Box<dyn Write>),
}

/// Writes snapshots to a dump file.
pub struct DumpWriter {
    sink: Option<Sink>,
    /// Per-column formats; empty means defaults.
    pub formats: Vec<ColFormat>,
    /// `dump_modify header no` writes only the rows.
    pub header: bool,
    /// Reuse [`Frame::raw`] text when a frame carries it (byte-identical rewrites).
    pub use_raw: bool,
    /// xyz element names by type (`dump_modify element`): type t prints `elements[t-1]`.
    pub elements: Vec<String>,
    /// File layout (native, yaml, extxyz).
    pub layout: Layout,
    /// `dump yaml`: the thermo block of the next snapshot (keywords, values), if any.
    pub yaml_thermo: Option<(Vec<String>, Vec<ThermoValue>)>,
    /// `dump extxyz`: the comment-line data of the next snapshot.
    pub extxyz: ExtXyzHeader,
    snapshots: usize,
    buf: String,
}

impl DumpWriter {
    /// Creates (truncates) `path`; a name ending in `.gz` is gzip-compressed.
    pub fn create(path: &str) -> std::io::Result<DumpWriter> {
        if !crate::lineio::writes_files() {
            return Ok(Self::with_sink(Sink::Dyn(Box::new(std::io::sink()))));
        }
        let f = BufWriter::with_capacity(1 << 16, File::create(path)?);
        let sink = if path.ends_with(".gz") {
            Sink::Gz(GzEncoder::new(f, Compression::default()))
        } else {
            Sink::Plain(f)
        };
        Ok(Self::with_sink(sink))
    }

    /// Opens `path` for appending (`dump_modify append yes`); plain files only.
    pub fn append(path: &str) -> std::io::Result<DumpWriter> {
        if !crate::lineio::writes_files() {
            return Ok(Self::with_sink(Sink::Dyn(Box::new(std::io::sink()))));
        }
        let f = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(path)?;
        let mut w = Self::with_sink(Sink::Plain(BufWriter::with_capacity(1 << 16, f)));
        w.snapshots = 1; // UNITS only at the start of a file
        Ok(w)
    }

    /// Writes into memory; get the bytes with [`DumpWriter::into_bytes`].
    pub fn in_memory() -> DumpWriter {
        Self::with_sink(Sink::Mem(Vec::new()))
    }

    /// Writes to any stream (e.g. stdout).
    pub fn to_writer(w: Box<dyn Write>) -> DumpWriter {
        Self::with_sink(Sink::Dyn(w))
    }

    fn with_sink(sink: Sink) -> DumpWriter {
        DumpWriter {
            sink: Some(sink),
            formats: Vec::new(),
            header: true,
            use_raw: true,
            elements: Vec::new(),
            layout: Layout::Native,
            yaml_thermo: None,
            extxyz: ExtXyzHeader::default(),
            snapshots: 0,
            buf: String::with_capacity(1 << 16),
        }
    }

    /// Snapshots written so far.
    pub fn snapshots(&self) -> usize {
        self.snapshots
    }

    fn put(&mut self) -> std::io::Result<()> {
        if self.buf.is_empty() {
            return Ok(());
        }
        let r = match self.sink.as_mut() {
            Some(Sink::Plain(w)) => write_whole(w, self.buf.as_bytes()),
            Some(Sink::Gz(w)) => w.write_all(self.buf.as_bytes()),
            Some(Sink::Mem(v)) => {
                v.extend_from_slice(self.buf.as_bytes());
                Ok(())
            }
            Some(Sink::Dyn(w)) => w.write_all(self.buf.as_bytes()),
            None => Err(std::io::Error::other("dump writer already finished")),
        };
        self.buf.clear();
        r
    }

    /// Appends one snapshot. The frame is rendered whole into memory first and reaches a
    /// plain file in one write (LAMMPS writes a snapshot in pieces and flushes it at its
    /// end): a run killed between snapshots leaves only whole frames, and a failed write
    /// (disk full, file size limit) is cut back to the end of the previous frame.
    pub fn write_frame(&mut self, f: &Frame) -> std::io::Result<()> {
        if self.layout == Layout::Yaml {
            if self.header {
                self.yaml_header(f);
            }
            self.yaml_rows(f)?;
            self.buf.push_str("...\n");
        } else if self.layout == Layout::ExtXyz {
            self.extxyz_frame(f)?;
        } else if f.kind == DumpKind::Xyz {
            self.xyz_frame(f);
        } else {
            if self.header {
                self.native_header(f);
            }
            self.native_rows(f)?;
        }
        self.snapshots += 1;
        self.put()
    }

    fn native_header(&mut self, f: &Frame) {
        let raw = if self.use_raw { f.raw.as_ref() } else { None };
        let b = &mut self.buf;
        if let Some(u) = &f.units {
            if self.snapshots == 0 {
                b.push_str("ITEM: UNITS\n");
                b.push_str(u);
                b.push('\n');
            }
        }
        if let Some(t) = f.time {
            b.push_str("ITEM: TIME\n");
            match raw.and_then(|r| r.time.as_deref()) {
                Some(s) => b.push_str(s),
                None => cfmt::write_g(b, t, 16),
            }
            b.push('\n');
        }
        b.push_str("ITEM: TIMESTEP\n");
        cfmt::write_d(b, f.timestep);
        let label = match &f.kind {
            DumpKind::Local { label } => label.as_str(),
            _ => "ATOMS",
        };
        b.push_str("\nITEM: NUMBER OF ");
        b.push_str(label);
        b.push('\n');
        let _ = std::fmt::Write::write_fmt(b, format_args!("{}\n", f.natoms));
        b.push_str("ITEM: BOX BOUNDS");
        if f.triclinic.is_some() {
            b.push_str(" xy xz yz");
        }
        if let Some(bd) = &f.boundary {
            for s in bd {
                b.push(' ');
                b.push_str(s);
            }
        }
        b.push('\n');
        match raw.filter(|r| r.box_lines.len() == 3) {
            Some(r) => {
                for l in &r.box_lines {
                    b.push_str(l);
                    b.push('\n');
                }
            }
            None => {
                for d in 0..3 {
                    cfmt::write_box(b, f.bounds[d][0]);
                    b.push(' ');
                    cfmt::write_box(b, f.bounds[d][1]);
                    if let Some(t) = f.triclinic {
                        b.push(' ');
                        cfmt::write_box(b, t[d]);
                    }
                    b.push('\n');
                }
            }
        }
        b.push_str("ITEM: ");
        b.push_str(label);
        for c in &f.columns {
            b.push(' ');
            b.push_str(c);
        }
        b.push('\n');
    }

    fn write_value(&mut self, f: &Frame, i: usize, c: usize, v: f64) {
        if let Some(s) = f.str_column(c) {
            if let Some(w) = s.values.get(i) {
                self.buf.push_str(w);
                return;
            }
        }
        match self.formats.get(c) {
            Some(ColFormat::User(cf)) => {
                if cf.is_int() {
                    cf.write_i64(&mut self.buf, v as i64)
                } else {
                    cf.write_f64(&mut self.buf, v)
                }
            }
            Some(ColFormat::Int) => cfmt::write_d(&mut self.buf, v as i64),
            Some(ColFormat::Float) => cfmt::write_g(&mut self.buf, v, 6),
            None => {
                if is_int_column(&f.columns[c]) {
                    cfmt::write_d(&mut self.buf, v as i64)
                } else {
                    cfmt::write_g(&mut self.buf, v, 6)
                }
            }
        }
    }

    fn native_rows(&mut self, f: &Frame) -> std::io::Result<()> {
        if self.use_raw {
            if let Some(r) = &f.raw {
                self.buf.push_str(&r.rows);
                return Ok(());
            }
        }
        let nc = f.ncols();
        let local = matches!(f.kind, DumpKind::Local { .. });
        let nrows = f.values.len().checked_div(nc).unwrap_or(0);
        for i in 0..nrows {
            for c in 0..nc {
                if c > 0 {
                    self.buf.push(' ');
                }
                self.write_value(f, i, c, f.values[i * nc + c]);
            }
            if local {
                self.buf.push(' ');
            }
            self.buf.push('\n');
        }
        Ok(())
    }

    /// `dump yaml` header: creator, timestep, optional units/time, natoms, boundary codes,
    /// the thermo block, box (bounding box, then tilts), keywords.
    fn yaml_header(&mut self, f: &Frame) {
        let b = &mut self.buf;
        b.push_str("---\ncreator: LAMMPS\ntimestep: ");
        cfmt::write_d(b, f.timestep);
        b.push('\n');
        if let Some(u) = &f.units {
            b.push_str("units: ");
            b.push_str(u);
            b.push('\n');
        }
        if let Some(t) = f.time {
            b.push_str("time: ");
            cfmt::write_g(b, t, 16);
            b.push('\n');
        }
        let _ = std::fmt::Write::write_fmt(b, format_args!("natoms: {}\n", f.natoms));
        b.push_str("boundary: [ ");
        if let Some(bd) = &f.boundary {
            for c in bd.iter().flat_map(|s| s.chars()) {
                b.push(c);
                b.push_str(", ");
            }
        }
        b.push_str("]\n");
        if let Some((kws, vals)) = &self.yaml_thermo {
            b.push_str("thermo:\n  - keywords: [ ");
            for k in kws {
                b.push_str(k);
                b.push_str(", ");
            }
            b.push_str("]\n  - data: [ ");
            for v in vals {
                match v {
                    ThermoValue::Int(n) => cfmt::write_d(b, *n),
                    ThermoValue::Float(x) => cfmt::write_shortest(b, *x),
                }
                b.push_str(", ");
            }
            b.push_str("]\n");
        }
        b.push_str("box:\n");
        for d in 0..3 {
            b.push_str("  - [ ");
            cfmt::write_shortest(b, f.bounds[d][0]);
            b.push_str(", ");
            cfmt::write_shortest(b, f.bounds[d][1]);
            b.push_str(" ]\n");
        }
        if let Some(t) = f.triclinic {
            b.push_str("  - [ ");
            for (k, x) in t.iter().enumerate() {
                if k > 0 {
                    b.push_str(", ");
                }
                cfmt::write_shortest(b, *x);
            }
            b.push_str(" ]\n");
        }
        b.push_str("keywords: [ ");
        for c in &f.columns {
            b.push_str(c);
            b.push_str(", ");
        }
        b.push_str(" ]\ndata:\n");
    }

    /// `dump yaml` rows: `  - [ v1 , v2 , ..., vn, ]` (each value but the last is followed
    /// by the blank of its column format).
    fn yaml_rows(&mut self, f: &Frame) -> std::io::Result<()> {
        let nc = f.ncols();
        let nrows = f.values.len().checked_div(nc).unwrap_or(0);
        for i in 0..nrows {
            self.buf.push_str("  - [ ");
            for c in 0..nc {
                self.write_value(f, i, c, f.values[i * nc + c]);
                if c + 1 < nc {
                    self.buf.push(' ');
                }
                self.buf.push_str(", ");
            }
            self.buf.push_str("]\n");
        }
        Ok(())
    }

    /// `dump extxyz` snapshot. Rows: column 0 is the element word (a [`StrColumn`] of the
    /// frame), the others `%g`, or all through the user's `format line`.
    fn extxyz_frame(&mut self, f: &Frame) -> std::io::Result<()> {
        let h = &self.extxyz;
        let b = &mut self.buf;
        let _ =
            std::fmt::Write::write_fmt(b, format_args!("{}\nTimestep={}", f.natoms, f.timestep));
        if let Some(t) = h.time {
            b.push_str(" Time=");
            cfmt::write_f(b, t, 6);
        }
        let tf = |p: bool| if p { "T" } else { "F" };
        let _ = std::fmt::Write::write_fmt(
            b,
            format_args!(
                " pbc=\"{} {} {}\"",
                tf(h.pbc[0]),
                tf(h.pbc[1]),
                tf(h.pbc[2])
            ),
        );
        b.push_str(" Lattice=\"");
        for (k, x) in h.lattice.iter().enumerate() {
            if k > 0 {
                b.push(' ');
            }
            cfmt::write_g(b, *x, 6);
        }
        b.push('"');
        if let Some(e) = h.potential_energy {
            b.push_str(" Potential_energy=");
            cfmt::write_shortest(b, e);
        }
        if let Some(t) = h.temperature {
            b.push_str(" Temperature=");
            cfmt::write_shortest(b, t);
        }
        if let Some(p) = h.stress {
            b.push_str(" Stress=\"");
            for (k, j) in [0, 3, 4, 3, 1, 5, 4, 5, 2].iter().enumerate() {
                if k > 0 {
                    b.push(' ');
                }
                cfmt::write_shortest(b, p[*j]);
            }
            b.push('"');
        }
        b.push_str(" Properties=");
        b.push_str(&h.properties);
        b.push('\n');
        let nc = f.ncols();
        let nrows = f.values.len().checked_div(nc).unwrap_or(0);
        let words = f.str_column(0);
        for i in 0..nrows {
            let w = words.and_then(|s| s.values.get(i)).map(|s| s.as_str());
            let w = w.unwrap_or("");
            let row = &f.values[i * nc..(i + 1) * nc];
            match &self.extxyz.line {
                Some(cf) => {
                    let mut args = Vec::with_capacity(nc);
                    args.push(cfmt::CArg::Str(w));
                    args.extend(row[1..].iter().map(|x| cfmt::CArg::Float(*x)));
                    // C's printf ignores arguments past the format's conversions
                    args.truncate(cf.nconv());
                    cf.write_args(&mut self.buf, &args)
                        .map_err(std::io::Error::other)?;
                }
                None => {
                    self.buf.push_str(w);
                    for x in &row[1..] {
                        self.buf.push(' ');
                        cfmt::write_g(&mut self.buf, *x, 6);
                    }
                }
            }
            self.buf.push('\n');
        }
        Ok(())
    }

    fn xyz_frame(&mut self, f: &Frame) {
        let raw = if self.use_raw { f.raw.as_ref() } else { None };
        let _ = std::fmt::Write::write_fmt(&mut self.buf, format_args!("{}\n", f.natoms));
        match raw.and_then(|r| r.comment.as_deref()) {
            Some(c) => self.buf.push_str(c),
            None => {
                let _ = std::fmt::Write::write_fmt(
                    &mut self.buf,
                    format_args!(" Atoms. Timestep: {}", f.timestep),
                );
            }
        }
        self.buf.push('\n');
        if let Some(r) = raw {
            self.buf.push_str(&r.rows);
            return;
        }
        let nc = f.ncols();
        let nrows = f.values.len().checked_div(nc).unwrap_or(0);
        for i in 0..nrows {
            for c in 0..nc {
                if c > 0 {
                    self.buf.push(' ');
                }
                let v = f.values[i * nc + c];
                if c == 0 && f.str_column(0).is_none() {
                    // First column = type number, or its element name.
                    let t = v as i64;
                    match usize::try_from(t - 1)
                        .ok()
                        .and_then(|k| self.elements.get(k))
                    {
                        Some(e) => self.buf.push_str(e),
                        None => cfmt::write_d(&mut self.buf, t),
                    }
                    continue;
                }
                self.write_value(f, i, c, v);
            }
            self.buf.push('\n');
        }
    }

    /// Flushes buffered output.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.put()?;
        match self.sink.as_mut() {
            Some(Sink::Plain(w)) => w.flush(),
            Some(Sink::Gz(w)) => w.flush(),
            Some(Sink::Dyn(w)) => w.flush(),
            _ => Ok(()),
        }
    }

    /// Flushes and closes (finishes the gzip stream).
    pub fn finish(mut self) -> std::io::Result<()> {
        self.finish_inner().map(|_| ())
    }

    fn finish_inner(&mut self) -> std::io::Result<Vec<u8>> {
        self.put()?;
        match self.sink.take() {
            Some(Sink::Plain(mut w)) => w.flush().map(|_| Vec::new()),
            Some(Sink::Gz(w)) => w.finish()?.flush().map(|_| Vec::new()),
            Some(Sink::Mem(v)) => Ok(v),
            Some(Sink::Dyn(mut w)) => w.flush().map(|_| Vec::new()),
            None => Ok(Vec::new()),
        }
    }

    /// The bytes written by an [`in_memory`](Self::in_memory) writer.
    pub fn into_bytes(mut self) -> std::io::Result<Vec<u8>> {
        self.finish_inner()
    }
}

impl Drop for DumpWriter {
    fn drop(&mut self) {
        let _ = self.finish_inner();
    }
}

/// One frame into a plain file: the buffered bytes first, then `b` at once; on an error the
/// file is cut back to its length before `b`, so that no part of a frame stays in it.
fn write_whole(w: &mut BufWriter<File>, b: &[u8]) -> std::io::Result<()> {
    w.flush()?;
    let f = w.get_mut();
    // the length, not the stream position: an appended file (`dump_modify append yes`)
    // reports position 0 until its first write
    let start = f.metadata().map(|m| m.len()).ok();
    let r = f.write_all(b);
    if r.is_err() {
        if let Some(start) = start {
            use std::io::Seek;
            if f.set_len(start).is_ok() {
                let _ = f.seek(std::io::SeekFrom::Start(start));
            }
        }
    }
    r
}
