//! Streaming reader for text dumps (native LAMMPS and xyz), plain or gzip.
//!
//! Room: turns bytes into [`Frame`]s one at a time with memory bounded by one frame; owns the
//! acceptance rules of formats.md §3 (exact `ITEM:` lines, optional UNITS/TIME, boundary
//! letters optional) and the error texts. Never panics on any input.

use super::{DumpError, DumpKind, Frame, RawText, StrColumn};
use flate2::read::MultiGzDecoder;
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};

enum Source {
    Plain(BufReader<File>),
    Gz(BufReader<MultiGzDecoder<File>>),
    Mem(std::io::Cursor<Vec<u8>>),
}

impl Source {
    fn read_line(&mut self, buf: &mut Vec<u8>) -> std::io::Result<usize> {
        use crate::lineio::{read_line_bounded, MAX_LINE};
        match self {
            Source::Plain(r) => read_line_bounded(r, buf, MAX_LINE),
            Source::Gz(r) => read_line_bounded(r, buf, MAX_LINE),
            Source::Mem(r) => read_line_bounded(r, buf, MAX_LINE),
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Format {
    Unknown,
    Native,
    Xyz,
}

#[derive(Clone, Copy, Debug)]
struct IndexEntry {
    step: i64,
    offset: u64,
    line: usize,
    frame: usize,
}

/// Streaming dump reader. Iterate with [`DumpReader::next_frame`] (or as an `Iterator` of
/// `Result<Frame, DumpError>`); jump with [`DumpReader::seek_timestep`].
pub struct DumpReader {
    path: String,
    src: Source,
    keep_text: bool,
    format: Format,
    /// Bytes consumed so far (of the decompressed stream).
    offset: u64,
    /// Lines consumed so far.
    line: usize,
    /// Frames returned so far.
    frames: usize,
    buf: Vec<u8>,
    /// A line read ahead but not consumed (`(text, offset before it)`).
    peeked: Option<(String, u64)>,
    index: Option<Vec<IndexEntry>>,
    done: bool,
}

fn trim_eol(b: &[u8]) -> &[u8] {
    let mut n = b.len();
    if n > 0 && b[n - 1] == b'\n' {
        n -= 1;
        if n > 0 && b[n - 1] == b'\r' {
            n -= 1;
        }
    }
    &b[..n]
}

fn parse_num(w: &str) -> Option<f64> {
    // Rust's parser accepts C's float syntax for finite numbers plus inf/nan words; refuse
    // the forms C's strtod would not read as a number in a dump ("infinity" is fine there).
    let b = w.as_bytes();
    if b.is_empty() || b.len() > 400 {
        return None;
    }
    w.parse::<f64>().ok()
}

impl DumpReader {
    /// Opens a dump file; names ending in `.gz` are decompressed on the fly.
    pub fn open(path: &str) -> Result<DumpReader, DumpError> {
        let f = File::open(path).map_err(|e| DumpError {
            file: path.to_string(),
            frame: None,
            line: 0,
            msg: format!("Cannot open dump file: {e}"),
        })?;
        let gz = path.ends_with(".gz");
        let src = if gz {
            Source::Gz(BufReader::with_capacity(1 << 16, MultiGzDecoder::new(f)))
        } else {
            Source::Plain(BufReader::with_capacity(1 << 16, f))
        };
        Ok(Self::with_source(path, src))
    }

    /// Reads a dump held in memory (`name` is used in error messages).
    pub fn from_bytes(name: &str, bytes: Vec<u8>) -> DumpReader {
        Self::with_source(name, Source::Mem(std::io::Cursor::new(bytes)))
    }

    fn with_source(path: &str, src: Source) -> DumpReader {
        DumpReader {
            path: path.to_string(),
            src,
            keep_text: false,
            format: Format::Unknown,
            offset: 0,
            line: 0,
            frames: 0,
            buf: Vec::with_capacity(256),
            peeked: None,
            index: None,
            done: false,
        }
    }

    /// Keep the original text of each frame in [`Frame::raw`] (for byte-identical rewriting).
    pub fn keep_text(mut self, yes: bool) -> DumpReader {
        self.keep_text = yes;
        self
    }

    /// The file name given to `open`.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// Number of frames returned so far.
    pub fn frames_read(&self) -> usize {
        self.frames
    }

    fn err(&self, msg: impl Into<String>) -> DumpError {
        DumpError {
            file: self.path.clone(),
            frame: Some(self.frames + 1),
            line: self.line,
            msg: msg.into(),
        }
    }

    /// Next line without its end-of-line, or `None` at end of file.
    fn next_line(&mut self) -> Result<Option<String>, DumpError> {
        if let Some((l, _)) = self.peeked.take() {
            self.line += 1;
            return Ok(Some(l));
        }
        let (l, _) = match self.raw_line()? {
            Some(x) => x,
            None => return Ok(None),
        };
        self.line += 1;
        Ok(Some(l))
    }

    fn raw_line(&mut self) -> Result<Option<(String, u64)>, DumpError> {
        self.buf.clear();
        let start = self.offset;
        let n = match self.src.read_line(&mut self.buf) {
            Ok(n) => n,
            Err(e) => {
                let mut er = self.err(format!("Read error: {e}"));
                er.line += 1;
                return Err(er);
            }
        };
        if n == 0 {
            return Ok(None);
        }
        self.offset += n as u64;
        match std::str::from_utf8(trim_eol(&self.buf)) {
            Ok(s) => Ok(Some((s.to_string(), start))),
            Err(_) => {
                let mut er = self.err("Line is not valid text (UTF-8)");
                er.line += 1;
                Err(er)
            }
        }
    }

    /// Offset of the next unread line.
    fn next_offset(&self) -> u64 {
        match &self.peeked {
            Some((_, off)) => *off,
            None => self.offset,
        }
    }

    fn expect_line(&mut self, what: &str) -> Result<String, DumpError> {
        match self.next_line()? {
            Some(l) => Ok(l),
            None => Err(self.err(format!(
                "Unexpected end of file while reading file (truncated frame: end of file while expecting {what})"
            ))),
        }
    }

    /// Reads the next frame; `Ok(None)` at a clean end of file.
    pub fn next_frame(&mut self) -> Result<Option<Frame>, DumpError> {
        if self.done {
            return Ok(None);
        }
        let r = self.read_frame();
        match &r {
            Ok(Some(_)) => self.frames += 1,
            Ok(None) | Err(_) => self.done = true,
        }
        r
    }

    fn read_frame(&mut self) -> Result<Option<Frame>, DumpError> {
        // Skip blank lines between/after frames.
        let first = loop {
            match self.raw_line()? {
                None => return Ok(None),
                Some((l, off)) => {
                    if l.trim().is_empty() {
                        self.line += 1;
                        continue;
                    }
                    break (l, off);
                }
            }
        };
        if self.format == Format::Unknown {
            self.format = if first.0.starts_with("ITEM:") {
                Format::Native
            } else if first.0.trim().parse::<u64>().is_ok() {
                Format::Xyz
            } else {
                self.line += 1;
                return Err(self.err(format!(
                    "Unknown dump file format: first line '{}' is neither an ITEM: line nor an atom count",
                    clip(&first.0)
                )));
            };
        }
        self.peeked = Some(first);
        match self.format {
            Format::Xyz => self.read_xyz().map(Some),
            _ => self.read_native().map(Some),
        }
    }

    fn read_native(&mut self) -> Result<Frame, DumpError> {
        let mut fr = Frame::default();
        let mut raw = RawText::default();
        // Optional UNITS and TIME blocks before TIMESTEP.
        let mut l = self.expect_line("ITEM: TIMESTEP")?;
        loop {
            match l.trim_end() {
                "ITEM: UNITS" => {
                    let u = self.expect_line("unit style")?;
                    fr.units = Some(u.trim().to_string());
                }
                "ITEM: TIME" => {
                    let t = self.expect_line("time value")?;
                    fr.time =
                        Some(parse_num(t.trim()).ok_or_else(|| {
                            self.err(format!("Invalid time value '{}'", clip(&t)))
                        })?);
                    raw.time = Some(t);
                }
                "ITEM: TIMESTEP" => break,
                _ => {
                    return Err(self.err(format!(
                        "Dump file is incorrectly formatted: expected 'ITEM: TIMESTEP', found '{}'",
                        clip(&l)
                    )))
                }
            }
            l = self.expect_line("ITEM: TIMESTEP")?;
        }
        let s = self.expect_line("timestep value")?;
        fr.timestep = s
            .trim()
            .parse::<i64>()
            .map_err(|_| self.err(format!("Invalid timestep '{}'", clip(&s))))?;
        let l = self.expect_line("ITEM: NUMBER OF ATOMS")?;
        let label = match l.trim_end().strip_prefix("ITEM: NUMBER OF ") {
            Some(lab) if !lab.is_empty() && !lab.contains(char::is_whitespace) => lab.to_string(),
            _ => {
                return Err(self.err(format!(
                "Dump file is incorrectly formatted: expected 'ITEM: NUMBER OF ATOMS', found '{}'",
                clip(&l)
            )))
            }
        };
        if label != "ATOMS" {
            fr.kind = DumpKind::Local {
                label: label.clone(),
            };
        }
        let s = self.expect_line("number of atoms")?;
        fr.natoms = s
            .trim()
            .parse::<u64>()
            .map_err(|_| self.err(format!(
                "Expected integer parameter instead of '{}' in input script or data file (invalid number of atoms)",
                clip(&s)
            )))?;
        let l = self.expect_line("ITEM: BOX BOUNDS")?;
        let lt = l.trim_end();
        let rest = if lt == "ITEM: BOX BOUNDS" {
            ""
        } else if let Some(r) = lt.strip_prefix("ITEM: BOX BOUNDS ") {
            r
        } else {
            return Err(self.err(format!(
                "Dump file is incorrectly formatted: expected 'ITEM: BOX BOUNDS', found '{}'",
                clip(&l)
            )));
        };
        let mut words: Vec<&str> = rest.split_whitespace().collect();
        let tri = words.len() >= 3 && words[..3] == ["xy", "xz", "yz"];
        if tri {
            words.drain(..3);
        }
        match words.len() {
            0 => {}
            3 => {
                fr.boundary = Some([
                    words[0].to_string(),
                    words[1].to_string(),
                    words[2].to_string(),
                ]);
            }
            _ => {
                return Err(self.err(format!(
                    "Dump file is incorrectly formatted: bad boundary codes in '{}'",
                    clip(&l)
                )))
            }
        }
        let mut tilt = [0.0; 3];
        #[allow(clippy::needless_range_loop)]
        for d in 0..3 {
            let bl = self.expect_line("box bounds")?;
            let nums: Vec<&str> = bl.split_whitespace().collect();
            let need = if tri { 3 } else { 2 };
            if nums.len() != need {
                return Err(self.err(format!(
                    "Dump file is incorrectly formatted: expected {need} numbers on box line, found '{}'",
                    clip(&bl)
                )));
            }
            for (k, w) in nums.iter().enumerate() {
                let v = parse_num(w)
                    .ok_or_else(|| self.err(format!("Invalid box value '{}'", clip(w))))?;
                if k < 2 {
                    fr.bounds[d][k] = v;
                } else {
                    tilt[d] = v;
                }
            }
            raw.box_lines.push(bl);
        }
        if tri {
            fr.triclinic = Some(tilt);
        }
        let l = self.expect_line("ITEM: ATOMS")?;
        let head = format!("ITEM: {label}");
        let cols = match l.trim_end().strip_prefix(head.as_str()) {
            Some(r) if r.is_empty() || r.starts_with(' ') => r,
            _ => {
                return Err(self.err(format!(
                    "Dump file is incorrectly formatted: expected '{head} ...', found '{}'",
                    clip(&l)
                )))
            }
        };
        fr.columns = cols.split_whitespace().map(str::to_string).collect();
        if fr.columns.is_empty() {
            return Err(self.err(format!("Dump file has no column names in '{}'", clip(&l))));
        }
        self.read_rows(&mut fr, &mut raw, 0)?;
        if self.keep_text {
            fr.raw = Some(raw);
        }
        Ok(fr)
    }

    /// Reads `fr.natoms` rows of `fr.columns.len()` words. In xyz frames column 0 is a word
    /// column; elsewhere a column whose first row is not a number becomes one.
    fn read_rows(
        &mut self,
        fr: &mut Frame,
        raw: &mut RawText,
        _skip: usize,
    ) -> Result<(), DumpError> {
        let nc = fr.columns.len();
        let n = fr.natoms;
        // A corrupt count must not reserve huge memory: grow as rows actually arrive.
        let cap = (n.min(1 << 14) as usize).saturating_mul(nc);
        fr.values = Vec::with_capacity(cap);
        let mut is_word: Vec<bool> = vec![false; nc];
        if fr.kind == DumpKind::Xyz {
            is_word[0] = true;
        }
        let mut word_cols: Vec<StrColumn> = Vec::new();
        for i in 0..n {
            let l = match self.next_line()? {
                Some(l) => l,
                None => {
                    return Err(self.err(format!(
                        "Unexpected end of file while reading file (truncated frame: expected {n} atoms, found {i})"
                    )))
                }
            };
            let mut k = 0;
            for w in l.split_whitespace() {
                if k >= nc {
                    k += 1;
                    continue;
                }
                if i == 0 && !is_word[k] && parse_num(w).is_none() && !fr.columns[k].is_empty() {
                    // First row decides: a non-number makes this a word column.
                    if w.starts_with(|c: char| c.is_ascii_alphabetic()) && !looks_numeric(w) {
                        is_word[k] = true;
                    }
                }
                if is_word[k] {
                    let pos = match word_cols.iter().position(|s| s.col == k) {
                        Some(p) => p,
                        None => {
                            word_cols.push(StrColumn {
                                col: k,
                                values: Vec::new(),
                            });
                            word_cols.len() - 1
                        }
                    };
                    word_cols[pos].values.push(w.to_string());
                    fr.values.push(f64::NAN);
                } else {
                    match parse_num(w) {
                        Some(v) => fr.values.push(v),
                        None => {
                            return Err(self.err(format!(
                                "Invalid value '{}' in column '{}'",
                                clip(w),
                                fr.columns[k]
                            )))
                        }
                    }
                }
                k += 1;
            }
            if k != nc {
                return Err(self.err(format!(
                    "Dump file is incorrectly formatted: expected {nc} values per line, found {k}"
                )));
            }
            if self.keep_text {
                raw.rows.push_str(&l);
                raw.rows.push('\n');
            }
        }
        word_cols.sort_by_key(|s| s.col);
        fr.strings = word_cols;
        Ok(())
    }

    fn read_xyz(&mut self) -> Result<Frame, DumpError> {
        let mut fr = Frame {
            kind: DumpKind::Xyz,
            ..Frame::default()
        };
        let mut raw = RawText::default();
        let s = self.expect_line("atom count")?;
        fr.natoms = s
            .trim()
            .parse::<u64>()
            .map_err(|_| self.err(format!("Invalid xyz atom count '{}'", clip(&s))))?;
        let c = self.expect_line("xyz comment line")?;
        fr.timestep = xyz_timestep(&c).unwrap_or(self.frames as i64);
        if let Some(t) = key_value(&c, "Time") {
            fr.time = parse_num(&t);
        }
        fr.columns = xyz_columns(&c);
        if let Some(lat) = key_value(&c, "Lattice") {
            let v: Vec<f64> = lat.split_whitespace().filter_map(parse_num).collect();
            if v.len() == 9 {
                let o: Vec<f64> = key_value(&c, "Origin")
                    .map(|o| o.split_whitespace().filter_map(parse_num).collect())
                    .unwrap_or_default();
                let o = if o.len() == 3 { o } else { vec![0.0; 3] };
                fr.bounds = [
                    [o[0], o[0] + v[0]],
                    [o[1], o[1] + v[4]],
                    [o[2], o[2] + v[8]],
                ];
            }
        }
        raw.comment = Some(c);
        // Extended XYZ rows may have more words than `xyz_columns` found; size from row 1.
        if let Some((l, off)) = self.raw_line()? {
            let nw = l.split_whitespace().count();
            if nw > fr.columns.len() {
                for k in fr.columns.len()..nw {
                    fr.columns.push(format!("col{}", k + 1));
                }
            }
            self.peeked = Some((l, off));
        }
        self.read_rows(&mut fr, &mut raw, 0)?;
        if self.keep_text {
            fr.raw = Some(raw);
        }
        Ok(fr)
    }

    /// Reads frames until one has timestep `step` and returns it; later calls to
    /// [`next_frame`](Self::next_frame) continue after it. Plain files are indexed on the
    /// first call (one pass) and then seeked; gzip files are rescanned from the start.
    pub fn seek_timestep(&mut self, step: i64) -> Result<Frame, DumpError> {
        let not_found = |r: &Self| DumpError {
            file: r.path.clone(),
            frame: None,
            line: 0,
            msg: format!("Dump file does not contain requested snapshot (timestep {step})"),
        };
        let seekable = matches!(self.src, Source::Plain(_) | Source::Mem(_));
        if seekable {
            if self.index.is_none() {
                self.rewind()?;
                let keep = self.keep_text;
                self.keep_text = false;
                let mut idx = Vec::new();
                loop {
                    let e = IndexEntry {
                        step: 0,
                        offset: self.next_offset(),
                        line: self.line,
                        frame: self.frames,
                    };
                    match self.next_frame() {
                        Ok(Some(f)) => idx.push(IndexEntry {
                            step: f.timestep,
                            ..e
                        }),
                        Ok(None) => break,
                        Err(er) => {
                            self.keep_text = keep;
                            return Err(er);
                        }
                    }
                }
                self.keep_text = keep;
                self.index = Some(idx);
            }
            let e = self
                .index
                .as_ref()
                .and_then(|ix| ix.iter().find(|e| e.step == step).copied())
                .ok_or_else(|| not_found(self))?;
            self.seek_to(e)?;
            match self.next_frame()? {
                Some(f) => Ok(f),
                None => Err(not_found(self)),
            }
        } else {
            self.rewind()?;
            while let Some(f) = self.next_frame()? {
                if f.timestep == step {
                    return Ok(f);
                }
            }
            Err(not_found(self))
        }
    }

    /// Timesteps of all frames (reads the whole file; plain files keep the index).
    pub fn timesteps(&mut self) -> Result<Vec<i64>, DumpError> {
        if matches!(self.src, Source::Plain(_) | Source::Mem(_)) {
            if self.index.is_none() {
                // Build the index through a seek that cannot match cheaply: scan everything.
                let _ = self.seek_timestep(i64::MIN);
                if self.index.is_none() {
                    // The scan hit an error: report it.
                    self.seek_timestep(i64::MIN)?;
                }
            }
            let steps = self
                .index
                .as_ref()
                .map(|ix| ix.iter().map(|e| e.step).collect())
                .unwrap_or_default();
            self.rewind()?;
            Ok(steps)
        } else {
            self.rewind()?;
            let mut v = Vec::new();
            while let Some(f) = self.next_frame()? {
                v.push(f.timestep);
            }
            self.rewind()?;
            Ok(v)
        }
    }

    /// Goes back to the first frame.
    pub fn rewind(&mut self) -> Result<(), DumpError> {
        self.seek_to(IndexEntry {
            step: 0,
            offset: 0,
            line: 0,
            frame: 0,
        })
    }

    fn seek_to(&mut self, e: IndexEntry) -> Result<(), DumpError> {
        let ioerr = |r: &Self, er: std::io::Error| DumpError {
            file: r.path.clone(),
            frame: None,
            line: 0,
            msg: format!("Cannot seek in dump file: {er}"),
        };
        match &mut self.src {
            Source::Plain(r) => {
                r.seek(SeekFrom::Start(e.offset))
                    .map_err(|er| ioerr(self, er))?;
            }
            Source::Mem(r) => {
                r.seek(SeekFrom::Start(e.offset))
                    .map_err(|er| ioerr(self, er))?;
            }
            Source::Gz(_) => {
                let f = File::open(&self.path).map_err(|er| ioerr(self, er))?;
                let mut g = BufReader::with_capacity(1 << 16, MultiGzDecoder::new(f));
                if e.offset > 0 {
                    let mut skip = (&mut g).take(e.offset);
                    std::io::copy(&mut skip, &mut std::io::sink()).map_err(|er| ioerr(self, er))?;
                }
                self.src = Source::Gz(g);
            }
        }
        self.offset = e.offset;
        self.line = e.line;
        self.frames = e.frame;
        self.peeked = None;
        self.done = false;
        Ok(())
    }
}

impl Iterator for DumpReader {
    type Item = Result<Frame, DumpError>;
    fn next(&mut self) -> Option<Self::Item> {
        self.next_frame().transpose()
    }
}

fn looks_numeric(w: &str) -> bool {
    let l = w.to_ascii_lowercase();
    matches!(l.trim_start_matches(['+', '-']), "inf" | "infinity" | "nan")
}

fn clip(s: &str) -> String {
    if s.chars().count() > 80 {
        let t: String = s.chars().take(77).collect();
        format!("{t}...")
    } else {
        s.to_string()
    }
}

/// `" Atoms. Timestep: N"` (LAMMPS xyz) or `Timestep=N` (extended XYZ).
fn xyz_timestep(c: &str) -> Option<i64> {
    if let Some(r) = c.trim().strip_prefix("Atoms. Timestep:") {
        return r.trim().parse().ok();
    }
    key_value(c, "Timestep").and_then(|v| v.trim().parse().ok())
}

/// Value of `key=value` or `key="quoted value"` in an extended-XYZ comment line.
fn key_value(c: &str, key: &str) -> Option<String> {
    let mut rest = c;
    while let Some(p) = rest.find(key) {
        let before_ok = p == 0 || rest.as_bytes()[p - 1] == b' ';
        let after = &rest[p + key.len()..];
        if before_ok {
            if let Some(v) = after.strip_prefix('=') {
                if let Some(q) = v.strip_prefix('"') {
                    return q.find('"').map(|e| q[..e].to_string());
                }
                return Some(v.split_whitespace().next().unwrap_or("").to_string());
            }
        }
        rest = after;
    }
    None
}

/// Column names of an xyz frame: from `Properties=` when present, else `element x y z`.
fn xyz_columns(c: &str) -> Vec<String> {
    let mut cols = Vec::new();
    if let Some(p) = key_value(c, "Properties") {
        let parts: Vec<&str> = p.split(':').collect();
        for t in parts.chunks(3) {
            if t.len() != 3 {
                break;
            }
            let n: usize = t[2].parse().unwrap_or(1).min(64);
            let names: &[&str] = match (t[0], n) {
                ("species", 1) => &["element"],
                ("pos", 3) => &["x", "y", "z"],
                ("vel" | "velo", 3) => &["vx", "vy", "vz"],
                ("forces" | "force", 3) => &["fx", "fy", "fz"],
                _ => &[],
            };
            if names.is_empty() {
                if n == 1 {
                    cols.push(t[0].to_string());
                } else {
                    for k in 0..n {
                        cols.push(format!("{}[{}]", t[0], k + 1));
                    }
                }
            } else {
                cols.extend(names.iter().map(|s| s.to_string()));
            }
        }
        if cols.first().map(String::as_str) == Some("element") {
            return cols;
        }
        cols.clear();
    }
    for s in ["element", "x", "y", "z"] {
        cols.push(s.to_string());
    }
    cols
}
