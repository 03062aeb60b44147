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
//! time; `volume` dimensions follow from the others. Orthogonal boxes only: the tilt
//! parameters `xy`, `xz`, `yz` are refused on an orthogonal box with LAMMPS's error and are
//! not yet implemented on a triclinic one (the settings array keeps their slots 3..6 so they
//! can be added).
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, END_OF_STEP};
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
    pub remap: Remap,
    pub flip: bool,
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
        let nevery = args::inumeric(&a[0])?;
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
                        let amplitude = args::numeric(&a[iarg + 2])?;
                        let period = args::numeric(&a[iarg + 3])?;
                        if period <= 0.0 {
                            bail!("Illegal fix {} wiggle period, must be positive", base.style);
                        }
                        (Style::Wiggle { amplitude, period }, 4)
                    }
                    "variable" => {
                        need(iarg, 4, st)?;
                        let mut names = vec![];
                        for k in 2..4 {
                            match a[iarg + k].strip_prefix("v_") {
                                Some(n) => names.push(n.to_string()),
                                None => bail!(
                                    "Illegal fix {} variable name {}",
                                    base.style,
                                    a[iarg + k]
                                ),
                            }
                        }
                        dims[i].vars = Some((names[0].clone(), names[1].clone()));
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
                bail!(
                    "Fix {} tilt factors (xy, xz, yz) are not yet implemented in lmp-rs",
                    base.style
                );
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

        // lattice scaling of the styles with distance units
        let any_dist = dims.iter().any(|d| {
            matches!(
                d.style,
                Style::Final { .. } | Style::Delta { .. } | Style::Vel(_) | Style::Wiggle { .. }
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

        if remap == Remap::V {
            bail!("Fix deform remap v is not yet implemented in lmp-rs");
        }

        Ok(Deform {
            base,
            nevery,
            dims,
            remap,
            flip,
        })
    }

    /// Which of x, y, z this fix controls (LAMMPS `dimflag`).
    pub fn dimflag(&self) -> [bool; 3] {
        [0, 1, 2].map(|i| self.dims[i].style != Style::None)
    }

    /// New targets from the strain styles (LAMMPS `apply_strain`).
    fn apply_strain(&mut self, lmp: &Lammps) -> Result<()> {
        let u = &lmp.update;
        let mut delta = (u.ntimestep - u.beginstep) as f64;
        if delta != 0.0 {
            delta /= (u.endstep - u.beginstep) as f64;
        }
        let elapsed = (u.ntimestep - u.beginstep) as f64 * u.dt;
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
                }
                Style::Wiggle { amplitude, period } => {
                    let shift = 0.5 * amplitude * (std::f64::consts::TAU * elapsed / period).sin();
                    dm.lo_target = dm.lo_start - shift;
                    dm.hi_target = dm.hi_start + shift;
                }
                Style::Variable => {
                    let (name, _) = dm.vars.clone().unwrap_or_default();
                    let del = crate::env::equal_variable(lmp, &name)?;
                    let dm = &mut self.dims[i];
                    dm.lo_target = dm.lo_start - 0.5 * del;
                    dm.hi_target = dm.hi_start + 0.5 * del;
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
        Ok(())
    }

    /// Targets of the `volume` dimensions from the others (LAMMPS `apply_volume`).
    fn apply_volume(&mut self) {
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
            let dm = &mut self.dims[i];
            dm.lo_target = 0.5 * (dm.lo_start + dm.hi_start) - shift;
            dm.hi_target = 0.5 * (dm.lo_start + dm.hi_start) + shift;
        }
    }

    /// Set the new box and carry the group's atoms along (LAMMPS `update_domain`, orthogonal).
    fn update_domain(&mut self, lmp: &mut Lammps) {
        let bit = self.base.groupbit;
        let remap_x = self.remap == Remap::X;
        // reduced coordinates in the old box: h_inv * (x - boxlo), h_inv = 1/prd
        let old_lo = lmp.domain.boxlo;
        let h_inv = [0, 1, 2].map(|d| 1.0 / lmp.domain.prd[d]);
        if remap_x {
            let atom = &mut lmp.atom;
            for (x, &m) in atom.x.iter_mut().zip(atom.mask.iter()) {
                if m & bit != 0 {
                    for d in 0..3 {
                        x[d] = h_inv[d] * (x[d] - old_lo[d]);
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
        lmp.domain.set_global_box();
        if remap_x {
            let lo = lmp.domain.boxlo;
            let h = lmp.domain.prd;
            let atom = &mut lmp.atom;
            for (x, &m) in atom.x.iter_mut().zip(atom.mask.iter()) {
                if m & bit != 0 {
                    for d in 0..3 {
                        x[d] = h[d] * x[d] + lo[d];
                    }
                }
            }
        }
        let d = &lmp.domain;
        lmp.neighbor.box_changed(d.boxlo, d.boxhi, d.prd);
    }
}

impl Fix for Deform {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        END_OF_STEP
    }
    fn nevery(&self) -> i64 {
        self.nevery
    }
    fn box_change(&self) -> bool {
        true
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
        for dm in &self.dims {
            if let Some((h, r)) = &dm.vars {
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
        Ok(())
    }
    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.apply_strain(lmp)?;
        self.apply_volume();
        self.update_domain(lmp);
        Ok(())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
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
}
