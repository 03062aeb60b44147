//! `read_dump` (LAMMPS `ReadDump`), and the snapshot machinery `rerun` shares.
//!
//! Room: turning dump snapshots into atom state and back. The file format itself is
//! `crate::dump` (the reader here only asks it for frames, in file order, the way LAMMPS's
//! native reader scans: the first snapshot at or after the requested step); field matching
//! by column label, scaled/unwrapped coordinates, replace/purge/trim/add, the box, the
//! remap into the periodic box with image flags, and the printed counts follow LAMMPS.
#![allow(clippy::needless_range_loop)]
use crate::dump::{DumpError, DumpReader, Frame};
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err, err_one};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Field {
    Id,
    Type,
    X,
    Y,
    Z,
    Vx,
    Vy,
    Vz,
    Q,
    Ix,
    Iy,
    Iz,
    Fx,
    Fy,
    Fz,
}

fn which_field(s: &str) -> Option<Field> {
    Some(match s {
        "id" => Field::Id,
        "type" => Field::Type,
        "x" => Field::X,
        "y" => Field::Y,
        "z" => Field::Z,
        "vx" => Field::Vx,
        "vy" => Field::Vy,
        "vz" => Field::Vz,
        "q" => Field::Q,
        "ix" => Field::Ix,
        "iy" => Field::Iy,
        "iz" => Field::Iz,
        "fx" => Field::Fx,
        "fy" => Field::Fy,
        "fz" => Field::Fz,
        _ => return None,
    })
}

fn field_label(f: Field) -> &'static str {
    match f {
        Field::Id => "id",
        Field::Type => "type",
        Field::X => "x",
        Field::Y => "y",
        Field::Z => "z",
        Field::Vx => "vx",
        Field::Vy => "vy",
        Field::Vz => "vz",
        Field::Q => "q",
        Field::Ix => "ix",
        Field::Iy => "iy",
        Field::Iz => "iz",
        Field::Fx => "fx",
        Field::Fy => "fy",
        Field::Fz => "fz",
    }
}

/// Coordinate column kinds, ordered as LAMMPS's `UNSET .. SCALE_WRAP`.
const UNSET: u8 = 0;

const NOSCALE_NOWRAP: u8 = 1;

const NOSCALE_WRAP: u8 = 2;

const SCALE_NOWRAP: u8 = 3;

const SCALE_WRAP: u8 = 4;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum AddFlag {
    No,
    Yes,
    Keep,
}

/// Options and open-file state of one read_dump / rerun.
pub(crate) struct ReadDump {
    files: Vec<String>,
    fields: Vec<Field>,
    labels: Vec<Option<String>>,
    boxflag: bool,
    timestepflag: bool,
    replace: bool,
    purge: bool,
    trim: bool,
    add: AddFlag,
    scaleflag: bool,
    wrapflag: bool,
    reader: Option<DumpReader>,
    currentfile: usize,
}

/// Column index of each field in one snapshot, plus the coordinate conversion.
pub(crate) struct Layout {
    col: Vec<usize>,
    scaled: bool,
    wrapped: bool,
    lo: [f64; 3],
    prd: [f64; 3],
    /// The snapshot's tilt factors (xy, xz, yz) when it is triclinic.
    tilt: Option<[f64; 3]>,
    /// Requested-field indices of y and z (scaled triclinic x and y need them).
    yz_field: [Option<usize>; 2],
    dimension: usize,
}

fn dump_err(e: DumpError) -> crate::error::LmpError {
    if e.msg.starts_with("Cannot open dump file") {
        let sys = e.msg.trim_start_matches("Cannot open dump file: ");
        let sys = match sys.find(" (os error") {
            Some(p) => &sys[..p],
            None => sys,
        };
        let sys = if sys.contains("No such file") {
            "No such file or directory"
        } else {
            sys
        };
        return err_one!("Cannot open file {}: {}", e.file, sys);
    }
    if e.msg.starts_with("Dump file is incorrectly formatted") {
        return err_one!("Dump file is incorrectly formatted ({})", e);
    }
    err_one!("{}", e)
}

