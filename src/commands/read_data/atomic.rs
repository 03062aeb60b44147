//! The `atom_style atomic` parts of `read_data` (LAMMPS `AtomVecAtomic`:
//! Atoms columns `id type x y z [ix iy iz]`, Velocities `id vx vy vz`, per-type masses in a
//! `Masses` section).
//!
//! Room: only what differs from sphere files; the header, box, section keywords and the
//! counting around the sections stay in the parent module.
use super::{is_type, nwords_before_comment, words, Header, Lines, Opts};
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail, err, err_one};

/// `size_data_atom` and `size_data_vel` of atom_style atomic.
const NWORDS_ATOM: usize = 5;
const NWORDS_VEL: usize = 4;

/// The per-type mass arrays sized for the current number of types (LAMMPS
/// `Atom::allocate_type_arrays`: new types start unset).
pub(super) fn fit_mass_arrays(lmp: &mut Lammps) {
    let a = &mut lmp.atom;
    let n = a.ntypes + 1;
    if a.type_mass.len() < n {
        a.type_mass.resize(n, 0.0);
        a.type_mass_set.resize(n, false);
    }
}

/// The `Masses` section: one `type mass` line per atom type of the file (LAMMPS
/// `ReadData::mass` + `Atom::set_mass`), with the type offset of `read_data offset`.
pub(super) fn masses(lmp: &mut Lammps, lines: &mut Lines, o: &Opts, h: &Header) -> Result<()> {
    fit_mass_arrays(lmp);
    const WHERE: &str = "Masses section of data file";
    for _ in 0..h.ntypes {
        let line = lines.need()?;
        let at = lines.at();
        let w = words(&line);
        if nwords_before_comment(&w) != 2 {
            bail!("Invalid format in {}: {}{}", WHERE, line, at);
        }
        let trimmed = line.trim_matches([' ', '\t', '\r', '\n', '\x0c']);
        let itype = match is_type(w[0]) {
            0 => args::inumeric(w[0]).map_err(|e| err!("{}{}", e.msg, at))?,
            1 => bail!("Invalid atom type in {}: {}{}", WHERE, trimmed, at),
            _ => return Err(err_one!("Invalid {}: {}{}", WHERE, trimmed, at)),
        } + o.toffset;
        if itype < 1 || itype > lmp.atom.ntypes as i64 {
            bail!(
                "Invalid atom type {} in {}: {}{}",
                itype,
                WHERE,
                trimmed,
                at
            );
        }
        let m = args::numeric(w[1]).map_err(|e| err!("{}{}", e.msg, at))?;
        if m <= 0.0 || m.is_nan() {
            bail!(
                "Invalid mass value {} in {}: {}{}",
                crate::fmt::shortest(m),
                WHERE,
                trimmed,
                at
            );
        }
        let a = &mut lmp.atom;
        a.type_mass[itype as usize] = m;
        a.type_mass_set[itype as usize] = true;
    }
    lmp.atom.sync_type_mass();
    Ok(())
}

/// The Atoms section of an atomic system (LAMMPS `Atom::data_atoms` + `AtomVecAtomic`):
/// `id type x y z [ix iy iz]`, no per-style values.
pub(super) fn atoms(
    lmp: &mut Lammps,
    lines: &mut Lines,
    o: &Opts,
    h: &Header,
    reset_image: &mut [bool; 3],
) -> Result<()> {
    fit_mass_arrays(lmp);
    super::read_atoms(
        lmp,
        lines,
        o,
        h,
        reset_image,
        NWORDS_ATOM,
        |_, _, _| Ok(()),
        |_, _, _| {},
    )
}

/// The Velocities section of an atomic system (`id vx vy vz`).
pub(super) fn velocities(lmp: &mut Lammps, lines: &mut Lines, o: &Opts, h: &Header) -> Result<()> {
    super::read_velocities(lmp, lines, o, h, NWORDS_VEL, |a, m, v| {
        a.v[m] = [v[0], v[1], v[2]];
    })
}
