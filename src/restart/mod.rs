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
mod claim;
mod read;
mod write;

pub use claim::{after_pair_init, before_pair_init, fix_created};
pub use read::read_restart;
pub use write::restart_bytes;

use crate::domain::Face;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{bail, err_one};
use std::collections::HashMap;

pub(crate) const MAGIC: &[u8; 16] = b"LammpS RestartT\0";

pub(crate) const ENDIAN: i32 = 1;

pub(crate) const FORMAT_REVISION: i32 = 3;

pub(crate) const VERSION_STRING: &str = "22 Jul 2025";

/// The pair history fix pair granular creates (LAMMPS `FixNeighHistory`).
pub(crate) const NEIGH_ID: &str = "NEIGH_HISTORY_GRANULAR";

pub(crate) const NEIGH_STYLE: &str = "NEIGH_HISTORY";

/// Doubles of a sphere atom record before any fix data: length, x, tag, type, mask,
/// image, v, radius, rmass, omega.
pub(crate) const SPHERE_RECORD: usize = 16;

/// Header and section flags (LAMMPS `lmprestart.h`, in enum order; all listed, some are
/// only reached as ranges).
#[allow(dead_code)]
pub(crate) mod flag {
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

pub(crate) fn face_code(f: Face) -> i32 {
    match f {
        Face::P => 0,
        Face::F => 1,
        Face::S => 2,
        Face::M => 3,
    }
}

pub(crate) fn face_of(c: i32) -> Result<Face> {
    Ok(match c {
        0 => Face::P,
        1 => Face::F,
        2 => Face::S,
        3 => Face::M,
        _ => bail!("Invalid flag in header section of restart file"),
    })
}

/// LAMMPS packs image flags into one int: 10 bits per dimension, offset 512.
pub(crate) fn pack_image(im: [i32; 3]) -> i64 {
    let m = |v: i32| ((v + 512) & 1023) as i64;
    (m(im[2]) << 20) | (m(im[1]) << 10) | m(im[0])
}

pub(crate) fn unpack_image(v: i64) -> [i32; 3] {
    [
        (v & 1023) as i32 - 512,
        ((v >> 10) & 1023) as i32 - 512,
        ((v >> 20) & 1023) as i32 - 512,
    ]
}

pub(crate) fn ubuf(v: i64) -> f64 {
    f64::from_bits(v as u64)
}

pub(crate) fn unubuf(v: f64) -> i64 {
    v.to_bits() as i64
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
            crate::error::sys_error(&e)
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
        crate::atom::wrap_and_exchange(&mut lmp.atom, &mut lmp.domain);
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
