//! The `thermo_modify` command.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{bail, err};

pub fn thermo_modify(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    let computes = lmp.output.thermo.modify(w)?;
    // temp / press name computes (LAMMPS Thermo::modify_params), applied in order: they
    // redirect the style's slot, and with it any c_ID column sharing that slot
    for (kw, id) in &computes {
        let th = &lmp.output.thermo;
        if kw == "temp" {
            let Some(slot) = th.temp_slot else {
                bail!("Thermo style does not use temp");
            };
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Could not find thermo_modify temperature compute {}", id))?;
            let c = lmp.modify.computes[k].clone();
            let group = c
                .temperature_group()
                .ok_or_else(|| err!("Thermo_modify compute {} does not compute temperature", id))?;
            if group != 1 {
                crate::warning!(
                    lmp.console,
                    "Temperature for thermo pressure is not for group all"
                );
            }
            // the pressure compute of the style (or thermo_press) follows the temperature
            let th = &lmp.output.thermo;
            let press = match th.press_slot.or(th.pressv_slot) {
                Some(p) => th.slots[p].0.clone(),
                None => "thermo_press".to_string(),
            };
            if let Some(p) = lmp.modify.find_compute(&press) {
                lmp.modify.computes[p].reset_temperature(id);
            }
            lmp.output.thermo.slots[slot].0 = id.clone();
        } else {
            if th.press_slot.is_none() && th.pressv_slot.is_none() {
                bail!("Thermo style does not use press");
            }
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Could not find thermo_modify pressure compute {}", id))?;
            if !is_pressure(&lmp.modify.computes[k]) {
                bail!("Thermo_modify compute {} does not compute pressure", id);
            }
            let th = &mut lmp.output.thermo;
            for slot in [th.press_slot, th.pressv_slot].into_iter().flatten() {
                th.slots[slot].0 = id.clone();
            }
        }
    }
    Ok(())
}

/// Whether a compute is a pressure compute (LAMMPS `pressflag`).
fn is_pressure(c: &crate::modify::ComputeRef) -> bool {
    c.style() == "pressure"
}
