//! The `dump`, `dump_modify`, `undump` and `write_dump` commands: what to write and when;
//! the byte layout is `crate::dump`'s writer (spec formats.md §2).
use crate::dump::{
    resolve_formats, DumpKind, DumpWriter, ExtXyzHeader, Frame, Layout, ThermoValue,
};
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::{atom_input_values, parse_atom_input, AtomInput};
use crate::{args, bail, err};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Atom,
    Custom,
    Xyz,
    Local,
    /// `dump yaml` (columns as dump custom).
    Yaml,
    /// `dump extxyz` (element, position, optional velocity/force/mass columns).
    ExtXyz,
}

pub struct Dump {
    pub id: String,
    pub groupbit: u32,
    pub style: Style,
    pub every: i64,
    pub file: String,
    pub columns: Vec<String>,
    pub inputs: Vec<AtomInput>,
    pub writer: Option<DumpWriter>,
    pub next: i64,
    pub last: i64,
    pub sort: i64, // 0 off, k>0 ascending col k (id = 1 special), <0 descending
    pub sort_id: bool,
    pub first: bool,
    pub pad: usize,
    pub units: bool,
    pub time: bool,
    pub scale: bool,
    pub image: bool,
    pub header: bool,
    pub append: bool,
    pub elements: Vec<String>,
    pub fmt_line: Option<String>,
    pub fmt_int: Option<String>,
    pub fmt_float: Option<String>,
    pub fmt_col: Vec<(usize, String)>,
    pub colnames: Vec<(usize, String)>,
    pub wrote_units: bool,
    /// `dump yaml`: `dump_modify thermo yes` embeds the thermo keywords and values.
    pub yaml_thermo: bool,
    /// `dump extxyz`: `dump_modify vel|forces|mass yes|no`.
    pub ext_vel: bool,
    pub ext_forces: bool,
    pub ext_mass: bool,
    /// Header data of the snapshot being written (yaml thermo block, extxyz comment line).
    pub pending_thermo: Option<(Vec<String>, Vec<ThermoValue>)>,
    pub pending_extxyz: Option<ExtXyzHeader>,
}

/// The columns of a `dump extxyz` snapshot: type (written as its element), position, then
/// velocity, force and mass as selected.
fn extxyz_columns(d: &Dump) -> Vec<String> {
    let mut c = vec!["type", "x", "y", "z"];
    if d.ext_vel {
        c.extend(["vx", "vy", "vz"]);
    }
    if d.ext_forces {
        c.extend(["fx", "fy", "fz"]);
    }
    if d.ext_mass {
        c.push("mass");
    }
    c.into_iter().map(String::from).collect()
}

/// The `Properties=` value of a `dump extxyz` snapshot.
fn extxyz_properties(d: &Dump) -> String {
    let mut p = String::from("species:S:1:pos:R:3");
    if d.ext_vel {
        p.push_str(":vel:R:3");
    }
    if d.ext_forces {
        p.push_str(":forces:R:3");
    }
    if d.ext_mass {
        p.push_str(":mass:R:1");
    }
    p
}

impl Dump {
    fn header_columns(&self) -> Vec<String> {
        let mut c = self.columns.clone();
        for (k, n) in &self.colnames {
            if *k >= 1 && *k <= c.len() {
                c[*k - 1] = n.clone();
            }
        }
        c
    }

    fn open(&mut self, ts: i64) -> Result<()> {
        let name = if self.file.contains('*') {
            let s = if self.pad > 0 {
                format!("{:0w$}", ts, w = self.pad)
            } else {
                ts.to_string()
            };
            self.file.replace('*', &s)
        } else {
            self.file.clone()
        };
        let w = if self.append {
            DumpWriter::append(&name)
        } else {
            DumpWriter::create(&name)
        };
        let mut w = w.map_err(|e| err_one_open(&name, e))?;
        w.header = self.header;
        w.elements = self.elements.clone();
        w.layout = match self.style {
            Style::Yaml => Layout::Yaml,
            Style::ExtXyz => Layout::ExtXyz,
            _ => Layout::Native,
        };
        self.writer = Some(w);
        Ok(())
    }
}

