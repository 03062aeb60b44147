//! `fix ID group move linear|wiggle|rotate|variable args [units box|lattice]` (LAMMPS
//! `FixMove`): prescribed motion. Positions are set from each atom's unwrapped position at
//! the time the fix was defined (`xoriginal`) and the time since then; components given as
//! `NULL` are integrated as `fix nve` does (half-step velocity, full-step position in
//! initial_integrate, half-step velocity in final_integrate). The new position is brought to
//! the periodic image nearest the old one (LAMMPS `Domain::remap_near`), image flags kept.
//! `rotate` also sets a sphere's angular velocity to the rotation's. `transrot` is an error.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, FINAL_INTEGRATE, INITIAL_INTEGRATE};
use crate::{args, bail};
use std::collections::HashMap;

enum Style {
    /// Velocity per dimension, None for NULL.
    Linear([Option<f64>; 3]),
    /// Amplitude per dimension, None for NULL.
    Wiggle([Option<f64>; 3]),
    Rotate {
        point: [f64; 3],
        runit: [f64; 3],
    },
    /// Displacement and velocity variables per dimension.
    Variable {
        disp: [Option<String>; 3],
        vel: [Option<String>; 3],
    },
}

pub struct Move {
    base: FixBase,
    style: Style,
    omega_rotate: f64,
    time_origin: i64,
    /// Unwrapped position at the fix's definition, by atom tag (0 for atoms outside the
    /// group then, as LAMMPS).
    xoriginal: HashMap<i64, [f64; 3]>,
    /// Variable styles decided at init: true for atom-style.
    disp_atom: [bool; 3],
    vel_atom: [bool; 3],
}

fn null_or_num(w: &str) -> Result<Option<f64>> {
    if w == "NULL" {
        Ok(None)
    } else {
        Ok(Some(args::numeric(w)?))
    }
}

fn null_or_var(w: &str) -> Result<Option<String>> {
    if w == "NULL" {
        return Ok(None);
    }
    match w.strip_prefix("v_") {
        Some(v) => Ok(Some(v.to_string())),
        None => bail!("Argument must be either NULL or variable reference"),
    }
}

/// LAMMPS `Domain::remap_near` (orthogonal box): `xnew` moved by whole periods to within
/// half a period of `xold` in each periodic dimension.
fn remap_near(d: &crate::domain::Domain, xnew: &mut [f64; 3], xold: &[f64; 3]) {
    for k in 0..3 {
        if !d.periodic[k] {
            continue;
        }
        let period = d.prd[k];
        let half = 0.5 * period;
        if xnew[k] - xold[k] > period {
            let n = ((xnew[k] - xold[k]) / period) as i32;
            xnew[k] -= n as f64 * period;
        }
        while xnew[k] - xold[k] > half {
            xnew[k] -= period;
        }
        if xold[k] - xnew[k] > period {
            let n = ((xold[k] - xnew[k]) / period) as i32;
            xnew[k] += n as f64 * period;
        }
        while xold[k] - xnew[k] > half {
            xnew[k] += period;
        }
    }
}

