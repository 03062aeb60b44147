//! `read_data` for `atom_style sphere` and `atomic` (spec formats.md §4; `write_data` is
//! `super::write_data`).
//!
//! Room: reading the data-file text format, following LAMMPS's `ReadData` and
//! `Atom::data_atoms`/`data_vels` line by line (header keywords, section keywords with the
//! one line after each keyword skipped, per-chunk column counts, box ownership of atoms,
//! the warnings and counts it prints). Errors name the data file and line; nothing here
//! panics on input.
#![allow(clippy::needless_range_loop)]
use crate::error::{sys_error, Result};
use crate::lammps::Lammps;
use crate::{args, bail, err, err_one};
use std::io::{BufRead, BufReader};
use std::time::Instant;

mod atomic;

/// LAMMPS `MY_4PI3` (`4.0 * MY_PI / 3.0`, as computed, not the rounded literal).
pub(crate) const MY_4PI3: f64 = 4.0 * std::f64::consts::PI / 3.0;

/// Lines per chunk of `read_lines_from_file`; the column count is taken per chunk.
const CHUNK: usize = 1024;

/// `size_data_atom` and `size_data_vel` of atom_style sphere.
const NWORDS_ATOM: usize = 7;

const NWORDS_VEL: usize = 7;

/// Relative slack of the periodic ownership test (`Atom::data_atoms` EPSILON).
const EPSILON: f64 = 1.0e-6;

/// Version string written in the data file header.
pub(crate) const VERSION: &str = "22 Jul 2025";

// LAMMPS's explanation links are added by `crate::error` from the message text.
const URL_SECTION: &str = "";

const URL_FORMAT: &str = "";

const URL_ASSIGN: &str = "";

const URL_BOX: &str = "";

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Add {
    None,
    Append,
    Value,
    Merge,
}

/// The text of one data file, line by line, with the line number for messages.
struct Lines {
    r: Box<dyn BufRead>,
    file: String,
    line: usize,
    buf: Vec<u8>,
}

impl Lines {
    fn open(path: &str) -> Result<Lines> {
        let f = std::fs::File::open(path)
            .map_err(|e| err_one!("Cannot open file {}: {}", path, sys_error(&e)))?;
        let r: Box<dyn BufRead> = if path.ends_with(".gz") {
            Box::new(BufReader::new(flate2::read::MultiGzDecoder::new(f)))
        } else {
            Box::new(BufReader::with_capacity(1 << 16, f))
        };
        Ok(Lines {
            r,
            file: path.to_string(),
            line: 0,
            buf: Vec::with_capacity(256),
        })
    }

    /// The next line without its end of line; `None` at end of file.
    fn next(&mut self) -> Result<Option<String>> {
        self.buf.clear();
        let n =
            crate::lineio::read_line_bounded(&mut self.r, &mut self.buf, crate::lineio::MAX_LINE)
                .map_err(|e| {
                err_one!(
                    "Error reading data file {} after line {}: {}",
                    self.file,
                    self.line,
                    e
                )
            })?;
        if n == 0 {
            return Ok(None);
        }
        self.line += 1;
        let mut b = &self.buf[..];
        if b.last() == Some(&b'\n') {
            b = &b[..b.len() - 1];
        }
        if b.last() == Some(&b'\r') {
            b = &b[..b.len() - 1];
        }
        Ok(Some(String::from_utf8_lossy(b).into_owned()))
    }

    /// The next line, or LAMMPS's `Unexpected end of data file`.
    fn need(&mut self) -> Result<String> {
        match self.next()? {
            Some(l) => Ok(l),
            None => Err(err!("Unexpected end of data file{}", self.at_eof())),
        }
    }

    /// ` (data file F, line N)` for messages about the line just read.
    fn at(&self) -> String {
        format!(" (data file {}, line {})", self.file, self.line)
    }

    fn at_eof(&self) -> String {
        format!(
            " (data file {}, end of file after line {})",
            self.file, self.line
        )
    }
}

/// Words of a line as LAMMPS's tokenizer splits them (blanks, tabs, CR, LF, FF).
fn words(line: &str) -> Vec<&str> {
    line.split([' ', '\t', '\r', '\n', '\x0c'])
        .filter(|w| !w.is_empty())
        .collect()
}

/// Number of words before the first word starting with `#`.
fn nwords_before_comment(w: &[&str]) -> usize {
    w.iter().position(|s| s.starts_with('#')).unwrap_or(w.len())
}

fn is_digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|c| c.is_ascii_digit())
}

/// LAMMPS regex class `\f+`: a run of `[0-9.eE+-]`.
fn is_float_chars(s: &str) -> bool {
    !s.is_empty()
        && s.bytes()
            .all(|c| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'+' | b'-'))
}

/// `utils::is_type`: 0 = a plain integer, 1 = a type label, -1 = invalid.
fn is_type(s: &str) -> i32 {
    if s.is_empty() {
        return -1;
    }
    if s.bytes().all(|c| c.is_ascii_digit()) {
        return 0;
    }
    if s.bytes().next().is_some_and(|c| c.is_ascii_digit()) || s.contains(char::is_whitespace) {
        return -1;
    }
    1
}

