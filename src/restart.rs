//! Binary restart files in the format of LAMMPS 22 Jul 2025: `write_restart`, periodic
//! `restart N file [file2]`, and `read_restart`.
//!
//! Room: owns the file format (header flags, sections, per-atom records) and the restart
//! information waiting to be claimed after `read_restart`: the per-atom data of fixes (the
//! pair's contact history, LAMMPS `FixNeighHistory`; wall/gran histories) is handed to a
//! fix when a fix of the same ID and style is defined, as LAMMPS's `Modify::add_fix` does.
//! It touches the atom, box, pair, comm and update state only through their public fields.
//!
//! The file: magic string, endian flag, format revision; a header of (flag, value) pairs
//! ended by -1; groups; per-type arrays (none for sphere) ended by -1; the force field
//! (pair style name and its `write_restart` data) ended by -1; fix information (global,
//! then per-atom: ID, style, size); the file layout; one PERPROC chunk of per-atom records
//! (doubles; integers as the bits of an int64); the magic string again.
use std::collections::HashMap;

use crate::atom::AtomStyle;
use crate::domain::Face;
use crate::error::Result;
use crate::force::granular::damping::DampingSpec;
use crate::force::granular::normal::NormalSpec;
use crate::force::granular::rolling::RollingSpec;
use crate::force::granular::tangential::TangentialSpec;
use crate::force::granular::twisting::TwistingSpec;
use crate::force::granular::{ContactKind, ModelSpec};
use crate::force::pair::Style;
use crate::lammps::Lammps;
use crate::{bail, err, err_one};

const MAGIC: &[u8; 16] = b"LammpS RestartT\0";
const ENDIAN: i32 = 1;
const FORMAT_REVISION: i32 = 3;
const VERSION_STRING: &str = "22 Jul 2025";
/// The pair history fix pair granular creates (LAMMPS `FixNeighHistory`).
const NEIGH_ID: &str = "NEIGH_HISTORY_GRANULAR";
const NEIGH_STYLE: &str = "NEIGH_HISTORY";
/// Doubles of a sphere atom record before any fix data: length, x, tag, type, mask,
/// image, v, radius, rmass, omega.
const SPHERE_RECORD: usize = 16;

/// Header and section flags (LAMMPS `lmprestart.h`, in enum order; all listed, some are
/// only reached as ranges).
#[allow(dead_code)]
mod flag {
    pub const VERSION: i32 = 0;
    pub const SMALLINT: i32 = 1;
    pub const TAGINT: i32 = 2;
    pub const BIGINT: i32 = 3;
    pub const UNITS: i32 = 4;
    pub const NTIMESTEP: i32 = 5;
    pub const DIMENSION: i32 = 6;
    pub const NPROCS: i32 = 7;
    pub const PROCGRID: i32 = 8;
    pub const NEWTON_PAIR: i32 = 9;
    pub const NEWTON_BOND: i32 = 10;
    pub const XPERIODIC: i32 = 11;
    pub const YPERIODIC: i32 = 12;
    pub const ZPERIODIC: i32 = 13;
    pub const BOUNDARY: i32 = 14;
    pub const ATOM_STYLE: i32 = 15;
    pub const NATOMS: i32 = 16;
    pub const NTYPES: i32 = 17;
    pub const NBONDS: i32 = 18;
    pub const NBONDTYPES: i32 = 19;
    pub const BOND_PER_ATOM: i32 = 20;
    pub const NANGLES: i32 = 21;
    pub const NANGLETYPES: i32 = 22;
    pub const ANGLE_PER_ATOM: i32 = 23;
    pub const NDIHEDRALS: i32 = 24;
    pub const NDIHEDRALTYPES: i32 = 25;
    pub const DIHEDRAL_PER_ATOM: i32 = 26;
    pub const NIMPROPERS: i32 = 27;
    pub const NIMPROPERTYPES: i32 = 28;
    pub const IMPROPER_PER_ATOM: i32 = 29;
    pub const TRICLINIC: i32 = 30;
    pub const BOXLO: i32 = 31;
    pub const BOXHI: i32 = 32;
    pub const XY: i32 = 33;
    pub const XZ: i32 = 34;
    pub const YZ: i32 = 35;
    pub const SPECIAL_LJ: i32 = 36;
    pub const SPECIAL_COUL: i32 = 37;
    pub const MASS: i32 = 38;
    pub const PAIR: i32 = 39;
    pub const BOND: i32 = 40;
    pub const MULTIPROC: i32 = 44;
    pub const MPIIO: i32 = 45;
    pub const PROCSPERFILE: i32 = 46;
    pub const PERPROC: i32 = 47;
    pub const IMAGEINT: i32 = 48;
    pub const BOUNDMIN: i32 = 49;
    pub const TIMESTEP: i32 = 50;
    pub const ATOM_ID: i32 = 51;
    pub const ATOM_MAP_STYLE: i32 = 52;
    pub const ATOM_MAP_USER: i32 = 53;
    pub const ATOM_SORTFREQ: i32 = 54;
    pub const ATOM_SORTBIN: i32 = 55;
    pub const COMM_MODE: i32 = 56;
    pub const COMM_CUTOFF: i32 = 57;
    pub const COMM_VEL: i32 = 58;
    pub const NO_PAIR: i32 = 59;
    pub const EXTRA_BOND_PER_ATOM: i32 = 60;
    pub const EXTRA_ANGLE_PER_ATOM: i32 = 61;
    pub const EXTRA_DIHEDRAL_PER_ATOM: i32 = 62;
    pub const EXTRA_IMPROPER_PER_ATOM: i32 = 63;
    pub const EXTRA_SPECIAL_PER_ATOM: i32 = 64;
    pub const ATOM_MAXSPECIAL: i32 = 65;
    pub const NELLIPSOIDS: i32 = 66;
    pub const NLINES: i32 = 67;
    pub const NTRIS: i32 = 68;
    pub const NBODIES: i32 = 69;
    pub const ATIME: i32 = 70;
    pub const ATIMESTEP: i32 = 71;
    pub const LABELMAP: i32 = 72;
    pub const TRICLINIC_GENERAL: i32 = 73;
    pub const ROTATE_G2R: i32 = 74;
    /// An int LAMMPS 22 Jul 2025 writes after ATOM_MAXSPECIAL (0 for granular systems).
    pub const FLAG75: i32 = 75;
}

// ------------------------------------------------------------------ pending restart state

/// Fix information of a restart file, waiting for a fix with the same ID and style.
#[derive(Debug, Clone, Default)]
pub struct PendingFix {
    pub id: String,
    pub style: String,
    pub used: bool,
    /// Per-atom values by atom tag (per-atom fixes only).
    pub peratom: HashMap<i64, Vec<f64>>,
}

/// `restart N file [file2]` settings.
#[derive(Debug, Clone, Default)]
pub struct Periodic {
    pub every: i64,
    pub file1: String,
    pub file2: Option<String>,
    pub toggle: bool,
    pub next: i64,
    pub last: i64,
}

