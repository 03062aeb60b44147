//! `write_data` (LAMMPS `WriteData`, spec formats.md §4): init, wrap, exchange, then the header,
//! optional pair coefficients, `Atoms # sphere` (or `# atomic` with `Masses`), `Velocities`, every
//! float in shortest round-trip form.
use crate::commands::read_data::MY_4PI3;
use crate::commands::read_data::VERSION;
use crate::error::sys_error;
use crate::error::Result;
use crate::fmt::write_shortest;
use crate::lammps::Lammps;
use crate::{bail, err_one};

/// Which pair coefficient table `write_data` writes (`pair ii` or `pair ij`).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum PairFlag {
    II,
    IJ,
}

/// `write_data file [nocoeff] [nofix] [nolabelmap] [pair ii|ij] [types numeric|labels]`.
pub fn write_data(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Write_data command before simulation box is defined");
    }
    if w.is_empty() {
        bail!("Illegal write_data command: missing argument(s)");
    }
    let file = match w[0].find('*') {
        Some(_) => w[0].replacen('*', &lmp.update.ntimestep.to_string(), 1),
        None => w[0].clone(),
    };
    let mut pairflag = PairFlag::II;
    let mut coeff = true;
    let mut noinit = false;
    let mut i = 1;
    while i < w.len() {
        match w[i].as_str() {
            "pair" => {
                match w.get(i + 1).map(|s| s.as_str()) {
                    Some("ii") => pairflag = PairFlag::II,
                    Some("ij") => pairflag = PairFlag::IJ,
                    Some(s) => bail!("Unknown write_data pair option: {}", s),
                    None => bail!("Illegal write_data pair command: missing argument(s)"),
                }
                i += 2;
            }
            "noinit" => {
                noinit = true;
                i += 1;
            }
            "nocoeff" => {
                coeff = false;
                i += 1;
            }
            "nofix" | "nolabelmap" => i += 1,
            "types" => {
                match w.get(i + 1).map(|s| s.as_str()) {
                    Some("numeric") => {}
                    Some("labels") => {
                        bail!("write_data types labels (type labels) is not yet implemented in lmp-rs")
                    }
                    Some(s) => bail!("Unknown write_data types option: {}", s),
                    None => bail!("Illegal write_data types command: missing argument(s)"),
                }
                i += 2;
            }
            "triclinic/general" => {
                bail!("write_data triclinic/general is not yet implemented in lmp-rs")
            }
            k => bail!("Unknown write_data keyword: {}", k),
        }
    }
    if !noinit {
        lmp.console.println("System init for write_data ...");
        crate::run::init(lmp)?;
        if lmp.neighbor.cutneighmax == 0.0 && lmp.comm.cutghostuser == 0.0 {
            crate::warning!(
                lmp.console,
                "Communication cutoff is 0.0. No ghost atoms will be generated. Energies and forces may be wrong and atoms may get lost."
            );
        }
        crate::atom::wrap_and_exchange(&mut lmp.atom, &mut lmp.domain);
    }
    let (text, warnings) = data_text(lmp, pairflag, coeff)?;
    for w in warnings {
        crate::warning!(lmp.console, "{}", w);
    }
    // whole or not at all: a kill during the write leaves the previous file
    crate::lineio::write_whole(&file, text.as_bytes()).map_err(|e| match e {
        crate::lineio::WriteError::Open(e) => {
            err_one!("Cannot open data file {}: {}", file, sys_error(&e))
        }
        crate::lineio::WriteError::Write(e) => {
            err_one!("Error writing data file {}: {}", file, sys_error(&e))
        }
    })?;
    Ok(())
}