fn one(e: crate::error::LmpError) -> crate::error::LmpError {
    crate::error::LmpError::one(e.msg, e.location, e.line)
}

/// LAMMPS `ReadData::style_match`: an empty style hint matches anything.
fn style_match(one: &str, two: &str) -> bool {
    const SUFFIXES: &[&str] = &[
        "/cuda",
        "/gpu",
        "/opt",
        "/omp",
        "/kk",
        "/coul/cut",
        "/coul/long",
        "/coul/msm",
        "/coul/dsf",
        "/coul/debye",
        "/coul/charmm",
    ];
    let mut len1 = one.len();
    let mut len2 = two.len();
    for s in SUFFIXES {
        if len1 > s.len() && one.ends_with(s) {
            len1 -= s.len();
        }
        if len2 > s.len() && two.ends_with(s) {
            len2 -= s.len();
        }
    }
    len1 == 0 || len1 == len2 || two.as_bytes().starts_with(&one.as_bytes()[..len1])
}

fn is_data_section(k: &str) -> bool {
    matches!(
        k,
        "Atoms"
            | "Velocities"
            | "Ellipsoids"
            | "Lines"
            | "Triangles"
            | "Bodies"
            | "Bonds"
            | "Angles"
            | "Dihedrals"
            | "Impropers"
            | "Masses"
            | "Pair Coeffs"
            | "PairIJ Coeffs"
            | "Bond Coeffs"
            | "Angle Coeffs"
            | "Dihedral Coeffs"
            | "Improper Coeffs"
            | "BondBond Coeffs"
            | "BondAngle Coeffs"
            | "MiddleBondTorsion Coeffs"
            | "EndBondTorsion Coeffs"
            | "AngleTorsion Coeffs"
            | "AngleAngleTorsion Coeffs"
            | "BondBond13 Coeffs"
            | "AngleAngle Coeffs"
            | "Atom Type Labels"
            | "Bond Type Labels"
            | "Angle Type Labels"
            | "Dihedral Type Labels"
            | "Improper Type Labels"
    )
}

/// The next section keyword (LAMMPS `ReadData::parse_keyword`): skips blank and comment
/// lines, splits off a `# style` hint, and consumes the one line after the keyword.
/// `first` holds the line that ended the header. Empty keyword at end of file.
fn parse_keyword(lines: &mut Lines, first: Option<String>) -> Result<(String, String)> {
    let mut line = match first {
        Some(l) => Some(l),
        None => lines.next()?,
    };
    let kw_line = loop {
        match line {
            None => return Ok((String::new(), String::new())),
            Some(l) => {
                let t = l.trim_start_matches([' ', '\t', '\r', '\n']);
                if t.is_empty() || t.starts_with('#') {
                    line = lines.next()?;
                } else {
                    break l;
                }
            }
        }
    };
    // the line after a section keyword is skipped (assumed blank)
    if lines.next()?.is_none() {
        return Ok((String::new(), String::new()));
    }
    let (kw, style) = match kw_line.find('#') {
        Some(p) => (
            &kw_line[..p],
            kw_line[p + 1..].trim_matches([' ', '\t', '\r', '\n']),
        ),
        None => (&kw_line[..], ""),
    };
    Ok((
        kw.trim_matches([' ', '\t', '\r', '\n']).to_string(),
        style.to_string(),
    ))
}

struct Opts {
    file: String,
    add: Add,
    id_offset: i64,
    coeff: bool,
    offset: bool,
    toffset: i64,
    shift: Option<[f64; 3]>,
    extra_types: usize,
    groupbit: u32,
}

