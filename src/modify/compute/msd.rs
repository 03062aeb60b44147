//! `compute msd`: mean-squared displacement.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::com::xcm;
use crate::modify::compute::Base;
use crate::modify::Compute;
use crate::{bail, err};

/// `compute msd [com yes|no] [average no]`: mean-squared displacement of the group from the
/// unwrapped positions at definition (LAMMPS `ComputeMSD`): [<dx²>, <dy²>, <dz²>, <dr²>],
/// averaged over the atoms in the group at definition; with `com yes` positions are taken
/// relative to the group's centre of mass (then and now). Reference positions are kept by tag.
pub struct Msd {
    base: Base,
    com: bool,
    origin: std::collections::HashMap<i64, [f64; 3]>,
}

impl Msd {
    pub fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<Msd> {
        let mut com = false;
        let mut i = 0;
        while i < rest.len() {
            let v = rest
                .get(i + 1)
                .ok_or_else(|| err!("Illegal compute msd command: missing argument"))?;
            match rest[i].as_str() {
                "com" => com = crate::args::logical(v)?,
                "average" => {
                    if crate::args::logical(v)? {
                        bail!("compute msd average yes is not yet implemented in lmp-rs");
                    }
                }
                k => bail!("Illegal compute msd command: unknown keyword {}", k),
            }
            i += 2;
        }
        let cm = if com {
            xcm(lmp, base.groupbit, None)
        } else {
            [0.0; 3]
        };
        let a = &lmp.atom;
        let prd = lmp.domain.prd;
        let mut origin = std::collections::HashMap::new();
        for k in 0..a.nlocal() {
            if a.mask[k] & base.groupbit != 0 {
                let im = a.image[k];
                let u = [
                    a.x[k][0] + im[0] as f64 * prd[0] - cm[0],
                    a.x[k][1] + im[1] as f64 * prd[1] - cm[1],
                    a.x[k][2] + im[2] as f64 * prd[2] - cm[2],
                ];
                origin.insert(a.tag[k], u);
            }
        }
        Ok(Msd { base, com, origin })
    }
}

impl Compute for Msd {
    fn base(&self) -> &Base {
        &self.base
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        let cm = if self.com {
            xcm(lmp, self.base.groupbit, None)
        } else {
            [0.0; 3]
        };
        let a = &lmp.atom;
        let prd = lmp.domain.prd;
        let mut msd = [0.0; 4];
        // LAMMPS divides by the group's atom count (taken at init)
        let mut count = 0usize;
        for k in 0..a.nlocal() {
            if a.mask[k] & self.base.groupbit == 0 {
                continue;
            }
            count += 1;
            let Some(o) = self.origin.get(&a.tag[k]) else {
                continue;
            };
            let im = a.image[k];
            let dx = a.x[k][0] + im[0] as f64 * prd[0] - cm[0] - o[0];
            let dy = a.x[k][1] + im[1] as f64 * prd[1] - cm[1] - o[1];
            let dz = a.x[k][2] + im[2] as f64 * prd[2] - cm[2] - o[2];
            msd[0] += dx * dx;
            msd[1] += dy * dy;
            msd[2] += dz * dz;
            msd[3] += dx * dx + dy * dy + dz * dz;
        }
        if count > 0 {
            for m in msd.iter_mut() {
                *m /= count as f64;
            }
        }
        Some(Ok(msd.to_vec()))
    }
}