impl ReadDump {
    /// Fields and keywords after the step (read_dump) or after `dump` (rerun); LAMMPS
    /// `ReadDump::fields_and_keywords`. Returns the words after `format STYLE`.
    pub(crate) fn parse(lmp: &mut Lammps, files: Vec<String>, w: &[String]) -> Result<ReadDump> {
        let mut rd = ReadDump {
            files,
            fields: vec![Field::Id],
            labels: vec![],
            boxflag: true,
            timestepflag: true,
            replace: true,
            purge: false,
            trim: false,
            add: AddFlag::No,
            scaleflag: false,
            wrapflag: true,
            reader: None,
            currentfile: 0,
        };
        let mut iarg = 0;
        while iarg < w.len() {
            let Some(f) = which_field(&w[iarg]) else {
                break;
            };
            if f == Field::Q {
                bail!("Read dump of charge property that isn't supported by atom style");
            }
            rd.fields.push(f);
            iarg += 1;
        }
        if rd.fields.len() == 1 {
            bail!("Read_dump command has no or invalid attribute fields");
        }
        let wants_add = w
            .windows(2)
            .any(|p| p[0] == "add" && (p[1] == "yes" || p[1] == "keep"));
        if wants_add && !rd.fields.contains(&Field::Type) {
            lmp.console
                .println("Adding 'type' field to requested per-atom fields");
            rd.fields.insert(1, Field::Type);
        }
        if lmp.domain.dimension == 2
            && rd
                .fields
                .iter()
                .any(|f| matches!(f, Field::Z | Field::Vz | Field::Iz | Field::Fz))
        {
            bail!("Illegal read_dump command: z-direction field in a 2d simulation");
        }
        for i in 0..rd.fields.len() {
            for j in i + 1..rd.fields.len() {
                if rd.fields[i] == rd.fields[j] {
                    bail!("Duplicate fields in read_dump command");
                }
            }
        }
        rd.labels = vec![None; rd.fields.len()];
        let mut nfile = 0;
        while iarg < w.len() {
            let need = |n: usize| -> Result<&str> {
                w.get(iarg + n).map(|s| s.as_str()).ok_or_else(|| {
                    err!("Illegal read_dump {} command: missing argument(s)", w[iarg])
                })
            };
            let yesno = |s: &str| -> Result<bool> {
                match s {
                    "yes" => Ok(true),
                    "no" => Ok(false),
                    _ => bail!("Illegal read_dump {} value: {}", w[iarg], s),
                }
            };
            match w[iarg].as_str() {
                "nfile" => {
                    nfile = args::inumeric(need(1)?)?;
                    iarg += 2;
                }
                flag @ ("box" | "timestep" | "replace" | "purge" | "trim") => {
                    let v = yesno(need(1)?)?;
                    *match flag {
                        "box" => &mut rd.boxflag,
                        "timestep" => &mut rd.timestepflag,
                        "replace" => &mut rd.replace,
                        "purge" => &mut rd.purge,
                        _ => &mut rd.trim,
                    } = v;
                    iarg += 2;
                }
                "add" => {
                    rd.add = match need(1)? {
                        "yes" => AddFlag::Yes,
                        "no" => AddFlag::No,
                        "keep" => AddFlag::Keep,
                        s => bail!("Illegal read_dump add value: {}", s),
                    };
                    iarg += 2;
                }
                "label" => {
                    let f = which_field(need(1)?);
                    let lab = need(2)?.to_string();
                    let k = f
                        .and_then(|f| rd.fields.iter().position(|&g| g == f))
                        .ok_or_else(|| {
                            err!(
                                "Illegal read_dump label: {} is not a requested field",
                                w[iarg + 1]
                            )
                        })?;
                    rd.labels[k] = Some(lab);
                    iarg += 3;
                }
                "scaled" => {
                    rd.scaleflag = yesno(need(1)?)?;
                    iarg += 2;
                }
                "wrapped" => {
                    rd.wrapflag = yesno(need(1)?)?;
                    iarg += 2;
                }
                "format" => {
                    let f = need(1)?;
                    if f != "native" {
                        bail!(
                            "read_dump format {} is not yet implemented in lmp-rs (only native)",
                            f
                        );
                    }
                    iarg += 2;
                    if iarg < w.len() {
                        bail!(
                            "Illegal read_dump format native arguments: {}",
                            w[iarg..].join(" ")
                        );
                    }
                    break;
                }
                k => bail!("Unknown read_dump keyword: {}", k),
            }
        }
        if nfile != 0 {
            bail!("Dump file is not a multi-proc file");
        }
        if rd.purge && (rd.replace || rd.trim) {
            bail!("If read_dump purges it cannot replace or trim");
        }
        if rd.files.iter().any(|f| f.contains('%')) {
            bail!("read_dump of per-processor files ('%' in the name) is not supported by lmp-rs");
        }
        Ok(rd)
    }