fn parse_opts(lmp: &mut Lammps, w: &[String]) -> Result<Opts> {
    if w.is_empty() {
        bail!("Illegal read_data command: missing argument(s)");
    }
    let mut o = Opts {
        file: w[0].clone(),
        add: Add::None,
        id_offset: 0,
        coeff: true,
        offset: false,
        toffset: 0,
        shift: None,
        extra_types: 0,
        groupbit: 0,
    };
    let mut i = 1;
    while i < w.len() {
        let need = |n: usize| -> Result<()> {
            if i + n >= w.len() {
                bail!("Illegal read_data {} command: missing argument(s)", w[i]);
            }
            Ok(())
        };
        match w[i].as_str() {
            "add" => {
                need(1)?;
                match w[i + 1].as_str() {
                    "append" => o.add = Add::Append,
                    "merge" => o.add = Add::Merge,
                    s => {
                        o.add = Add::Value;
                        let n = args::inumeric(s)?;
                        if n > i32::MAX as i64 {
                            bail!("Read data add atomID offset {} is too big", n);
                        }
                        o.id_offset = n;
                    }
                }
                i += 2;
            }
            "offset" => {
                need(5)?;
                o.offset = true;
                let mut v = [0i64; 5];
                for (k, x) in v.iter_mut().enumerate() {
                    *x = args::inumeric(&w[i + 1 + k])?;
                }
                if v.iter().any(|&x| x < 0) {
                    bail!("Illegal read_data offset value(s)");
                }
                o.toffset = v[0];
                i += 6;
            }
            "shift" => {
                need(3)?;
                let s = [
                    args::numeric(&w[i + 1])?,
                    args::numeric(&w[i + 2])?,
                    args::numeric(&w[i + 3])?,
                ];
                if lmp.domain.dimension == 2 && s[2] != 0.0 {
                    bail!("Non-zero read_data shift z value for 2d simulation not allowed");
                }
                o.shift = Some(s);
                i += 4;
            }
            "nocoeff" => {
                o.coeff = false;
                i += 1;
            }
            "extra/atom/types" => {
                need(1)?;
                let n = args::inumeric(&w[i + 1])?;
                if n < 0 {
                    bail!("Illegal read_data extra/atom/types value {}", n);
                }
                o.extra_types = n as usize;
                i += 2;
            }
            "extra/bond/types"
            | "extra/angle/types"
            | "extra/dihedral/types"
            | "extra/improper/types" => {
                need(1)?;
                let what = w[i].trim_start_matches("extra/").trim_end_matches("/types");
                bail!(
                    "No {}s allowed with atom style {}",
                    what,
                    lmp.atom.style_name()
                );
            }
            "extra/bond/per/atom"
            | "extra/angle/per/atom"
            | "extra/dihedral/per/atom"
            | "extra/improper/per/atom" => {
                need(1)?;
                let what = w[i]
                    .trim_start_matches("extra/")
                    .trim_end_matches("/per/atom");
                bail!(
                    "No {}s allowed with atom style {}",
                    what,
                    lmp.atom.style_name()
                );
            }
            "extra/special/per/atom" => {
                need(1)?;
                bail!(
                    "No bonded interactions allowed with atom style {}",
                    lmp.atom.style_name()
                );
            }
            "group" => {
                need(1)?;
                let g = lmp.groups.find_or_create(&w[i + 1])?;
                o.groupbit = 1u32 << g;
                i += 2;
            }
            "fix" => {
                need(3)?;
                if is_data_section(&w[i + 3]) {
                    bail!(
                        "Custom data section name {} for fix {} collides with existing data section",
                        w[i + 3],
                        w[i + 1]
                    );
                }
                let Some(k) = lmp.modify.find_fix(&w[i + 1]) else {
                    bail!("Fix ID {} for read_data does not exist", w[i + 1]);
                };
                let style = lmp.modify.fixes[k].borrow().base().style.clone();
                bail!(
                    "read_data fix keyword: fix {} (style {}) has no data file header or section support in lmp-rs",
                    w[i + 1],
                    style
                );
            }
            k => bail!("Unknown read_data keyword {}", k),
        }
    }
    Ok(o)
}

/// Header values of one data file.
struct Header {
    natoms: i64,
    ntypes: usize,
    boxlo: [f64; 3],
    boxhi: [f64; 3],
    triclinic: bool,
    /// Tilt factors of an `xy xz yz` line.
    tilt: [f64; 3],
}