/// Restart state owned by this module: what `read_restart` left for fixes, and the
/// periodic `restart` settings.
#[derive(Debug, Clone, Default)]
pub struct RestartState {
    pub global: Vec<PendingFix>,
    pub peratom: Vec<PendingFix>,
    /// The "re-assigned"/"Unused" report is still due (first init after read_restart).
    pub report_due: bool,
    pub periodic: Periodic,
}

// ------------------------------------------------------------------------------ writing

struct Out {
    b: Vec<u8>,
}

impl Out {
    fn i32(&mut self, v: i32) {
        self.b.extend_from_slice(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.b.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.b.extend_from_slice(&v.to_le_bytes());
    }
    /// A C string with its terminating NUL, preceded by its length.
    fn cstr(&mut self, s: &str) {
        self.i32(s.len() as i32 + 1);
        self.b.extend_from_slice(s.as_bytes());
        self.b.push(0);
    }
    fn flag_int(&mut self, f: i32, v: i32) {
        self.i32(f);
        self.i32(v);
    }
    fn flag_bigint(&mut self, f: i32, v: i64) {
        self.i32(f);
        self.i64(v);
    }
    fn flag_double(&mut self, f: i32, v: f64) {
        self.i32(f);
        self.f64(v);
    }
    fn flag_string(&mut self, f: i32, s: &str) {
        self.i32(f);
        self.cstr(s);
    }
    fn flag_int_vec(&mut self, f: i32, v: &[i32]) {
        self.i32(f);
        self.i32(v.len() as i32);
        v.iter().for_each(|&x| self.i32(x));
    }
    fn flag_double_vec(&mut self, f: i32, v: &[f64]) {
        self.i32(f);
        self.i32(v.len() as i32);
        v.iter().for_each(|&x| self.f64(x));
    }
}

fn face_code(f: Face) -> i32 {
    match f {
        Face::P => 0,
        Face::F => 1,
        Face::S => 2,
        Face::M => 3,
    }
}

fn face_of(c: i32) -> Result<Face> {
    Ok(match c {
        0 => Face::P,
        1 => Face::F,
        2 => Face::S,
        3 => Face::M,
        _ => bail!("Invalid flag in header section of restart file"),
    })
}

/// LAMMPS packs image flags into one int: 10 bits per dimension, offset 512.
fn pack_image(im: [i32; 3]) -> i64 {
    let m = |v: i32| ((v + 512) & 1023) as i64;
    (m(im[2]) << 20) | (m(im[1]) << 10) | m(im[0])
}

fn unpack_image(v: i64) -> [i32; 3] {
    [
        (v & 1023) as i32 - 512,
        ((v >> 10) & 1023) as i32 - 512,
        ((v >> 20) & 1023) as i32 - 512,
    ]
}

fn ubuf(v: i64) -> f64 {
    f64::from_bits(v as u64)
}

fn unubuf(v: f64) -> i64 {
    v.to_bits() as i64
}

/// The raw (name, coefficients) of each of the six sub-models, as LAMMPS's
/// `GranularModel::write_restart` stores them (NULL is -1).
fn submodels(spec: &ModelSpec) -> Result<Vec<(&'static str, Vec<f64>)>> {
    let c = |v: Option<f64>| v.unwrap_or(-1.0);
    let normal = match spec.normal {
        NormalSpec::Hooke { k, damp } => ("hooke", vec![c(k), c(damp)]),
        NormalSpec::Hertz { k, damp } => ("hertz", vec![c(k), c(damp)]),
        NormalSpec::HertzMaterial { e, damp, nu, .. } => {
            ("hertz/material", vec![c(e), c(damp), c(nu)])
        }
    };
    let damping = (spec.damping.name(), vec![]);
    let tangential = match spec.tangential {
        Some(t) => {
            let co = match t {
                TangentialSpec::LinearNoHistory { xt, mu } => vec![c(xt), c(mu)],
                TangentialSpec::LinearHistory { kt, xt, mu }
                | TangentialSpec::LinearHistoryClassic { kt, xt, mu }
                | TangentialSpec::MindlinClassic { kt, xt, mu }
                | TangentialSpec::Mindlin { kt, xt, mu, .. } => vec![c(kt), c(xt), c(mu)],
            };
            (t.name(), co)
        }
        None => bail!("write_restart: a pair granular model without a tangential model"),
    };
    let rolling = match spec.rolling {
        RollingSpec::None => ("none", vec![]),
        RollingSpec::Sds { k, gamma, mu } => ("sds", vec![c(k), c(gamma), c(mu)]),
    };
    let twisting = match spec.twisting {
        TwistingSpec::None => ("none", vec![]),
        TwistingSpec::Marshall => ("marshall", vec![]),
        TwistingSpec::Sds { k, damp, mu } => ("sds", vec![c(k), c(damp), c(mu)]),
    };
    Ok(vec![
        normal,
        damping,
        tangential,
        rolling,
        twisting,
        ("none", vec![]),
    ])
}

/// Pair granular's restart data: the distinct explicit models, then per type pair i <= j
/// the set flag, cutoff (-1 = none) and model index.
fn write_pair_granular(o: &mut Out, lmp: &Lammps) -> Result<()> {
    let p = lmp.pair.as_ref().expect("caller checked");
    let n = p.ntypes;
    let mut models: Vec<ModelSpec> = vec![];
    let mut index = vec![0i32; (n + 1) * (n + 1)];
    for i in 1..=n {
        for j in i..=n {
            let k = i * (n + 1) + j;
            if let Some(s) = p.spec[k] {
                let mut s0 = s;
                s0.cutoff = None;
                let m = match models.iter().position(|m| *m == s0) {
                    Some(m) => m,
                    None => {
                        models.push(s0);
                        models.len() - 1
                    }
                };
                index[k] = m as i32;
            }
        }
    }
    o.i32(models.len() as i32);
    for m in &models {
        for (name, co) in submodels(m)? {
            o.i32(name.len() as i32);
            o.b.extend_from_slice(name.as_bytes());
            o.i32(co.len() as i32);
            co.iter().for_each(|&v| o.f64(v));
        }
        o.i32(m.limit_damping as i32);
    }
    for i in 1..=n {
        for j in i..=n {
            let k = i * (n + 1) + j;
            match p.spec[k] {
                Some(s) => {
                    o.i32(1);
                    o.f64(s.cutoff.unwrap_or(-1.0));
                    o.i32(index[k]);
                }
                None => o.i32(0),
            }
        }
    }
    Ok(())
}

/// Per-atom contact history as LAMMPS `FixNeighHistory::pre_exchange` leaves it: for every
/// touching pair, the partner and its values on atom i, and the partner i with the values
/// seen from j (transfer factors) on atom j. Keyed by tag, partners in LAMMPS's order
/// (owned partners while looping over the list, ghost partners after).
fn partners_by_tag(lmp: &Lammps) -> HashMap<i64, Vec<(i64, Vec<f64>)>> {
    let mut out: HashMap<i64, Vec<(i64, Vec<f64>)>> = HashMap::new();
    let Some(p) = lmp.pair.as_ref() else {
        return out;
    };
    let l = &lmp.neighbor.list;
    let hs = l.hsize;
    if hs == 0 || hs != p.hsize || l.firstneigh.is_empty() {
        return out;
    }
    let transfer = p.transfer_factors();
    let flip = |h: &[f64]| -> Vec<f64> {
        h.iter()
            .enumerate()
            .map(|(m, &v)| transfer.get(m).copied().unwrap_or(-1.0) * v)
            .collect()
    };
    let nlocal = l.nlocal;
    let mut ghost_side: Vec<(i64, i64, Vec<f64>)> = vec![];
    for i in 0..nlocal {
        let ti = l.itag[i];
        for k in l.range(i) {
            if !l.touch[k] {
                continue;
            }
            let h = &l.history[k * hs..(k + 1) * hs];
            let tj = l.jtag[k];
            out.entry(ti).or_default().push((tj, h.to_vec()));
            if (l.pairs[k] as usize) < nlocal {
                out.entry(tj).or_default().push((ti, flip(h)));
            } else if l.newton {
                ghost_side.push((tj, ti, flip(h)));
            }
        }
    }
    for (tj, ti, v) in ghost_side {
        out.entry(tj).or_default().push((ti, v));
    }
    out
}

/// The whole restart file (LAMMPS `WriteRestart::write`).
pub fn restart_bytes(lmp: &Lammps) -> Result<Vec<u8>> {
    let a = &lmp.atom;
    let d = &lmp.domain;
    let nlocal = a.nlocal();
    if nlocal as u64 != a.natoms_total
        && lmp.output.thermo.lost == crate::output::thermo::Lost::Error
    {
        bail!("Atom count is inconsistent, cannot write restart file");
    }
    let pair_style = match lmp.pair.as_ref() {
        None => None,
        Some(p) if p.style == Style::Granular => Some(p.style_name.as_str()),
        Some(p) => bail!(
            "write_restart with pair style {} is not yet implemented in lmp-rs (only granular)",
            p.style_name
        ),
    };
    let mut o = Out { b: Vec::new() };
    o.b.extend_from_slice(MAGIC);
    o.i32(ENDIAN);
    o.i32(FORMAT_REVISION);
    // header
    o.flag_string(flag::VERSION, VERSION_STRING);
    o.flag_int(flag::SMALLINT, 4);
    o.flag_int(flag::IMAGEINT, 4);
    o.flag_int(flag::TAGINT, 4);
    o.flag_int(flag::BIGINT, 8);
    o.flag_string(flag::UNITS, lmp.units.style);
    o.flag_bigint(flag::NTIMESTEP, lmp.update.ntimestep);
    o.flag_int(flag::DIMENSION, d.dimension as i32);
    o.flag_int(flag::NPROCS, 1);
    o.flag_int_vec(flag::PROCGRID, &[1, 1, 1]);
    o.flag_int(flag::NEWTON_PAIR, lmp.newton_pair as i32);
    o.flag_int(flag::NEWTON_BOND, 1);
    o.flag_int(flag::XPERIODIC, d.periodic[0] as i32);
    o.flag_int(flag::YPERIODIC, d.periodic[1] as i32);
    o.flag_int(flag::ZPERIODIC, d.periodic[2] as i32);
    let mut faces = [0i32; 6];
    for k in 0..3 {
        faces[2 * k] = face_code(d.boundary[k][0]);
        faces[2 * k + 1] = face_code(d.boundary[k][1]);
    }
    o.flag_int_vec(flag::BOUNDARY, &faces);
    // LAMMPS keeps a minimum extent only for `m` faces (0 otherwise)
    let mut minb = [0.0; 6];
    for k in 0..3 {
        if d.boundary[k][0] == Face::M {
            minb[2 * k] = d.minlo[k];
        }
        if d.boundary[k][1] == Face::M {
            minb[2 * k + 1] = d.minhi[k];
        }
    }
    o.flag_double_vec(flag::BOUNDMIN, &minb);
    o.flag_string(flag::ATOM_STYLE, "sphere");
    match a.style {
        Some(AtomStyle::Sphere { dynamic: true }) => {
            o.i32(1);
            o.cstr("1");
        }
        _ => o.i32(0),
    }
    o.flag_bigint(flag::NATOMS, nlocal as i64);
    o.flag_int(flag::NTYPES, a.ntypes as i32);
    for f in [
        flag::NBONDS,
        flag::NANGLES,
        flag::NDIHEDRALS,
        flag::NIMPROPERS,
    ] {
        o.flag_bigint(f, 0);
        o.flag_int(f + 1, 0);
        o.flag_int(f + 2, 0);
    }
    o.flag_int(flag::TRICLINIC, d.triclinic as i32);
    o.flag_double_vec(flag::BOXLO, &d.boxlo);
    o.flag_double_vec(flag::BOXHI, &d.boxhi);
    o.flag_double(flag::XY, d.xy);
    o.flag_double(flag::XZ, d.xz);
    o.flag_double(flag::YZ, d.yz);
    o.flag_int(flag::TRICLINIC_GENERAL, 0);
    o.flag_double_vec(flag::SPECIAL_LJ, &[0.0; 3]);
    o.flag_double_vec(flag::SPECIAL_COUL, &[0.0; 3]);
    o.flag_double(flag::TIMESTEP, lmp.update.dt);
    o.flag_int(flag::ATOM_ID, 1);
    o.flag_int(flag::ATOM_MAP_STYLE, if a.map_user { 1 } else { 0 });
    o.flag_int(flag::ATOM_MAP_USER, if a.map_user { 1 } else { 0 });
    o.flag_int(flag::ATOM_SORTFREQ, a.sortfreq as i32);
    o.flag_double(flag::ATOM_SORTBIN, a.sortbin);
    o.flag_int(flag::COMM_MODE, lmp.comm.mode_multi as i32);
    o.flag_double(flag::COMM_CUTOFF, lmp.comm.cutghostuser);
    o.flag_int(flag::COMM_VEL, lmp.comm.ghost_velocity as i32);
    for f in flag::EXTRA_BOND_PER_ATOM..=flag::EXTRA_IMPROPER_PER_ATOM {
        o.flag_int(f, 0);
    }
    o.flag_int(flag::ATOM_MAXSPECIAL, 1);
    o.flag_int(flag::FLAG75, 0);
    for f in flag::NELLIPSOIDS..=flag::NBODIES {
        o.flag_bigint(f, 0);
    }
    o.flag_bigint(flag::ATIMESTEP, lmp.update.atimestep);
    o.flag_double(flag::ATIME, lmp.update.atime);
    o.i32(-1);
    // groups: the count, then names in slot order up to the last defined one
    let names = &lmp.groups.names;
    let ngroup = names.iter().filter(|n| n.is_some()).count();
    o.i32(ngroup as i32);
    let last = names.iter().rposition(|n| n.is_some()).unwrap_or(0);
    for n in &names[..=last] {
        match n {
            Some(s) => o.cstr(s),
            None => o.i32(0),
        }
    }
    // per-type arrays: none for atom_style sphere
    o.i32(-1);
    // force field
    if let Some(name) = pair_style {
        o.i32(flag::PAIR);
        o.cstr(name);
        write_pair_granular(&mut o, lmp)?;
    }
    o.i32(-1);
    // fixes: global, then per-atom
    let hsize = lmp.pair.as_ref().map(|p| p.hsize).unwrap_or(0);
    let history = pair_style.is_some() && hsize > 0;
    let partners = if history {
        partners_by_tag(lmp)
    } else {
        HashMap::new()
    };
    if history {
        o.i32(1);
        o.cstr(NEIGH_ID);
        o.cstr(NEIGH_STYLE);
        o.i32(0);
    } else {
        o.i32(0);
    }
    let fixes: Vec<_> = lmp
        .modify
        .fixes
        .iter()
        .filter(|f| f.borrow().restart_peratom_size() > 0)
        .cloned()
        .collect();
    o.i32(fixes.len() as i32 + history as i32);
    if history {
        o.cstr(NEIGH_ID);
        o.cstr(NEIGH_STYLE);
        let maxp = partners.values().map(|v| v.len()).max().unwrap_or(0);
        o.i32(((hsize + 1) * maxp + 2) as i32);
    }
    for f in &fixes {
        let b = f.borrow();
        o.cstr(&b.base().id);
        o.cstr(&b.base().style);
        o.i32(b.restart_peratom_size() as i32);
    }
    // file layout
    o.flag_int(flag::MULTIPROC, 0);
    o.i32(-1);
    // atoms
    let mut buf: Vec<f64> = Vec::with_capacity(nlocal * SPHERE_RECORD);
    for i in 0..nlocal {
        let start = buf.len();
        buf.push(0.0);
        buf.extend_from_slice(&a.x[i]);
        buf.push(ubuf(a.tag[i]));
        buf.push(ubuf(a.type_[i] as i64));
        buf.push(ubuf(a.mask[i] as i32 as i64));
        buf.push(ubuf(pack_image(a.image[i])));
        buf.extend_from_slice(&a.v[i]);
        buf.push(a.radius[i]);
        buf.push(a.rmass[i]);
        buf.extend_from_slice(&a.omega[i]);
        if history {
            let np = partners.get(&a.tag[i]).map(|v| v.as_slice()).unwrap_or(&[]);
            buf.push((2 + np.len() * (hsize + 1)) as f64);
            buf.push(np.len() as f64);
            for (t, v) in np {
                buf.push(ubuf(*t));
                buf.extend_from_slice(v);
            }
        }
        for f in &fixes {
            let b = f.borrow();
            let v = b.pack_restart(a.tag[i]);
            buf.push((v.len() + 1) as f64);
            buf.extend_from_slice(&v);
        }
        buf[start] = (buf.len() - start) as f64;
    }
    o.flag_int(flag::PERPROC, buf.len() as i32);
    buf.iter().for_each(|&v| o.f64(v));
    o.b.extend_from_slice(MAGIC);
    Ok(o.b)
}

fn file_name(pattern: &str, ts: i64) -> String {
    match pattern.find('*') {
        Some(k) => format!("{}{}{}", &pattern[..k], ts, &pattern[k + 1..]),
        None => pattern.to_string(),
    }
}

fn write_file(lmp: &Lammps, file: &str) -> Result<()> {
    let bytes = restart_bytes(lmp)?;
    // whole or not at all: a kill during the write leaves the previous file
    crate::lineio::write_whole(file, &bytes).map_err(|e| match e {
        crate::lineio::WriteError::Open(e) | crate::lineio::WriteError::Write(e) => err_one!(
            "Cannot open restart file {}: {}",
            file,
            crate::commands::data::sys_error(&e)
        ),
    })
}

fn check_file_options(file: &str, opts: &[String]) -> Result<bool> {
    if file.contains('%') {
        bail!("write_restart with % in the file name (one file per processor) is not yet implemented in lmp-rs");
    }
    if file.contains(".mpiio") {
        bail!("Writing to MPI-IO filename when MPIIO package is not installed");
    }
    let mut noinit = false;
    let mut i = 0;
    while i < opts.len() {
        match opts[i].as_str() {
            "fileper" | "nfile" => {
                if i + 1 >= opts.len() {
                    bail!("Illegal write_restart command: missing argument(s)");
                }
                bail!(
                    "Cannot use write_restart {} without % in restart file name",
                    opts[i]
                );
            }
            "noinit" => {
                noinit = true;
                i += 1;
            }
            k => bail!("Unknown write_restart keyword: {}", k),
        }
    }
    Ok(noinit)
}

/// `write_restart file [noinit]`.
pub fn write_restart(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Write_restart command before simulation box is defined");
    }
    if w.is_empty() {
        bail!("Illegal write_restart command: missing argument(s)");
    }
    let file = file_name(&w[0], lmp.update.ntimestep);
    let noinit = check_file_options(&w[0], &w[1..])?;
    if !noinit {
        lmp.console.println("System init for write_restart ...");
        crate::run::init(lmp)?;
        if lmp.neighbor.cutneighmax == 0.0 && lmp.comm.cutghostuser == 0.0 {
            crate::warning!(
                lmp.console,
                "Communication cutoff is 0.0. No ghost atoms will be generated. Energies and forces may be wrong and atoms may get lost."
            );
        }
        // the history goes by tags, so it survives the wrap (and any lost atom)
        let keep_list = lmp.neighbor.list.clone();
        let n = lmp.atom.nlocal();
        crate::commands::data::wrap_and_exchange(lmp);
        if lmp.atom.nlocal() != n {
            // atoms were dropped: the list no longer matches; its history is read by tags
            lmp.neighbor.list = keep_list;
        }
    }
    write_file(lmp, &file)
}

