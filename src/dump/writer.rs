//! Dump writer shared by the `dump` command and the dump tool.
//!
//! Room: renders [`Frame`]s exactly as LAMMPS lays them out (formats.md §2.1–2.5): header
//! items, `%-1.16e` box lines, per-column value formats, local-dump trailing blanks, xyz
//! frames; plain or gzip output. Knows nothing about atoms or timing of snapshots.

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
    snapshots: usize,
    buf: String,
}

impl DumpWriter {
    /// Creates (truncates) `path`; a name ending in `.gz` is gzip-compressed.
    pub fn create(path: &str) -> std::io::Result<DumpWriter> {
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
            Some(Sink::Plain(w)) => w.write_all(self.buf.as_bytes()),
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

    /// Appends one snapshot.
    pub fn write_frame(&mut self, f: &Frame) -> std::io::Result<()> {
        if f.kind == DumpKind::Xyz {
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
            if self.buf.len() > 1 << 16 {
                self.put()?;
            }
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