    fn open(&mut self, k: usize) -> Result<()> {
        self.reader = Some(DumpReader::open(&self.files[k]).map_err(dump_err)?);
        Ok(())
    }

    fn next_frame(&mut self) -> Result<Option<Frame>> {
        match self.reader.as_mut() {
            Some(r) => r.next_frame().map_err(dump_err),
            None => Ok(None),
        }
    }

    /// First snapshot with step >= `nrequest` over the files in order (LAMMPS `seek`);
    /// with `exact`, it must be that step.
    pub(crate) fn seek(&mut self, nrequest: i64, exact: bool) -> Result<Option<Frame>> {
        for k in 0..self.files.len() {
            self.open(k)?;
            self.currentfile = k;
            while let Some(f) = self.next_frame()? {
                if f.timestep >= nrequest {
                    if exact && f.timestep != nrequest {
                        self.reader = None;
                        return Ok(None);
                    }
                    return Ok(Some(f));
                }
            }
            self.reader = None;
        }
        Ok(None)
    }

    /// Next snapshot after `ncurrent` and at most `nlast`, on a multiple of `nevery` (if
    /// set), taking every `nskip`-th such snapshot (LAMMPS `next`).
    pub(crate) fn next(
        &mut self,
        ncurrent: i64,
        nlast: i64,
        nevery: i64,
        nskip: i64,
    ) -> Result<Option<Frame>> {
        let mut iskip = 0;
        loop {
            if self.reader.is_none() {
                if self.currentfile + 1 >= self.files.len() {
                    return Ok(None);
                }
                self.currentfile += 1;
                self.open(self.currentfile)?;
            }
            let Some(f) = self.next_frame()? else {
                self.reader = None;
                continue;
            };
            let step = f.timestep;
            if step > nlast {
                self.reader = None;
                return Ok(None);
            }
            if step <= ncurrent {
                continue;
            }
            if iskip == nskip {
                iskip = 0;
            }
            iskip += 1;
            if nevery != 0 && step % nevery != 0 {
                continue;
            }
            if iskip < nskip {
                continue;
            }
            return Ok(Some(f));
        }
    }