/// `restart 0` | `restart N file [file2] [fileper P | nfile N]`.
pub fn restart(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() {
        bail!("Illegal restart command: missing argument(s)");
    }
    if w[0].starts_with("v_") {
        bail!("restart with a variable interval is not yet implemented in lmp-rs");
    }
    let every = crate::args::inumeric32(&w[0])?;
    let per = &mut lmp.restart.periodic;
    if every == 0 {
        if w.len() != 1 {
            bail!("Illegal restart command");
        }
        per.every = 0;
        return Ok(());
    }
    if every < 0 {
        bail!("Illegal restart command");
    }
    if w.len() < 2 {
        bail!("Illegal restart command: missing argument(s)");
    }
    // one file name, or two followed by keywords
    let two = w.len() >= 3 && !matches!(w[2].as_str(), "fileper" | "nfile" | "noinit");
    let nfiles = if two { 2 } else { 1 };
    if two && (w[1].contains('*') || w[2].contains('*')) {
        bail!("Illegal restart command: wildcard '*' not allowed with two restart files");
    }
    for f in &w[1..1 + nfiles] {
        check_file_options(f, &[])?;
    }
    check_file_options(&w[1], &w[1 + nfiles..])?;
    per.every = every;
    per.file1 = w[1].clone();
    per.file2 = if two { Some(w[2].clone()) } else { None };
    per.toggle = false;
    per.last = -1;
    Ok(())
}

