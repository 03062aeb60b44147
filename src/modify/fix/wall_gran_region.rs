//! `fix ID group wall/gran/region <model words> region R [contacts]` (LAMMPS
//! `FixWallGranRegion`): the surface of a region as a granular wall, with the contact models
//! of `fix wall/gran` (granular or classic). Regions: every style, either side,
//! open faces, moving and rotating (`crate::region::Region::surface` gives the contact
//! points and the wall velocity at each; a moving region's displacement and velocity are
//! updated once per call, LAMMPS's `prematch` + `set_velocity`).
//!
//! LAMMPS 22 Jul 2025's behaviour kept on purpose, for bitwise agreement:
//! - an atom outside the region keeps its contact history untouched;
//! - per atom up to one history record per touching surface (`walls`, matched by surface
//!   index); when contacts change, LAMMPS's `update_contacts` fills `c2r` as slot → contact
//!   but the force loop reads it as contact → slot, and `c2r` persists from atom to atom;
//! - the touch test uses the region's distance r (r·r < radius²) and the force uses r itself.
use super::wall_gran::parse_model;
use crate::error::Result;
use crate::force::granular::{compute_contact_region, GranularModel};
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::region::Contact;
use crate::{bail, err};
use std::collections::HashMap;

/// Per-atom history: the surfaces in contact and one record per surface.
#[derive(Clone, Default)]
struct AtomHistory {
    walls: Vec<i32>,
    records: Vec<Vec<f64>>,
}

pub struct WallGranRegion {
    base: FixBase,
    model: GranularModel,
    region: String,
    hsize: usize,
    history: HashMap<i64, AtomHistory>,
    /// LAMMPS's `c2r`, kept across atoms as LAMMPS keeps it.
    c2r: [usize; 6],
    contacts: Option<Vec<[f64; 8]>>,
    /// the region definition this fix last saw (LAMMPS compares the region pointer)
    serial: u64,
    /// LAMMPS `tmax`: the most contacts one particle may touch
    tmax: usize,
}

/// LAMMPS's error when the region does not exist.
fn check_region(lmp: &Lammps, id: &str) -> Result<()> {
    if lmp.find_region(id).is_none() {
        bail!("Region {} for fix wall/gran/region does not exist", id);
    }
    Ok(())
}