/// The whole data file as text, and the warnings LAMMPS prints while writing it.
pub fn data_text(
    lmp: &Lammps,
    pairflag: PairFlag,
    coeff: bool,
) -> Result<(String, Vec<&'static str>)> {
    let mut warnings: Vec<&'static str> = vec![];
    let a = &lmp.atom;
    let nlocal = a.nlocal();
    if nlocal as u64 != a.natoms_total
        && lmp.output.thermo.lost == crate::output::thermo::Lost::Error
    {
        bail!("Atom count is inconsistent, cannot write data file");
    }
    let d = &lmp.domain;
    let mut s = String::with_capacity(256 + nlocal * 200);
    s.push_str(&format!(
        "LAMMPS data file via write_data, version {}, timestep = {}, units = {}\n\n",
        VERSION, lmp.update.ntimestep, lmp.units.style
    ));
    s.push_str(&format!(
        "{} atoms\n{} atom types\n\n",
        a.natoms_total, a.ntypes
    ));
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        write_shortest(&mut s, d.boxlo[k]);
        s.push(' ');
        write_shortest(&mut s, d.boxhi[k]);
        s.push_str(&format!(" {}lo {}hi\n", name, name));
    }
    if d.triclinic {
        write_shortest(&mut s, d.xy);
        s.push(' ');
        write_shortest(&mut s, d.xz);
        s.push(' ');
        write_shortest(&mut s, d.yz);
        s.push_str(" xy xz yz\n");
    }
    let is_atomic = a.style == Some(crate::atom::AtomStyle::Atomic);
    if is_atomic {
        write_atomic_masses(lmp, &mut s);
    }
    if coeff {
        if let Some(p) = &lmp.pair {
            if p.style == crate::force::pair::Style::Zero {
                let nt = a.ntypes;
                let cut = p.global_cutoff.unwrap_or(0.0);
                match pairflag {
                    PairFlag::II => {
                        // LAMMPS Pair::mixed_flag: an explicitly set I != J pair means the
                        // Pair Coeffs (I I only) section cannot reproduce every pair
                        let explicit_ij =
                            (1..=nt).any(|t| (t + 1..=nt).any(|u| p.set[t * (nt + 1) + u]));
                        if explicit_ij {
                            warnings.push("Not all mixed pair coeffs generated from mixing. Use write_data with 'pair ij' option to store all pair coeffs.");
                        }
                        s.push_str("\nPair Coeffs # zero\n\n");
                        for t in 1..=nt {
                            s.push_str(&format!("{}\n", t));
                        }
                    }
                    PairFlag::IJ => {
                        s.push_str("\nPairIJ Coeffs # zero\n\n");
                        for t in 1..=nt {
                            for u in t..=nt {
                                s.push_str(&format!("{} {} {}\n", t, u, crate::fmt::fmt_g(cut, 6)));
                            }
                        }
                    }
                }
            }
        }
    }
    if nlocal > 0 && is_atomic {
        write_atomic_atoms(lmp, &mut s);
    } else if nlocal > 0 {
        s.push_str("\nAtoms # sphere\n\n");
        for i in 0..nlocal {
            let r = a.radius[i];
            let density = if r != 0.0 {
                a.rmass[i] / (MY_4PI3 * r * r * r)
            } else {
                a.rmass[i]
            };
            // LAMMPS AtomVec::write_data: per-atom scalars (diameter, density) with {:.16},
            // per-atom vectors (x) with {} (shortest round trip)
            s.push_str(&format!("{} {} ", a.tag[i], a.type_[i]));
            crate::fmt::write_g(&mut s, r * 2.0, 16);
            s.push(' ');
            crate::fmt::write_g(&mut s, density, 16);
            for k in 0..3 {
                s.push(' ');
                write_shortest(&mut s, a.x[i][k]);
            }
            let im = a.image[i];
            s.push_str(&format!(" {} {} {}\n", im[0], im[1], im[2]));
        }
        s.push_str("\nVelocities\n\n");
        for i in 0..nlocal {
            s.push_str(&a.tag[i].to_string());
            for k in 0..3 {
                s.push(' ');
                write_shortest(&mut s, a.v[i][k]);
            }
            for k in 0..3 {
                s.push(' ');
                write_shortest(&mut s, a.omega[i][k]);
            }
            s.push('\n');
        }
    }
    Ok((s, warnings))
}

// atom_style atomic (LAMMPS `AtomVecAtomic`)

/// `Masses` (LAMMPS `WriteData::type_arrays`: every type, `{:.16g}`; unset masses are 0).
fn write_atomic_masses(lmp: &Lammps, s: &mut String) {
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
fn write_atomic_atoms(lmp: &Lammps, s: &mut String) {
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