/// LAMMPS `Output::setup`: the next restart step after this one.
pub fn output_setup(lmp: &mut Lammps) {
    let p = &mut lmp.restart.periodic;
    if p.every > 0 {
        let ts = lmp.update.ntimestep;
        p.next = (ts / p.every) * p.every + p.every;
    }
}

/// The next step a periodic restart file is due, if any.
pub fn output_next(lmp: &Lammps) -> Option<i64> {
    let p = &lmp.restart.periodic;
    (p.every > 0).then_some(p.next)
}

/// LAMMPS `Output::write`: a periodic restart file on its step (no init, no wrap).
pub fn output_write(lmp: &mut Lammps) -> Result<()> {
    let ts = lmp.update.ntimestep;
    let p = lmp.restart.periodic.clone();
    if p.every <= 0 || p.next != ts {
        return Ok(());
    }
    let file = match &p.file2 {
        None => file_name(&p.file1, ts),
        Some(f2) => {
            if p.toggle {
                f2.clone()
            } else {
                p.file1.clone()
            }
        }
    };
    if p.last != ts {
        write_file(lmp, &file)?;
    }
    let q = &mut lmp.restart.periodic;
    if q.file2.is_some() {
        q.toggle = !q.toggle;
    }
    q.last = ts;
    q.next += q.every;
    Ok(())
}