    /// Match the requested fields to the snapshot's columns (LAMMPS
    /// `ReaderNative::read_header` + `ReadDump::header`).
    pub(crate) fn layout(&self, lmp: &Lammps, f: &Frame) -> Result<Layout> {
        if f.triclinic.is_some() != lmp.domain.triclinic {
            return Err(err_one!(
                "Read_dump triclinic status does not match simulation"
            ));
        }
        let find = |name: &str| f.columns.iter().position(|c| c == name);
        let mut col = Vec::with_capacity(self.fields.len());
        let mut flag = [UNSET; 3];
        let mut missing = false;
        for (i, &fd) in self.fields.iter().enumerate() {
            let idx = if let Some(lab) = &self.labels[i] {
                let d = match fd {
                    Field::X => Some(0),
                    Field::Y => Some(1),
                    Field::Z => Some(2),
                    _ => None,
                };
                if let Some(d) = d {
                    flag[d] = 2 * self.scaleflag as u8 + self.wrapflag as u8 + 1;
                }
                find(lab)
            } else {
                match fd {
                    Field::X | Field::Y | Field::Z => {
                        let d = match fd {
                            Field::X => 0,
                            Field::Y => 1,
                            _ => 2,
                        };
                        let base = ["x", "y", "z"][d];
                        match find(base) {
                            Some(p) => {
                                flag[d] = NOSCALE_WRAP;
                                Some(p)
                            }
                            None => {
                                let mut best: Option<(usize, u8)> = None;
                                for (suffix, kind) in [
                                    ("s", SCALE_WRAP),
                                    ("u", NOSCALE_NOWRAP),
                                    ("su", SCALE_NOWRAP),
                                ] {
                                    if let Some(p) = find(&format!("{}{}", base, suffix)) {
                                        if best.is_none_or(|(b, _)| p < b) {
                                            best = Some((p, kind));
                                        }
                                    }
                                }
                                best.map(|(p, kind)| {
                                    flag[d] = kind;
                                    p
                                })
                            }
                        }
                    }
                    _ => find(field_label(fd)),
                }
            };
            match idx {
                Some(p) => col.push(p),
                None => {
                    missing = true;
                    col.push(0);
                }
            }
        }
        if missing {
            return Err(err_one!(
                "One of the requested read_dump per-atom fields not found in dump file"
            ));
        }
        let value = flag.iter().copied().max().unwrap_or(UNSET);
        if flag.iter().any(|&v| v != UNSET && v != value) {
            return Err(err_one!(
                "Read_dump xyz fields do not have consistent scaling/wrapping"
            ));
        }
        let mut v = UNSET;
        for &x in &flag {
            if x != UNSET {
                v = x;
            }
        }
        let (scaled, wrapped) = match v {
            NOSCALE_WRAP => (false, true),
            SCALE_NOWRAP => (true, false),
            SCALE_WRAP => (true, true),
            _ => (false, false),
        };
        let b = f.box_lo_hi();
        let yf = self.fields.iter().position(|&fd| fd == Field::Y);
        let zf = self.fields.iter().position(|&fd| fd == Field::Z);
        Ok(Layout {
            col,
            scaled,
            wrapped,
            lo: [b[0][0], b[1][0], b[2][0]],
            prd: [b[0][1] - b[0][0], b[1][1] - b[1][0], b[2][1] - b[2][0]],
            tilt: f.triclinic,
            yz_field: [yf, zf],
            dimension: lmp.domain.dimension,
        })
    }
}

/// Counts printed by read_dump.
#[derive(Default)]
pub(crate) struct Counts {
    purge: usize,
    replace: usize,
    trim: usize,
    add: usize,
}

/// LAMMPS `ReadDump::xfield/yfield/zfield`: coordinate `d` of snapshot atom `i` from its
/// value `v`; scaled values of a triclinic snapshot add the tilt times the (scaled) y and
/// z of the same atom, with the snapshot's own box.
fn coord(lay: &Layout, d: usize, v: f64, f: &Frame, i: usize) -> f64 {
    if !lay.scaled {
        return v;
    }
    let Some([xy, xz, yz]) = lay.tilt else {
        return v * lay.prd[d] + lay.lo[d];
    };
    let other = |k: usize| lay.yz_field[k].map_or(0.0, |fd| f.get(i, lay.col[fd]));
    match d {
        0 if lay.dimension == 2 => lay.prd[0] * v + xy * other(0) + lay.lo[0],
        0 => lay.prd[0] * v + xy * other(0) + xz * other(1) + lay.lo[0],
        1 if lay.dimension == 2 => lay.prd[1] * v + lay.lo[1],
        1 => lay.prd[1] * v + yz * other(1) + lay.lo[1],
        _ => v * lay.prd[2] + lay.lo[2],
    }
}

