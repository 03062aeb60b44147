//! LAMMPS text dump files: the in-memory snapshot, a streaming reader and a writer.
//!
//! Room: this module owns the dump *file format* (spec/formats.md §2, §3) and nothing of the
//! simulation: a [`Frame`] is plain data (box, column names, row-major values). The `dump`
//! command fills a `Frame` and hands it to a [`DumpWriter`]; `read_dump`/`rerun` and the
//! `lmp-rs dump` tool ([`cli`]) pull frames from a [`DumpReader`]. Number rendering comes
//! from [`crate::fmt`]; nothing here may reach into atoms, styles or the input pipeline.
//!
//! Round trips are byte-identical because the reader can keep the original text of each
//! frame ([`RawText`]); without it the writer re-renders values with the per-column formats
//! (`%d` for integer columns, `%g` otherwise), which reproduces any `%g`-written dump exactly
//! (a `%g` text parses to a double whose `%g` is the same text).

pub mod cli;
mod reader;
mod writer;

pub use reader::DumpReader;
pub use writer::{resolve_formats, ColFormat, DumpWriter, ExtXyzHeader, Layout, ThermoValue};

use std::fmt;

/// Which kind of dump a frame belongs to.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum DumpKind {
    /// `dump atom` / `dump custom`: `ITEM: NUMBER OF ATOMS`, `ITEM: ATOMS ...`.
    #[default]
    Atom,
    /// `dump local`: `ITEM: NUMBER OF <label>`, `ITEM: <label> ...` (default label
    /// `ENTRIES`); rows end with a blank.
    Local { label: String },
    /// `dump xyz` (also read: extended XYZ): count line, comment line, `element x y z` rows.
    Xyz,
}

impl DumpKind {
    /// `dump local` with the default `ENTRIES` label.
    pub fn local() -> DumpKind {
        DumpKind::Local {
            label: "ENTRIES".to_string(),
        }
    }
}

/// The original text of a frame as read, for byte-identical rewriting.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RawText {
    /// The line after `ITEM: TIME`.
    pub time: Option<String>,
    /// The three box lines (native dumps).
    pub box_lines: Vec<String>,
    /// xyz comment line (second line of an xyz frame).
    pub comment: Option<String>,
    /// All row lines, each ending with `\n`, exactly as in the file.
    pub rows: String,
}

/// A column whose values are words, not numbers (xyz `element`, custom `element`).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct StrColumn {
    /// Column index into [`Frame::columns`].
    pub col: usize,
    /// One word per row.
    pub values: Vec<String>,
}

/// One snapshot of a dump file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Frame {
    pub kind: DumpKind,
    pub timestep: i64,
    /// Number of rows (atoms, or entries of a local dump).
    pub natoms: u64,
    /// Boundary codes as written (`["pp","pp","ff"]`); `None` when the file has none.
    pub boundary: Option<[String; 3]>,
    /// Tilt factors `xy xz yz` of a triclinic box.
    pub triclinic: Option<[f64; 3]>,
    /// `[lo, hi]` per dimension as written in the file (for triclinic: the bounding box).
    pub bounds: [[f64; 2]; 3],
    pub columns: Vec<String>,
    /// Row-major `natoms x columns.len()`; NaN in word columns (see `strings`).
    pub values: Vec<f64>,
    /// Word-valued columns.
    pub strings: Vec<StrColumn>,
    /// `ITEM: UNITS` (first snapshot of a file only).
    pub units: Option<String>,
    /// `ITEM: TIME`.
    pub time: Option<f64>,
    /// Original text when the reader was asked to keep it.
    pub raw: Option<RawText>,
}

impl Frame {
    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.columns.len()
    }

    /// Index of a column by name.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// One row of values.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.ncols();
        &self.values[i * n..(i + 1) * n]
    }

    /// Value at row `i`, column `c`.
    pub fn get(&self, i: usize, c: usize) -> f64 {
        self.values[i * self.ncols() + c]
    }

    /// The word column for column index `c`, if it holds words.
    pub fn str_column(&self, c: usize) -> Option<&StrColumn> {
        self.strings.iter().find(|s| s.col == c)
    }

    /// The real box `[lo, hi]` per dimension: for triclinic frames the bounding box of the
    /// file is undone (formats.md §2.3).
    pub fn box_lo_hi(&self) -> [[f64; 2]; 3] {
        let b = self.bounds;
        match self.triclinic {
            None => b,
            Some([xy, xz, yz]) => {
                let xmin = 0f64.min(xy).min(xz).min(xy + xz);
                let xmax = 0f64.max(xy).max(xz).max(xy + xz);
                [
                    [b[0][0] - xmin, b[0][1] - xmax],
                    [b[1][0] - 0f64.min(yz), b[1][1] - 0f64.max(yz)],
                    b[2],
                ]
            }
        }
    }

    /// Keeps only the named columns, in the given order. Raw row text is rebuilt from the
    /// original words so numbers keep their spelling.
    pub fn select_columns(&mut self, names: &[String]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(names.len());
        for n in names {
            idx.push(self.col(n).ok_or_else(|| {
                format!(
                    "Column '{n}' not in dump (have: {})",
                    self.columns.join(" ")
                )
            })?);
        }
        let nc = self.ncols();
        let nrows = self.natoms as usize;
        let mut values = Vec::with_capacity(nrows * idx.len());
        for i in 0..nrows {
            for &c in &idx {
                values.push(self.values[i * nc + c]);
            }
        }
        let mut strings = Vec::new();
        for (newc, &c) in idx.iter().enumerate() {
            if let Some(s) = self.str_column(c) {
                strings.push(StrColumn {
                    col: newc,
                    values: s.values.clone(),
                });
            }
        }
        if let Some(raw) = self.raw.as_mut() {
            let trailing = matches!(self.kind, DumpKind::Local { .. });
            let mut rows = String::with_capacity(raw.rows.len());
            for line in raw.rows.lines() {
                let words: Vec<&str> = line.split_whitespace().collect();
                for (k, &c) in idx.iter().enumerate() {
                    if k > 0 {
                        rows.push(' ');
                    }
                    rows.push_str(words.get(c).copied().unwrap_or(""));
                }
                if trailing {
                    rows.push(' ');
                }
                rows.push('\n');
            }
            raw.rows = rows;
        }
        self.columns = names.to_vec();
        self.values = values;
        self.strings = strings;
        Ok(())
    }
}

/// Integer-valued per-atom attributes, printed with `%d` by default.
pub fn is_int_column(name: &str) -> bool {
    matches!(
        name,
        "id" | "type" | "ix" | "iy" | "iz" | "proc" | "procp1" | "mol" | "index"
    )
}

/// A problem reading a dump file: which file, which frame (1-based), which line (1-based).
#[derive(Clone, Debug, PartialEq)]
pub struct DumpError {
    pub file: String,
    pub frame: Option<usize>,
    pub line: usize,
    pub msg: String,
}

impl fmt::Display for DumpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Dump file {}", self.file)?;
        if let Some(k) = self.frame {
            write!(f, ", frame {k}")?;
        }
        if self.line > 0 {
            write!(f, ", line {}", self.line)?;
        }
        write!(f, ": {}", self.msg)
    }
}

impl std::error::Error for DumpError {}