impl WallGranRegion {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if !lmp.atom.has_attr("omega") {
            bail!("Fix wall/gran requires atom attribute omega");
        }
        if a.is_empty() {
            bail!("Illegal fix wall/gran command: missing argument(s)");
        }
        let words: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        let (model, mut iarg) = parse_model(&words)?;
        if words.get(iarg) != Some(&"region") {
            bail!("Illegal fix wall/gran/region command: expected region ID after the model");
        }
        let Some(id) = words.get(iarg + 1) else {
            bail!("Illegal fix wall/gran command");
        };
        let region = id.to_string();
        iarg += 2;
        let mut contacts = None;
        while iarg < words.len() {
            match words[iarg] {
                "wiggle" | "shear" => bail!("Cannot wiggle or shear with fix wall/gran/region"),
                "contacts" => {
                    contacts = Some(vec![]);
                    iarg += 1;
                }
                "temperature" => bail!(
                    "fix wall/gran temperature (heat models) is not yet implemented in lmp-rs"
                ),
                _ => bail!("Illegal fix wall/gran command"),
            }
        }
        check_region(lmp, &region)?;
        let r = lmp.find_region(&region).expect("checked");
        let (serial, tmax) = (r.serial, r.tmax);
        Ok(WallGranRegion {
            serial,
            tmax,
            base,
            model,
            region,
            hsize: model.history_size(),
            history: HashMap::new(),
            c2r: [0; 6],
            contacts,
        })
    }

    /// LAMMPS `update_contacts`: drop the records of surfaces no longer touched (the last
    /// record moves into the hole), add zero records for new ones, set `c2r`.
    fn update_contacts(&mut self, h: &mut AtomHistory, nc: &[Contact]) {
        let mut iold = 0;
        while iold < h.walls.len() {
            if nc.iter().any(|c| c.iwall == h.walls[iold]) {
                iold += 1;
            } else {
                let ilast = h.walls.len() - 1;
                h.records.swap(iold, ilast);
                h.walls[iold] = h.walls[ilast];
                h.walls.pop();
                h.records.pop();
            }
        }
        let nold = h.walls.len();
        for (inew, c) in nc.iter().enumerate() {
            match h.walls[..nold].iter().position(|&w| w == c.iwall) {
                Some(m) => self.c2r[m] = inew,
                None => {
                    self.c2r[h.walls.len()] = inew;
                    h.walls.push(c.iwall);
                    h.records.push(vec![0.0; self.hsize]);
                }
            }
        }
    }

    fn compute(&mut self, lmp: &mut Lammps, history_update: bool) -> Result<()> {
        let k = lmp
            .regions
            .iter()
            .position(|r| r.id == self.region)
            .ok_or_else(|| {
                err!(
                    "Region {} for fix wall/gran/region does not exist",
                    self.region
                )
            })?;
        // LAMMPS prematch + set_velocity of a moving region, once per call
        let region = if lmp.regions[k].dynamic {
            let mut r = crate::env::region_now(lmp, &self.region)?.expect("found above");
            r.set_velocity(lmp.update.ntimestep, lmp.update.dt);
            lmp.regions[k] = r.clone();
            r
        } else {
            lmp.regions[k].clone()
        };
        let dt = lmp.update.dt;
        let use_history = self.hsize > 0;
        let nlocal = lmp.atom.nlocal();
        if let Some(c) = self.contacts.as_mut() {
            c.clear();
            c.resize(nlocal, [0.0; 8]);
        }
        let mut nc = Vec::with_capacity(6);
        let model = self.model;
        for i in 0..nlocal {
            let a = &mut lmp.atom;
            if a.mask[i] & self.base.groupbit == 0 {
                continue;
            }
            let x = a.x[i];
            if !region.contains(&x) {
                continue;
            }
            region.surface(&x, a.radius[i], &mut nc);
            if nc.len() > self.tmax {
                return Err(crate::err_one!(
                    "Too many wallgran/region contacts for one particle"
                ));
            }
            let tag = a.tag[i];
            let mut h = if use_history {
                if nc.is_empty() {
                    self.history.remove(&tag);
                    continue;
                }
                let mut h = self.history.remove(&tag).unwrap_or_default();
                if nc.len() == 1 {
                    self.c2r[0] = 0;
                    if h.walls.is_empty() {
                        h.walls.push(nc[0].iwall);
                        h.records.push(vec![0.0; self.hsize]);
                    } else if h.walls.len() > 1 || nc[0].iwall != h.walls[0] {
                        self.update_contacts(&mut h, &nc);
                    }
                } else {
                    self.update_contacts(&mut h, &nc);
                }
                Some(h)
            } else {
                None
            };
            let mut empty: [f64; 0] = [];
            for (ic, c) in nc.iter().enumerate() {
                let hist: &mut [f64] = match h.as_mut() {
                    Some(h) => &mut h.records[self.c2r[ic]],
                    None => &mut empty,
                };
                let inp = super::wall_gran::wall_input(
                    c.del,
                    c.radius,
                    c.vwall,
                    a.v[i],
                    a.omega[i],
                    a.radius[i],
                    a.rmass[i],
                    dt,
                    history_update,
                );
                // not touching: the kernel zeroes the record, as LAMMPS does
                let Some(o) = compute_contact_region(&model, &inp, c.r, hist) else {
                    continue;
                };
                for k in 0..3 {
                    a.f[i][k] += o.f[k];
                }
                for k in 0..3 {
                    a.torque[i][k] += o.torque_i[k];
                }
                if let Some(cs) = self.contacts.as_mut() {
                    cs[i] = [
                        1.0,
                        o.f[0],
                        o.f[1],
                        o.f[2],
                        x[0] - c.del[0],
                        x[1] - c.del[1],
                        x[2] - c.del[2],
                        a.radius[i],
                    ];
                }
            }
            if let Some(h) = h {
                self.history.insert(tag, h);
            }
        }
        Ok(())
    }
}

impl Fix for WallGranRegion {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        POST_FORCE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        if lmp.find_region(&self.region).is_none() {
            bail!(
                "Region {} for fix wall/gran/region does not exist",
                self.region
            );
        }
        let r = lmp
            .regions
            .iter_mut()
            .find(|r| r.id == self.region)
            .expect("checked");
        if r.serial != self.serial {
            // LAMMPS: a redefined region (a new Region object) restarts the motion
            r.reset_vel();
            self.serial = r.serial;
            self.tmax = r.tmax;
            crate::warning!(
                lmp.console,
                "Region properties for region {} changed between runs, resetting its motion",
                self.region
            );
        }
        check_region(lmp, &self.region)
    }
    /// Setup: the same pass without history updates.
    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.compute(lmp, false)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.compute(lmp, true)
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let c = self.contacts.as_ref()?;
        let n = lmp.atom.nlocal();
        Some(match col {
            Some(k @ 1..=8) => Ok((0..n)
                .map(|i| c.get(i).map(|r| r[k - 1]).unwrap_or(0.0))
                .collect()),
            Some(_) => Err(err!("Fix wall/gran/region contacts column is out of range")),
            None => Err(err!(
                "Fix wall/gran/region contacts is a per-atom array: use f_ID[i]"
            )),
        })
    }
}
