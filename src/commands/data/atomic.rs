//! The `atom_style atomic` parts of `read_data` / `write_data` (LAMMPS `AtomVecAtomic`:
//! Atoms columns `id type x y z [ix iy iz]`, Velocities `id vx vy vz`, per-type masses in a
//! `Masses` section).
//!
//! Room: only what differs from sphere files; the header, box, section keywords and the
//! counting around the sections stay in the parent module.
use super::{is_type, nwords_before_comment, one, words, Header, Lines, Opts, CHUNK, EPSILON};
use crate::error::Result;
use crate::fmt::write_shortest;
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

/// The Atoms section of an atomic system (LAMMPS `Atom::data_atoms` + `AtomVecAtomic`).
pub(super) fn atoms(
    lmp: &mut Lammps,
    lines: &mut Lines,
    o: &Opts,
    h: &Header,
    reset_image: &mut [bool; 3],
) -> Result<()> {
    lmp.console.println("  reading atoms ...");
    fit_mass_arrays(lmp);
    let dom = lmp.domain.clone();
    let ntypes = lmp.atom.ntypes as i64;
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
    let mut nwords = 0;
    for i in 0..natoms {
        let line = lines.need()?;
        let at = lines.at();
        let w = words(&line);
        if i % CHUNK == 0 {
            nwords = nwords_before_comment(&w);
            if nwords != NWORDS_ATOM && nwords != NWORDS_ATOM + 3 {
                bail!(
                    "Incorrect format in Atoms section of data file: {}{}",
                    line,
                    at
                );
            }
        }
        if w.is_empty() || w[0].starts_with('#') {
            continue;
        }
        if w.len() < nwords || (w.len() > nwords && !w[nwords].starts_with('#')) {
            bail!(
                "Incorrect format in Atoms section of data file: {}{}",
                line,
                at
            );
        }
        let oneerr = |e: crate::error::LmpError| one(err!("{}{}", e.msg, at));
        let mut image = [0i32; 3];
        if nwords == NWORDS_ATOM + 3 {
            for k in 0..3 {
                image[k] = args::inumeric(w[NWORDS_ATOM + k]).map_err(oneerr)? as i32;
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
            x[k] = args::numeric(w[2 + k]).map_err(oneerr)?;
        }
        if let Some(s) = o.shift {
            for k in 0..3 {
                x[k] += s[k];
            }
        }
        dom.remap(&mut x, &mut image);
        let coord = if tri { dom.x2lamda(&x) } else { x };
        if !(0..3).all(|k| coord[k] >= sublo[k] && coord[k] < subhi[k]) {
            continue;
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
        lmp.atom.add(tag + o.id_offset, itype as usize, x, image);
    }
    Ok(())
}

/// The Velocities section of an atomic system (`id vx vy vz`).
pub(super) fn velocities(lmp: &mut Lammps, lines: &mut Lines, o: &Opts, h: &Header) -> Result<()> {
    lmp.console.println("  reading velocities ...");
    let natoms = h.natoms.max(0) as usize;
    let max_tag = lmp.atom.max_tag();
    let mut nwords = 0;
    for i in 0..natoms {
        let line = lines.need()?;
        let at = lines.at();
        let w = words(&line);
        if i % CHUNK == 0 {
            nwords = nwords_before_comment(&w);
            if nwords != NWORDS_VEL {
                bail!(
                    "Incorrect format in Velocities section of data file: {}{}",
                    line,
                    at
                );
            }
        }
        if w.is_empty() || w[0].starts_with('#') {
            continue;
        }
        if w.len() < nwords || (w.len() > nwords && !w[nwords].starts_with('#')) {
            bail!(
                "Incorrect format in Velocities section of data file: {}{}",
                line,
                at
            );
        }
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
        let mut v = [0.0; 3];
        for k in 0..3 {
            v[k] = args::numeric(w[1 + k]).map_err(oneerr)?;
        }
        if let Some(m) = lmp.atom.map(tag) {
            lmp.atom.v[m] = v;
        }
    }
    lmp.console.println(&format!("  {} velocities", natoms));
    Ok(())
}

/// `Masses` (LAMMPS `WriteData::type_arrays`: every type, `{:.16g}`; unset masses are 0).
pub(super) fn write_masses(lmp: &Lammps, s: &mut String) {
    let a = &lmp.atom;
    s.push_str("\nMasses\n\n");
    for t in 1..=a.ntypes {
        let m = a.type_mass.get(t).copied().unwrap_or(0.0);
        s.push_str(&format!("{} ", t));
        crate::fmt::write_g(s, m, 16);
        s.push('\n');
    }
}

/// `Atoms # atomic` and `Velocities` (coordinates and velocities in shortest round trip).
pub(super) fn write_atoms(lmp: &Lammps, s: &mut String) {
    let a = &lmp.atom;
    s.push_str("\nAtoms # atomic\n\n");
    for i in 0..a.nlocal() {
        s.push_str(&format!("{} {}", a.tag[i], a.type_[i]));
        for k in 0..3 {
            s.push(' ');
            write_shortest(s, a.x[i][k]);
        }
        let im = a.image[i];
        s.push_str(&format!(" {} {} {}\n", im[0], im[1], im[2]));
    }
    s.push_str("\nVelocities\n\n");
    for i in 0..a.nlocal() {
        s.push_str(&a.tag[i].to_string());
        for k in 0..3 {
            s.push(' ');
            write_shortest(s, a.v[i][k]);
        }
        s.push('\n');
    }
}
