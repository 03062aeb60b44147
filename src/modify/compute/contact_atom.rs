//! `compute contact/atom`: the number of contacts of each atom.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

pub struct ContactAtom(Base);

impl Compute for ContactAtom {
    fn base(&self) -> &Base {
        &self.0
    }
    fn peratom_cols(&self) -> usize {
        0
    }
    fn peratom(&self, lmp: &Lammps, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
        // LAMMPS compute contact/atom: count pairs of the current list with
        // |dx| <= ri + rj for both atoms; with newton on, counts on ghosts go to their atoms
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let nb = &lmp.neighbor;
        let list = &nb.list;
        let mut c = vec![0.0; nlocal];
        if !list.fits(nlocal) || nb.ghosts.nlocal != nlocal {
            return Some(Ok(c));
        }
        let gx = nb.ghosts.positions(&a.x);
        let mut cg = vec![0.0; gx.len()];
        let bit = self.0.groupbit;
        for i in 0..nlocal {
            let gi = a.mask[i] & bit != 0;
            for k in list.range(i) {
                let j = list.pairs[k] as usize;
                let (xj, jo) = if j < nlocal {
                    (a.x[j], j)
                } else {
                    (gx[j - nlocal], nb.ghosts.owner[j - nlocal] as usize)
                };
                let gj = a.mask[jo] & bit != 0;
                if !gi && !gj {
                    continue;
                }
                let dx = a.x[i][0] - xj[0];
                let dy = a.x[i][1] - xj[1];
                let dz = a.x[i][2] - xj[2];
                let rsq = dx * dx + dy * dy + dz * dz;
                let radsum = a.radius[i] + a.radius[jo];
                if rsq <= radsum * radsum {
                    if gi {
                        c[i] += 1.0;
                    }
                    if gj {
                        if j < nlocal {
                            c[j] += 1.0;
                        } else {
                            cg[j - nlocal] += 1.0;
                        }
                    }
                }
            }
        }
        if list.newton {
            nb.ghosts.reverse_scalar(&mut c, &mut cg);
        }
        Some(Ok(c))
    }
}

impl ContactAtom {
    /// The `compute ID group contact/atom ...` arguments after the style.
    pub fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<ContactAtom> {
        if !lmp.atom.has_attr("radius") {
            bail!("Compute contact/atom requires atom attribute radius");
        }
        if !rest.is_empty() {
            bail!("compute contact/atom group2 is not yet implemented in lmp-rs");
        }
        Ok(ContactAtom(base))
    }
}