fn err_one_open(name: &str, e: std::io::Error) -> crate::error::LmpError {
    crate::err_one!("Cannot open dump file {}: {}", name, e)
}

/// The dump styles [`dump_command`] knows (for `-help` and "Did you mean").
pub const STYLES: &[&str] = &[
    "atom",
    "atom/gz",
    "custom",
    "custom/gz",
    "local",
    "local/gz",
    "xyz",
    "xyz/gz",
    "yaml",
    "extxyz",
];

/// `dump ID group style N file args`.
pub fn dump_command(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() < 5 {
        bail!("Illegal dump command: missing argument(s)");
    }
    let id = words[0].clone();
    if lmp.output.dumps.iter().any(|d| d.id == id) {
        bail!("Reuse of dump ID {}", id);
    }
    let groupbit = lmp.groups.bit(&words[1])?;
    let (style, gz) = match words[2].as_str() {
        "atom" => (Style::Atom, false),
        "custom" => (Style::Custom, false),
        "xyz" => (Style::Xyz, false),
        "local" => (Style::Local, false),
        "atom/gz" => (Style::Atom, true),
        "custom/gz" => (Style::Custom, true),
        "xyz/gz" => (Style::Xyz, true),
        "local/gz" => (Style::Local, true),
        // LAMMPS has no yaml/gz or extxyz/gz styles: a file name ending in .gz is piped
        // through gzip by any style
        "yaml" => (Style::Yaml, false),
        "extxyz" => (Style::ExtXyz, false),
        s => return Err(err!("Unrecognized dump style '{}'", s).suggest(s, STYLES.to_vec())),
    };
    let every = args::inumeric32(&words[3])?;
    if every <= 0 {
        bail!("Illegal dump command: dump frequency must be > 0");
    }
    let file = words[4].clone();
    if gz && !file.ends_with(".gz") {
        bail!("Dump {} output file must end in .gz", words[2]);
    }
    if file.ends_with(".bin")
        || file.ends_with(".zst")
        || file.ends_with(".bz2")
        || file.ends_with(".xz")
    {
        bail!(
            "dump output format of {} is not yet implemented in lmp-rs",
            file
        );
    }
    if file.contains('%') {
        bail!("Dump file name with '%' (one file per processor) is not supported by lmp-rs");
    }
    let mut columns: Vec<String> = match style {
        Style::Atom => ["id", "type", "xs", "ys", "zs"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        Style::Xyz => vec!["type".into(), "x".into(), "y".into(), "z".into()],
        Style::ExtXyz => vec![],
        Style::Custom | Style::Local | Style::Yaml => words[5..].to_vec(),
    };
    if matches!(style, Style::Atom | Style::Xyz | Style::ExtXyz) && words.len() > 5 {
        bail!("Illegal dump {} command: too many arguments", words[2]);
    }
    if matches!(style, Style::Custom | Style::Yaml) && columns.is_empty() {
        bail!("Illegal dump {} command: no attributes", words[2]);
    }
    let mut inputs = vec![];
    if style == Style::Local {
        for c in &columns {
            if c == "index" {
                inputs.push(AtomInput::Attr("index".into()));
                continue;
            }
            match crate::arginfo::parse(c) {
                Some((crate::arginfo::Kind::Compute, id, col)) => {
                    let k = lmp
                        .modify
                        .find_compute(&id)
                        .ok_or_else(|| err!("Could not find dump local compute ID {}", id))?;
                    if lmp.modify.computes[k].local(lmp).is_none() {
                        bail!("Dump local compute {} does not compute local info", id);
                    }
                    inputs.push(AtomInput::Compute(id, col));
                }
                _ => bail!("Invalid attribute {} in dump local command", c),
            }
        }
    }
    for c in columns.iter().filter(|_| style != Style::Local) {
        let inp = parse_atom_input(c);
        if let AtomInput::Attr(a) = &inp {
            crate::modify::compute::atom_attr(lmp, a)
                .map_err(|_| err!("Invalid attribute {} in dump {} command", a, words[2]))?;
            if !crate::modify::compute::sphere_attr_ok(lmp, a) {
                bail!("Dumping an atom property that isn't allocated");
            }
        }
        if let AtomInput::Compute(cid, _) = &inp {
            if lmp.modify.find_compute(cid).is_none() {
                bail!("Could not find dump {} compute ID {}", words[2], cid);
            }
        }
        inputs.push(inp);
    }
    if style == Style::Atom {
        columns = ["id", "type", "xs", "ys", "zs"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    let mut d = Dump {
        id,
        groupbit,
        style,
        every,
        file,
        columns,
        inputs,
        writer: None,
        next: 0,
        last: -1,
        sort: 0,
        sort_id: matches!(style, Style::Xyz | Style::ExtXyz),
        first: false,
        pad: 0,
        units: false,
        time: false,
        scale: true,
        image: false,
        header: true,
        append: false,
        elements: vec![],
        fmt_line: None,
        fmt_int: None,
        fmt_float: None,
        fmt_col: vec![],
        colnames: vec![],
        wrote_units: false,
        yaml_thermo: false,
        ext_vel: true,
        ext_forces: true,
        ext_mass: false,
        pending_thermo: None,
        pending_extxyz: None,
    };
    if style == Style::ExtXyz {
        // the element names of LAMMPS type labels would also do; lmp-rs has no labelmap
        d.time = true;
        d.columns = extxyz_columns(&d);
        d.inputs = d.columns.iter().map(|s| parse_atom_input(s)).collect();
    }
    lmp.output.dumps.push(d);
    Ok(())
}

pub fn dump_modify(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() < 2 {
        bail!("Illegal dump_modify command: missing argument(s)");
    }
    let ntypes = lmp.atom.ntypes;
    let d = lmp
        .output
        .dumps
        .iter_mut()
        .find(|d| d.id == words[0])
        .ok_or_else(|| err!("Could not find dump_modify ID {}", words[0]))?;
    let w = &words[1..];
    let mut i = 0;
    while i < w.len() {
        let need = |k: usize| -> Result<&String> {
            w.get(i + k)
                .ok_or_else(|| err!("Illegal dump_modify {} command: missing argument", w[i]))
        };
        match w[i].as_str() {
            "sort" => {
                let v = need(1)?;
                match v.as_str() {
                    "off" => {
                        d.sort = 0;
                        d.sort_id = false;
                    }
                    "id" => {
                        d.sort = 0;
                        d.sort_id = true;
                    }
                    n => {
                        let k = args::inumeric(n)?;
                        if k == 0 || k.unsigned_abs() as usize > d.columns.len() {
                            bail!("Illegal dump_modify sort column: {}", n);
                        }
                        d.sort = k;
                        d.sort_id = false;
                    }
                }
                i += 2;
            }
            "thermo" if d.style == Style::Yaml => {
                d.yaml_thermo = args::logical(need(1)?)?;
                i += 2;
            }
            flag @ ("vel" | "forces" | "mass") if d.style == Style::ExtXyz => {
                let v = args::logical(need(1)?)?;
                *match flag {
                    "vel" => &mut d.ext_vel,
                    "forces" => &mut d.ext_forces,
                    _ => &mut d.ext_mass,
                } = v;
                d.columns = extxyz_columns(d);
                d.inputs = d.columns.iter().map(|s| parse_atom_input(s)).collect();
                i += 2;
            }
            "format" if d.style == Style::ExtXyz => {
                // dump xyz/extxyz know only `format line` (one format for the whole row)
                let what = need(1)?.clone();
                match what.as_str() {
                    "none" => {
                        d.fmt_line = None;
                        i += 2;
                    }
                    "line" => {
                        let f = need(2)?.clone();
                        crate::fmt::CFormat::parse(&f).map_err(|e| err!("{}", e))?;
                        d.fmt_line = Some(f);
                        i += 3;
                    }
                    k => bail!("Unknown dump_modify format keyword: {}", k),
                }
            }
            "format" => {
                let what = need(1)?.clone();
                if what == "none" {
                    d.fmt_line = None;
                    d.fmt_int = None;
                    d.fmt_float = None;
                    d.fmt_col.clear();
                    i += 2;
                    continue;
                }
                let f = need(2)?.clone();
                match what.as_str() {
                    "line" => d.fmt_line = Some(f),
                    "int" => d.fmt_int = Some(f),
                    "float" => d.fmt_float = Some(f),
                    n => {
                        let k = args::inumeric(n)?;
                        d.fmt_col.push((k as usize, f));
                    }
                }
                // validate now
                resolve_formats(
                    &d.columns,
                    d.fmt_line.as_deref(),
                    d.fmt_int.as_deref(),
                    d.fmt_float.as_deref(),
                    &d.fmt_col,
                )
                .map_err(|e| err!("{}", e))?;
                i += 3;
            }
            "every" => {
                let n = args::inumeric(need(1)?)?;
                if n <= 0 {
                    bail!("Illegal dump_modify every value: {}", n);
                }
                d.every = n;
                i += 2;
            }
            "pad" => {
                d.pad = args::inumeric(need(1)?)?.max(0) as usize;
                i += 2;
            }
            flag @ ("first" | "units" | "time" | "scale" | "image" | "header" | "append") => {
                let v = args::logical(need(1)?)?;
                *match flag {
                    "first" => &mut d.first,
                    "units" => &mut d.units,
                    "time" => &mut d.time,
                    "scale" => &mut d.scale,
                    "image" => &mut d.image,
                    "header" => &mut d.header,
                    _ => &mut d.append,
                } = v;
                i += 2;
            }
            "flush" => {
                need(1)?;
                i += 2;
            }
            "colname" => {
                let what = need(1)?.clone();
                if what == "default" {
                    d.colnames.clear();
                    i += 2;
                    continue;
                }
                let name = need(2)?.clone();
                let k = match what.parse::<i64>() {
                    Ok(n) if n < 0 => (d.columns.len() as i64 + n + 1) as usize,
                    Ok(n) => n as usize,
                    Err(_) => d
                        .columns
                        .iter()
                        .position(|c| *c == what)
                        .map(|p| p + 1)
                        .ok_or_else(|| err!("Dump_modify colname column {} not found", what))?,
                };
                d.colnames.push((k, name));
                i += 3;
            }
            "element" => {
                if w.len() < i + 1 + ntypes {
                    return Err(err!(
                        "Number of dump_modify element names does not match number of atom types"
                    )
                    .at_arg(i + 2));
                }
                d.elements = w[i + 1..i + 1 + ntypes].to_vec();
                i += 1 + ntypes;
            }
            k => bail!(
                "dump_modify keyword '{}' is not yet implemented in lmp-rs",
                k
            ),
        }
    }
    // dump atom with scale/image options changes its columns
    if d.style == Style::Atom {
        let mut c: Vec<String> = vec!["id".into(), "type".into()];
        if d.scale {
            c.extend(["xs", "ys", "zs"].iter().map(|s| s.to_string()));
        } else {
            c.extend(["x", "y", "z"].iter().map(|s| s.to_string()));
        }
        if d.image {
            c.extend(["ix", "iy", "iz"].iter().map(|s| s.to_string()));
        }
        d.inputs = c.iter().map(|s| parse_atom_input(s)).collect();
        d.columns = c;
    }
    Ok(())
}

pub fn undump(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() != 1 {
        bail!("Illegal undump command");
    }
    let k = lmp
        .output
        .dumps
        .iter()
        .position(|d| d.id == words[0])
        .ok_or_else(|| err!("Could not find undump ID {}", words[0]))?;
    let d = lmp.output.dumps.remove(k);
    if let Some(w) = d.writer {
        w.finish()
            .map_err(|e| err!("Error closing dump file: {}", e))?;
    }
    Ok(())
}

/// Rows of a local dump: `index` and compute local columns.
fn local_rows(lmp: &Lammps, d: &Dump) -> Result<(usize, Vec<f64>)> {
    let mut tables: Vec<Option<Vec<Vec<f64>>>> = vec![];
    let mut nrows = None;
    for inp in &d.inputs {
        if let AtomInput::Compute(id, _) = inp {
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Could not find dump local compute ID {}", id))?;
            let rows = lmp.modify.computes[k]
                .local(lmp)
                .ok_or_else(|| err!("Dump local compute {} does not compute local info", id))??;
            if let Some(n) = nrows {
                if n != rows.len() {
                    bail!("Dump local count is not consistent across input fields");
                }
            }
            nrows = Some(rows.len());
            tables.push(Some(rows));
        } else {
            tables.push(None);
        }
    }
    let n = nrows.unwrap_or(0);
    let mut values = Vec::with_capacity(n * d.inputs.len());
    for r in 0..n {
        for (c, inp) in d.inputs.iter().enumerate() {
            match (inp, &tables[c]) {
                (AtomInput::Compute(_, col), Some(t)) => {
                    let k = col.unwrap_or(1) - 1;
                    values.push(
                        *t[r]
                            .get(k)
                            .ok_or_else(|| err!("Dump local compute column out of range"))?,
                    );
                }
                _ => values.push((r + 1) as f64),
            }
        }
    }
    Ok((n, values))
}

/// Box bounds a dump header prints: the box, or for a triclinic box its bounding box
/// (LAMMPS `Dump::write`: `boxlo_bound`/`boxhi_bound`).
fn box_bounds(dom: &crate::domain::Domain) -> [[f64; 2]; 3] {
    let (lo, hi) = if dom.triclinic {
        (dom.boxlo_bound, dom.boxhi_bound)
    } else {
        (dom.boxlo, dom.boxhi)
    };
    [[lo[0], hi[0]], [lo[1], hi[1]], [lo[2], hi[2]]]
}

/// Tilt factors of the `ITEM: BOX BOUNDS xy xz yz` header of a triclinic box.
fn box_tilt(dom: &crate::domain::Domain) -> Option<[f64; 3]> {
    dom.triclinic.then_some([dom.xy, dom.xz, dom.yz])
}

/// LAMMPS `Dump::init` checks, at each run's init.
pub fn init(lmp: &Lammps) -> Result<()> {
    for d in &lmp.output.dumps {
        if d.style == Style::ExtXyz && d.elements.is_empty() {
            return Err(err!(
                "Must use either type lables or dump_modify element with dump style extxyz"
            )
            .no_last_line());
        }
    }
    Ok(())
}

/// Build the snapshot of dump `k` at the current step and write it.
fn write_one(lmp: &mut Lammps, k: usize) -> Result<()> {
    let ts = lmp.update.ntimestep;
    if lmp.output.dumps[k].style == Style::Local {
        let d = &lmp.output.dumps[k];
        let (n, values) = local_rows(lmp, d)?;
        let dom = &lmp.domain;
        let frame = Frame {
            kind: DumpKind::local(),
            timestep: ts,
            natoms: n as u64,
            boundary: Some(dom.boundary_string()),
            triclinic: box_tilt(dom),
            bounds: box_bounds(dom),
            columns: d.header_columns(),
            values,
            strings: vec![],
            units: None,
            time: if d.time {
                Some(lmp.update.time())
            } else {
                None
            },
            raw: None,
        };
        return emit(lmp, k, frame);
    }
    let d = &lmp.output.dumps[k];
    let a = &lmp.atom;
    let mut sel: Vec<usize> = (0..a.nlocal())
        .filter(|&i| a.mask[i] & d.groupbit != 0)
        .collect();
    let mut cols: Vec<Vec<f64>> = Vec::with_capacity(d.inputs.len());
    for inp in &d.inputs {
        cols.push(atom_input_values(lmp, inp)?);
    }
    if d.sort_id {
        sel.sort_by_key(|&i| a.tag[i]);
    } else if d.sort != 0 {
        let c = (d.sort.unsigned_abs() - 1) as usize;
        let desc = d.sort < 0;
        sel.sort_by(|&p, &q| {
            let o = cols[c][p]
                .partial_cmp(&cols[c][q])
                .unwrap_or(std::cmp::Ordering::Equal);
            if desc {
                o.reverse()
            } else {
                o
            }
        });
    }
    let ncol = cols.len();
    let mut values = Vec::with_capacity(sel.len() * ncol);
    for &i in &sel {
        for c in &cols {
            values.push(c[i]);
        }
    }
    // `element` columns: the element name of each atom's type (LAMMPS's default is C)
    let mut strings = vec![];
    if d.style == Style::ExtXyz {
        if d.elements.is_empty() {
            return Err(err!(
                "Must use either type lables or dump_modify element with dump style extxyz"
            )
            .no_last_line());
        }
        let names: Vec<String> = sel
            .iter()
            .map(|&i| d.elements.get(a.type_[i] - 1).cloned().unwrap_or_default())
            .collect();
        strings.push(crate::dump::StrColumn {
            col: 0,
            values: names,
        });
    }
    if matches!(d.style, Style::Custom | Style::Yaml) {
        for (c, name) in d.columns.iter().enumerate() {
            if name == "element" {
                let names: Vec<String> = sel
                    .iter()
                    .map(|&i| {
                        d.elements
                            .get(a.type_[i] - 1)
                            .cloned()
                            .unwrap_or_else(|| "C".to_string())
                    })
                    .collect();
                strings.push(crate::dump::StrColumn {
                    col: c,
                    values: names,
                });
            }
        }
    }
    let dom = &lmp.domain;
    let frame = Frame {
        kind: if d.style == Style::Xyz {
            DumpKind::Xyz
        } else {
            DumpKind::Atom
        },
        timestep: ts,
        natoms: sel.len() as u64,
        boundary: Some(dom.boundary_string()),
        triclinic: box_tilt(dom),
        bounds: box_bounds(dom),
        columns: d.header_columns(),
        values,
        strings,
        // dump yaml repeats the units in every snapshot; a multi-file dump (`*`) opens a
        // new file for each, which LAMMPS starts with its units
        units: if d.units && (!d.wrote_units || d.style == Style::Yaml || d.file.contains('*')) {
            Some(lmp.units.style.to_string())
        } else {
            None
        },
        time: if d.time {
            Some(lmp.update.time())
        } else {
            None
        },
        raw: None,
    };
    let yaml_thermo = if d.style == Style::Yaml && d.yaml_thermo {
        yaml_thermo_block(lmp)?
    } else {
        None
    };
    let ext = if d.style == Style::ExtXyz {
        Some(extxyz_header(lmp, d)?)
    } else {
        None
    };
    let dm = &mut lmp.output.dumps[k];
    dm.pending_thermo = yaml_thermo;
    dm.pending_extxyz = ext;
    emit(lmp, k, frame)
}

/// The thermo block of a `dump yaml ... thermo yes` snapshot: present on the steps thermo
/// output happened (LAMMPS computes the thermo row before the dumps), with the thermo
/// keywords' default names (not `thermo_modify colname`) and the values of the row.
fn yaml_thermo_block(lmp: &Lammps) -> Result<Option<(Vec<String>, Vec<ThermoValue>)>> {
    if lmp.output.thermo_step != Some(lmp.update.ntimestep) {
        return Ok(None);
    }
    let vals = crate::output::thermo_values(lmp)?;
    let vals = vals
        .into_iter()
        .map(|v| match v {
            crate::output::thermo::Val::I(n) => ThermoValue::Int(n),
            crate::output::thermo::Val::F(x) => ThermoValue::Float(x),
        })
        .collect();
    Ok(Some((lmp.output.thermo.default_names.clone(), vals)))
}

/// The comment line data of a `dump extxyz` snapshot. The energy, temperature and stress
/// of the thermo's computes appear only when that compute was invoked on this step (by the
/// thermo row, or anything else such as fix ave/time), as LAMMPS 22 Jul 2025 writes them.
fn extxyz_header(lmp: &Lammps, d: &Dump) -> Result<ExtXyzHeader> {
    let ts = lmp.update.ntimestep;
    let dom = &lmp.domain;
    let th = &lmp.output.thermo;
    let compute = |id: &Option<String>| {
        id.as_deref()
            .and_then(|id| lmp.modify.find_compute(id))
            .map(|k| lmp.modify.computes[k].clone())
    };
    let mut h = ExtXyzHeader {
        time: d.time.then(|| lmp.update.time()),
        pbc: dom.periodic,
        lattice: [
            dom.prd[0], 0.0, 0.0, dom.xy, dom.prd[1], 0.0, dom.xz, dom.yz, dom.prd[2],
        ],
        properties: extxyz_properties(d),
        line: match &d.fmt_line {
            Some(f) => Some(crate::fmt::CFormat::parse(f).map_err(|e| err!("{}", e))?),
            None => None,
        },
        ..Default::default()
    };
    if let Some(c) = compute(&th.init_pe) {
        // lmp-rs's thermo energy keywords do not evaluate the pe compute (it is 0)
        let by_thermo = lmp.output.thermo_step == Some(ts);
        if by_thermo || c.invoked_scalar() == Some(ts) {
            h.potential_energy = c.scalar(lmp).transpose()?;
        }
    }
    if let Some(c) = compute(&th.init_temp) {
        if c.invoked_scalar() == Some(ts) {
            h.temperature = c.scalar(lmp).transpose()?;
        }
    }
    if let Some(c) = compute(&th.init_press) {
        if c.invoked_vector() == Some(ts) {
            if let Some(v) = c.vector(lmp).transpose()? {
                if v.len() >= 6 {
                    h.stress = Some([v[0], v[1], v[2], v[3], v[4], v[5]]);
                }
            }
        }
    }
    Ok(h)
}

/// Open (per `*` file names) and write one frame of dump `k`.
fn emit(lmp: &mut Lammps, k: usize, frame: Frame) -> Result<()> {
    let ts = lmp.update.ntimestep;
    let d = &lmp.output.dumps[k];
    let formats = resolve_formats(
        &d.columns,
        d.fmt_line.as_deref().filter(|_| d.style != Style::ExtXyz),
        d.fmt_int.as_deref(),
        d.fmt_float.as_deref(),
        &d.fmt_col,
    )
    .map_err(|e| err!("{}", e))?;
    let multi = d.file.contains('*');
    let dm = &mut lmp.output.dumps[k];
    if dm.writer.is_none() || multi {
        if let Some(w) = dm.writer.take() {
            w.finish()
                .map_err(|e| err!("Error closing dump file: {}", e))?;
        }
        dm.open(ts)?;
        dm.wrote_units = false;
    }
    let w = dm.writer.as_mut().expect("opened above");
    w.formats = formats;
    w.yaml_thermo = dm.pending_thermo.take();
    if let Some(h) = dm.pending_extxyz.take() {
        w.extxyz = h;
    }
    w.write_frame(&frame)
        .map_err(|e| crate::err_one!("Error writing dump file {}: {}", dm.file, e))?;
    w.flush()
        .map_err(|e| crate::err_one!("Error writing dump file {}: {}", dm.file, e))?;
    if frame.units.is_some() {
        dm.wrote_units = true;
    }
    dm.last = ts;
    Ok(())
}

/// Write dump `k`'s snapshot of the current step now, whatever its schedule
/// (`write_dump`).
pub fn write_snapshot(lmp: &mut Lammps, k: usize) -> Result<()> {
    write_one(lmp, k)
}

/// At run setup: write dumps due on this step, compute their next step.
pub fn setup(lmp: &mut Lammps) -> Result<()> {
    let ts = lmp.update.ntimestep;
    for k in 0..lmp.output.dumps.len() {
        let d = &lmp.output.dumps[k];
        let due = (ts % d.every == 0 || d.first) && d.last != ts;
        if due {
            write_one(lmp, k)?;
            lmp.output.dumps[k].first = false;
        }
        let d = &mut lmp.output.dumps[k];
        d.next = (ts / d.every) * d.every + d.every;
    }
    Ok(())
}

pub fn write_due(lmp: &mut Lammps) -> Result<()> {
    let ts = lmp.update.ntimestep;
    for k in 0..lmp.output.dumps.len() {
        if lmp.output.dumps[k].next == ts {
            if lmp.output.dumps[k].last != ts {
                write_one(lmp, k)?;
            }
            let d = &mut lmp.output.dumps[k];
            d.next = (ts / d.every) * d.every + d.every;
        }
    }
    Ok(())
}

/// Close all dump files (end of input or `clear`).
pub fn close_all(lmp: &mut Lammps) {
    for d in lmp.output.dumps.iter_mut() {
        if let Some(w) = d.writer.take() {
            let _ = w.finish();
        }
    }
}