impl Move {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.is_empty() {
            bail!("Illegal fix move command: missing argument(s)");
        }
        let need = |n: usize| -> Result<()> {
            if a.len() < n + 1 {
                bail!("Illegal fix move {} command: missing argument(s)", a[0]);
            }
            Ok(())
        };
        let (mut style, iarg, period) = match a[0].as_str() {
            "linear" => {
                need(3)?;
                let v = [
                    null_or_num(&a[1])?,
                    null_or_num(&a[2])?,
                    null_or_num(&a[3])?,
                ];
                (Style::Linear(v), 4, None)
            }
            "wiggle" => {
                need(4)?;
                let v = [
                    null_or_num(&a[1])?,
                    null_or_num(&a[2])?,
                    null_or_num(&a[3])?,
                ];
                (Style::Wiggle(v), 5, Some(args::numeric(&a[4])?))
            }
            "rotate" => {
                need(7)?;
                let mut p = [0.0; 3];
                let mut ax = [0.0; 3];
                for k in 0..3 {
                    p[k] = args::numeric(&a[1 + k])?;
                    ax[k] = args::numeric(&a[4 + k])?;
                }
                let len = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
                if len == 0.0 {
                    bail!("Zero length rotation vector with fix move");
                }
                let runit = [ax[0] / len, ax[1] / len, ax[2] / len];
                (
                    Style::Rotate { point: p, runit },
                    8,
                    Some(args::numeric(&a[7])?),
                )
            }
            "variable" => {
                need(6)?;
                let disp = [
                    null_or_var(&a[1])?,
                    null_or_var(&a[2])?,
                    null_or_var(&a[3])?,
                ];
                let vel = [
                    null_or_var(&a[4])?,
                    null_or_var(&a[5])?,
                    null_or_var(&a[6])?,
                ];
                (Style::Variable { disp, vel }, 7, None)
            }
            "transrot" => bail!("fix move transrot is not yet implemented in lmp-rs"),
            m => bail!("Unknown fix move mode {}", m),
        };
        let mut scale = true;
        let mut i = iarg;
        while i < a.len() {
            match a[i].as_str() {
                "units" => {
                    let Some(u) = a.get(i + 1) else {
                        bail!("Illegal fix move units command: missing argument(s)");
                    };
                    scale = match u.as_str() {
                        "box" => false,
                        "lattice" => true,
                        _ => bail!("Unknown fix move units setting {}", u),
                    };
                    i += 2;
                }
                k => bail!("Unknown fix move keyword {}", k),
            }
        }
        if lmp.domain.dimension == 2 {
            match &style {
                Style::Linear(v) if v[2].is_some_and(|z| z != 0.0) => {
                    bail!("Fix move cannot set linear z motion for 2d problem")
                }
                Style::Wiggle(v) if v[2].is_some_and(|z| z != 0.0) => {
                    bail!("Fix move cannot set wiggle z motion for 2d problem")
                }
                Style::Rotate { runit, .. } if runit[0] != 0.0 || runit[1] != 0.0 => {
                    bail!("Fix move cannot rotate around non z-axis for 2d problem")
                }
                Style::Variable { disp, vel } if disp[2].is_some() || vel[2].is_some() => {
                    bail!("Fix move cannot define z or vz variable for 2d problem")
                }
                _ => {}
            }
        }
        if scale {
            let sc = lmp.lattice.spacing;
            match &mut style {
                Style::Linear(v) | Style::Wiggle(v) => {
                    for k in 0..3 {
                        if let Some(x) = v[k].as_mut() {
                            *x *= sc[k];
                        }
                    }
                }
                Style::Rotate { point, .. } => {
                    for k in 0..3 {
                        point[k] *= sc[k];
                    }
                }
                Style::Variable { .. } => {}
            }
        }
        let omega_rotate = match period {
            Some(p) => 2.0 * std::f64::consts::PI / p,
            None => 0.0,
        };
        let at = &lmp.atom;
        let mut xoriginal = HashMap::new();
        for i in 0..at.nlocal() {
            let x0 = if at.mask[i] & base.groupbit != 0 {
                lmp.domain.unmap(&at.x[i], &at.image[i])
            } else {
                [0.0; 3]
            };
            xoriginal.insert(at.tag[i], x0);
        }
        Ok(Move {
            base,
            style,
            omega_rotate,
            time_origin: lmp.update.ntimestep,
            xoriginal,
            disp_atom: [false; 3],
            vel_atom: [false; 3],
        })
    }

    /// The original position of local atom `i`; an atom created after the fix gets one as
    /// LAMMPS's `set_arrays` gives it (its position now, backed up along the motion).
    fn xorig(&mut self, lmp: &Lammps, i: usize) -> Result<[f64; 3]> {
        let a = &lmp.atom;
        let tag = a.tag[i];
        if let Some(x) = self.xoriginal.get(&tag) {
            return Ok(*x);
        }
        if a.mask[i] & self.base.groupbit == 0 {
            self.xoriginal.insert(tag, [0.0; 3]);
            return Ok([0.0; 3]);
        }
        let x = lmp.domain.unmap(&a.x[i], &a.image[i]);
        if lmp.update.ntimestep != self.time_origin {
            bail!("fix move with atoms added after the fix moved them is not yet implemented in lmp-rs");
        }
        self.xoriginal.insert(tag, x);
        Ok(x)
    }

    /// Which dimensions are integrated (NULL) rather than prescribed.
    fn free(&self) -> [bool; 3] {
        match &self.style {
            Style::Linear(v) | Style::Wiggle(v) => [v[0].is_none(), v[1].is_none(), v[2].is_none()],
            Style::Rotate { .. } => [false; 3],
            Style::Variable { disp, vel } => {
                [0, 1, 2].map(|k| disp[k].is_none() && vel[k].is_none())
            }
        }
    }
}

