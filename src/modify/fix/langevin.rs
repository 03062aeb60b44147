//! `fix langevin Tstart Tstop damp seed [omega yes|no] [zero yes|no] [scale type ratio]...
//! [tally yes|no] [angmom no|factor] [gjf no]`: drag plus uniform random force (and torque
//! with `omega yes`), spec granular.md §11.1, LAMMPS `FixLangevin` (gjf no).
//!
//! The RanMars stream (seed + rank 0) is created at definition and consumed at setup and
//! every step, atoms in local index order: first three draws per group atom for the force,
//! then (omega) three per group atom for the torque.
#![allow(clippy::needless_range_loop)] // x/y/z loops index several arrays in LAMMPS's order
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, END_OF_STEP, POST_FORCE};
use crate::random::RanMars;
use crate::{args, bail, err_one};
use std::cell::Cell;

/// Moment of inertia prefactor of a solid sphere.
const SINERTIA: f64 = 0.4;

#[derive(Clone, PartialEq)]
enum TStyle {
    Constant(f64),
    /// `v_name`, resolved at init to equal or atom style.
    Var(String),
}

pub struct Langevin {
    base: FixBase,
    tstyle: TStyle,
    /// Atom-style temperature variable (decided at init).
    tatom: bool,
    t_stop: f64,
    t_period: f64,
    random: RanMars,
    ratio: Vec<f64>,
    oflag: bool,
    zeroflag: bool,
    tallyflag: bool,
    ascale: f64,
    /// Current target temperature (`t_target`) and its square root for constant/equal.
    t_target: f64,
    tsqrt: f64,
    /// Per-atom temperatures of an atom-style variable (local order).
    tforce: Vec<f64>,
    /// Langevin force of the last post_force, per local atom (tally only).
    flangevin: Vec<[f64; 3]>,
    flangevin_allocated: bool,
    /// Reservoir energy bookkeeping (tally); cells because `compute_scalar` edits them.
    energy: Cell<f64>,
    energy_onestep: Cell<f64>,
}

fn yes_no(w: Option<&String>) -> Result<bool> {
    match w {
        Some(s) => args::logical(s),
        None => bail!("Illegal fix langevin command"),
    }
}