/// Replace/purge/trim/add atoms from one snapshot, then the box and the remap (LAMMPS
/// `ReadDump::atoms`).
pub(crate) fn process(lmp: &mut Lammps, rd: &ReadDump, f: &Frame, lay: &Layout) -> Result<Counts> {
    let mut c = Counts::default();
    if rd.purge {
        c.purge = lmp.atom.nlocal();
        let all = vec![true; c.purge];
        lmp.atom.delete_where(&all);
        lmp.atom.natoms_total = 0;
    }
    let nnew = f.natoms as usize;
    let nf = rd.fields.len();
    let val = |i: usize, k: usize| f.get(i, lay.col[k]);
    let nlocal = lmp.atom.nlocal();
    let max_tag = lmp.atom.max_tag();
    let mut updated = vec![false; nlocal];
    let mut newflag = vec![true; nnew];
    for i in 0..nnew {
        let tag = val(i, 0) as i64;
        let m = if tag <= max_tag {
            lmp.atom.map(tag)
        } else {
            None
        };
        let Some(m) = m.filter(|&m| m < nlocal) else {
            continue;
        };
        updated[m] = true;
        newflag[i] = false;
        if !rd.replace {
            continue;
        }
        c.replace += 1;
        let a = &mut lmp.atom;
        let mut image = a.image[m];
        for k in 1..nf {
            let v = val(i, k);
            match rd.fields[k] {
                Field::X => a.x[m][0] = coord(lay, 0, v, f, i),
                Field::Y => a.x[m][1] = coord(lay, 1, v, f, i),
                Field::Z => a.x[m][2] = coord(lay, 2, v, f, i),
                Field::Vx => a.v[m][0] = v,
                Field::Vy => a.v[m][1] = v,
                Field::Vz => a.v[m][2] = v,
                Field::Ix => image[0] = v as i32,
                Field::Iy => image[1] = v as i32,
                Field::Iz => image[2] = v as i32,
                Field::Fx => a.f[m][0] = v,
                Field::Fy => a.f[m][1] = v,
                Field::Fz => a.f[m][2] = v,
                Field::Id | Field::Type | Field::Q => {}
            }
        }
        if !lay.wrapped {
            image = [0; 3];
        }
        a.image[m] = image;
    }
    if rd.trim {
        let del: Vec<bool> = updated.iter().map(|&u| !u).collect();
        c.trim = del.iter().filter(|&&d| d).count();
        if c.trim > 0 {
            lmp.atom.delete_where(&del);
        }
        lmp.atom.natoms_total = lmp.atom.nlocal() as u64;
    }
    if rd.add != AddFlag::No {
        let tcol = rd.fields.iter().position(|&f| f == Field::Type);
        let Some(tcol) = tcol else {
            bail!("Cannot add atoms if dump file does not store atom type");
        };
        let ntypes = lmp.atom.ntypes as i32;
        for i in 0..nnew {
            if !newflag[i] {
                continue;
            }
            let itype = val(i, tcol) as i32;
            if itype < 1 || itype > ntypes {
                return Err(err_one!(
                    "Invalid atom type {} of atom {} in dump file {}",
                    itype,
                    val(i, 0),
                    rd.files[rd.currentfile]
                ));
            }
            let mut one = [0.0; 3];
            for k in 1..nf {
                match rd.fields[k] {
                    Field::X => one[0] = coord(lay, 0, val(i, k), f, i),
                    Field::Y => one[1] = coord(lay, 1, val(i, k), f, i),
                    Field::Z => one[2] = coord(lay, 2, val(i, k), f, i),
                    _ => {}
                }
            }
            let tag = if rd.add == AddFlag::Keep {
                val(i, 0) as i64
            } else {
                0
            };
            let a = &mut lmp.atom;
            a.add(tag, itype as usize, one, [0; 3]);
            let m = a.nlocal() - 1;
            let mut image = [0i32; 3];
            for k in 0..nf {
                let v = val(i, k);
                match rd.fields[k] {
                    Field::Vx => a.v[m][0] = v,
                    Field::Vy => a.v[m][1] = v,
                    Field::Vz => a.v[m][2] = v,
                    Field::Ix => image[0] = v as i32,
                    Field::Iy => image[1] = v as i32,
                    Field::Iz => image[2] = v as i32,
                    _ => {}
                }
            }
            a.image[m] = image;
            c.add += 1;
        }
        let a = &mut lmp.atom;
        if rd.add == AddFlag::Yes {
            // Atom::tag_extend: new atoms get IDs after the largest one, in storage order
            let mut next = a.max_tag();
            for t in a.tag.iter_mut() {
                if *t == 0 {
                    next += 1;
                    *t = next;
                }
            }
        }
        a.rebuild_map();
        a.natoms_total = a.nlocal() as u64;
    }
    crate::commands::read_data::tag_check(lmp)?;
    let mut small = None;
    if rd.boxflag {
        let b = f.box_lo_hi();
        let d = &mut lmp.domain;
        let nd = if d.dimension == 3 { 3 } else { 2 };
        for k in 0..nd {
            d.boxlo[k] = b[k][0];
            d.boxhi[k] = b[k][1];
        }
        if let Some([xy, xz, yz]) = f.triclinic {
            d.xy = xy;
            if d.dimension == 3 {
                d.xz = xz;
                d.yz = yz;
            }
        }
        // LAMMPS Domain::set_initial_box: inverted or empty bounds (or NaN) are an error
        if (0..3).any(|k| !(d.boxlo[k] < d.boxhi[k])) {
            return Err(crate::err_one!("Box bounds are invalid or missing"));
        }
        small = Some(crate::commands::read_data::set_initial_box(d));
        d.set_global_box();
    }
    // migrate_atoms_by_coords: remap every atom into the periodic box, shrink-wrap
    let a = &mut lmp.atom;
    for i in 0..a.nlocal() {
        lmp.domain.remap(&mut a.x[i], &mut a.image[i]);
    }
    if lmp.domain.triclinic {
        // x2lamda, reset_box and the migration in lamda coordinates, lamda2x
        if let Some(s) = small {
            lmp.domain.small = s;
        }
        let d = &mut lmp.domain;
        d.x2lamda_all(&mut a.x);
        d.reset_box_lamda(&mut a.x, &mut a.image);
        d.lamda2x_all(&mut a.x);
        return Ok(c);
    }
    match small {
        Some(s) => crate::commands::read_data::reset_box(lmp, s),
        None => {
            if lmp.domain.shrinkwrap_any() {
                lmp.domain.shrink_wrap(&a.x);
            }
        }
    }
    Ok(c)
}

