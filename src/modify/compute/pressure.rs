//! `compute pressure`: scalar and tensor from a temperature compute and the virial.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::temp::temperature;
use crate::modify::compute::Base;
use crate::modify::Compute;
use crate::{bail, err};

/// Pressure scalar of ComputePressure::compute_scalar from temperature `t` with `dof`
/// degrees of freedom and the virial.
pub fn pressure_scalar(lmp: &Lammps, t: f64, dof: f64, vir: &[f64; 6]) -> f64 {
    let inv_volume = 1.0 / lmp.domain.volume();
    let nktv2p = lmp.units.nktv2p;
    let boltz = lmp.units.boltz;
    if lmp.domain.dimension == 3 {
        (dof * boltz * t + vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * nktv2p
    } else {
        (dof * boltz * t + vir[0] + vir[1]) / 2.0 * inv_volume * nktv2p
    }
}

/// Pressure tensor of ComputePressure::compute_vector (xx yy zz xy xz yz).
pub fn pressure_tensor(lmp: &Lammps, ke: &[f64; 6], vir: &[f64; 6]) -> [f64; 6] {
    let inv_volume = 1.0 / lmp.domain.volume();
    let nktv2p = lmp.units.nktv2p;
    let mut out = [0.0; 6];
    for k in 0..6 {
        out[k] = (ke[k] + vir[k]) * inv_volume * nktv2p;
    }
    out
}

/// `compute ID all pressure temp-ID|NULL [ke] [pair] [virial]` (LAMMPS `ComputePressure`):
/// the scalar pressure and the tensor (xx yy zz xy xz yz) from the kinetic part of the
/// temperature compute and the pair virial. Without keywords both parts are included;
/// `virial` means every part but ke (here: the pair's).
pub struct Pressure {
    base: Base,
    temp_id: std::cell::RefCell<Option<String>>,
    keflag: bool,
    pairflag: bool,
}

impl Pressure {
    pub fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<Pressure> {
        if base.groupbit != 1 {
            bail!("Compute pressure must use group all");
        }
        let Some(tid) = rest.first() else {
            bail!("Illegal compute pressure command: missing argument(s)");
        };
        let (mut keflag, mut pairflag) = (true, true);
        if rest.len() > 1 {
            keflag = false;
            pairflag = false;
            for w in &rest[1..] {
                match w.as_str() {
                    "ke" => keflag = true,
                    "pair" => pairflag = true,
                    "virial" => pairflag = true,
                    "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                    "pair/hybrid" => {
                        bail!("compute pressure pair/hybrid is not yet implemented in lmp-rs")
                    }
                    k => bail!("Illegal compute pressure command: unknown keyword {}", k),
                }
            }
        }
        let temp_id = if tid == "NULL" {
            if keflag {
                bail!("Compute pressure requires temperature ID to include kinetic energy");
            }
            None
        } else {
            let k = lmp
                .modify
                .find_compute(tid)
                .ok_or_else(|| err!("Could not find compute pressure temperature ID {}", tid))?;
            if lmp.modify.computes[k].temperature_group().is_none() {
                bail!(
                    "Compute pressure temperature ID {} does not compute temperature",
                    tid
                );
            }
            Some(tid.clone())
        };
        Ok(Pressure {
            base,
            temp_id: std::cell::RefCell::new(temp_id),
            keflag,
            pairflag,
        })
    }

    /// Temperature, its degrees of freedom and kinetic tensor from the temperature compute.
    fn kinetic(&self, lmp: &Lammps) -> Result<(f64, f64, [f64; 6])> {
        if !self.keflag {
            return Ok((0.0, 0.0, [0.0; 6]));
        }
        let id = self.temp_id.borrow().clone().unwrap_or_default();
        let k = lmp
            .modify
            .find_compute(&id)
            .ok_or_else(|| err!("Could not find compute pressure temperature ID {}", id))?;
        let c = lmp.modify.computes[k].clone();
        let group = c.temperature_group().ok_or_else(|| {
            err!(
                "Compute pressure temperature ID {} does not compute temperature",
                id
            )
        })?;
        let t = c
            .scalar(lmp)
            .ok_or_else(|| err!("Compute {} does not compute scalar", id))??;
        let v = c
            .vector(lmp)
            .ok_or_else(|| err!("Compute {} does not compute vector", id))??;
        let mut ke = [0.0; 6];
        ke.copy_from_slice(&v[..6]);
        Ok((t, temperature(lmp, group).1, ke))
    }

    fn virial(&self, lmp: &Lammps) -> Result<[f64; 6]> {
        if !self.pairflag {
            return Ok([0.0; 6]);
        }
        let Some(p) = lmp.pair.as_ref() else {
            return Ok([0.0; 6]);
        };
        // the Verlet loop skips the virial on steps nothing should read it
        // (`crate::force::vflag`); a read there means that rule missed a reader
        if lmp.update.run_active && lmp.update.vflag_global != lmp.update.ntimestep {
            bail!("Virial was not tallied on needed timestep");
        }
        Ok(p.virial)
    }
}

impl Compute for Pressure {
    fn base(&self) -> &Base {
        &self.base
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        Some(self.kinetic(lmp).and_then(|(t, dof, _)| {
            let vir = self.virial(lmp)?;
            Ok(pressure_scalar(lmp, t, dof, &vir))
        }))
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        Some(self.kinetic(lmp).and_then(|(_, _, ke)| {
            let vir = self.virial(lmp)?;
            Ok(pressure_tensor(lmp, &ke, &vir).to_vec())
        }))
    }
    fn reset_temperature(&self, id: &str) -> bool {
        *self.temp_id.borrow_mut() = Some(id.to_string());
        true
    }
}
