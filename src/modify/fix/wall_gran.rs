//! `fix wall/gran (granular <model words> | hooke|hooke/history|hertz/history Kn Kt gn gt
//! xmu dampflag [limit_damping]) (xplane|yplane|zplane lo hi | zcylinder R)
//! [wiggle dim A period] [shear dim v] [contacts]`: frictional walls with the same contact
//! models as pair granular (spec granular.md §10, LAMMPS `FixWallGran`).
//!
//! One history record per atom, kept by atom tag so that sorting and deletion, which
//! permute local indices, carry it along (LAMMPS migrates it with the atom).
use crate::error::Result;
use crate::force::granular::{
    classic_model, compute_contact, parse_wall_model, ContactInput, ContactKind, GranularModel,
};
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::{args, bail, err};

/// Wall half-space bound for a `NULL` side.
const BIG: f64 = 1.0e20;

#[derive(Clone, Copy, PartialEq, Debug)]
pub enum WallStyle {
    /// Plane normal to axis 0, 1 or 2.
    Plane(usize),
    ZCylinder(f64),
}

#[derive(Clone, Copy, PartialEq)]
enum Motion {
    None,
    Wiggle {
        axis: usize,
        amplitude: f64,
        omega: f64,
    },
    Shear {
        axis: usize,
        vshear: f64,
    },
}

pub struct WallGran {
    base: FixBase,
    model: GranularModel,
    pub wallstyle: WallStyle,
    lo: f64,
    hi: f64,
    motion: Motion,
    time_origin: i64,
    hsize: usize,
    /// History records indexed by atom tag (`tag * hsize ..`).
    history: Vec<f64>,
    /// Per tag: the history record may be non-zero (a contact since it was last cleared).
    hist_live: Vec<bool>,
    /// Records by tag once tags run far beyond the number of atoms (one atom with tag 10^9
    /// must not size a table of 10^9 records): a missing record is a zero one.
    sparse: Option<std::collections::HashMap<usize, Vec<f64>>>,
    /// Largest tag + 1 the dense table grows to (at least 2^20, 4 per atom).
    dense_limit: usize,
    members: crate::atom::GroupCache,
    /// Scratch: the members within reach of a flat wall this step.
    near: Vec<u32>,
    /// `contacts`: per local atom [touch, fx, fy, fz, px, py, pz, radius].
    contacts: Option<Vec<[f64; 8]>>,
}

fn axis_of(w: &str) -> Result<usize> {
    match w {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => bail!("Illegal fix wall/gran command"),
    }
}

fn bound(w: &str, null: f64) -> Result<f64> {
    if w == "NULL" {
        Ok(null)
    } else {
        args::numeric(w)
    }
}

/// The contact model words of `fix wall/gran` and `fix wall/gran/region` (`granular ...` or
/// a classic style with its six numbers and `limit_damping`): the derived wall model and the
/// index of the first word after them.
pub fn parse_model(words: &[&str]) -> Result<(GranularModel, usize)> {
    let (spec, iarg) = if words[0] == "granular" {
        let (spec, n) = parse_wall_model(&words[1..]).map_err(|e| err!("{}", e))?;
        let iarg = 1 + n;
        if let Some(w) = words.get(iarg) {
            if !matches!(*w, "xplane" | "yplane" | "zplane" | "zcylinder" | "region") {
                bail!("Unknown fix wall/gran keyword {}", w);
            }
        }
        (spec, iarg)
    } else {
        if words.len() < 7 {
            bail!("Illegal fix wall/gran command");
        }
        let mut cargs: Vec<&str> = words[1..7].to_vec();
        let mut iarg = 7;
        if words.get(7) == Some(&"limit_damping") {
            cargs.push("limit_damping");
            iarg = 8;
        }
        let spec = classic_model(words[0], &cargs).map_err(|e| err!("{}", e))?;
        (spec, iarg)
    };
    let model = spec.derive(ContactKind::Wall).map_err(|e| err!("{}", e))?;
    Ok((model, iarg))
}

