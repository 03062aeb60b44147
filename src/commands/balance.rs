//! `balance thresh style args [keywords]` (LAMMPS `Balance::command`) on one rank per world:
//! the whole box is the one sub-domain, so the imbalance factor is always 1 and no cut moves.
//! The command still does what LAMMPS does around the balancing: the `Balancing ...` line,
//! a system init (pair mixing, the `Neighbor list info` block when it changed), atoms wrapped
//! into the box and lost ones dropped; when the threshold does not exceed 1 (LAMMPS balances
//! unless `imbalance < thresh`), the statistics block LAMMPS prints after a rebalance.
//! Keywords `weight` and `out` stop with an error; `sort` is accepted (one rank sends nothing).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

#[derive(Clone, Copy, PartialEq)]
enum Style {
    None,
    Xyz,
    Shift,
    Rcb,
}

/// Checks a `shift` dimension string as LAMMPS does (`x`, `y`, `z` each at most once, no
/// `z` in 2d); `what` is `Balance` or `Fix balance`.
pub fn check_shift_string(lmp: &Lammps, s: &str, what: &str) -> Result<()> {
    let b = s.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        let dup = b[i + 1..].contains(&c);
        if !matches!(c, b'x' | b'y' | b'z') || (c == b'z' && lmp.domain.dimension == 2) || dup {
            bail!("{} shift string {} is invalid", what, s);
        }
    }
    Ok(())
}

/// LAMMPS `Balance::shift` works in lamda coordinates: every position goes to lamda and
/// back (`x2lamda`, `lamda2x`), which can move it by an ulp.
pub fn lamda_round_trip(lmp: &mut Lammps) {
    let nl = lmp.atom.nlocal();
    let x = &mut lmp.atom.x[..nl];
    lmp.domain.x2lamda_all(x);
    lmp.domain.lamda2x_all(x);
}

/// The optional keywords of `balance` and `fix balance` (LAMMPS `Balance::options`).
pub fn options(w: &[String], mut i: usize) -> Result<()> {
    while i < w.len() {
        match w[i].as_str() {
            "weight" => bail!("(fix) balance weight is not yet implemented in lmp-rs"),
            "sort" => {
                let Some(v) = w.get(i + 1) else {
                    bail!("Illegal (fix) balance sort command: missing argument(s)");
                };
                args::logical(v)?;
                i += 2;
            }
            "out" => {
                if w.get(i + 1).is_none() {
                    bail!("Illegal (fix) balance out command: missing argument(s)");
                }
                bail!("(fix) balance out is not yet implemented in lmp-rs");
            }
            k => bail!("Unknown (fix) balance keyword {}", k),
        }
    }
    Ok(())
}

pub fn balance(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Balance command before simulation box is defined");
    }
    lmp.console.println("Balancing ...");
    if w.len() < 2 {
        bail!("Illegal balance command: missing argument(s)");
    }
    let thresh = args::numeric(&w[0])?;
    let mut style = Style::None;
    let set = |s: Style, style: &mut Style| -> Result<()> {
        if *style != Style::None && (*style != s || s != Style::Xyz) {
            bail!("Must not combine multiple balancing styles");
        }
        *style = s;
        Ok(())
    };
    let mut i = 1;
    while i < w.len() {
        match w[i].as_str() {
            d @ ("x" | "y" | "z") => {
                set(Style::Xyz, &mut style)?;
                let Some(next) = w.get(i + 1) else {
                    bail!("Illegal balance {} command: missing argument(s)", d);
                };
                if d == "z" && lmp.domain.dimension == 2 {
                    bail!("Cannot balance in z dimension for 2d simulation");
                }
                // one rank per dimension: no user cut positions to read after the letter
                i += if next == "uniform" { 2 } else { 1 };
            }
            "shift" => {
                set(Style::Shift, &mut style)?;
                if i + 4 > w.len() {
                    bail!("Illegal balance shift command: missing argument(s)");
                }
                if w[i + 1].len() > 3 {
                    bail!("Illegal balance shift command");
                }
                let niter = args::inumeric(&w[i + 2])?;
                if niter <= 0 {
                    bail!("Illegal balance shift value {}", w[i + 2]);
                }
                let stop = args::numeric(&w[i + 3])?;
                if stop < 1.0 {
                    bail!("Illegal balance stop threshold value {}", w[i + 3]);
                }
                check_shift_string(lmp, &w[i + 1], "Balance")?;
                i += 4;
            }
            "rcb" => {
                set(Style::Rcb, &mut style)?;
                bail!("Balance rcb cannot be used with comm_style brick");
            }
            _ => break,
        }
    }
    options(w, i)?;
    crate::run::init(lmp)?;
    if crate::output::runinfo::cutghost(lmp) == 0.0 {
        crate::warning!(
            lmp.console,
            "Communication cutoff is 0.0. No ghost atoms will be generated. Energies and forces may be wrong and atoms may get lost."
        );
    }
    crate::atom::wrap_and_exchange(&mut lmp.atom, &mut lmp.domain);
    // one sub-domain: the imbalance factor is 1 before and after
    if 1.0 < thresh {
        return Ok(());
    }
    let natoms = lmp.atom.nlocal() as f64;
    let niter = if style == Style::Shift { 1 } else { 0 };
    if style == Style::Shift && natoms > 0.0 {
        lamda_round_trip(lmp);
    }
    let g = |v: f64| crate::fmt::fmt_g(v, 6);
    let mut s = String::from(" rebalancing time: 0.000 seconds\n");
    s += &format!("  iteration count = {}\n", niter);
    s += &format!(
        "  initial/final maximal load/proc = {} {}\n",
        g(natoms),
        g(natoms)
    );
    s += "  initial/final imbalance factor  = 1 1\n";
    s += "  x cuts: 0 1\n  y cuts: 0 1\n  z cuts: 0 1";
    lmp.console.println(&s);
    Ok(())
}
