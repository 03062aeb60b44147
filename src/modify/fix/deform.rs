//! `fix ID group deform N dim style args ... [remap x|v|none] [flip yes|no] [units lattice|box]`:
//! change the box every N steps during a run (LAMMPS `FixDeform`, 22 Jul 2025).
//!
//! Room: owns the per-dimension settings and their start/stop values; at `end_of_step` it sets
//! new box bounds and, with `remap x`, carries the group's atoms along in reduced coordinates.
//! It never rebuilds neighbor lists itself: it tells the neighbor module that the box changed
//! ([`crate::neighbor::Neighbor::box_changed`]) so that ghost images use the new periods and
//! the rebuild trigger shrinks by the box motion, as LAMMPS's `box_change` machinery does.
//!
//! Arithmetic follows LAMMPS: the start values are taken at `init` (the run's first step, or
//! the values when the fix was defined when `run start/stop` spans several runs); between
//! start and stop the bounds move linearly with `delta = (step - beginstep) / (endstep -
//! beginstep)`; `trate`, `wiggle` and `variable` set the bounds directly from the elapsed
//! time; `volume` dimensions follow from the others. Triclinic boxes: the tilts `xy`, `xz`,
//! `yz` (final delta vel erate trate wiggle variable) move the same way; each step the tilt
//! target is moved by whole box lengths to the image nearest the current tilt, and with
//! `flip yes` a tilt past half its box length flips the box at the next reneighboring
//! (`pre_exchange`: image flags by `Domain::image_flip`, atoms remapped); `remap x` carries
//! atoms in lamda coordinates. The box rates `h_rate`/`h_ratelo` are kept in the domain for
//! `remap v`: ghost images then carry the rate of their periodic shift and atoms crossing a
//! periodic face get it added or removed (`Domain::pbc_vremap`, `Ghosts::forward_vel`).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, END_OF_STEP, PRE_EXCHANGE};
use crate::{args, bail};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Style {
    None,
    Final { lo: f64, hi: f64 },
    Delta { dlo: f64, dhi: f64 },
    Scale(f64),
    Vel(f64),
    Erate(f64),
    Trate(f64),
    Volume,
    Wiggle { amplitude: f64, period: f64 },
    Variable,
}

/// A tilt factor's style (LAMMPS `set[3..6]`: yz, xz, xy).
#[derive(Debug, Clone, Copy, PartialEq)]
enum TiltStyle {
    None,
    Final(f64),
    Delta(f64),
    Vel(f64),
    Erate(f64),
    Trate(f64),
    Wiggle { amplitude: f64, period: f64 },
    Variable,
}

/// One tilt factor's setting and its values at fix definition, run start and stop, the
/// current target and the value after a flip; `min`/`max` bound a wiggle over the run.
#[derive(Debug, Clone)]
struct Tilt {
    style: TiltStyle,
    vars: Option<(String, String)>,
    initial: f64,
    start: f64,
    stop: f64,
    target: f64,
    flip: f64,
    min: f64,
    max: f64,
}

/// Tilt slots in LAMMPS's order: 0 = yz, 1 = xz, 2 = xy (LAMMPS indices 3, 4, 5).
const YZ: usize = 0;
const XZ: usize = 1;
const XY: usize = 2;