impl WallGran {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if !lmp.atom.has_attr("omega") {
            bail!("Fix wall/gran requires atom attribute omega");
        }
        if a.is_empty() {
            bail!("Illegal fix wall/gran command: missing argument(s)");
        }
        let words: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        let (model, mut iarg) = parse_model(&words)?;
        if iarg >= words.len() {
            bail!("Illegal fix wall/gran command");
        }
        let (wallstyle, lo, hi) = match words[iarg] {
            w @ ("xplane" | "yplane" | "zplane") => {
                if words.len() < iarg + 3 {
                    bail!("Illegal fix wall/gran command");
                }
                let dim = (w.as_bytes()[0] - b'x') as usize;
                let lo = bound(words[iarg + 1], -BIG)?;
                let hi = bound(words[iarg + 2], BIG)?;
                iarg += 3;
                (WallStyle::Plane(dim), lo, hi)
            }
            "zcylinder" => {
                if words.len() < iarg + 2 {
                    bail!("Illegal fix wall/gran command");
                }
                let r = args::numeric(words[iarg + 1])?;
                iarg += 2;
                (WallStyle::ZCylinder(r), 0.0, 0.0)
            }
            "region" => bail!("Region option only compatible with fix wall/gran/region"),
            _ => bail!("Illegal fix wall/gran command"),
        };
        let mut motion = Motion::None;
        let mut nmotion = 0;
        let mut contacts = None;
        while iarg < words.len() {
            match words[iarg] {
                "wiggle" => {
                    if iarg + 4 > words.len() {
                        bail!("Illegal fix wall/gran command");
                    }
                    let axis = axis_of(words[iarg + 1])?;
                    let amplitude = args::numeric(words[iarg + 2])?;
                    let period = args::numeric(words[iarg + 3])?;
                    let omega = 2.0 * std::f64::consts::PI / period;
                    motion = Motion::Wiggle {
                        axis,
                        amplitude,
                        omega,
                    };
                    nmotion |= 1;
                    iarg += 4;
                }
                "shear" => {
                    if iarg + 3 > words.len() {
                        bail!("Illegal fix wall/gran command");
                    }
                    let axis = axis_of(words[iarg + 1])?;
                    let vshear = args::numeric(words[iarg + 2])?;
                    motion = Motion::Shear { axis, vshear };
                    nmotion |= 2;
                    iarg += 3;
                }
                "contacts" => {
                    contacts = Some(vec![]);
                    iarg += 1;
                }
                "temperature" => {
                    bail!(
                        "fix wall/gran temperature (heat models) is not yet implemented in lmp-rs"
                    )
                }
                _ => bail!("Illegal fix wall/gran command"),
            }
        }
        let f = WallGran {
            base,
            model,
            wallstyle,
            lo,
            hi,
            motion,
            time_origin: lmp.update.ntimestep,
            hsize: model.history_size(),
            history: vec![],
            hist_live: vec![],
            sparse: None,
            dense_limit: 1 << 20,
            members: Default::default(),
            near: vec![],
            contacts,
        };
        f.check_periodic(lmp)?;
        if nmotion == 3 {
            bail!("Cannot wiggle and shear fix wall/gran");
        }
        match (motion, wallstyle) {
            (Motion::Wiggle { axis, .. }, WallStyle::ZCylinder(_)) if axis != 2 => {
                bail!("Invalid wiggle direction for fix wall/gran")
            }
            (Motion::Shear { axis, .. }, WallStyle::Plane(d)) if axis == d => {
                bail!("Invalid shear direction for fix wall/gran")
            }
            _ => {}
        }
        Ok(f)
    }

    fn check_periodic(&self, lmp: &Lammps) -> Result<()> {
        let p = lmp.domain.periodic;
        let bad = match self.wallstyle {
            WallStyle::Plane(d) => p[d],
            WallStyle::ZCylinder(_) => p[0] || p[1],
        };
        if bad {
            bail!("Cannot use wall in periodic dimension");
        }
        Ok(())
    }

    /// The dimensions this wall needs non-periodic.
    pub fn dims(&self) -> Vec<usize> {
        match self.wallstyle {
            WallStyle::Plane(d) => vec![d],
            WallStyle::ZCylinder(_) => vec![0, 1],
        }
    }

    /// The atom with this tag does not touch the wall: its history record, if any, is
    /// cleared (a record never allocated is zero already).
    #[inline]
    fn separate(&mut self, tag: i64) {
        let tag = tag.max(0) as usize;
        if let Some(m) = self.sparse.as_mut() {
            if !m.is_empty() {
                m.remove(&tag);
            }
            return;
        }
        if tag < self.hist_live.len() && self.hist_live[tag] {
            let hs = self.hsize;
            self.history[tag * hs..(tag + 1) * hs]
                .iter_mut()
                .for_each(|h| *h = 0.0);
            self.hist_live[tag] = false;
        }
    }

    /// The record of the atom with this tag, made (zero) if new and marked live.
    fn record(&mut self, tag: usize) -> &mut [f64] {
        let hs = self.hsize;
        if self.sparse.is_none() && tag + 1 > self.dense_limit {
            // from the dense table to records by tag (the live ones carry over)
            let mut m = std::collections::HashMap::new();
            for (t, &live) in self.hist_live.iter().enumerate() {
                if live {
                    m.insert(t, self.history[t * hs..(t + 1) * hs].to_vec());
                }
            }
            self.history = vec![];
            self.hist_live = vec![];
            self.sparse = Some(m);
        }
        if let Some(m) = self.sparse.as_mut() {
            return m.entry(tag).or_insert_with(|| vec![0.0; hs]);
        }
        if self.hist_live.len() < tag + 1 {
            self.history.resize((tag + 1) * hs, 0.0);
            self.hist_live.resize(tag + 1, false);
        }
        self.hist_live[tag] = true;
        &mut self.history[tag * hs..(tag + 1) * hs]
    }

    /// One pass over the group: LAMMPS `post_force` (`history_update` false at setup).
    fn compute(&mut self, lmp: &mut Lammps, history_update: bool) {
        let dt = lmp.update.dt;
        let (mut wlo, mut whi) = (self.lo, self.hi);
        let mut vwall = [0.0f64; 3];
        let mut vshear_cyl = 0.0;
        let mut shear_axis = 3;
        match self.motion {
            Motion::Wiggle {
                axis,
                amplitude,
                omega,
            } => {
                let arg = omega * (lmp.update.ntimestep - self.time_origin) as f64 * dt;
                if self.wallstyle == WallStyle::Plane(axis) {
                    wlo = self.lo + amplitude - amplitude * arg.cos();
                    whi = self.hi + amplitude - amplitude * arg.cos();
                }
                vwall[axis] = amplitude * omega * arg.sin();
            }
            Motion::Shear { axis, vshear } => {
                vwall[axis] = vshear;
                vshear_cyl = vshear;
                shear_axis = axis;
            }
            Motion::None => {}
        }
        let atom = &mut lmp.atom;
        let nlocal = atom.nlocal();
        self.dense_limit = self.dense_limit.max(4 * nlocal);
        if let Some(c) = self.contacts.as_mut() {
            c.clear();
            c.resize(nlocal, [0.0; 8]);
        }
        let mut cache = std::mem::take(&mut self.members);
        let members = atom.group_members(self.base.groupbit, &mut cache);
        // A flat wall: one tight pass keeps the members within reach, with the kernel's own
        // touch test (rj = 0: radsum = ri; only dx[d] is non-zero, so dd² = dot(dx, dx));
        // the others only get their history cleared. Atoms are independent here, so
        // evaluating the near ones afterwards, in member order, changes no result.
        let mut near = std::mem::take(&mut self.near);
        near.clear();
        let todo: &[u32] = match self.wallstyle {
            WallStyle::Plane(d) => {
                let d = d.min(2);
                let (xs, rad) = (&atom.x[..nlocal], &atom.radius[..nlocal]);
                let tags = &atom.tag[..nlocal];
                for &i in members {
                    let iu = i as usize;
                    if iu >= nlocal {
                        continue;
                    }
                    let dd = crate::physics::flat_wall_gap(xs[iu][d], wlo, whi);
                    let ri = rad[iu];
                    if dd * dd < ri * ri {
                        near.push(i);
                    } else {
                        self.separate(tags[iu]);
                    }
                }
                &near
            }
            WallStyle::ZCylinder(_) => members,
        };
        for &i in todo {
            let i = i as usize;
            let x = atom.x[i];
            let mut dx = [0.0f64; 3];
            let mut rwall = 0.0;
            match self.wallstyle {
                WallStyle::Plane(d) => {
                    let dd = crate::physics::flat_wall_gap(x[d], wlo, whi);
                    // quick rejection with the kernel's own touch test (rj = 0 for a flat
                    // wall: radsum = ri; only dx[d] is non-zero, so dd² = dot(dx, dx)); a
                    // separated contact only needs its history cleared
                    let ri = atom.radius[i];
                    if !(dd * dd < ri * ri) {
                        self.separate(atom.tag[i]);
                        continue;
                    }
                    dx[d] = dd;
                }
                WallStyle::ZCylinder(cylradius) => {
                    let delxy = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    let delr = cylradius - delxy;
                    if delr > atom.radius[i] {
                        dx[2] = cylradius;
                        rwall = 0.0;
                    } else {
                        dx[0] = -delr / delxy * x[0];
                        dx[1] = -delr / delxy * x[1];
                        rwall = if delxy < cylradius {
                            -2.0 * cylradius
                        } else {
                            2.0 * cylradius
                        };
                        // LAMMPS accumulates this into the shared wall velocity, atom
                        // after atom (it is never reset inside the loop)
                        if shear_axis < 3 && shear_axis != 2 {
                            vwall[0] += vshear_cyl * x[1] / delxy;
                            vwall[1] += -vshear_cyl * x[0] / delxy;
                            vwall[2] = 0.0;
                        }
                    }
                    // the same quick rejection for a flat (far) cylinder wall
                    if rwall == 0.0 {
                        let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                        let ri = atom.radius[i];
                        if !(rsq < ri * ri) {
                            self.separate(atom.tag[i]);
                            continue;
                        }
                    }
                }
            }
            let tag = atom.tag[i].max(0) as usize;
            let model = self.model;
            let hist = self.record(tag);
            let inp = wall_input(
                dx,
                rwall,
                vwall,
                atom.v[i],
                atom.omega[i],
                atom.radius[i],
                atom.rmass[i],
                dt,
                history_update,
            );
            let Some(o) = compute_contact(&model, &inp, hist) else {
                continue;
            };
            for k in 0..3 {
                atom.f[i][k] += o.f[k];
                atom.torque[i][k] += o.torque_i[k];
            }
            if let Some(c) = self.contacts.as_mut() {
                c[i] = [
                    1.0,
                    o.f[0],
                    o.f[1],
                    o.f[2],
                    x[0] - dx[0],
                    x[1] - dx[1],
                    x[2] - dx[2],
                    atom.radius[i],
                ];
            }
        }
        self.near = near;
        self.members = cache;
    }
}