/// Reads the header (LAMMPS `ReadData::header`) and returns it with the line that ended it.
fn header(lmp: &mut Lammps, lines: &mut Lines, o: &Opts) -> Result<(Header, Option<String>)> {
    let mut h = Header {
        natoms: 0,
        ntypes: 0,
        boxlo: [-0.5; 3],
        boxhi: [0.5; 3],
        triclinic: false,
        tilt: [0.0; 3],
    };
    if o.add == Add::None {
        lmp.atom.ntypes = o.extra_types;
    }
    let Some(title) = lines.next()? else {
        bail!("Unexpected end of data file{}", lines.at_eof());
    };
    // LAMMPS: a title naming `units = STYLE` other than the current style is warned about
    if let Some(p) = title.find("units = ") {
        let rest = &title[p + "units = ".len()..];
        let style: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !style.is_empty() && style != lmp.units.style {
            crate::warning!(
                lmp.console,
                "Inconsistent units in data file: current = {}, data file = {}",
                lmp.units.style,
                style
            );
        }
    }
    let mut topo = [0i64; 8];
    let end = loop {
        let Some(mut line) = lines.next()? else {
            break None;
        };
        if let Some(p) = line.find('#') {
            line.truncate(p);
        }
        let w = words(&line);
        if w.is_empty() {
            continue;
        }
        let count = |kw: &[&str]| -> bool {
            w.len() > kw.len() && is_digits(w[0]) && w[1..=kw.len()] == *kw
        };
        let boxline = |kw: &[&str]| -> bool {
            w.len() >= 2 + kw.len()
                && is_float_chars(w[0])
                && is_float_chars(w[1])
                && w[2..2 + kw.len()] == *kw
        };
        let at = lines.at();
        let int = |s: &str| args::inumeric(s).map_err(|e| err!("{}{}", e.msg, at));
        let num = |s: &str| args::numeric(s).map_err(|e| err!("{}{}", e.msg, at));
        if count(&["atoms"]) {
            h.natoms = int(w[0])?;
        } else if count(&["ellipsoids"]) {
            bail!("No ellipsoids allowed with this atom style");
        } else if count(&["lines"]) {
            bail!("No lines allowed with this atom style");
        } else if count(&["triangles"]) {
            bail!("No triangles allowed with this atom style");
        } else if count(&["bodies"]) {
            bail!("No bodies allowed with this atom style");
        } else if count(&["bonds"]) {
            topo[0] = int(w[0])?;
        } else if count(&["angles"]) {
            topo[1] = int(w[0])?;
        } else if count(&["dihedrals"]) {
            topo[2] = int(w[0])?;
        } else if count(&["impropers"]) {
            topo[3] = int(w[0])?;
        } else if count(&["atom", "types"]) {
            let n = int(w[0])?;
            h.ntypes = n.max(0) as usize;
            if o.add == Add::None {
                lmp.atom.ntypes = h.ntypes + o.extra_types;
            }
        } else if count(&["bond", "types"]) {
            topo[4] = int(w[0])?;
        } else if count(&["angle", "types"]) {
            topo[5] = int(w[0])?;
        } else if count(&["dihedral", "types"]) {
            topo[6] = int(w[0])?;
        } else if count(&["improper", "types"]) {
            topo[7] = int(w[0])?;
        } else if line.contains("extra bond per atom")
            || line.contains("extra angle per atom")
            || line.contains("extra dihedral per atom")
            || line.contains("extra improper per atom")
            || line.contains("extra special per atom")
        {
            if o.add == Add::None {
                int(w[0])?;
            }
        } else if boxline(&["xlo", "xhi"]) {
            h.boxlo[0] = num(w[0])?;
            h.boxhi[0] = num(w[1])?;
        } else if boxline(&["ylo", "yhi"]) {
            h.boxlo[1] = num(w[0])?;
            h.boxhi[1] = num(w[1])?;
        } else if boxline(&["zlo", "zhi"]) {
            h.boxlo[2] = num(w[0])?;
            h.boxhi[2] = num(w[1])?;
        } else if w.len() >= 6
            && is_float_chars(w[0])
            && is_float_chars(w[1])
            && is_float_chars(w[2])
            && w[3..6] == ["xy", "xz", "yz"]
        {
            h.triclinic = true;
            h.tilt = [num(w[0])?, num(w[1])?, num(w[2])?];
        } else {
            break Some(line);
        }
    };
    if h.natoms < 0 {
        bail!("System in data file is too big");
    }
    let (kw, _style) = parse_keyword(lines, Some(end.unwrap_or_default()))?;
    if !is_data_section(&kw) {
        bail!("Unknown identifier in data file: {}{}", kw, lines.at());
    }
    let names = ["bonds", "angles", "dihedrals", "impropers"];
    for k in 0..4 {
        if topo[k] != 0 || topo[k + 4] != 0 {
            bail!("No {} allowed with this atom style", names[k]);
        }
    }
    Ok((h, Some(kw)))
}

/// The section keyword and its style hint, carried between sections.
struct Section {
    kw: String,
    style: String,
}