/// LAMMPS `Update::reset_timestep` as read_dump and rerun call it.
pub(crate) fn reset_timestep(lmp: &mut Lammps, n: i64, in_rerun: bool) -> Result<()> {
    if n < 0 {
        bail!("Timestep must be >= 0");
    }
    if !in_rerun
        && lmp
            .output
            .dumps
            .iter()
            .any(|d| d.last >= 0 && !d.file.contains('*'))
    {
        bail!("Cannot reset timestep with active dump - must undump first");
    }
    let u = &mut lmp.update;
    let old = u.ntimestep;
    u.ntimestep = n;
    if n >= old {
        u.atime += (n - u.atimestep) as f64 * u.dt;
        u.atimestep = n;
    } else {
        u.atime = 0.0;
        u.atimestep = n;
    }
    // Output::reset_timestep: next dump/thermo steps = next multiples at or after n
    let up = |every: i64| -> i64 {
        let m = (n / every) * every;
        if m < n {
            m + every
        } else {
            m
        }
    };
    let mut next = i64::MAX;
    for d in lmp.output.dumps.iter_mut() {
        d.next = up(d.every);
        next = next.min(d.next);
    }
    let every = lmp.output.thermo.every;
    lmp.output.next_thermo = if every > 0 {
        up(every)
    } else {
        lmp.update.laststep
    };
    lmp.output.next = next.min(lmp.output.next_thermo);
    Ok(())
}

/// `read_dump file Nstep field ... [keyword value ...]`.
pub fn read_dump(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Read_dump command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal read_dump command: missing argument(s)");
    }
    let nstep = args::inumeric(&w[1])?;
    let mut rd = ReadDump::parse(lmp, vec![w[0].clone()], &w[2..])?;
    lmp.console.println("Scanning dump file ...");
    let Some(frame) = rd.seek(nstep, true)? else {
        bail!("Dump file does not contain requested snapshot");
    };
    let lay = rd.layout(lmp, &frame)?;
    if rd.timestepflag {
        reset_timestep(lmp, nstep, false)?;
    }
    lmp.console.println("Reading snapshot from dump file ...");
    let natoms_prev = lmp.atom.natoms_total;
    let c = process(lmp, &rd, &frame, &lay)?;
    rd.reader = None;
    let t = lmp.domain.box_line();
    lmp.console.print(&format!(
        "  {}\n  {} atoms before read\n  {} atoms in snapshot\n  {} atoms purged\n  {} atoms replaced\n  {} atoms trimmed\n  {} atoms added\n  {} atoms after read\n",
        t, natoms_prev, frame.natoms, c.purge, c.replace, c.trim, c.add, lmp.atom.natoms_total
    ));
    Ok(())
}