/// The contact input of a sphere with a wall (LAMMPS `FixWallGran::post_force`): `dx` is
/// the sphere minus the wall point, `rwall` the wall's curvature radius (0: flat), the wall
/// velocity `vwall`, no wall spin, the sphere's own mass as the effective mass.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn wall_input(
    dx: [f64; 3],
    rwall: f64,
    vwall: [f64; 3],
    v: [f64; 3],
    omega: [f64; 3],
    radius: f64,
    rmass: f64,
    dt: f64,
    history_update: bool,
) -> ContactInput {
    ContactInput {
        dx,
        vi: v,
        vj: vwall,
        omegai: omega,
        omegaj: [0.0; 3],
        ri: radius,
        rj: rwall,
        meff: rmass,
        dt,
        history_update,
    }
}

impl Fix for WallGran {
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
        self.check_periodic(lmp)
    }
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        use crate::engine::forms::MobileForm;
        match (self.wallstyle, self.motion, &self.contacts) {
            (WallStyle::Plane(dim), Motion::None, None) => MobileForm::FlatWall {
                model: self.model,
                dim,
                lo: self.lo,
                hi: self.hi,
            },
            _ => MobileForm::Unsupported(format!(
                "fix {} (wall/gran) is not a fixed flat wall without `contacts`",
                self.base.id
            )),
        }
    }
    /// Setup: the same contact pass without history updates (spec granular.md §2).
    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.compute(lmp, false);
        Ok(())
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.compute(lmp, true);
        Ok(())
    }
    fn restart_peratom_size(&self) -> usize {
        if self.hsize > 0 {
            self.hsize + 1
        } else {
            0
        }
    }
    fn pack_restart(&self, tag: i64) -> Vec<f64> {
        let (t, hs) = (tag.max(0) as usize, self.hsize);
        if let Some(m) = self.sparse.as_ref() {
            return m.get(&t).cloned().unwrap_or_else(|| vec![0.0; hs]);
        }
        match self.history.get(t * hs..(t + 1) * hs) {
            Some(h) => h.to_vec(),
            None => vec![0.0; hs],
        }
    }
    fn unpack_restart(&mut self, tag: i64, values: &[f64]) {
        let (t, hs) = (tag.max(0) as usize, self.hsize);
        if hs == 0 || values.len() < hs {
            return;
        }
        let live = values[..hs].iter().any(|&v| v != 0.0);
        if !live && (self.sparse.is_some() || t >= self.hist_live.len()) {
            // a zero record is a missing one
            self.separate(tag);
            return;
        }
        self.record(t).copy_from_slice(&values[..hs]);
        if self.sparse.is_none() {
            self.hist_live[t] = live;
        }
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let c = self.contacts.as_ref()?;
        let n = lmp.atom.nlocal();
        Some(match col {
            Some(k @ 1..=8) => Ok((0..n)
                .map(|i| c.get(i).map(|r| r[k - 1]).unwrap_or(0.0))
                .collect()),
            Some(_) => Err(err!("Fix wall/gran contacts column is out of range")),
            None => Err(err!(
                "Fix wall/gran contacts is a per-atom array: use f_ID[i]"
            )),
        })
    }
}