impl Fix for Move {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        INITIAL_INTEGRATE | FINAL_INTEGRATE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        if let Style::Variable { disp, vel } = &self.style {
            for (names, flags) in [(disp, &mut self.disp_atom), (vel, &mut self.vel_atom)] {
                for k in 0..3 {
                    if let Some(n) = &names[k] {
                        flags[k] = match var_kind(lmp, n) {
                            None => bail!("Variable name {} for fix move does not exist", n),
                            Some(VarKind::Equal) => false,
                            Some(VarKind::Atom) => true,
                            Some(_) => bail!("Variable name {} for fix move is invalid style", n),
                        };
                    }
                }
            }
        }
        Ok(())
    }
    fn initial_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        let dt = lmp.update.dt;
        let dtv = dt;
        let dtf = 0.5 * dt * lmp.units.ftm2v;
        let delta = (lmp.update.ntimestep - self.time_origin) as f64 * dt;
        let bit = self.base.groupbit;
        // the variables of this step, x y z then vx vy vz (LAMMPS's order)
        let mut deq = [0.0; 3];
        let mut veq = [0.0; 3];
        let mut datom: [Vec<f64>; 3] = Default::default();
        let mut vatom: [Vec<f64>; 3] = Default::default();
        if let Style::Variable { disp, vel } = &self.style {
            for k in 0..3 {
                if let Some(n) = &disp[k] {
                    if self.disp_atom[k] {
                        datom[k] = crate::env::atom_variable(lmp, n)?;
                    } else {
                        deq[k] = crate::env::equal_variable(lmp, n)?;
                    }
                }
            }
            for k in 0..3 {
                if let Some(n) = &vel[k] {
                    if self.vel_atom[k] {
                        vatom[k] = crate::env::atom_variable(lmp, n)?;
                    } else {
                        veq[k] = crate::env::equal_variable(lmp, n)?;
                    }
                }
            }
        }
        let (sine, cosine) = {
            let arg = self.omega_rotate * delta;
            (arg.sin(), arg.cos())
        };
        let w = self.omega_rotate;
        let sphere = lmp.atom.has_attr("omega");
        for i in 0..lmp.atom.nlocal() {
            if lmp.atom.mask[i] & bit == 0 {
                continue;
            }
            let x0 = self.xorig(lmp, i)?;
            let a = &mut lmp.atom;
            let xold = a.x[i];
            let dtfm = dtf / a.rmass[i];
            let (x, v, f) = (&mut a.x[i], &mut a.v[i], a.f[i]);
            let nve = |k: usize, x: &mut [f64; 3], v: &mut [f64; 3]| {
                v[k] += dtfm * f[k];
                x[k] += dtv * v[k];
            };
            match &self.style {
                Style::Linear(vel) => {
                    for k in 0..3 {
                        match vel[k] {
                            Some(vk) => {
                                v[k] = vk;
                                x[k] = x0[k] + vk * delta;
                            }
                            None => nve(k, x, v),
                        }
                    }
                }
                Style::Wiggle(amp) => {
                    for k in 0..3 {
                        match amp[k] {
                            Some(ak) => {
                                v[k] = ak * w * cosine;
                                x[k] = x0[k] + ak * sine;
                            }
                            None => nve(k, x, v),
                        }
                    }
                }
                Style::Rotate { point, runit } => {
                    let r = runit;
                    let d = [x0[0] - point[0], x0[1] - point[1], x0[2] - point[2]];
                    let ddotr = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
                    let c = [ddotr * r[0], ddotr * r[1], ddotr * r[2]];
                    let aa = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
                    let b = [
                        r[1] * aa[2] - r[2] * aa[1],
                        r[2] * aa[0] - r[0] * aa[2],
                        r[0] * aa[1] - r[1] * aa[0],
                    ];
                    let disp = [
                        aa[0] * cosine + b[0] * sine,
                        aa[1] * cosine + b[1] * sine,
                        aa[2] * cosine + b[2] * sine,
                    ];
                    x[0] = point[0] + c[0] + disp[0];
                    x[1] = point[1] + c[1] + disp[1];
                    x[2] = point[2] + c[2] + disp[2];
                    v[0] = w * (r[1] * disp[2] - r[2] * disp[1]);
                    v[1] = w * (r[2] * disp[0] - r[0] * disp[2]);
                    v[2] = w * (r[0] * disp[1] - r[1] * disp[0]);
                    if sphere && a.radius[i] > 0.0 {
                        a.omega[i] = [w * r[0], w * r[1], w * r[2]];
                    }
                }
                Style::Variable { disp, vel } => {
                    for k in 0..3 {
                        let dk = if self.disp_atom[k] {
                            datom[k].get(i).copied().unwrap_or(0.0)
                        } else {
                            deq[k]
                        };
                        let vk = if self.vel_atom[k] {
                            vatom[k].get(i).copied().unwrap_or(0.0)
                        } else {
                            veq[k]
                        };
                        match (disp[k].is_some(), vel[k].is_some()) {
                            (true, true) => {
                                v[k] = vk;
                                x[k] = x0[k] + dk;
                            }
                            (true, false) => x[k] = x0[k] + dk,
                            (false, true) => {
                                v[k] = vk;
                                x[k] += dtv * v[k];
                            }
                            (false, false) => nve(k, x, v),
                        }
                    }
                }
            }
            remap_near(&lmp.domain, &mut lmp.atom.x[i], &xold);
        }
        Ok(())
    }
    fn final_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        let free = self.free();
        if !free.iter().any(|&f| f) {
            return Ok(());
        }
        let dtf = 0.5 * lmp.update.dt * lmp.units.ftm2v;
        let a = &mut lmp.atom;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.base.groupbit != 0 {
                let dtfm = dtf / a.rmass[i];
                for k in 0..3 {
                    if free[k] {
                        a.v[i][k] += dtfm * a.f[i][k];
                    }
                }
            }
        }
        Ok(())
    }
}
