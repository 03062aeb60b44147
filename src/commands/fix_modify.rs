//! `fix_modify ID keyword value ...` (LAMMPS `Fix::modify_params`): `energy yes|no` adds
//! the fix's global energy to the potential energy (fixes with an energy: spring/self);
//! `virial no`, and `respa N` for fixes with rRESPA levels (spring/self; no effect under
//! run_style verlet, the only one lmp-rs has). Other keywords are LAMMPS's errors, or
//! lmp-rs's where LAMMPS would do something lmp-rs does not.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

/// Fix styles whose energy or virial LAMMPS can add to thermo but lmp-rs cannot yet.
const ENERGY_NOT_YET: &[&str] = &["gravity", "addforce"];
const VIRIAL_NOT_YET: &[&str] = &["addforce"];
const RESPA_STYLES: &[&str] = &["spring/self"];

pub fn fix_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal fix_modify command: missing argument(s)");
    }
    let Some(k) = lmp.modify.find_fix(&w[0]) else {
        bail!("Could not find fix_modify ID {}", w[0]);
    };
    let fix = lmp.modify.fixes[k].clone();
    let mut f = fix.borrow_mut();
    let (id, style) = (f.base().id.clone(), f.base().style.clone());
    let mut i = 1;
    while i < w.len() {
        let kw = w[i].as_str();
        let value = |n: usize| -> Result<&String> {
            match w.get(i + n) {
                Some(v) => Ok(v),
                None => bail!("Illegal fix_modify {} command: missing argument(s)", kw),
            }
        };
        match kw {
            "energy" => {
                let on = args::logical(value(1)?)?;
                if on && !f.energy_global() {
                    if ENERGY_NOT_YET.contains(&style.as_str()) {
                        bail!(
                            "fix_modify energy yes for fix {} is not yet implemented in lmp-rs",
                            style
                        );
                    }
                    bail!(
                        "Fix {} {} does not support fix_modify energy command",
                        id,
                        style
                    );
                }
                f.set_thermo_energy(on);
                i += 2;
            }
            "virial" => {
                if args::logical(value(1)?)? {
                    if VIRIAL_NOT_YET.contains(&style.as_str()) {
                        bail!(
                            "fix_modify virial yes for fix {} is not yet implemented in lmp-rs",
                            style
                        );
                    }
                    bail!(
                        "Fix {} {} does not support fix_modify virial command",
                        id,
                        style
                    );
                }
                i += 2;
            }
            "respa" => {
                let v = value(1)?;
                if !RESPA_STYLES.contains(&style.as_str()) {
                    bail!(
                        "fix_modify respa for fix {} is not yet implemented in lmp-rs",
                        style
                    );
                }
                if args::inumeric(v)? < 0 {
                    bail!("Illegal fix_modify respa command");
                }
                i += 2;
            }
            "dynamic/dof" => bail!("fix_modify dynamic/dof is not yet implemented in lmp-rs"),
            _ => bail!(
                "Fix {} {} does not support fix_modify {} command",
                id,
                style,
                kw
            ),
        }
    }
    Ok(())
}