/// `read_data file [keyword value ...]`.
pub fn read_data(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let t0 = Instant::now();
    let mut o = parse_opts(lmp, w)?;
    if lmp.domain.dimension == 2 && !lmp.domain.periodic[2] {
        bail!("Cannot run 2d simulation with nonperiodic Z dimension");
    }
    if lmp.domain.box_exist && o.add == Add::None {
        bail!(
            "Cannot use read_data without add keyword after simulation box is defined{}",
            URL_BOX
        );
    }
    if !lmp.domain.box_exist && o.add != Add::None {
        bail!("Cannot use read_data add before simulation box is defined");
    }
    if o.offset && o.add == Add::None {
        bail!("Cannot use read_data offset without add keyword");
    }
    if o.shift.is_some() && o.add == Add::None {
        bail!("Cannot use read_data shift without add keyword");
    }
    if o.add != Add::None && o.extra_types > 0 {
        bail!("Cannot use any read_data extra/*/types keyword with add keyword");
    }
    if lmp.atom.style.is_none() {
        // LAMMPS's default atom style
        lmp.atom.style = Some(crate::atom::AtomStyle::Atomic);
    }
    let is_atomic = lmp.atom.style == Some(crate::atom::AtomStyle::Atomic);
    if let Err(e) = std::fs::File::open(&o.file) {
        bail!("Cannot open file {}: {}", o.file, sys_error(&e));
    }
    let mut reset_image = [false; 3];
    if o.add == Add::None {
        lmp.domain.box_exist = true;
        lmp.update.ntimestep = 0;
        lmp.update.atimestep = 0;
        lmp.update.atime = 0.0;
    }
    if o.add == Add::Append {
        o.id_offset = lmp.atom.max_tag();
    }
    let nlocal_previous = lmp.atom.nlocal();
    lmp.console.println("Reading data file ...");
    let mut lines = Lines::open(&o.file)?;
    let (h, kw) = header(lmp, &mut lines, &o)?;
    let natoms_before = if o.add == Add::None {
        0
    } else {
        lmp.atom.natoms_total as i64
    };
    let natoms_expected = natoms_before + h.natoms;
    // LAMMPS 22 Jul 2025: a subsequent file (add) keeps the box's triclinic-ness and tilt
    if o.add != Add::None {
        let d = &lmp.domain;
        if h.triclinic && !d.triclinic {
            bail!("Read_data subsequent file cannot switch to restricted triclinic");
        }
        if h.triclinic && [d.xy, d.xz, d.yz] != h.tilt {
            bail!("Read_data subsequent file tilt factors must be same as first file");
        }
        if !h.triclinic && d.triclinic {
            bail!("Read_data subsequent file cannot switch to orthogonal");
        }
    }
    let small = setup_box(lmp, &h, &o)?;
    fit_pair_to_ntypes(lmp)?;
    if is_atomic {
        atomic::fit_mass_arrays(lmp);
    }

    let mut sec = Section {
        kw: kw.unwrap_or_default(),
        style: String::new(),
    };
    let mut atomflag = false;
    while !sec.kw.is_empty() {
        match sec.kw.as_str() {
            "Atoms" => {
                atomflag = true;
                if !style_match(&sec.style, lmp.atom.style_name()) {
                    crate::warning!(
                        lmp.console,
                        "Atom style in data file differs from currently defined atom style"
                    );
                }
                if is_atomic {
                    atomic::atoms(lmp, &mut lines, &o, &h, &mut reset_image)?;
                } else {
                    atoms(lmp, &mut lines, &o, &h, &mut reset_image)?;
                }
                for (d, name) in ["x", "y", "z"].iter().enumerate() {
                    if reset_image[d] {
                        crate::warning!(
                            lmp.console,
                            "Non-zero imageflag(s) in {} direction for non-periodic boundary reset to zero",
                            name
                        );
                    }
                }
                let n = lmp.atom.nlocal() as i64;
                let nassign = n - natoms_before;
                lmp.console.println(&format!("  {} atoms", nassign));
                if n != natoms_expected {
                    bail!(
                        "Did not assign all atoms correctly{} (data file {})",
                        URL_ASSIGN,
                        o.file
                    );
                }
                tag_check(lmp)?;
            }
            "Velocities" => {
                if !atomflag {
                    bail!("Must read Atoms before Velocities{}", lines.at());
                }
                if is_atomic {
                    atomic::velocities(lmp, &mut lines, &o, &h)?;
                } else {
                    velocities(lmp, &mut lines, &o, &h)?;
                }
            }
            "Masses" if is_atomic => atomic::masses(lmp, &mut lines, &o, &h)?,
            "Masses" => {
                for _ in 0..h.ntypes {
                    lines.need()?;
                }
                bail!("Cannot set mass for atom style sphere{}", lines.at());
            }
            "Pair Coeffs" | "PairIJ Coeffs" => {
                let ij = sec.kw == "PairIJ Coeffs";
                let n = if ij {
                    h.ntypes * (h.ntypes + 1) / 2
                } else {
                    h.ntypes
                };
                if !o.coeff {
                    for _ in 0..n {
                        lines.need()?;
                    }
                } else {
                    let Some(p) = lmp.pair.as_ref() else {
                        bail!("Must define pair_style before {}{}", sec.kw, lines.at());
                    };
                    if !style_match(&sec.style, &p.style_name) {
                        crate::warning!(
                            lmp.console,
                            "Pair style in data file differs from currently defined pair style"
                        );
                    }
                    for _ in 0..n {
                        let mut l = lines.need()?;
                        if let Some(q) = l.find('#') {
                            l.truncate(q);
                        }
                        let ws = words(&l);
                        if ws.is_empty() {
                            bail!("Unexpected empty line in PairCoeffs section{}", lines.at());
                        }
                        let mut a: Vec<String> = ws.iter().map(|s| s.to_string()).collect();
                        if !ij {
                            a.insert(1, a[0].clone());
                        }
                        if o.toffset > 0 {
                            for x in a.iter_mut().take(2) {
                                if let Ok(t) = x.parse::<i64>() {
                                    *x = (t + o.toffset).to_string();
                                }
                            }
                        }
                        let at = lines.at();
                        crate::force::pair::pair_coeff(lmp, &a)
                            .map_err(|e| err!("{}{}", e.msg, at))?;
                    }
                }
            }
            "Bond Coeffs"
            | "Angle Coeffs"
            | "Dihedral Coeffs"
            | "Improper Coeffs"
            | "BondBond Coeffs"
            | "BondAngle Coeffs"
            | "UreyBradley Coeffs"
            | "MiddleBondTorsion Coeffs"
            | "EndBondTorsion Coeffs"
            | "AngleTorsion Coeffs"
            | "AngleAngleTorsion Coeffs"
            | "BondBond13 Coeffs"
            | "AngleAngle Coeffs"
            | "Bonds"
            | "Angles"
            | "Dihedrals"
            | "Impropers"
            | "Ellipsoids"
            | "Lines"
            | "Triangles"
            | "Bodies" => {
                bail!("Invalid data file section: {}{}", sec.kw, lines.at());
            }
            "Atom Type Labels" => {
                bail!(
                    "data file section Atom Type Labels (type labels) is not yet implemented in lmp-rs{}",
                    lines.at()
                );
            }
            "Bond Type Labels"
            | "Angle Type Labels"
            | "Dihedral Type Labels"
            | "Improper Type Labels" => {
                // zero such types in a sphere system: LAMMPS reads no lines
            }
            k => bail!(
                "Unknown identifier in data file: {}{}{}",
                k,
                URL_SECTION,
                lines.at()
            ),
        }
        let (kw, style) = parse_keyword(&mut lines, None)?;
        sec = Section { kw, style };
    }
    if h.natoms > 0 && !atomflag {
        bail!("No valid atoms found in data file {}", o.file);
    }
    if o.groupbit != 0 {
        let n = lmp.atom.nlocal();
        for m in &mut lmp.atom.mask[nlocal_previous..n] {
            *m |= o.groupbit;
        }
    }
    reset_box(lmp, small);
    lmp.atom.sync_type_mass();
    lmp.atom.natoms_total = lmp.atom.nlocal() as u64;
    lmp.console.println(&format!(
        "  read_data CPU = {:.3} seconds",
        t0.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// Box from the header (first file) or the union with the shifted new box (`add`), printed
/// and set up as LAMMPS does (`print_box`, `set_initial_box`, processor grid).
fn setup_box(lmp: &mut Lammps, h: &Header, o: &Opts) -> Result<[f64; 3]> {
    let d = &mut lmp.domain;
    if o.add == Add::None {
        d.boxlo = h.boxlo;
        d.boxhi = h.boxhi;
        if h.triclinic {
            d.triclinic = true;
            [d.xy, d.xz, d.yz] = h.tilt;
        }
    } else {
        let s = o.shift.unwrap_or([0.0; 3]);
        let (olo, ohi) = (d.boxlo, d.boxhi);
        for k in 0..3 {
            d.boxlo[k] = d.boxlo[k].min(h.boxlo[k] + s[k]);
            d.boxhi[k] = d.boxhi[k].max(h.boxhi[k] + s[k]);
        }
        if olo != d.boxlo || ohi != d.boxhi {
            // LAMMPS warns whenever the box grows (its image flag test starts at 1)
            crate::warning!(
                lmp.console,
                "Non-zero image flags with growing box can produce bad coordinates"
            );
        }
    }
    let t = lmp.domain.box_line();
    lmp.console.println(&format!("  {}", t));
    let d = &mut lmp.domain;
    if (0..3).any(|k| d.boxlo[k] >= d.boxhi[k]) {
        return Err(err_one!("Box bounds are invalid or missing"));
    }
    if d.dimension == 2 && (d.boxlo[2] >= 0.0 || d.boxhi[2] <= 0.0) {
        bail!("Read_data zlo/zhi for 2d simulation must straddle 0.0");
    }
    crate::commands::create_box::check_tilt(lmp)?;
    let d = &mut lmp.domain;
    let small = set_initial_box(d);
    d.set_global_box();
    let grid = crate::output::runinfo::procgrid_line(lmp)?;
    lmp.console.println(&grid);
    Ok(small)
}

/// LAMMPS `Domain::set_initial_box(1)` (see [`crate::domain::Domain::set_initial_box`]);
/// returns the margins for symmetry with [`reset_box`].
pub(crate) fn set_initial_box(d: &mut crate::domain::Domain) -> [f64; 3] {
    d.set_initial_box(true);
    d.small
}

/// LAMMPS `Domain::reset_box` with the margins of the initial box.
pub(crate) fn reset_box(lmp: &mut Lammps, small: [f64; 3]) {
    lmp.domain.small = small;
    lmp.domain.shrink_wrap(&lmp.atom.x);
}

/// A pair style defined before the box was sized for zero atom types; give it the table
/// size of the box now (coefficients cannot have been set before the box).
fn fit_pair_to_ntypes(lmp: &mut Lammps) -> Result<()> {
    let nt = lmp.atom.ntypes;
    match lmp.pair.as_mut() {
        Some(p) => p.fit_to_ntypes(nt),
        None => Ok(()),
    }
}

/// The `n` lines of a per-atom section (LAMMPS `Atom::data_atoms` / `data_vels`): the word
/// count is read from the first line of each chunk of CHUNK lines and must be one of
/// `counts`; blank and comment lines are skipped; every other line must have that many words
/// before a comment and goes to `each(line, words, nwords, at)`.
fn section_lines(
    lines: &mut Lines,
    n: usize,
    section: &str,
    counts: &[usize],
    mut each: impl FnMut(&str, &[&str], usize, &str) -> Result<()>,
) -> Result<()> {
    let bad = |line: &str, at: &str| {
        err!(
            "Incorrect format in {} section of data file: {}{}{}",
            section,
            line,
            URL_FORMAT,
            at
        )
    };
    let mut nwords = 0;
    for i in 0..n {
        let line = lines.need()?;
        let at = lines.at();
        let w = words(&line);
        if i % CHUNK == 0 {
            nwords = nwords_before_comment(&w);
            if !counts.contains(&nwords) {
                return Err(bad(&line, &at));
            }
        }
        if w.is_empty() || w[0].starts_with('#') {
            continue;
        }
        if w.len() < nwords || (w.len() > nwords && !w[nwords].starts_with('#')) {
            return Err(bad(&line, &at));
        }
        each(&line, &w, nwords, &at)?;
    }
    Ok(())
}

/// The Atoms section (LAMMPS `ReadData::atoms` + `Atom::data_atoms` + `AtomVecSphere`):
/// `id type diameter density x y z [ix iy iz]`.
fn atoms(
    lmp: &mut Lammps,
    lines: &mut Lines,
    o: &Opts,
    h: &Header,
    reset_image: &mut [bool; 3],
) -> Result<()> {
    read_atoms(
        lmp,
        lines,
        o,
        h,
        reset_image,
        NWORDS_ATOM,
        |w, at, oneerr| {
            let diameter = args::numeric(w[2]).map_err(oneerr)?;
            let density = args::numeric(w[3]).map_err(oneerr)?;
            let radius = 0.5 * diameter;
            let mut rmass = density;
            if radius > 0.0 {
                rmass *= MY_4PI3 * radius * radius * radius;
            }
            if rmass <= 0.0 || rmass.is_nan() {
                return Err(err_one!(
                    "Invalid density in Atoms section of data file{}",
                    at
                ));
            }
            Ok((radius, rmass))
        },
        |a, n, (radius, rmass)| {
            a.radius[n] = radius;
            a.rmass[n] = rmass;
        },
    )
}

/// An Atoms section of `nwords_atom` columns: `id type`, the style's own values, then
/// `x y z` (and optional image flags). Per line, in LAMMPS's order of checks: image flags,
/// coordinates (shifted, remapped, kept if this processor owns them), ID, type, then the
/// style's values (`per_style`, which may reject the line) and the new atom's per-style
/// attributes (`store`).
fn read_atoms<E>(
    lmp: &mut Lammps,
    lines: &mut Lines,
    o: &Opts,
    h: &Header,
    reset_image: &mut [bool; 3],
    nwords_atom: usize,
    per_style: impl Fn(
        &[&str],
        &str,
        &dyn Fn(crate::error::LmpError) -> crate::error::LmpError,
    ) -> Result<E>,
    store: impl Fn(&mut crate::atom::Atom, usize, E),
) -> Result<()> {
    lmp.console.println("  reading atoms ...");
    let dom = lmp.domain.clone();
    let ntypes = lmp.atom.ntypes as i64;
    let xcol = nwords_atom - 3;
    // ownership bounds of the single processor, with the periodic slack
    // (triclinic boxes: in lamda coordinates, the slack EPSILON itself)
    let tri = dom.triclinic;
    let (mut sublo, mut subhi) = if tri {
        (
            crate::domain::Domain::SUBLO_LAMDA,
            crate::domain::Domain::SUBHI_LAMDA,
        )
    } else {
        (dom.boxlo, dom.boxhi)
    };
    for k in 0..3 {
        if dom.periodic[k] {
            let eps = if tri { EPSILON } else { dom.prd[k] * EPSILON };
            sublo[k] -= eps;
            subhi[k] += 2.0 * eps;
        }
    }
    let natoms = h.natoms.max(0) as usize;
    let counts = [nwords_atom, nwords_atom + 3];
    section_lines(lines, natoms, "Atoms", &counts, |line, w, nwords, at| {
        let oneerr = |e: crate::error::LmpError| one(err!("{}{}", e.msg, at));
        let mut image = [0i32; 3];
        if nwords == nwords_atom + 3 {
            for k in 0..3 {
                let v = args::inumeric(w[nwords_atom + k]).map_err(oneerr)?;
                image[k] = v as i32;
            }
            if dom.dimension == 2 && image[2] != 0 {
                bail!("Z-direction image flag must be 0 for 2d-systems{}", at);
            }
            for k in 0..3 {
                if !dom.periodic[k] && image[k] != 0 {
                    reset_image[k] = true;
                    image[k] = 0;
                }
            }
        }
        let mut x = [0.0; 3];
        for k in 0..3 {
            x[k] = args::numeric(w[xcol + k]).map_err(oneerr)?;
        }
        if let Some(s) = o.shift {
            for k in 0..3 {
                x[k] += s[k];
            }
        }
        dom.remap(&mut x, &mut image);
        let coord = if tri { dom.x2lamda(&x) } else { x };
        if !(0..3).all(|k| coord[k] >= sublo[k] && coord[k] < subhi[k]) {
            return Ok(());
        }
        let tag = args::inumeric(w[0]).map_err(oneerr)?;
        if tag <= 0 {
            return Err(err_one!(
                "Invalid atom ID {} in line {} of Atoms section of data file{}",
                tag,
                lmp.atom.nlocal() + 1,
                at
            ));
        }
        let tstr = w[1];
        if is_type(tstr) != 0 {
            return Err(err_one!(
                "Invalid line in Atoms section of data file: {}{}",
                line.trim(),
                at
            ));
        }
        let itype = args::inumeric(tstr).map_err(oneerr)? + o.toffset;
        if itype < 1 || itype > ntypes {
            return Err(err_one!(
                "Invalid atom type {} in Atoms section of data file: {}{}",
                itype,
                line.trim(),
                at
            ));
        }
        let values = per_style(w, at, &oneerr)?;
        let a = &mut lmp.atom;
        a.add(tag + o.id_offset, itype as usize, x, image);
        let n = a.nlocal() - 1;
        store(a, n, values);
        Ok(())
    })
}

/// LAMMPS `Atom::tag_check` for a system with atom IDs.
pub(crate) fn tag_check(lmp: &Lammps) -> Result<()> {
    let a = &lmp.atom;
    if a.nlocal() == 0 {
        return Ok(());
    }
    let min = a.tag.iter().copied().min().unwrap_or(0);
    let max = a.tag.iter().copied().max().unwrap_or(0);
    if min < 0 {
        bail!("One or more Atom IDs are negative");
    }
    if max >= i32::MAX as i64 {
        bail!("One or more atom IDs are too big");
    }
    if max > 0 && min == 0 {
        bail!("One or more atom IDs are zero");
    }
    if max < a.nlocal() as i64 {
        bail!("Duplicate atom IDs exist");
    }
    Ok(())
}

/// The Velocities section (LAMMPS `Atom::data_vels`): `id vx vy vz wx wy wz` for sphere.
fn velocities(lmp: &mut Lammps, lines: &mut Lines, o: &Opts, h: &Header) -> Result<()> {
    read_velocities(lmp, lines, o, h, NWORDS_VEL, |a, m, v| {
        a.v[m] = [v[0], v[1], v[2]];
        a.omega[m] = [v[3], v[4], v[5]];
    })
}

/// A Velocities section of `nwords` columns: `id` and `nwords - 1` values handed to `store`
/// for the atom of that ID.
fn read_velocities(
    lmp: &mut Lammps,
    lines: &mut Lines,
    o: &Opts,
    h: &Header,
    nwords: usize,
    store: impl Fn(&mut crate::atom::Atom, usize, &[f64]),
) -> Result<()> {
    lmp.console.println("  reading velocities ...");
    let natoms = h.natoms.max(0) as usize;
    let max_tag = lmp.atom.max_tag();
    let counts = [nwords];
    section_lines(lines, natoms, "Velocities", &counts, |line, w, _, at| {
        let oneerr = |e: crate::error::LmpError| one(err!("{}{}", e.msg, at));
        let tag = args::inumeric(w[0]).map_err(oneerr)? + o.id_offset;
        if tag <= 0 || tag > max_tag {
            return Err(err_one!(
                "Invalid atom ID {} in Velocities section of data file: {}{}",
                tag,
                line,
                at
            ));
        }
        let mut v = [0.0; 6];
        for k in 0..nwords - 1 {
            v[k] = args::numeric(w[1 + k]).map_err(oneerr)?;
        }
        if let Some(m) = lmp.atom.map(tag) {
            store(&mut lmp.atom, m, &v[..nwords - 1]);
        }
        Ok(())
    })?;
    lmp.console.println(&format!("  {} velocities", natoms));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_matches_lammps_golden() {
        let r = 0.5 * 0.004;
        let m = 2500.0 * (MY_4PI3 * r * r * r);
        assert_eq!(format!("{:.19e}", m), "8.3775804095727817540e-5");
        let r = 0.5 * 0.003;
        let m = 2500.0 * (MY_4PI3 * r * r * r);
        assert_eq!(format!("{:.19e}", m), "3.5342917352885170907e-5");
    }

    #[test]
    fn style_hints() {
        assert!(style_match("", "sphere"));
        assert!(style_match("sphere", "sphere"));
        // LAMMPS quirks: a hint of the same length, or a prefix, counts as a match
        assert!(style_match("atomic", "sphere"));
        assert!(style_match("spher", "sphere"));
        assert!(!style_match("spherex", "sphere"));
        assert!(!style_match("bond", "sphere"));
        assert!(style_match("zero", "zero"));
        assert!(style_match("granular/omp", "granular"));
    }

    #[test]
    fn header_helpers() {
        assert!(is_float_chars("-1.5e-3"));
        assert!(!is_float_chars("x"));
        assert_eq!(is_type("12"), 0);
        assert_eq!(is_type("C"), 1);
        assert_eq!(is_type("1C"), -1);
        assert_eq!(nwords_before_comment(&["1", "2", "#c", "3"]), 2);
    }
}