impl Langevin {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 4 {
            bail!("Illegal fix langevin command");
        }
        let tstyle = match a[0].strip_prefix("v_") {
            Some(name) => TStyle::Var(name.to_string()),
            None => TStyle::Constant(args::numeric(&a[0])?),
        };
        let t_stop = args::numeric(&a[1])?;
        let t_period = args::numeric(&a[2])?;
        let seed = args::inumeric(&a[3])?;
        if t_period <= 0.0 {
            bail!("Fix langevin period must be > 0.0");
        }
        if seed <= 0 {
            bail!("Illegal fix langevin command");
        }
        // processor-unique seed: seed + rank, rank 0 in a serial code
        let random = RanMars::new(seed).map_err(|e| err_one!("{}", e))?;
        let ntypes = lmp.atom.ntypes;
        let mut f = Langevin {
            base,
            t_target: match tstyle {
                TStyle::Constant(t) => t,
                TStyle::Var(_) => 0.0,
            },
            tstyle,
            tatom: false,
            t_stop,
            t_period,
            random,
            ratio: vec![1.0; ntypes + 1],
            oflag: false,
            zeroflag: false,
            tallyflag: false,
            ascale: 0.0,
            tsqrt: 0.0,
            tforce: vec![],
            flangevin: vec![],
            flangevin_allocated: false,
            energy: Cell::new(0.0),
            energy_onestep: Cell::new(0.0),
        };
        let mut i = 4;
        while i < a.len() {
            match a[i].as_str() {
                "angmom" => {
                    let Some(w) = a.get(i + 1) else {
                        bail!("Illegal fix langevin command");
                    };
                    f.ascale = if w == "no" { 0.0 } else { args::numeric(w)? };
                    i += 2;
                }
                "gjf" => {
                    match a.get(i + 1).map(|s| s.as_str()) {
                        Some("no") => {}
                        Some("vfull") | Some("vhalf") => bail!(
                            "fix langevin gjf {} is not supported by lmp-rs (use gjf no)",
                            a[i + 1]
                        ),
                        _ => bail!("Illegal fix langevin command"),
                    }
                    i += 2;
                }
                "omega" => {
                    f.oflag = yes_no(a.get(i + 1))?;
                    i += 2;
                }
                "scale" => {
                    if i + 3 > a.len() {
                        bail!("Illegal fix langevin command");
                    }
                    let itype = args::inumeric(&a[i + 1])?;
                    let scale = args::numeric(&a[i + 2])?;
                    if itype <= 0 || itype as usize > ntypes {
                        bail!("Illegal fix langevin command");
                    }
                    f.ratio[itype as usize] = scale;
                    i += 3;
                }
                "tally" => {
                    f.tallyflag = yes_no(a.get(i + 1))?;
                    i += 2;
                }
                "zero" => {
                    f.zeroflag = yes_no(a.get(i + 1))?;
                    i += 2;
                }
                _ => bail!("Illegal fix langevin command"),
            }
        }
        Ok(f)
    }

    /// LAMMPS `compute_target`: ramp between Tstart and Tstop over [beginstep, endstep],
    /// or the variable's value.
    fn compute_target(&mut self, lmp: &Lammps) -> Result<()> {
        let u = &lmp.update;
        let mut delta = (u.ntimestep - u.beginstep) as f64;
        if delta != 0.0 {
            delta /= (u.endstep - u.beginstep) as f64;
        }
        match &self.tstyle {
            TStyle::Constant(t_start) => {
                self.t_target = t_start + delta * (self.t_stop - t_start);
                self.tsqrt = self.t_target.sqrt();
            }
            TStyle::Var(name) => {
                if !self.tatom {
                    self.t_target = crate::env::equal_variable(lmp, name)?;
                    if self.t_target < 0.0 {
                        return Err(err_one!(
                            "Fix langevin variable returned negative temperature"
                        ));
                    }
                    self.tsqrt = self.t_target.sqrt();
                } else {
                    self.tforce = crate::env::atom_variable(lmp, name)?;
                    let a = &lmp.atom;
                    for i in 0..a.nlocal() {
                        if a.mask[i] & self.base.groupbit != 0 && self.tforce[i] < 0.0 {
                            return Err(err_one!(
                                "Fix langevin variable returned negative temperature"
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn omega_thermostat(&mut self, lmp: &mut Lammps) {
        let boltz = lmp.units.boltz;
        let mvv2e = lmp.units.mvv2e;
        let ftm2v = lmp.units.ftm2v;
        let dt = lmp.update.dt;
        let a = &mut lmp.atom;
        let g = self.base.groupbit;
        let tendivthree = 10.0 / 3.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & g != 0 && a.radius[i] > 0.0 {
                let inertiaone = SINERTIA * a.radius[i] * a.radius[i] * a.rmass[i];
                if self.tatom {
                    self.tsqrt = self.tforce[i].sqrt();
                }
                let ratio = self.ratio[a.type_[i]];
                let mut gamma1 = -tendivthree * inertiaone / self.t_period / ftm2v;
                let mut gamma2 =
                    inertiaone.sqrt() * (80.0 * boltz / self.t_period / dt / mvv2e).sqrt() / ftm2v;
                gamma1 *= 1.0 / ratio;
                gamma2 *= 1.0 / ratio.sqrt() * self.tsqrt;
                let tran = [
                    gamma2 * (self.random.uniform() - 0.5),
                    gamma2 * (self.random.uniform() - 0.5),
                    gamma2 * (self.random.uniform() - 0.5),
                ];
                for k in 0..3 {
                    a.torque[i][k] += gamma1 * a.omega[i][k] + tran[k];
                }
            }
        }
    }

    /// Σ flangevin·v over the group (tally bookkeeping).
    fn tally_power(&self, lmp: &Lammps) -> f64 {
        let a = &lmp.atom;
        let mut e = 0.0;
        for i in 0..a.nlocal().min(self.flangevin.len()) {
            if a.mask[i] & self.base.groupbit != 0 {
                let fl = self.flangevin[i];
                e += fl[0] * a.v[i][0] + fl[1] * a.v[i][1] + fl[2] * a.v[i][2];
            }
        }
        e
    }
}

impl Fix for Langevin {
    /// LAMMPS `extscalar = 1`: divided by the atom count with `thermo_modify norm yes`.
    fn extscalar(&self) -> bool {
        true
    }
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        if self.tallyflag {
            POST_FORCE | END_OF_STEP
        } else {
            POST_FORCE
        }
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn dynamic_group_allow(&self) -> bool {
        true
    }

    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        if self.ascale != 0.0 {
            bail!("Fix langevin angmom requires atom style ellipsoid");
        }
        if let TStyle::Var(name) = &self.tstyle {
            match var_kind(lmp, name) {
                None => bail!("Variable name {} for fix langevin does not exist", name),
                Some(VarKind::Equal) => self.tatom = false,
                Some(VarKind::Atom) => self.tatom = true,
                Some(_) => bail!("Variable {} for fix langevin is invalid style", name),
            }
        }
        if self.oflag && !lmp.atom.has_attr("omega") {
            bail!("Fix langevin omega requires atom attribute omega");
        }
        if self.oflag {
            let a = &lmp.atom;
            for i in 0..a.nlocal() {
                if a.mask[i] & self.base.groupbit != 0 && a.radius[i] == 0.0 {
                    return Err(err_one!("Fix langevin omega requires extended particles"));
                }
            }
        }
        Ok(())
    }

    /// LAMMPS's setup is post_force (gjf no): the setup force uses v(n) and draws numbers.
    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }

    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.compute_target(lmp)?;
        let boltz = lmp.units.boltz;
        let mvv2e = lmp.units.mvv2e;
        let ftm2v = lmp.units.ftm2v;
        let dt = lmp.update.dt;
        let g = self.base.groupbit;
        let nlocal = lmp.atom.nlocal();
        let mut fsum = [0.0f64; 3];
        let mut count = 0u64;
        if self.zeroflag {
            count = lmp.atom.mask.iter().filter(|&&m| m & g != 0).count() as u64;
            if count == 0 {
                bail!("Cannot zero Langevin force of 0 atoms");
            }
        }
        if self.tallyflag {
            self.flangevin.resize(nlocal, [0.0; 3]);
            self.flangevin_allocated = true;
        }
        let a = &mut lmp.atom;
        for i in 0..nlocal {
            if a.mask[i] & g == 0 {
                continue;
            }
            if self.tatom {
                self.tsqrt = self.tforce[i].sqrt();
            }
            let m = a.rmass[i];
            let ratio = self.ratio[a.type_[i]];
            let mut gamma1 = -m / self.t_period / ftm2v;
            let mut gamma2 = m.sqrt() * (24.0 * boltz / self.t_period / dt / mvv2e).sqrt() / ftm2v;
            gamma1 *= 1.0 / ratio;
            gamma2 *= 1.0 / ratio.sqrt() * self.tsqrt;
            let fran = [
                gamma2 * (self.random.uniform() - 0.5),
                gamma2 * (self.random.uniform() - 0.5),
                gamma2 * (self.random.uniform() - 0.5),
            ];
            let fdrag = [gamma1 * a.v[i][0], gamma1 * a.v[i][1], gamma1 * a.v[i][2]];
            for k in 0..3 {
                a.f[i][k] += fdrag[k] + fran[k];
            }
            if self.zeroflag {
                for k in 0..3 {
                    fsum[k] += fran[k];
                }
            }
            if self.tallyflag {
                self.flangevin[i] = [fdrag[0] + fran[0], fdrag[1] + fran[1], fdrag[2] + fran[2]];
            }
        }
        if self.zeroflag {
            let n = count as f64;
            let fsumall = [fsum[0] / n, fsum[1] / n, fsum[2] / n];
            for i in 0..nlocal {
                if a.mask[i] & g != 0 {
                    for k in 0..3 {
                        a.f[i][k] -= fsumall[k];
                    }
                    if self.tallyflag {
                        for k in 0..3 {
                            self.flangevin[i][k] -= fsumall[k];
                        }
                    }
                }
            }
        }
        if self.oflag {
            self.omega_thermostat(lmp);
        }
        Ok(())
    }

    /// Energy tally (only with `tally yes`).
    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        if !self.tallyflag {
            return Ok(());
        }
        let e1 = self.tally_power(lmp);
        self.energy_onestep.set(e1);
        self.energy.set(self.energy.get() + e1 * lmp.update.dt);
        Ok(())
    }

    /// Cumulative energy added to the reservoir (0 unless `tally yes`).
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        if !self.tallyflag || !self.flangevin_allocated {
            return Some(Ok(0.0));
        }
        let dt = lmp.update.dt;
        if lmp.update.ntimestep == lmp.update.beginstep {
            let e1 = self.tally_power(lmp);
            self.energy_onestep.set(e1);
            self.energy.set(0.5 * e1 * dt);
        }
        let energy_me = self.energy.get() - 0.5 * self.energy_onestep.get() * dt;
        Some(Ok(-energy_me))
    }
}
