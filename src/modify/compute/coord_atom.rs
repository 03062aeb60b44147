//! `compute coord/atom cutoff Rc [group ID] [typeN ...]`: the number of neighbors of each
//! group atom closer than Rc, one column per type range (LAMMPS `ComputeCoordAtom`, cutoff
//! form; `orientorder` is not implemented).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;
use crate::{args, bail};
use std::collections::HashMap;

pub struct CoordAtom {
    base: Base,
    cutsq: f64,
    jgroupbit: u32,
    /// Inclusive type ranges, one per output column.
    ranges: Vec<(usize, usize)>,
}

impl CoordAtom {
    pub fn new(lmp: &Lammps, base: Base, a: &[String]) -> Result<CoordAtom> {
        if a.len() < 2 {
            bail!("Illegal compute coord/atom command");
        }
        match a[0].as_str() {
            "cutoff" => {}
            "orientorder" => {
                bail!("compute coord/atom orientorder is not yet implemented in lmp-rs")
            }
            _ => bail!("Invalid cstyle in compute coord/atom"),
        }
        let cutoff = args::numeric(&a[1])?;
        let mut k = 2;
        let mut jgroupbit = lmp.groups.bit("all")?;
        // LAMMPS: `group ID` only when at least one more word follows `group`
        if a.len() > 3 && a[2] == "group" {
            jgroupbit = match lmp.groups.bit(&a[3]) {
                Ok(b) => b,
                Err(_) => bail!(
                    "Group ID {} requested by compute coord/atom does not exist",
                    a[3]
                ),
            };
            k = 4;
        }
        let ntypes = lmp.atom.ntypes as i64;
        let mut ranges = vec![];
        if k == a.len() {
            ranges.push((1, ntypes as usize));
        }
        for w in &a[k..] {
            let (lo, hi) = args::bounds(w, 1, ntypes)?;
            if lo > hi {
                bail!("Illegal compute coord/atom command");
            }
            ranges.push((lo as usize, hi as usize));
        }
        Ok(CoordAtom {
            base,
            cutsq: cutoff * cutoff,
            jgroupbit,
            ranges,
        })
    }

    /// The counts, `ranges.len()` per atom (row-major).
    fn counts(&self, lmp: &Lammps) -> Vec<f64> {
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let ncol = self.ranges.len();
        let mut out = vec![0.0; nlocal * ncol];
        let nb = &lmp.neighbor;
        // the occasional full list holds the local atoms and the ghosts of the last build,
        // at their current positions; a pair is in it within the type pair's neighbor cutoff
        let gx = if nb.ghosts.nlocal == nlocal {
            nb.ghosts.positions(&a.x)
        } else {
            vec![]
        };
        let owner = |j: usize| -> usize {
            if j < nlocal {
                j
            } else {
                nb.ghosts.owner[j - nlocal] as usize
            }
        };
        let pos = |j: usize| -> [f64; 3] {
            if j < nlocal {
                a.x[j]
            } else {
                gx[j - nlocal]
            }
        };
        let ntot = nlocal + gx.len();
        let Some(pair) = lmp.pair.as_ref() else {
            return out;
        };
        let skin = nb.skin;
        let cut = self.cutsq.sqrt().max(1e-300);
        let cell = |x: &[f64; 3]| -> (i64, i64, i64) {
            (
                (x[0] / cut).floor() as i64,
                (x[1] / cut).floor() as i64,
                (x[2] / cut).floor() as i64,
            )
        };
        let mut bins: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
        for j in 0..ntot {
            bins.entry(cell(&pos(j))).or_default().push(j);
        }
        for i in 0..nlocal {
            if a.mask[i] & self.base.groupbit == 0 {
                continue;
            }
            let xi = a.x[i];
            let ti = a.type_[i];
            let (cx, cy, cz) = cell(&xi);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let Some(list) = bins.get(&(cx + dx, cy + dy, cz + dz)) else {
                            continue;
                        };
                        for &j in list {
                            if j == i {
                                continue;
                            }
                            let jo = owner(j);
                            let tj = a.type_[jo];
                            if a.mask[jo] & self.jgroupbit == 0 {
                                continue;
                            }
                            if nb.excluded(ti, tj, a.mask[i], a.mask[jo]) {
                                continue;
                            }
                            let xj = pos(j);
                            let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                            let cn = pair.cut[ti * (pair.ntypes + 1) + tj] + skin;
                            if rsq > cn * cn || rsq >= self.cutsq {
                                continue;
                            }
                            for (m, &(lo, hi)) in self.ranges.iter().enumerate() {
                                if tj >= lo && tj <= hi {
                                    out[i * ncol + m] += 1.0;
                                }
                            }
                        }
                    }
                }
            }
        }
        out
    }
}

impl Compute for CoordAtom {
    fn base(&self) -> &Base {
        &self.base
    }
    fn peratom_cols(&self) -> usize {
        if self.ranges.len() == 1 {
            0
        } else {
            self.ranges.len()
        }
    }
    fn init(&self, lmp: &Lammps) -> Result<()> {
        let Some(pair) = lmp.pair.as_ref() else {
            bail!("Compute coord/atom requires a pair style be defined");
        };
        let cutforce = pair.cut.iter().cloned().fold(0.0, f64::max);
        if self.cutsq.sqrt() > cutforce {
            bail!("Compute coord/atom cutoff is longer than pairwise cutoff");
        }
        Ok(())
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let ncol = self.ranges.len();
        let m = match col {
            None if ncol == 1 => 0,
            Some(c) if c >= 1 && c <= ncol && ncol > 1 => c - 1,
            _ => return None,
        };
        let c = self.counts(lmp);
        Some(Ok(c.chunks(ncol).map(|r| r[m]).collect()))
    }
}
