//! `compute property/atom`: per-atom attributes by name (and `atom_attr`, shared by dumps and
//! references).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;
use crate::{bail, err};

/// Whether the per-atom attribute `name` exists in this atom style (radius, diameter, omega
/// and torque components are sphere-only).
pub fn sphere_attr_ok(lmp: &Lammps, name: &str) -> bool {
    let sphere_only = matches!(
        name,
        "radius" | "diameter" | "omegax" | "omegay" | "omegaz" | "tqx" | "tqy" | "tqz"
    );
    !sphere_only || lmp.atom.has_attr("radius")
}

/// Per-atom attribute by name (`x`, `vx`, `radius`, `diameter`, `mass`, `omegax`, `tqx`, ...).
pub fn atom_attr(lmp: &Lammps, name: &str) -> Result<Vec<f64>> {
    let a = &lmp.atom;
    let d = &lmp.domain;
    let n = a.nlocal();
    let col3 = |v: &Vec<[f64; 3]>, k: usize| -> Vec<f64> { v.iter().map(|p| p[k]).collect() };
    Ok(match name {
        "id" => a.tag.iter().map(|&t| t as f64).collect(),
        "type" => a.type_.iter().map(|&t| t as f64).collect(),
        "mass" => a.rmass.clone(),
        "radius" => a.radius.clone(),
        "diameter" => a.radius.iter().map(|r| 2.0 * r).collect(),
        "x" => col3(&a.x, 0),
        "y" => col3(&a.x, 1),
        "z" => col3(&a.x, 2),
        "xu" | "yu" | "zu" if d.triclinic => {
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n).map(|i| d.unmap(&a.x[i], &a.image[i])[k]).collect()
        }
        "xs" | "ys" | "zs" if d.triclinic => {
            // LAMMPS pack_xs_triclinic: the lamda coordinate
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n).map(|i| d.x2lamda(&a.x[i])[k]).collect()
        }
        "xsu" | "ysu" | "zsu" if d.triclinic => {
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n)
                .map(|i| d.x2lamda(&a.x[i])[k] + (a.image[i][k] + 512) as f64 - 512.0)
                .collect()
        }
        "xu" | "yu" | "zu" => {
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n)
                .map(|i| a.x[i][k] + a.image[i][k] as f64 * d.prd[k])
                .collect()
        }
        "xs" | "ys" | "zs" => {
            // LAMMPS multiplies by the inverse box length
            let k = (name.as_bytes()[0] - b'x') as usize;
            let inv = 1.0 / d.prd[k];
            (0..n).map(|i| (a.x[i][k] - d.boxlo[k]) * inv).collect()
        }
        "xsu" | "ysu" | "zsu" => {
            // scaled position plus the image count, added as LAMMPS does: the image flag
            // still carries its IMGMAX offset (512) when it meets the double
            const IMGMAX: i32 = 512;
            let k = (name.as_bytes()[0] - b'x') as usize;
            let inv = 1.0 / d.prd[k];
            (0..n)
                .map(|i| {
                    (a.x[i][k] - d.boxlo[k]) * inv + (a.image[i][k] + IMGMAX) as f64 - IMGMAX as f64
                })
                .collect()
        }
        // the type; a dump writes it as its element name (dump_modify element)
        "element" => a.type_.iter().map(|&t| t as f64).collect(),
        "ix" | "iy" | "iz" => {
            let k = (name.as_bytes()[1] - b'x') as usize;
            a.image.iter().map(|im| im[k] as f64).collect()
        }
        "vx" => col3(&a.v, 0),
        "vy" => col3(&a.v, 1),
        "vz" => col3(&a.v, 2),
        "fx" => col3(&a.f, 0),
        "fy" => col3(&a.f, 1),
        "fz" => col3(&a.f, 2),
        "omegax" => col3(&a.omega, 0),
        "omegay" => col3(&a.omega, 1),
        "omegaz" => col3(&a.omega, 2),
        "tqx" => col3(&a.torque, 0),
        "tqy" => col3(&a.torque, 1),
        "tqz" => col3(&a.torque, 2),
        "mol" | "q" => vec![0.0; n],
        "proc" => vec![0.0; n],
        "procp1" => vec![1.0; n],
        _ => bail!("Invalid keyword {} for a per-atom attribute", name),
    })
}

pub struct PropertyAtom {
    base: Base,
    inputs: Vec<String>,
}

impl Compute for PropertyAtom {
    fn base(&self) -> &Base {
        &self.base
    }
    fn peratom_cols(&self) -> usize {
        if self.inputs.len() == 1 {
            0
        } else {
            self.inputs.len()
        }
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let k = match col {
            None => 0,
            Some(c) => c.saturating_sub(1),
        };
        let name = self.inputs.get(k)?;
        let mut v = match atom_attr(lmp, name) {
            Ok(v) => v,
            Err(e) => return Some(Err(e)),
        };
        for (i, x) in v.iter_mut().enumerate() {
            if lmp.atom.mask[i] & self.base.groupbit == 0 {
                *x = 0.0;
            }
        }
        Some(Ok(v))
    }
}

impl PropertyAtom {
    /// The `compute ID group property/atom ...` arguments after the style.
    pub fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<PropertyAtom> {
        if rest.is_empty() {
            bail!("Illegal compute property/atom command: missing argument(s)");
        }
        for w in rest {
            if w == "element" {
                // a dump-only column
                bail!("Compute property/atom {} is not available", w);
            }
            if w == "rmass" && !lmp.atom.has_attr("rmass") {
                bail!(
                    "Invalid keyword {} for atom style {} in compute property/atom command ",
                    w,
                    lmp.atom.style_name()
                );
            }
            if !sphere_attr_ok(lmp, w) {
                bail!("Compute property/atom {} is not available", w);
            }
            atom_attr(lmp, w).map_err(|_| err!("Compute property/atom {} is not available", w))?;
        }
        Ok(PropertyAtom {
            base,
            inputs: rest.to_vec(),
        })
    }
}
