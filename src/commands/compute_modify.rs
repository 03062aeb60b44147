//! `compute_modify ID extra/dof N | dynamic/dof yes|no` (LAMMPS `Compute::modify_params`):
//! the degrees of freedom a temperature compute subtracts (default: the dimension) and
//! whether it recounts its atoms at every evaluation (default no: counted at each init, so
//! atoms poured or lost during a run count from the next run on). lmp-rs keeps these per
//! group of the temperature compute (`Update::dof_settings`); other computes accept them
//! without effect, as LAMMPS's do.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{args, bail};

pub fn compute_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 2 {
        bail!("Illegal compute_modify command: missing argument(s)");
    }
    let Some(k) = lmp.modify.find_compute(&w[0]) else {
        bail!("Could not find compute_modify ID {}", w[0]);
    };
    let c = lmp.modify.computes[k].clone();
    let dim = lmp.domain.dimension as f64;
    let group = c.temperature_group();
    let mut i = 1;
    while i < w.len() {
        let kw = w[i].as_str();
        let Some(v) = w.get(i + 1) else {
            bail!("Illegal compute_modify {} command: missing argument(s)", kw);
        };
        match kw {
            "extra/dof" => {
                let extra = args::numeric(v)?;
                if let Some(g) = group {
                    lmp.update.dof_settings.entry(g).or_insert((false, dim)).1 = extra;
                }
            }
            "dynamic/dof" => {
                let dynamic = args::logical(v)?;
                if let Some(g) = group {
                    lmp.update.dof_settings.entry(g).or_insert((false, dim)).0 = dynamic;
                }
            }
            _ => bail!(
                "Compute {} {} does not support compute_modify {} command",
                c.id(),
                c.style(),
                kw
            ),
        }
        i += 2;
    }
    Ok(())
}