/// How a `volume` dimension follows the others (LAMMPS ONE_FROM_ONE, ONE_FROM_TWO,
/// TWO_FROM_ONE).
#[derive(Debug, Clone, Copy, PartialEq)]
enum VolumeLink {
    OneFromOne { fixed: usize, dynamic: usize },
    OneFromTwo { dynamic1: usize, dynamic2: usize },
    TwoFromOne { fixed: usize, dynamic: usize },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Remap {
    X,
    V,
    None,
}

/// One box dimension's setting and its bounds at fix definition, run start, run stop and
/// the current target.
#[derive(Debug, Clone)]
struct Dim {
    style: Style,
    link: Option<VolumeLink>,
    /// `variable` style: names of the length-change and rate variables.
    vars: Option<(String, String)>,
    lo_initial: f64,
    hi_initial: f64,
    vol_initial: f64,
    lo_start: f64,
    hi_start: f64,
    vol_start: f64,
    lo_stop: f64,
    hi_stop: f64,
    lo_target: f64,
    hi_target: f64,
}

pub struct Deform {
    base: FixBase,
    nevery: i64,
    dims: Vec<Dim>,
    tilts: Vec<Tilt>,
    triclinic: bool,
    pub remap: Remap,
    pub flip: bool,
    /// A flip is pending for the next reneighboring (LAMMPS `flip`) and its B/C shifts
    /// (`flipxy`, `flipxz`, `flipyz`).
    flip_pending: bool,
    flipxy: i32,
    flipxz: i32,
    flipyz: i32,
}

fn dim_of(w: &str) -> Option<usize> {
    match w {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

impl Deform {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        let cmd = format!("fix {}", base.style);
        if a.is_empty() {
            bail!("Illegal {} command: missing argument(s)", cmd);
        }
        let nevery = args::inumeric32(&a[0])?;
        if nevery <= 0 {
            bail!("Fix {} Nevery must be > 0", base.style);
        }
        let d = &lmp.domain;
        let vol = d.prd[0] * d.prd[1] * d.prd[2];
        let mut dims: Vec<Dim> = (0..3)
            .map(|i| Dim {
                style: Style::None,
                link: None,
                vars: None,
                lo_initial: d.boxlo[i],
                hi_initial: d.boxhi[i],
                vol_initial: vol,
                lo_start: d.boxlo[i],
                hi_start: d.boxhi[i],
                vol_start: vol,
                lo_stop: d.boxlo[i],
                hi_stop: d.boxhi[i],
                lo_target: d.boxlo[i],
                hi_target: d.boxhi[i],
            })
            .collect();
        let tilt0 = [d.yz, d.xz, d.xy];
        let mut tilts: Vec<Tilt> = (0..3)
            .map(|t| Tilt {
                style: TiltStyle::None,
                vars: None,
                initial: tilt0[t],
                start: tilt0[t],
                stop: tilt0[t],
                target: tilt0[t],
                flip: tilt0[t],
                min: 0.0,
                max: 0.0,
            })
            .collect();
        let mut iarg = 1;
        let need = |iarg: usize, n: usize, what: &str| -> Result<()> {
            if iarg + n > a.len() {
                if what.is_empty() {
                    bail!("Illegal {} command: missing argument(s)", cmd);
                }
                bail!("Illegal {} {} command: missing argument(s)", cmd, what);
            }
            Ok(())
        };
        while iarg < a.len() {
            let w = a[iarg].as_str();
            if let Some(i) = dim_of(w) {
                need(iarg, 2, "")?;
                let st = a[iarg + 1].as_str();
                let (style, n) = match st {
                    "final" => {
                        need(iarg, 4, st)?;
                        let lo = args::numeric(&a[iarg + 2])?;
                        let hi = args::numeric(&a[iarg + 3])?;
                        (Style::Final { lo, hi }, 4)
                    }
                    "delta" => {
                        need(iarg, 4, st)?;
                        let dlo = args::numeric(&a[iarg + 2])?;
                        let dhi = args::numeric(&a[iarg + 3])?;
                        (Style::Delta { dlo, dhi }, 4)
                    }
                    "scale" | "vel" | "erate" | "trate" => {
                        need(iarg, 3, st)?;
                        let v = args::numeric(&a[iarg + 2])?;
                        let s = match st {
                            "scale" => Style::Scale(v),
                            "vel" => Style::Vel(v),
                            "erate" => Style::Erate(v),
                            _ => Style::Trate(v),
                        };
                        (s, 3)
                    }
                    "volume" => (Style::Volume, 2),
                    "wiggle" => {
                        need(iarg, 4, st)?;
                        let (amplitude, period) = wiggle_args(&a[iarg + 2..iarg + 4], &base)?;
                        (Style::Wiggle { amplitude, period }, 4)
                    }
                    "variable" => {
                        need(iarg, 4, st)?;
                        dims[i].vars = Some(variable_args(&a[iarg + 2..iarg + 4], &base)?);
                        (Style::Variable, 4)
                    }
                    _ => bail!("Illegal fix {} command argument: {}", base.style, st),
                };
                dims[i].style = style;
                iarg += n;
            } else if matches!(w, "xy" | "xz" | "yz") {
                if !lmp.domain.triclinic {
                    bail!("Fix {} tilt factors require triclinic box", base.style);
                }
                let t = match w {
                    "xy" => XY,
                    "xz" => XZ,
                    _ => YZ,
                };
                need(iarg, 2, "")?;
                let st = a[iarg + 1].as_str();
                let (style, n) = match st {
                    "final" | "delta" | "vel" | "erate" | "trate" => {
                        need(iarg, 3, st)?;
                        let v = args::numeric(&a[iarg + 2])?;
                        let s = match st {
                            "final" => TiltStyle::Final(v),
                            "delta" => TiltStyle::Delta(v),
                            "vel" => TiltStyle::Vel(v),
                            "erate" => TiltStyle::Erate(v),
                            _ => TiltStyle::Trate(v),
                        };
                        (s, 3)
                    }
                    "wiggle" => {
                        need(iarg, 4, st)?;
                        let (amplitude, period) = wiggle_args(&a[iarg + 2..iarg + 4], &base)?;
                        (TiltStyle::Wiggle { amplitude, period }, 4)
                    }
                    "variable" => {
                        need(iarg, 4, st)?;
                        tilts[t].vars = Some(variable_args(&a[iarg + 2..iarg + 4], &base)?);
                        (TiltStyle::Variable, 4)
                    }
                    _ => bail!("Illegal fix {} command argument: {}", base.style, st),
                };
                tilts[t].style = style;
                iarg += n;
            } else {
                break;
            }
        }

        // keywords
        let mut remap = Remap::X;
        let mut scaleflag = true;
        let mut flip = true;
        while iarg < a.len() {
            let kw = a[iarg].as_str();
            match kw {
                "remap" | "units" | "flip" => {
                    need(iarg, 2, kw)?;
                }
                _ => bail!("Unknown fix {} keyword: {}", base.style, kw),
            }
            let v = a[iarg + 1].as_str();
            match kw {
                "remap" => {
                    remap = match v {
                        "x" => Remap::X,
                        "v" => Remap::V,
                        "none" => Remap::None,
                        _ => bail!("Illegal fix {} remap command: {}", base.style, v),
                    }
                }
                "units" => {
                    scaleflag = match v {
                        "box" => false,
                        "lattice" => true,
                        _ => bail!("Illegal fix {} units command: {}", base.style, v),
                    }
                }
                _ => flip = args::logical(v)?,
            }
            iarg += 2;
        }

        // no deformation of shrink-wrapped dimensions (shrink-wrap sets their length)
        use crate::domain::Face;
        for (i, dm) in dims.iter().enumerate() {
            let b = lmp.domain.boundary[i];
            let shrink = |f: Face| matches!(f, Face::S | Face::M);
            if dm.style != Style::None && (shrink(b[0]) || shrink(b[1])) {
                bail!("Cannot use fix {} on a shrink-wrapped boundary", base.style);
            }
        }

        // no tilt deformation when its 2nd dimension is shrink-wrapped (reset_box sets it)
        for (t, second) in [(YZ, 2), (XZ, 2), (XY, 1)] {
            let b = lmp.domain.boundary[second];
            let shrink = |f: Face| matches!(f, Face::S | Face::M);
            if tilts[t].style != TiltStyle::None && (shrink(b[0]) || shrink(b[1])) {
                bail!(
                    "Cannot use fix {} tilt on a shrink-wrapped 2nd dim",
                    base.style
                );
            }
        }

        // lattice scaling of the styles with distance units
        let any_dist = dims.iter().any(|d| {
            matches!(
                d.style,
                Style::Final { .. } | Style::Delta { .. } | Style::Vel(_) | Style::Wiggle { .. }
            )
        }) || tilts.iter().any(|t| {
            matches!(
                t.style,
                TiltStyle::Final(_)
                    | TiltStyle::Delta(_)
                    | TiltStyle::Vel(_)
                    | TiltStyle::Wiggle { .. }
            )
        });
        let scale = if any_dist && scaleflag {
            lmp.lattice.spacing
        } else {
            [1.0; 3]
        };
        for (i, dm) in dims.iter_mut().enumerate() {
            let m = scale[i];
            dm.style = match dm.style {
                Style::Final { lo, hi } => Style::Final {
                    lo: lo * m,
                    hi: hi * m,
                },
                Style::Delta { dlo, dhi } => Style::Delta {
                    dlo: dlo * m,
                    dhi: dhi * m,
                },
                Style::Vel(v) => Style::Vel(v * m),
                Style::Wiggle { amplitude, period } => Style::Wiggle {
                    amplitude: amplitude * m,
                    period,
                },
                s => s,
            };
        }

        // tilts scale with their first dimension: x for xy and xz, y for yz
        for (t, first) in [(YZ, 1), (XZ, 0), (XY, 0)] {
            let m = scale[first];
            tilts[t].style = match tilts[t].style {
                TiltStyle::Final(v) => TiltStyle::Final(v * m),
                TiltStyle::Delta(v) => TiltStyle::Delta(v * m),
                TiltStyle::Vel(v) => TiltStyle::Vel(v * m),
                TiltStyle::Wiggle { amplitude, period } => TiltStyle::Wiggle {
                    amplitude: amplitude * m,
                    period,
                },
                s => s,
            };
        }

        // links of volume dimensions to the others
        for i in 0..3 {
            if dims[i].style != Style::Volume {
                continue;
            }
            let o1 = (i + 1) % 3;
            let o2 = (i + 2) % 3;
            let s1 = dims[o1].style;
            let s2 = dims[o2].style;
            let passive = |s: Style| matches!(s, Style::None | Style::Volume);
            if passive(s1) && passive(s2) {
                bail!("Fix {} volume setting is invalid", base.style);
            }
            dims[i].link = Some(if s1 == Style::None {
                VolumeLink::OneFromOne {
                    fixed: o1,
                    dynamic: o2,
                }
            } else if s2 == Style::None {
                VolumeLink::OneFromOne {
                    fixed: o2,
                    dynamic: o1,
                }
            } else if s1 == Style::Volume {
                VolumeLink::TwoFromOne {
                    fixed: o1,
                    dynamic: o2,
                }
            } else if s2 == Style::Volume {
                VolumeLink::TwoFromOne {
                    fixed: o2,
                    dynamic: o1,
                }
            } else {
                VolumeLink::OneFromTwo {
                    dynamic1: o1,
                    dynamic2: o2,
                }
            });
        }

        let triclinic = lmp.domain.triclinic;
        Ok(Deform {
            base,
            nevery,
            dims,
            tilts,
            triclinic,
            remap,
            flip,
            flip_pending: false,
            flipxy: 0,
            flipxz: 0,
            flipyz: 0,
        })
    }

    /// Which of x, y, z this fix controls (LAMMPS `dimflag`).
    pub fn dimflag(&self) -> [bool; 3] {
        [0, 1, 2].map(|i| self.dims[i].style != Style::None)
    }

    /// New targets from the strain styles (LAMMPS `apply_strain`); the styles whose rate
    /// changes during the run (trate, wiggle, variable) also set `h_rate` here.
    fn apply_strain(&mut self, lmp: &mut Lammps) -> Result<()> {
        let u = &lmp.update;
        let mut delta = (u.ntimestep - u.beginstep) as f64;
        if delta != 0.0 {
            delta /= (u.endstep - u.beginstep) as f64;
        }
        let elapsed = (u.ntimestep - u.beginstep) as f64 * u.dt;
        const TWOPI: f64 = std::f64::consts::TAU;
        for i in 0..3 {
            let dm = &mut self.dims[i];
            match dm.style {
                Style::None => {
                    dm.lo_target = lmp.domain.boxlo[i];
                    dm.hi_target = lmp.domain.boxhi[i];
                }
                Style::Trate(rate) => {
                    let shift = 0.5 * ((dm.hi_start - dm.lo_start) * (rate * elapsed).exp());
                    dm.lo_target = 0.5 * (dm.lo_start + dm.hi_start) - shift;
                    dm.hi_target = 0.5 * (dm.lo_start + dm.hi_start) + shift;
                    let d = &mut lmp.domain;
                    d.h_rate[i] = rate * d.h[i];
                    d.h_ratelo[i] = -0.5 * d.h_rate[i];
                }
                Style::Wiggle { amplitude, period } => {
                    let shift = 0.5 * amplitude * (TWOPI * elapsed / period).sin();
                    dm.lo_target = dm.lo_start - shift;
                    dm.hi_target = dm.hi_start + shift;
                    let d = &mut lmp.domain;
                    d.h_rate[i] = TWOPI / period * amplitude * (TWOPI * elapsed / period).cos();
                    d.h_ratelo[i] = -0.5 * d.h_rate[i];
                }
                Style::Variable => {
                    let (name, rname) = dm.vars.clone().unwrap_or_default();
                    let del = crate::env::equal_variable(lmp, &name)?;
                    let dm = &mut self.dims[i];
                    dm.lo_target = dm.lo_start - 0.5 * del;
                    dm.hi_target = dm.hi_start + 0.5 * del;
                    let r = crate::env::equal_variable(lmp, &rname)?;
                    let d = &mut lmp.domain;
                    d.h_rate[i] = r;
                    d.h_ratelo[i] = -0.5 * d.h_rate[i];
                }
                Style::Final { .. }
                | Style::Delta { .. }
                | Style::Scale(_)
                | Style::Vel(_)
                | Style::Erate(_) => {
                    dm.lo_target = dm.lo_start + delta * (dm.lo_stop - dm.lo_start);
                    dm.hi_target = dm.hi_start + delta * (dm.hi_stop - dm.hi_start);
                }
                Style::Volume => {}
            }
        }
        if !self.triclinic {
            return Ok(());
        }
        for t in 0..3 {
            let hi = 3 + t;
            let tl = &mut self.tilts[t];
            match tl.style {
                TiltStyle::None => {
                    tl.target = [lmp.domain.yz, lmp.domain.xz, lmp.domain.xy][t];
                }
                TiltStyle::Trate(rate) => {
                    tl.target = tl.start * (rate * elapsed).exp();
                    let d = &mut lmp.domain;
                    d.h_rate[hi] = rate * d.h[hi];
                }
                TiltStyle::Wiggle { amplitude, period } => {
                    tl.target = tl.start + amplitude * (TWOPI * elapsed / period).sin();
                    lmp.domain.h_rate[hi] =
                        TWOPI / period * amplitude * (TWOPI * elapsed / period).cos();
                }
                TiltStyle::Variable => {
                    let (name, rname) = tl.vars.clone().unwrap_or_default();
                    let del = crate::env::equal_variable(lmp, &name)?;
                    let tl = &mut self.tilts[t];
                    tl.target = tl.start + del;
                    lmp.domain.h_rate[hi] = crate::env::equal_variable(lmp, &rname)?;
                }
                TiltStyle::Final(_)
                | TiltStyle::Delta(_)
                | TiltStyle::Vel(_)
                | TiltStyle::Erate(_) => {
                    tl.target = tl.start + delta * (tl.stop - tl.start);
                }
            }
        }
        Ok(())
    }

    /// Targets of the `volume` dimensions from the others (LAMMPS `apply_volume`).
    fn apply_volume(&mut self, lmp: &mut Lammps) {
        for i in 0..3 {
            let Some(link) = self.dims[i].link else {
                continue;
            };
            let len_t = |k: usize| self.dims[k].hi_target - self.dims[k].lo_target;
            let len_s = |k: usize| self.dims[k].hi_start - self.dims[k].lo_start;
            let v0 = self.dims[i].vol_start;
            let shift = match link {
                VolumeLink::OneFromOne { fixed, dynamic } => {
                    0.5 * (v0 / len_t(dynamic) / len_s(fixed))
                }
                VolumeLink::OneFromTwo { dynamic1, dynamic2 } => {
                    0.5 * (v0 / len_t(dynamic1) / len_t(dynamic2))
                }
                VolumeLink::TwoFromOne { fixed, dynamic } => {
                    0.5 * (v0 * len_s(i) / len_t(dynamic) / len_s(fixed)).sqrt()
                }
            };
            let d = &mut lmp.domain;
            d.h_rate[i] = (2.0 * shift / (d.boxhi[i] - d.boxlo[i]) - 1.0) / lmp.update.dt;
            d.h_ratelo[i] = -0.5 * d.h_rate[i];
            let dm = &mut self.dims[i];
            dm.lo_target = 0.5 * (dm.lo_start + dm.hi_start) - shift;
            dm.hi_target = 0.5 * (dm.lo_start + dm.hi_start) + shift;
        }
    }

    /// Set the new box and carry the group's atoms along (LAMMPS `update_domain`).
    fn update_domain(&mut self, lmp: &mut Lammps) {
        if self.triclinic {
            // tilt targets may be far from the current tilt: add or subtract box lengths
            // until the target is the image closest to the current tilt
            let h = lmp.domain.h;
            for t in 0..3 {
                let idenom = if t == YZ { 1 } else { 0 };
                let denom = self.dims[idenom].hi_target - self.dims[idenom].lo_target;
                let current = h[3 + t] / h[idenom];
                let tl = &mut self.tilts[t];
                while tl.target / denom - current > 0.0 {
                    tl.target -= denom;
                }
                while tl.target / denom - current < 0.0 {
                    tl.target += denom;
                }
                if (tl.target / denom - 1.0 - current).abs() < (tl.target / denom - current).abs() {
                    tl.target -= denom;
                }
            }
        }

        // a tilt past half its box length flips the box on the next reneighboring (only
        // across periodic dimensions: B by one A for xy, C by one A for xz, C by one B for yz)
        if self.triclinic && self.flip {
            let xprd = self.dims[0].hi_target - self.dims[0].lo_target;
            let yprd = self.dims[1].hi_target - self.dims[1].lo_target;
            let xprdinv = 1.0 / xprd;
            let yprdinv = 1.0 / yprd;
            let tg = |t: usize| self.tilts[t].target;
            let out = |r: f64| !(-0.5..=0.5).contains(&r);
            if out(tg(YZ) * yprdinv) || out(tg(XZ) * xprdinv) || out(tg(XY) * xprdinv) {
                for t in 0..3 {
                    self.tilts[t].flip = self.tilts[t].target;
                }
                let (mut fxy, mut fxz, mut fyz) = (0, 0, 0);
                let per = lmp.domain.periodic;
                if per[1] {
                    if self.tilts[YZ].flip * yprdinv < -0.5 {
                        self.tilts[YZ].flip += yprd;
                        self.tilts[XZ].flip += self.tilts[XY].flip;
                        fyz = 1;
                    } else if self.tilts[YZ].flip * yprdinv > 0.5 {
                        self.tilts[YZ].flip -= yprd;
                        self.tilts[XZ].flip -= self.tilts[XY].flip;
                        fyz = -1;
                    }
                }
                if per[0] {
                    if self.tilts[XZ].flip * xprdinv < -0.5 {
                        self.tilts[XZ].flip += xprd;
                        fxz = 1;
                    }
                    if self.tilts[XZ].flip * xprdinv > 0.5 {
                        self.tilts[XZ].flip -= xprd;
                        fxz = -1;
                    }
                    if self.tilts[XY].flip * xprdinv < -0.5 {
                        self.tilts[XY].flip += xprd;
                        fxy = 1;
                    }
                    if self.tilts[XY].flip * xprdinv > 0.5 {
                        self.tilts[XY].flip -= xprd;
                        fxy = -1;
                    }
                }
                self.flipxy = fxy;
                self.flipxz = fxz;
                self.flipyz = fyz;
                self.flip_pending = fxy != 0 || fxz != 0 || fyz != 0;
                if self.flip_pending {
                    lmp.neighbor.forced.push(lmp.update.ntimestep + 1);
                }
            }
        }

        // remap x: the group's atoms keep their lamda coordinates in the new box
        let bit = self.base.groupbit;
        let remap_x = self.remap == Remap::X;
        let tri = self.triclinic;
        let old_lo = lmp.domain.boxlo;
        let h_inv = [0, 1, 2].map(|d| 1.0 / lmp.domain.prd[d]);
        if remap_x {
            let dom = &lmp.domain;
            let atom = &mut lmp.atom;
            for (x, &m) in atom.x.iter_mut().zip(atom.mask.iter()) {
                if m & bit != 0 {
                    if tri {
                        *x = dom.x2lamda(x);
                    } else {
                        for d in 0..3 {
                            x[d] = h_inv[d] * (x[d] - old_lo[d]);
                        }
                    }
                }
            }
        }
        let flags = self.dimflag();
        for d in 0..3 {
            if flags[d] {
                lmp.domain.boxlo[d] = self.dims[d].lo_target;
                lmp.domain.boxhi[d] = self.dims[d].hi_target;
            }
        }
        if tri {
            if self.tilts[YZ].style != TiltStyle::None {
                lmp.domain.yz = self.tilts[YZ].target;
            }
            if self.tilts[XZ].style != TiltStyle::None {
                lmp.domain.xz = self.tilts[XZ].target;
            }
            if self.tilts[XY].style != TiltStyle::None {
                lmp.domain.xy = self.tilts[XY].target;
            }
        }
        lmp.domain.set_global_box();
        if remap_x {
            let lo = lmp.domain.boxlo;
            let h = lmp.domain.prd;
            let dom = &lmp.domain;
            let atom = &mut lmp.atom;
            for (x, &m) in atom.x.iter_mut().zip(atom.mask.iter()) {
                if m & bit != 0 {
                    if tri {
                        *x = dom.lamda2x(x);
                    } else {
                        for d in 0..3 {
                            x[d] = h[d] * x[d] + lo[d];
                        }
                    }
                }
            }
        }
        lmp.neighbor.box_changed_domain(&lmp.domain);
    }
}

impl Fix for Deform {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        // reneighboring is forced (and the flip done in pre_exchange) only when tilts can flip
        let tilting = self.tilts.iter().any(|t| t.style != TiltStyle::None);
        if self.flip && tilting {
            END_OF_STEP | PRE_EXCHANGE
        } else {
            END_OF_STEP
        }
    }
    fn nevery(&self) -> i64 {
        self.nevery
    }
    fn box_change(&self) -> bool {
        true
    }
    /// The box flipped on the previous step (LAMMPS `pre_exchange`): set the flipped tilts,
    /// adjust the image flags (`image_flip`, before the remap changes them) and remap the
    /// atoms into the new box.
    fn pre_exchange(&mut self, lmp: &mut Lammps) -> Result<()> {
        if !self.flip_pending {
            return Ok(());
        }
        for t in 0..3 {
            self.tilts[t].target = self.tilts[t].flip;
        }
        let d = &mut lmp.domain;
        d.yz = self.tilts[YZ].flip;
        d.xz = self.tilts[XZ].flip;
        d.xy = self.tilts[XY].flip;
        d.set_global_box();
        let atom = &mut lmp.atom;
        crate::domain::Domain::image_flip(&mut atom.image, self.flipxy, self.flipxz, self.flipyz);
        for (x, im) in atom.x.iter_mut().zip(atom.image.iter_mut()) {
            d.remap(x, im);
        }
        // x2lamda, (serial) irregular migration, lamda2x
        for x in atom.x.iter_mut() {
            *x = d.lamda2x(&d.x2lamda(x));
        }
        self.flip_pending = false;
        // only this step's entry: other fixes (fix balance) schedule theirs too
        let ts = lmp.update.ntimestep;
        lmp.neighbor.forced.retain(|&s| s != ts);
        lmp.neighbor.box_changed_domain(&lmp.domain);
        Ok(())
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        let count = lmp
            .modify
            .fixes
            .iter()
            .filter(|f| {
                f.try_borrow()
                    .map(|f| f.base().style == "deform")
                    .unwrap_or(true)
            })
            .count();
        if count > 1 {
            bail!("More than one fix deform");
        }
        let u = &lmp.update;
        let delt = (u.endstep - u.beginstep) as f64 * u.dt;
        let names = self
            .dims
            .iter()
            .map(|d| &d.vars)
            .chain(self.tilts.iter().map(|t| &t.vars));
        for vars in names {
            if let Some((h, r)) = vars {
                for name in [h, r] {
                    match super::var_kind(lmp, name) {
                        None => bail!("Variable name {} for fix deform does not exist", name),
                        Some(super::VarKind::Equal) => {}
                        Some(_) => bail!("Variable {} for fix deform is invalid style", name),
                    }
                }
            }
        }
        let single = u.firststep == u.beginstep;
        let d = &lmp.domain;
        let vol = d.prd[0] * d.prd[1] * d.prd[2];
        for i in 0..3 {
            let dm = &mut self.dims[i];
            if single {
                dm.lo_start = d.boxlo[i];
                dm.hi_start = d.boxhi[i];
                dm.vol_start = vol;
            } else {
                dm.lo_start = dm.lo_initial;
                dm.hi_start = dm.hi_initial;
                dm.vol_start = dm.vol_initial;
            }
            let (lo, hi) = (dm.lo_start, dm.hi_start);
            match dm.style {
                Style::Final { lo: flo, hi: fhi } => {
                    dm.lo_stop = flo;
                    dm.hi_stop = fhi;
                }
                Style::Delta { dlo, dhi } => {
                    dm.lo_stop = lo + dlo;
                    dm.hi_stop = hi + dhi;
                }
                Style::Scale(s) => {
                    let shift = 0.5 * s * (hi - lo);
                    dm.lo_stop = 0.5 * (lo + hi) - shift;
                    dm.hi_stop = 0.5 * (lo + hi) + shift;
                }
                Style::Vel(v) => {
                    dm.lo_stop = lo - 0.5 * delt * v;
                    dm.hi_stop = hi + 0.5 * delt * v;
                }
                Style::Erate(r) => {
                    let shift = 0.5 * delt * r * (hi - lo);
                    dm.lo_stop = lo - shift;
                    dm.hi_stop = hi + shift;
                    if dm.hi_stop <= dm.lo_stop {
                        bail!("Final box dimension due to fix deform is < 0.0");
                    }
                }
                Style::Trate(r) => {
                    let shift = 0.5 * ((hi - lo) * (r * delt).exp());
                    dm.lo_stop = 0.5 * (lo + hi) - shift;
                    dm.hi_stop = 0.5 * (lo + hi) + shift;
                }
                Style::Wiggle { amplitude, period } => {
                    let shift = 0.5 * amplitude * (std::f64::consts::TAU * delt / period).sin();
                    dm.lo_stop = lo - shift;
                    dm.hi_stop = hi + shift;
                }
                Style::None | Style::Volume | Style::Variable => {}
            }
        }
        let tilt_now = [d.yz, d.xz, d.xy];
        // the second dimension's start length for erate (z for yz and xz, y for xy)
        let len_start = |k: usize| self.dims[k].hi_start - self.dims[k].lo_start;
        let h_bb = [len_start(2), len_start(2), len_start(1)];
        for t in 0..3 {
            let tl = &mut self.tilts[t];
            tl.start = if single { tilt_now[t] } else { tl.initial };
            let start = tl.start;
            match tl.style {
                TiltStyle::Final(f) => tl.stop = f,
                TiltStyle::Delta(dt) => tl.stop = start + dt,
                TiltStyle::Vel(v) => tl.stop = start + delt * v,
                TiltStyle::Erate(r) => tl.stop = start + delt * r * h_bb[t],
                TiltStyle::Trate(r) => tl.stop = start * (r * delt).exp(),
                TiltStyle::Wiggle { amplitude, period } => {
                    let shift = amplitude * (std::f64::consts::TAU * delt / period).sin();
                    tl.stop = start + shift;
                    // extremes the tilt reaches during the run
                    let (mn, mx) = if amplitude >= 0.0 {
                        if delt < 0.25 * period {
                            (start, start + shift)
                        } else if delt < 0.5 * period {
                            (start, start + amplitude)
                        } else if delt < 0.75 * period {
                            (start - shift, start + amplitude)
                        } else {
                            (start - amplitude, start + amplitude)
                        }
                    } else if delt < 0.25 * period {
                        (start - shift, start)
                    } else if delt < 0.5 * period {
                        (start - amplitude, start)
                    } else if delt < 0.75 * period {
                        (start - amplitude, start + shift)
                    } else {
                        (start - amplitude, start + amplitude)
                    };
                    tl.min = mn;
                    tl.max = mx;
                }
                TiltStyle::None | TiltStyle::Variable => {}
            }
        }
        for t in 0..3 {
            if matches!(self.tilts[t].style, TiltStyle::Trate(_)) && self.tilts[t].start == 0.0 {
                bail!("Cannot use fix deform trate on a box with zero tilt");
            }
        }

        // a yz change that would flip the box cannot go with a changing xy (the flips would
        // change xz continuously)
        let (yz, xy) = (&self.tilts[YZ], &self.tilts[XY]);
        if yz.style != TiltStyle::None && xy.style != TiltStyle::None {
            if self.flip && yz.style == TiltStyle::Variable {
                bail!("Fix deform cannot use yz variable with xy");
            }
            let (lo, hi) = if matches!(yz.style, TiltStyle::Wiggle { .. }) {
                (yz.min, yz.max)
            } else {
                (yz.stop, yz.stop)
            };
            if self.flip {
                let y = &self.dims[1];
                let mut bad = false;
                let ls = y.hi_start - y.lo_start;
                if lo / ls < -0.5 || hi / ls > 0.5 {
                    bad = true;
                }
                if y.style != Style::None {
                    let le = y.hi_stop - y.lo_stop;
                    if lo / le < -0.5 || hi / le > 0.5 {
                        bad = true;
                    }
                }
                if bad {
                    bail!("Fix deform is changing yz too much with xy");
                }
            }
        }

        // box rates for remap v: constant for the linear styles, set every step by the others
        let dom = &mut lmp.domain;
        for i in 0..3 {
            let dm = &self.dims[i];
            dom.h_rate[i] = 0.0;
            dom.h_ratelo[i] = 0.0;
            if matches!(
                dm.style,
                Style::Final { .. }
                    | Style::Delta { .. }
                    | Style::Scale(_)
                    | Style::Vel(_)
                    | Style::Erate(_)
            ) {
                let (dlo_dt, dhi_dt) = if delt != 0.0 {
                    (
                        (dm.lo_stop - dm.lo_start) / delt,
                        (dm.hi_stop - dm.hi_start) / delt,
                    )
                } else {
                    (0.0, 0.0)
                };
                dom.h_rate[i] = dhi_dt - dlo_dt;
                dom.h_ratelo[i] = dlo_dt;
            }
        }
        for t in 0..3 {
            let tl = &self.tilts[t];
            dom.h_rate[3 + t] = 0.0;
            if matches!(
                tl.style,
                TiltStyle::Final(_) | TiltStyle::Delta(_) | TiltStyle::Vel(_) | TiltStyle::Erate(_)
            ) && delt != 0.0
            {
                dom.h_rate[3 + t] = (tl.stop - tl.start) / delt;
            }
        }
        // Domain::init: remap v shifts velocities across periodic faces
        if self.remap == Remap::V {
            dom.deform_vremap = true;
            dom.deform_groupbit = self.base.groupbit;
        }
        Ok(())
    }
    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.apply_strain(lmp)?;
        self.apply_volume(lmp);
        self.update_domain(lmp);
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// `wiggle A Tp` of a dimension or tilt: amplitude and a positive period.
fn wiggle_args(w: &[String], base: &FixBase) -> Result<(f64, f64)> {
    let amplitude = args::numeric(&w[0])?;
    let period = args::numeric(&w[1])?;
    if period <= 0.0 {
        bail!("Illegal fix {} wiggle period, must be positive", base.style);
    }
    Ok((amplitude, period))
}

/// `variable v_lo v_hi` (dimension) or `variable v_tilt v_rate` (tilt): the variable names.
fn variable_args(w: &[String], base: &FixBase) -> Result<(String, String)> {
    let name = |k: usize| -> Result<String> {
        match w[k].strip_prefix("v_") {
            Some(n) => Ok(n.to_string()),
            None => bail!("Illegal fix {} variable name {}", base.style, w[k]),
        }
    };
    Ok((name(0)?, name(1)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lmp_with_box() -> Lammps {
        let mut lmp = Lammps::new();
        for l in [
            "units si",
            "atom_style sphere",
            "region box block 0 1 0 2 0 3 units box",
            "create_box 1 box",
        ] {
            assert!(lmp.one(l).is_ok(), "{l}");
        }
        lmp
    }

    fn error_of(lmp: &mut Lammps, line: &str) -> String {
        match lmp.one(line) {
            Err(crate::input::Stop::Error(e)) => e.to_string(),
            _ => String::from("no error"),
        }
    }

    #[test]
    fn tilt_needs_triclinic() {
        let mut lmp = lmp_with_box();
        let e = error_of(&mut lmp, "fix d all deform 1 xy final 0.1");
        assert!(
            e.contains("Fix deform tilt factors require triclinic box"),
            "{e}"
        );
    }

    #[test]
    fn errors_as_lammps() {
        let mut lmp = lmp_with_box();
        let e = error_of(&mut lmp, "fix d all deform 0 x final 0 2");
        assert!(e.contains("Fix deform Nevery must be > 0"));
        let e = error_of(&mut lmp, "fix d all deform 1 x volume");
        assert!(e.contains("Fix deform volume setting is invalid"));
        let e = error_of(&mut lmp, "fix d all deform 1 x final 0 2 bogus 1");
        assert!(e.contains("Unknown fix deform keyword: bogus"));
        let e = error_of(&mut lmp, "fix d all deform 1 x wiggle 0.1 0");
        assert!(e.contains("wiggle period, must be positive"));
    }

    fn lmp_with_prism(boundary: &str) -> Lammps {
        let mut lmp = Lammps::new();
        for l in [
            "units si",
            "atom_style sphere",
            boundary,
            "region box prism 0 1 0 1 0 1 0 0 0 units box",
            "create_box 1 box",
        ] {
            assert!(lmp.one(l).is_ok(), "{l}");
        }
        lmp
    }

    /// Each script line in turn; the error of the first failing one (texts checked against
    /// LAMMPS 22 Jul 2025).
    fn first_error(lmp: &mut Lammps, lines: &[&str]) -> String {
        for l in lines {
            let e = error_of(lmp, l);
            if e != "no error" {
                return e;
            }
        }
        String::from("no error")
    }

    #[test]
    fn tilt_errors_as_lammps() {
        let cases: [(&str, &[&str], &str); 8] = [
            (
                "boundary p p p",
                &["fix d all deform 1 xy final 0.1 yz final 0.6", "run 0"],
                "Fix deform is changing yz too much with xy",
            ),
            (
                "boundary p p p",
                &[
                    "fix d all deform 1 yz wiggle 0.7 1e-8 xy final 0.1",
                    "run 10",
                ],
                "Fix deform is changing yz too much with xy",
            ),
            (
                "boundary p p p",
                &[
                    "variable a equal 0",
                    "variable b equal 0",
                    "fix d all deform 1 yz variable v_a v_b xy final 0.1",
                    "run 0",
                ],
                "Fix deform cannot use yz variable with xy",
            ),
            (
                "boundary p p p",
                &["fix d all deform 1 xy trate 0.1", "run 0"],
                "Cannot use fix deform trate on a box with zero tilt",
            ),
            (
                "boundary p s p",
                &["fix d all deform 1 xy final 0.1"],
                "Cannot use fix deform tilt on a shrink-wrapped 2nd dim",
            ),
            (
                "boundary p p p",
                &["fix d all deform 1 xy bogus 1"],
                "Illegal fix deform command argument: bogus",
            ),
            (
                "boundary p p p",
                &["fix d all deform 1 xz final"],
                "Illegal fix deform final command: missing argument(s)",
            ),
            (
                "boundary p p p",
                &["fix d all deform 1 xy erate 0.1 remap q"],
                "Illegal fix deform remap command: q",
            ),
        ];
        for (b, lines, want) in cases {
            let mut lmp = lmp_with_prism(b);
            let e = first_error(&mut lmp, lines);
            assert!(e.contains(want), "{lines:?}: {e}");
        }
        // without the flip check, yz may change freely along with xy (LAMMPS accepts it)
        let mut lmp = lmp_with_prism("boundary p p p");
        let e = first_error(
            &mut lmp,
            &[
                "fix d all deform 1 yz final 0.6 xy final 0.1 flip no",
                "run 0",
            ],
        );
        assert_eq!(e, "no error");
    }

    #[test]
    fn remap_v_sets_domain_rates() {
        let mut lmp = lmp_with_prism("boundary p p p");
        for l in [
            "fix d all deform 1 xy erate 0.5 x vel 0.2 remap v",
            "timestep 0.01",
            "run 10",
        ] {
            assert!(lmp.one(l).is_ok(), "{l}");
        }
        let d = &lmp.domain;
        assert!(d.deform_vremap);
        // xy erate: rate times the start y length; x vel: the length rate, lo moving at -v/2
        // (LAMMPS: (stop - start) / delt over the run, 0 for a run of 0 steps)
        assert_eq!(d.h_rate[5], 0.5);
        assert!((d.h_rate[0] - 0.2).abs() < 1e-12, "{}", d.h_rate[0]);
        assert!((d.h_ratelo[0] + 0.1).abs() < 1e-12, "{}", d.h_ratelo[0]);
    }
}