// ------------------------------------------------------------------------------ reading

struct In<'a> {
    b: &'a [u8],
    at: usize,
}

fn corrupt() -> crate::error::LmpError {
    err!("Incomplete or corrupted LAMMPS restart file")
}

impl In<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        if self.at + n > self.b.len() {
            return Err(corrupt());
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn i32(&mut self) -> Result<i32> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn i64(&mut self) -> Result<i64> {
        Ok(i64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn count(&mut self) -> Result<usize> {
        let n = self.i32()?;
        if n < 0 || n as usize > self.b.len() {
            return Err(corrupt());
        }
        Ok(n as usize)
    }
    /// A length-prefixed string; the stored NUL (if any) is dropped.
    fn string(&mut self) -> Result<String> {
        let n = self.count()?;
        let s = self.take(n)?;
        let s = s.strip_suffix(&[0]).unwrap_or(s);
        Ok(String::from_utf8_lossy(s).into_owned())
    }
    fn int_vec(&mut self) -> Result<Vec<i32>> {
        let n = self.count()?;
        (0..n).map(|_| self.i32()).collect()
    }
    fn double_vec(&mut self) -> Result<Vec<f64>> {
        let n = self.count()?;
        (0..n).map(|_| self.f64()).collect()
    }
}

/// What the header says.
#[derive(Default)]
struct Header {
    version: String,
    units: String,
    ntimestep: i64,
    dimension: usize,
    nprocs: usize,
    newton_pair: bool,
    boundary: Vec<i32>,
    boundmin: Vec<f64>,
    atom_style: String,
    atom_args: Vec<String>,
    natoms: i64,
    ntypes: usize,
    triclinic: bool,
    boxlo: Vec<f64>,
    boxhi: Vec<f64>,
    dt: Option<f64>,
    map_user: bool,
    sortfreq: Option<i64>,
    sortbin: Option<f64>,
    comm_multi: bool,
    comm_cutoff: f64,
    comm_vel: bool,
    atime: f64,
    atimestep: i64,
    bonds: bool,
}

fn read_header(r: &mut In) -> Result<Header> {
    let mut h = Header {
        dimension: 3,
        nprocs: 1,
        newton_pair: true,
        ..Default::default()
    };
    loop {
        let f = r.i32()?;
        match f {
            -1 => break,
            flag::VERSION => h.version = r.string()?,
            flag::SMALLINT | flag::IMAGEINT | flag::TAGINT => {
                if r.i32()? != 4 {
                    bail!("Restart file was written with incompatible integer sizes (smallint, imageint, tagint); lmp-rs reads only the default LAMMPS build");
                }
            }
            flag::BIGINT => {
                if r.i32()? != 8 {
                    bail!("Bigint in restart file is not compatible with current LAMMPS");
                }
            }
            flag::UNITS => h.units = r.string()?,
            flag::NTIMESTEP => h.ntimestep = r.i64()?,
            flag::DIMENSION => h.dimension = r.i32()? as usize,
            flag::NPROCS => h.nprocs = r.i32()?.max(1) as usize,
            flag::PROCGRID | flag::BOUNDARY => {
                let v = r.int_vec()?;
                if f == flag::BOUNDARY {
                    h.boundary = v;
                }
            }
            flag::NEWTON_PAIR => h.newton_pair = r.i32()? != 0,
            flag::NEWTON_BOND | flag::XPERIODIC | flag::YPERIODIC | flag::ZPERIODIC => {
                r.i32()?;
            }
            flag::BOUNDMIN => h.boundmin = r.double_vec()?,
            flag::ATOM_STYLE => {
                h.atom_style = r.string()?;
                let n = r.count()?;
                for _ in 0..n {
                    h.atom_args.push(r.string()?);
                }
            }
            flag::NATOMS => h.natoms = r.i64()?,
            flag::NTYPES => h.ntypes = r.i32()?.max(0) as usize,
            flag::NBONDS | flag::NANGLES | flag::NDIHEDRALS | flag::NIMPROPERS => {
                h.bonds |= r.i64()? != 0;
            }
            flag::NBONDTYPES..=flag::IMPROPER_PER_ATOM => {
                r.i32()?;
            }
            flag::TRICLINIC => h.triclinic = r.i32()? != 0,
            flag::BOXLO => h.boxlo = r.double_vec()?,
            flag::BOXHI => h.boxhi = r.double_vec()?,
            flag::XY
            | flag::XZ
            | flag::YZ
            | flag::ATOM_SORTBIN
            | flag::COMM_CUTOFF
            | flag::TIMESTEP
            | flag::ATIME => {
                let v = r.f64()?;
                match f {
                    flag::TIMESTEP => h.dt = Some(v),
                    flag::ATOM_SORTBIN => h.sortbin = Some(v),
                    flag::COMM_CUTOFF => h.comm_cutoff = v,
                    flag::ATIME => h.atime = v,
                    _ => {}
                }
            }
            flag::SPECIAL_LJ | flag::SPECIAL_COUL | flag::ROTATE_G2R => {
                r.double_vec()?;
            }
            flag::ATOM_ID | flag::ATOM_MAP_STYLE | flag::NO_PAIR | flag::TRICLINIC_GENERAL => {
                let v = r.i32()?;
                if f == flag::TRICLINIC_GENERAL && v != 0 {
                    bail!(
                        "read_restart of a general triclinic box is not yet implemented in lmp-rs"
                    );
                }
            }
            flag::ATOM_MAP_USER => h.map_user = r.i32()? != 0,
            flag::ATOM_SORTFREQ => h.sortfreq = Some(r.i32()? as i64),
            flag::COMM_MODE => h.comm_multi = r.i32()? != 0,
            flag::COMM_VEL => h.comm_vel = r.i32()? != 0,
            flag::EXTRA_BOND_PER_ATOM..=flag::ATOM_MAXSPECIAL | flag::FLAG75 => {
                r.i32()?;
            }
            flag::NELLIPSOIDS..=flag::NBODIES | flag::ATIMESTEP => {
                let v = r.i64()?;
                if f == flag::ATIMESTEP {
                    h.atimestep = v;
                }
            }
            flag::LABELMAP => bail!("read_restart of type labels is not yet implemented in lmp-rs"),
            _ => bail!("Invalid flag in header section of restart file"),
        }
    }
    Ok(h)
}

/// One granular model of the PAIR section (LAMMPS `GranularModel::read_restart`).
fn read_model(r: &mut In) -> Result<ModelSpec> {
    let mut subs: Vec<(String, Vec<f64>)> = vec![];
    for _ in 0..6 {
        let n = r.count()?;
        let name = String::from_utf8_lossy(r.take(n)?).into_owned();
        let nc = r.count()?;
        let co = (0..nc).map(|_| r.f64()).collect::<Result<Vec<f64>>>()?;
        subs.push((name, co));
    }
    let limit_damping = r.i32()? != 0;
    let need = |(name, co): &(String, Vec<f64>), n: usize| -> Result<Vec<f64>> {
        if co.len() != n {
            bail!("Incomplete or corrupted LAMMPS restart file");
        }
        let _ = name;
        Ok(co.clone())
    };
    let normal = match subs[0].0.as_str() {
        "hooke" => {
            let c = need(&subs[0], 2)?;
            NormalSpec::Hooke {
                k: Some(c[0]),
                damp: Some(c[1]),
            }
        }
        "hertz" => {
            let c = need(&subs[0], 2)?;
            NormalSpec::Hertz {
                k: Some(c[0]),
                damp: Some(c[1]),
            }
        }
        "hertz/material" => {
            let c = need(&subs[0], 3)?;
            NormalSpec::HertzMaterial {
                e: Some(c[0]),
                damp: Some(c[1]),
                nu: Some(c[2]),
                e_is_effective: false,
            }
        }
        n => bail!(
            "Normal model {} (from restart file) is not yet implemented in lmp-rs",
            n
        ),
    };
    let damping = DampingSpec::from_name(&subs[1].0).ok_or_else(|| {
        err!(
            "Damping model {} (from restart file) is not yet implemented in lmp-rs",
            subs[1].0
        )
    })?;
    let tname = subs[2].0.as_str();
    let nt = TangentialSpec::num_coeffs(tname).ok_or_else(|| {
        err!(
            "Tangential model {} (from restart file) is not yet implemented in lmp-rs",
            tname
        )
    })?;
    let tc = need(&subs[2], nt)?;
    let mindlin = tname.starts_with("mindlin") && tname != "mindlin_classic";
    let tco: Vec<Option<f64>> = tc
        .iter()
        .enumerate()
        .map(|(m, &v)| {
            if mindlin && m == 0 && v == -1.0 {
                None
            } else {
                Some(v)
            }
        })
        .collect();
    let tangential = TangentialSpec::from_name(tname, &tco).ok_or_else(corrupt)?;
    let rolling = match subs[3].0.as_str() {
        "none" => RollingSpec::None,
        "sds" => {
            let c = need(&subs[3], 3)?;
            RollingSpec::Sds {
                k: Some(c[0]),
                gamma: Some(c[1]),
                mu: Some(c[2]),
            }
        }
        n => bail!(
            "Rolling model {} (from restart file) is not yet implemented in lmp-rs",
            n
        ),
    };
    let twisting = match subs[4].0.as_str() {
        "none" => TwistingSpec::None,
        "marshall" => TwistingSpec::Marshall,
        "sds" => {
            let c = need(&subs[4], 3)?;
            TwistingSpec::Sds {
                k: Some(c[0]),
                damp: Some(c[1]),
                mu: Some(c[2]),
            }
        }
        n => bail!(
            "Twisting model {} (from restart file) is not yet implemented in lmp-rs",
            n
        ),
    };
    if subs[5].0 != "none" {
        bail!("Heat models are not yet implemented in lmp-rs");
    }
    Ok(ModelSpec {
        normal,
        damping,
        tangential: Some(tangential),
        rolling,
        twisting,
        limit_damping,
        synchronized_verlet: false,
        cutoff: None,
    })
}

/// `read_restart file [remap]`.
pub fn read_restart(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() {
        bail!("Illegal read_restart command: missing argument(s)");
    }
    if lmp.domain.box_exist {
        bail!("Cannot read_restart after simulation box is defined");
    }
    let mut remap = false;
    for k in &w[1..] {
        match k.as_str() {
            "remap" => remap = true,
            _ => bail!("Illegal read_restart command: {}", k),
        }
    }
    let t0 = std::time::Instant::now();
    lmp.console.println("Reading restart file ...");
    let mut file = w[0].clone();
    if file.contains('*') {
        file = newest_match(&file)?;
    }
    if file.contains('%') {
        bail!("read_restart of per-processor restart files (% in the name) is not yet implemented in lmp-rs");
    }
    let bytes = std::fs::read(&file).map_err(|e| {
        err_one!(
            "Cannot open restart file {}: {}",
            file,
            crate::commands::data::sys_error(&e)
        )
    })?;
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        bail!("Invalid LAMMPS restart file");
    }
    if bytes.len() < 2 * MAGIC.len() || &bytes[bytes.len() - MAGIC.len()..] != MAGIC {
        return Err(corrupt());
    }
    let mut r = In {
        b: &bytes[..bytes.len() - MAGIC.len()],
        at: MAGIC.len(),
    };
    let endian = r.i32()?;
    if endian == 0x1000 {
        bail!("Restart file byte ordering is swapped");
    }
    if endian != ENDIAN {
        bail!("Restart file byte ordering is not recognized");
    }
    let revision = r.i32()?;
    if revision != FORMAT_REVISION {
        bail!("Restart file format revision incompatible with current LAMMPS version");
    }
    let h = read_header(&mut r)?;
    lmp.console.println(&format!(
        "  restart file = {}, LAMMPS = {}",
        h.version, VERSION_STRING
    ));
    if h.version != VERSION_STRING {
        crate::warning!(
            lmp.console,
            "Restart file version does not match LAMMPS version"
        );
    }
    if h.atom_style != "sphere" {
        bail!(
            "read_restart of atom style {} is not supported by lmp-rs (only sphere)",
            h.atom_style
        );
    }
    if h.bonds {
        bail!("read_restart of a system with bonds is not supported by lmp-rs");
    }
    if h.triclinic {
        bail!("read_restart of a triclinic box is not yet implemented in lmp-rs");
    }
    if h.boxlo.len() != 3 || h.boxhi.len() != 3 || h.boundary.len() != 6 {
        return Err(corrupt());
    }
    // units first: they reset timestep and skin, which the file then overrides
    let u = crate::units::Units::new(&h.units)?;
    lmp.units = u;
    lmp.update.dt = u.dt;
    lmp.update.dt_default = true;
    lmp.neighbor.skin = u.skin;
    if let Some(dt) = h.dt {
        lmp.update.dt = dt;
        lmp.update.dt_default = false;
    }
    lmp.update.ntimestep = h.ntimestep;
    lmp.update.atime = h.atime;
    lmp.update.atimestep = h.atimestep;
    lmp.newton_pair = h.newton_pair;
    let dynamic = match h.atom_args.first().map(|s| s.as_str()) {
        None | Some("0") => false,
        Some("1") => true,
        Some(x) => bail!("Illegal atom_style sphere command: {}", x),
    };
    lmp.atom.style = Some(AtomStyle::Sphere { dynamic });
    lmp.console
        .println("  restoring atom style sphere from restart");
    lmp.atom.ntypes = h.ntypes;
    lmp.atom.map_user = h.map_user;
    if let Some(f) = h.sortfreq {
        lmp.atom.sortfreq = f;
    }
    if let Some(b) = h.sortbin {
        lmp.atom.sortbin = b;
    }
    lmp.comm.mode_multi = h.comm_multi;
    lmp.comm.cutghostuser = h.comm_cutoff;
    lmp.comm.ghost_velocity = h.comm_vel;
    {
        let d = &mut lmp.domain;
        d.dimension = h.dimension;
        let mut b = [[Face::P; 2]; 3];
        for k in 0..3 {
            b[k] = [face_of(h.boundary[2 * k])?, face_of(h.boundary[2 * k + 1])?];
        }
        d.set_boundary(b);
        for k in 0..3 {
            d.boxlo[k] = h.boxlo[k];
            d.boxhi[k] = h.boxhi[k];
        }
        if h.boundmin.len() == 6 {
            for k in 0..3 {
                if b[k][0] == Face::M {
                    d.minlo[k] = h.boundmin[2 * k];
                }
                if b[k][1] == Face::M {
                    d.minhi[k] = h.boundmin[2 * k + 1];
                }
            }
        }
    }
    let t = crate::commands::boxcmd::box_text(lmp);
    lmp.console.println(&format!("  orthogonal box = {}", t));
    lmp.domain.set_initial_box(false);
    lmp.domain.set_global_box();
    lmp.domain.box_exist = true;
    let grid = crate::output::runinfo::procgrid_line(lmp)?;
    lmp.console.println(&grid);
    // groups
    let ngroup = r.count()?;
    let mut names: Vec<Option<String>> = vec![None; lmp.groups.names.len()];
    let mut found = 0;
    let mut slot = 0;
    while found < ngroup {
        if slot >= names.len() {
            return Err(corrupt());
        }
        let n = r.count()?;
        if n > 0 {
            let s = r.take(n)?;
            let s = s.strip_suffix(&[0]).unwrap_or(s);
            names[slot] = Some(String::from_utf8_lossy(s).into_owned());
            found += 1;
        }
        slot += 1;
    }
    if names[0].as_deref() != Some("all") {
        return Err(corrupt());
    }
    lmp.groups.names = names;
    // per-type arrays
    loop {
        match r.i32()? {
            -1 => break,
            flag::MASS => bail!("Per-type masses are not supported by atom_style sphere"),
            _ => bail!("Invalid flag in type arrays section of restart file"),
        }
    }
    // force field
    loop {
        match r.i32()? {
            -1 => break,
            flag::PAIR => {
                let style = r.string()?;
                if style != "granular" {
                    bail!(
                        "read_restart of pair style {} is not yet implemented in lmp-rs (only granular)",
                        style
                    );
                }
                lmp.console
                    .println(&format!("  restoring pair style {} from restart", style));
                let nmodels = r.count()?;
                let models = (0..nmodels)
                    .map(|_| read_model(&mut r))
                    .collect::<Result<Vec<_>>>()?;
                crate::force::pair::pair_style(lmp, &["granular".to_string()])?;
                let n = lmp.atom.ntypes;
                let p = lmp.pair.as_mut().expect("just defined");
                // LAMMPS does not store the global cutoff; the restored style has 0, so
                // type pairs without their own cutoff get a zero cutoff (its init_one)
                p.global_cutoff = Some(0.0);
                for i in 1..=n {
                    for j in i..=n {
                        if r.i32()? != 0 {
                            let cut = r.f64()?;
                            let m = r.i32()?;
                            let mut s = *models
                                .get(m.max(0) as usize)
                                .filter(|_| m >= 0)
                                .ok_or_else(corrupt)?;
                            s.cutoff = (cut > 0.0).then_some(cut);
                            s.derive(ContactKind::Pair).map_err(|e| err!("{}", e))?;
                            p.spec[i * (n + 1) + j] = Some(s);
                            p.set[i * (n + 1) + j] = true;
                        }
                    }
                }
            }
            flag::BOND..=43 => {
                bail!("read_restart of bonded interactions is not supported by lmp-rs")
            }
            _ => bail!("Invalid flag in force field section of restart file"),
        }
    }
    // fix information
    let nglobal = r.count()?;
    let mut global = vec![];
    for _ in 0..nglobal {
        let id = r.string()?;
        let style = r.string()?;
        let size = r.count()?;
        r.take(size)?;
        global.push(PendingFix {
            id,
            style,
            ..Default::default()
        });
    }
    let nperatom = r.count()?;
    let mut peratom = vec![];
    for _ in 0..nperatom {
        let id = r.string()?;
        let style = r.string()?;
        r.i32()?;
        peratom.push(PendingFix {
            id,
            style,
            ..Default::default()
        });
    }
    // file layout
    loop {
        match r.i32()? {
            -1 => break,
            flag::MULTIPROC => {
                if r.i32()? != 0 {
                    bail!("read_restart of per-processor restart files is not yet implemented in lmp-rs");
                }
            }
            flag::MPIIO => {
                bail!("Reading from MPI-IO filename when MPIIO package is not installed")
            }
            flag::PROCSPERFILE => {
                r.i32()?;
            }
            _ => bail!("Invalid flag in layout section of restart file"),
        }
    }
    // atoms: one chunk per processor that wrote the file
    for _ in 0..h.nprocs {
        if r.i32()? != flag::PERPROC {
            return Err(corrupt());
        }
        let n = r.count()?;
        let buf = (0..n).map(|_| r.f64()).collect::<Result<Vec<f64>>>()?;
        unpack_atoms(lmp, &buf, &mut peratom)?;
    }
    if r.at != r.b.len() {
        return Err(corrupt());
    }
    let a = &mut lmp.atom;
    if a.nlocal() as i64 != h.natoms {
        bail!("Did not assign all restart atoms correctly");
    }
    a.natoms_total = a.nlocal() as u64;
    a.rebuild_map();
    if remap {
        let a = &mut lmp.atom;
        for i in 0..a.nlocal() {
            lmp.domain.remap(&mut a.x[i], &mut a.image[i]);
        }
    }
    lmp.console.println(&format!("  {} atoms", h.natoms));
    // the pair history goes straight to the neighbor list's first build
    if let Some(k) = peratom.iter().position(|f| f.id == NEIGH_ID) {
        let hist = &peratom[k].peratom;
        let mut keyed = vec![];
        for i in 0..lmp.atom.nlocal() {
            let t = lmp.atom.tag[i];
            if let Some(v) = hist.get(&t) {
                keyed.push((t, v.clone()));
            }
        }
        lmp.neighbor.restart_history = keyed;
    }
    lmp.restart.global = global;
    lmp.restart.peratom = peratom;
    lmp.restart.report_due = !lmp.restart.global.is_empty() || !lmp.restart.peratom.is_empty();
    lmp.console.println(&format!(
        "  read_restart CPU = {:.3} seconds",
        t0.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// `file*`: the restart file with the largest timestep in place of `*`.
fn newest_match(pattern: &str) -> Result<String> {
    let path = std::path::Path::new(pattern);
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let k = name.find('*').expect("caller checked");
    let (pre, post) = (&name[..k], &name[k + 1..]);
    let mut best: Option<(i64, String)> = None;
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let f = e.file_name().to_string_lossy().into_owned();
            if f.len() > pre.len() + post.len() && f.starts_with(pre) && f.ends_with(post) {
                let mid = &f[pre.len()..f.len() - post.len()];
                if let Ok(n) = mid.parse::<i64>() {
                    if best.as_ref().map(|b| n > b.0).unwrap_or(true) {
                        best = Some((n, f));
                    }
                }
            }
        }
    }
    match best {
        Some((_, f)) => Ok(dir.join(f).to_string_lossy().into_owned()),
        None => bail!("Found no restart file matching pattern"),
    }
}

/// The per-atom records of one PERPROC chunk (LAMMPS `AtomVec::unpack_restart`; what follows
/// the sphere fields is each per-atom fix's data, in the order of the fix list).
fn unpack_atoms(lmp: &mut Lammps, buf: &[f64], peratom: &mut [PendingFix]) -> Result<()> {
    let mut m = 0;
    while m < buf.len() {
        let len = buf[m];
        // compared as doubles: a huge length must not overflow `m + len`
        if !(len >= SPHERE_RECORD as f64) || len > (buf.len() - m) as f64 || len.fract() != 0.0 {
            return Err(corrupt());
        }
        let rec = &buf[m..m + len as usize];
        m += len as usize;
        let tag = unubuf(rec[4]);
        let itype = unubuf(rec[5]);
        if tag <= 0 || itype < 1 || itype as usize > lmp.atom.ntypes {
            return Err(corrupt());
        }
        let a = &mut lmp.atom;
        a.add(
            tag,
            itype as usize,
            [rec[1], rec[2], rec[3]],
            unpack_image(unubuf(rec[7])),
        );
        let i = a.nlocal() - 1;
        a.mask[i] = unubuf(rec[6]) as u32;
        a.v[i] = [rec[8], rec[9], rec[10]];
        a.radius[i] = rec[11];
        a.rmass[i] = rec[12];
        a.omega[i] = [rec[13], rec[14], rec[15]];
        let mut e = SPHERE_RECORD;
        for f in peratom.iter_mut() {
            let Some(&n) = rec.get(e) else {
                return Err(corrupt());
            };
            if !(n >= 1.0) || n > (rec.len() - e) as f64 || n.fract() != 0.0 {
                return Err(corrupt());
            }
            let vals = &rec[e + 1..e + n as usize];
            e += n as usize;
            f.peratom.insert(tag, vals.to_vec());
        }
    }
    Ok(())
}

/// Per-partner (partner tag, values) of one atom's NEIGH_HISTORY record.
pub fn neigh_partners(vals: &[f64], hsize: usize) -> Vec<(i64, &[f64])> {
    let mut out = vec![];
    let Some(&np) = vals.first() else {
        return out;
    };
    let np = np.max(0.0) as usize;
    for n in 0..np {
        let at = 1 + n * (hsize + 1);
        if at + hsize + 1 > vals.len() {
            break;
        }
        out.push((unubuf(vals[at]), &vals[at + 1..at + 1 + hsize]));
    }
    out
}

// --------------------------------------------------- claiming fix information after reading

fn reset_message(lmp: &mut Lammps, kind: &str, style: &str, id: &str) {
    lmp.console.println(&format!(
        "Resetting {} fix info from restart file:\n  fix style: {}, fix ID: {}",
        kind, style, id
    ));
}

/// A fix was just defined (LAMMPS `Modify::add_fix`): hand it its restart data.
pub fn fix_created(lmp: &mut Lammps, id: &str) {
    let Some(k) = lmp.modify.find_fix(id) else {
        return;
    };
    let fx = lmp.modify.fixes[k].clone();
    let style = fx.borrow().base().style.clone();
    if let Some(g) = lmp
        .restart
        .global
        .iter_mut()
        .find(|g| g.id == id && g.style == style)
    {
        g.used = true;
        reset_message(lmp, "global", &style, id);
    }
    let Some(p) = lmp
        .restart
        .peratom
        .iter()
        .position(|p| p.id == id && p.style == style)
    else {
        return;
    };
    lmp.restart.peratom[p].used = true;
    {
        let data = &lmp.restart.peratom[p].peratom;
        let mut b = fx.borrow_mut();
        for i in 0..lmp.atom.nlocal() {
            let t = lmp.atom.tag[i];
            if let Some(v) = data.get(&t) {
                b.unpack_restart(t, v);
            }
        }
    }
    reset_message(lmp, "peratom", &style, id);
}

/// Start of `init` (LAMMPS `PairGranular::init_style` creating its history fix): the
/// pair's history fix claims its restart data.
pub fn before_pair_init(lmp: &mut Lammps) {
    let history = match lmp.pair.as_ref() {
        Some(p) if p.style == Style::Granular => p.spec.iter().flatten().any(|s| {
            s.derive(ContactKind::Pair)
                .map(|m| m.history_size() > 0)
                .unwrap_or(false)
        }),
        _ => false,
    };
    if !history {
        return;
    }
    if let Some(g) = lmp
        .restart
        .global
        .iter_mut()
        .find(|g| g.id == NEIGH_ID && !g.used)
    {
        g.used = true;
        reset_message(lmp, "global", NEIGH_STYLE, NEIGH_ID);
    }
    if let Some(g) = lmp
        .restart
        .peratom
        .iter_mut()
        .find(|g| g.id == NEIGH_ID && !g.used)
    {
        g.used = true;
        reset_message(lmp, "peratom", NEIGH_STYLE, NEIGH_ID);
    }
}

/// After the pair's init (LAMMPS `Modify::init` on the first init after read_restart):
/// which restart fix information was claimed; the rest is dropped.
pub fn after_pair_init(lmp: &mut Lammps) {
    if !lmp.restart.report_due {
        return;
    }
    lmp.restart.report_due = false;
    if !lmp
        .restart
        .peratom
        .iter()
        .any(|f| f.id == NEIGH_ID && f.used)
    {
        // an unclaimed pair history is dropped
        lmp.neighbor.restart_history.clear();
    }
    for (kind, list) in [
        ("global", std::mem::take(&mut lmp.restart.global)),
        ("peratom", std::mem::take(&mut lmp.restart.peratom)),
    ] {
        if list.is_empty() {
            continue;
        }
        if list.iter().all(|f| f.used) {
            lmp.console.println(&format!(
                "All restart file {} fix info was re-assigned",
                kind
            ));
        } else {
            lmp.console
                .println(&format!("Unused restart file {} fix info:", kind));
            for f in list.iter().filter(|f| !f.used) {
                lmp.console
                    .println(&format!("  fix style: {}, fix ID: {}", f.style, f.id));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_flags_round_trip() {
        for im in [[0, 0, 0], [-1, 2, -511], [511, -512, 3]] {
            assert_eq!(unpack_image(pack_image(im)), im);
        }
        assert_eq!(pack_image([0, -1, 0]), 537394688);
    }

    #[test]
    fn star_is_the_timestep() {
        assert_eq!(file_name("r.*.bin", 300), "r.300.bin");
        assert_eq!(file_name("r.bin", 300), "r.bin");
    }
}
