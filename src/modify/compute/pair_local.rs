//! `compute pair/local`: per-contact values.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::Base;
use crate::modify::Compute;

/// `compute pair/local dist eng force fx fy fz pN ... [cutoff type|radius]`: one row per
/// neighbor-list pair of group atoms within the cutoff, values from the pair style's
/// `single()` (LAMMPS: fforce = Fnormal/r, p1..p12 = fs, |fs|, fr, |fr|, twist, dx).
/// Unlike LAMMPS (whose `single` can rescale a sliding contact's stored history, and looks the
/// history up in the pair style's own list, which for some ghost pairs finds another slot),
/// the evaluation works on a copy of this pair's own history.
pub struct PairLocal {
    base: Base,
    values: Vec<PairValue>,
    cut_radius: bool,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum PairValue {
    Dist,
    Eng,
    Force,
    Fx,
    Fy,
    Fz,
    P(usize),
}

impl Compute for PairLocal {
    fn base(&self) -> &Base {
        &self.base
    }
    fn local(&self, lmp: &Lammps) -> Option<Result<Vec<Vec<f64>>>> {
        Some(self.rows(lmp))
    }
    fn peratom_cols(&self) -> usize {
        self.values.len()
    }
}

impl PairLocal {
    fn rows(&self, lmp: &Lammps) -> Result<Vec<Vec<f64>>> {
        use crate::force::granular::{compute_contact, ContactInput};
        let Some(pair) = lmp.pair.as_ref() else {
            bail!("No pair style is defined for compute pair/local");
        };
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let nb = &lmp.neighbor;
        let list = &nb.list;
        let g = self.base.groupbit;
        let mut rows = vec![];
        if !list.fits(nlocal) || nb.ghosts.nlocal != nlocal {
            return Ok(rows);
        }
        let gx = nb.ghosts.positions(&a.x);
        for (i, k) in (0..nlocal).flat_map(|i| list.range(i).map(move |k| (i, k))) {
            let jraw = list.pairs[k] as usize;
            let (xj, j) = if jraw < nlocal {
                (a.x[jraw], jraw)
            } else {
                (gx[jraw - nlocal], nb.ghosts.owner[jraw - nlocal] as usize)
            };
            if a.mask[i] & g == 0 || a.mask[j] & g == 0 {
                continue;
            }
            let dx = [a.x[i][0] - xj[0], a.x[i][1] - xj[1], a.x[i][2] - xj[2]];
            let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
            let (ti, tj) = (a.type_[i], a.type_[j]);
            if self.cut_radius {
                let rs = a.radius[i] + a.radius[j];
                if rsq >= rs * rs {
                    continue;
                }
            } else {
                let c = pair.cut[ti * (pair.ntypes + 1) + tj];
                if rsq >= c * c {
                    continue;
                }
            }
            let mut fpair = 0.0;
            let mut sv = [0.0; 12];
            if let Some(m) = pair.model(ti, tj) {
                let mut hist: Vec<f64> = if list.hsize > 0 {
                    list.history[k * list.hsize..k * list.hsize + m.history_size()].to_vec()
                } else {
                    vec![]
                };
                let (mi, mj) = (a.rmass[i], a.rmass[j]);
                let mut meff = mi * mj / (mi + mj);
                if a.mask[i] & pair.freeze_bit != 0 {
                    meff = mj;
                }
                if a.mask[j] & pair.freeze_bit != 0 {
                    meff = mi;
                }
                // a ghost's velocity is the one forward communication gave it this step
                let vj = if jraw >= nlocal && !nb.ghosts.v.is_empty() {
                    nb.ghosts.v[jraw - nlocal]
                } else {
                    a.v[j]
                };
                let omegaj = if jraw >= nlocal && !nb.ghosts.omega.is_empty() {
                    nb.ghosts.omega[jraw - nlocal]
                } else {
                    a.omega[j]
                };
                let inp = ContactInput {
                    dx,
                    vi: a.v[i],
                    vj,
                    omegai: a.omega[i],
                    omegaj,
                    ri: a.radius[i],
                    rj: a.radius[j],
                    meff,
                    dt: lmp.update.dt,
                    history_update: false,
                };
                if let Some(o) = compute_contact(m, &inp, &mut hist) {
                    // 22 Jul 2025: single() returns the total normal force (with damping)
                    // times rinv = 1/r, as the kernel computes rinv
                    fpair = o.fn_tot * (1.0 / rsq.sqrt());
                    let fsm = (o.fs[0] * o.fs[0] + o.fs[1] * o.fs[1] + o.fs[2] * o.fs[2]).sqrt();
                    sv = [
                        o.fs[0], o.fs[1], o.fs[2], fsm, o.fr[0], o.fr[1], o.fr[2], o.fr_mag,
                        o.twist, dx[0], dx[1], dx[2],
                    ];
                }
            }
            let r = rsq.sqrt();
            rows.push(
                self.values
                    .iter()
                    .map(|v| match v {
                        PairValue::Dist => r,
                        PairValue::Eng => 0.0,
                        PairValue::Force => r * fpair,
                        PairValue::Fx => dx[0] * fpair,
                        PairValue::Fy => dx[1] * fpair,
                        PairValue::Fz => dx[2] * fpair,
                        PairValue::P(n) => sv[n - 1],
                    })
                    .collect(),
            );
        }
        Ok(rows)
    }
}

impl PairLocal {
    /// The `compute ID group pair/local ...` arguments after the style.
    pub fn new(_lmp: &Lammps, base: Base, rest: &[String]) -> Result<PairLocal> {
        let mut values = vec![];
        let mut cut_radius = false;
        let mut i = 0;
        while i < rest.len() {
            let w = rest[i].as_str();
            let v = match w {
                "dist" => PairValue::Dist,
                "eng" => PairValue::Eng,
                "force" => PairValue::Force,
                "fx" => PairValue::Fx,
                "fy" => PairValue::Fy,
                "fz" => PairValue::Fz,
                "cutoff" => {
                    cut_radius = match rest.get(i + 1).map(|s| s.as_str()) {
                        Some("type") => false,
                        Some("radius") => true,
                        _ => bail!("Illegal compute pair/local cutoff keyword"),
                    };
                    i += 2;
                    continue;
                }
                _ => match w.strip_prefix('p').and_then(|n| n.parse::<usize>().ok()) {
                    Some(n) if (1..=12).contains(&n) => PairValue::P(n),
                    Some(_) => bail!("Invalid keyword {} in compute pair/local command", w),
                    None => bail!("Invalid keyword {} in compute pair/local command", w),
                },
            };
            values.push(v);
            i += 1;
        }
        if values.is_empty() {
            bail!("Illegal compute pair/local command: no values");
        }
        Ok(PairLocal {
            base,
            values,
            cut_radius,
        })
    }
}
