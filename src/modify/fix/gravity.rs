//! `fix gravity mag (vector x y z | spherical phi theta | chute angle)`, each number may be
//! `v_name` (equal-style, re-evaluated every step). Spec granular.md §10.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::{args, bail};

#[derive(Clone)]
enum Num {
    C(f64),
    V(String),
}

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Vector,
    Spherical,
    Chute,
}

pub struct Gravity {
    base: FixBase,
    mag: Num,
    style: Style,
    p: Vec<Num>,
    egrav: f64,
    /// The step `egrav` was computed on (-1: never).
    egrav_step: i64,
    members: crate::atom::GroupCache,
}

fn num(s: &str) -> Result<Num> {
    match s.strip_prefix("v_") {
        Some(v) => Ok(Num::V(v.to_string())),
        None => Ok(Num::C(args::numeric(s)?)),
    }
}

impl Gravity {
    pub fn new(_lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 2 {
            bail!("Illegal fix gravity command: missing argument(s)");
        }
        let mag = num(&a[0])?;
        let (style, n) = match a[1].as_str() {
            "vector" => (Style::Vector, 3),
            "spherical" => (Style::Spherical, 2),
            "chute" => (Style::Chute, 1),
            s => bail!("Illegal fix gravity command: unknown style {}", s),
        };
        if a.len() < 2 + n {
            bail!("Illegal fix gravity command: missing argument(s)");
        }
        let mut p = vec![];
        for w in &a[2..2 + n] {
            p.push(num(w)?);
        }
        for w in &a[2 + n..] {
            if w == "disable" {
                bail!("fix gravity disable is not yet implemented in lmp-rs");
            }
            bail!("Illegal fix gravity command: {}", w);
        }
        Ok(Gravity {
            base,
            mag,
            style,
            p,
            egrav: 0.0,
            egrav_step: -1,
            members: Default::default(),
        })
    }

    fn value(lmp: &Lammps, n: &Num) -> Result<f64> {
        match n {
            Num::C(x) => Ok(*x),
            Num::V(name) => crate::env::equal_variable(lmp, name),
        }
    }

    fn acceleration(&self, lmp: &Lammps) -> Result<[f64; 3]> {
        let mag = Self::value(lmp, &self.mag)?;
        let deg2rad = std::f64::consts::PI / 180.0;
        let dim3 = lmp.domain.dimension == 3;
        let (x, y, z) = match self.style {
            Style::Vector => {
                let x = Self::value(lmp, &self.p[0])?;
                let y = Self::value(lmp, &self.p[1])?;
                let z = Self::value(lmp, &self.p[2])?;
                if dim3 {
                    let len = (x * x + y * y + z * z).sqrt();
                    (x / len, y / len, z / len)
                } else {
                    let len = (x * x + y * y).sqrt();
                    (x / len, y / len, 0.0)
                }
            }
            Style::Spherical | Style::Chute => {
                let (phi, theta) = if self.style == Style::Chute {
                    (0.0, 180.0 - Self::value(lmp, &self.p[0])?)
                } else {
                    (Self::value(lmp, &self.p[0])?, Self::value(lmp, &self.p[1])?)
                };
                if dim3 {
                    let phi = phi * deg2rad;
                    let theta = theta * deg2rad;
                    (
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    )
                } else {
                    let theta = theta * deg2rad;
                    (theta.sin(), theta.cos(), 0.0)
                }
            }
        };
        let _ = &self.egrav;
        Ok([mag * x, mag * y, mag * z])
    }
}

impl Gravity {
    /// The magnitude and the unit direction (LAMMPS `magnitude`, `xgrav ygrav zgrav`), for
    /// fix pour.
    pub fn magnitude_direction(&self, lmp: &Lammps) -> Result<(f64, [f64; 3])> {
        let mag = Self::value(lmp, &self.mag)?;
        let unit = Gravity {
            mag: Num::C(1.0),
            ..self.clone_config()
        };
        Ok((mag, unit.acceleration(lmp)?))
    }
    fn clone_config(&self) -> Gravity {
        Gravity {
            base: self.base.clone(),
            mag: self.mag.clone(),
            style: self.style,
            p: self.p.clone(),
            egrav: 0.0,
            egrav_step: -1,
            members: Default::default(),
        }
    }
}

impl Fix for Gravity {
    /// LAMMPS `extscalar = 1`: divided by the atom count with `thermo_modify norm yes`.
    fn extscalar(&self) -> bool {
        true
    }
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        POST_FORCE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn mobile_form(&self, lmp: &Lammps) -> crate::engine::forms::MobileForm {
        use crate::engine::forms::MobileForm;
        let constant =
            matches!(self.mag, Num::C(_)) && self.p.iter().all(|n| matches!(n, Num::C(_)));
        if !constant {
            return MobileForm::Unsupported(format!(
                "fix {} (gravity) is driven by a variable",
                self.base.id
            ));
        }
        match self.acceleration(lmp) {
            Ok(acc) => MobileForm::Gravity { acc },
            Err(e) => MobileForm::Unsupported(e.to_string()),
        }
    }
    fn frozen_bed_sync(&mut self, lmp: &Lammps) {
        // the energy as post_force computes it, from the positions of this step
        if !crate::force::vflag::fix_energy_due(lmp, &self.base.id) {
            return;
        }
        let Ok(acc) = self.acceleration(lmp) else {
            return;
        };
        let a = &lmp.atom;
        let mut egrav = 0.0;
        let members = a.group_members(self.base.groupbit, &mut self.members);
        let nl = a.nlocal();
        for &i in members {
            let i = i as usize;
            if i >= nl {
                continue;
            }
            let m = a.rmass[i];
            let xi = a.x[i];
            egrav -= m * (acc[0] * xi[0] + acc[1] * xi[1] + acc[2] * xi[2]);
        }
        self.egrav = egrav;
        self.egrav_step = lmp.update.ntimestep;
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let acc = self.acceleration(lmp)?;
        // the energy only on steps something may read it (crate::force::vflag)
        if !crate::force::vflag::fix_energy_due(lmp, &self.base.id) {
            let a = &mut lmp.atom;
            let members = a.group_members(self.base.groupbit, &mut self.members);
            let nl = a.nlocal();
            let (f, rmass) = (&mut a.f[..nl], &a.rmass[..nl]);
            for &i in members {
                let i = i as usize;
                if i >= nl {
                    continue;
                }
                f[i] = crate::physics::gravity_force(f[i], rmass[i], acc);
            }
            return Ok(());
        }
        self.egrav_step = lmp.update.ntimestep;
        let a = &mut lmp.atom;
        let mut egrav = 0.0;
        let members = a.group_members(self.base.groupbit, &mut self.members);
        // the per-atom arrays cut to nlocal: one index test covers them all
        let nl = a.nlocal();
        let (x, f, rmass) = (&a.x[..nl], &mut a.f[..nl], &a.rmass[..nl]);
        for &i in members {
            let i = i as usize;
            if i >= nl {
                continue;
            }
            let m = rmass[i];
            f[i] = crate::physics::gravity_force(f[i], m, acc);
            let xi = x[i];
            egrav -= m * (acc[0] * xi[0] + acc[1] * xi[1] + acc[2] * xi[2]);
        }
        self.egrav = egrav;
        Ok(())
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        // a read on a step the energy was skipped means crate::force::vflag missed a reader
        if lmp.update.run_active && self.egrav_step != lmp.update.ntimestep {
            return Some(Err(crate::err!(
                "Fix gravity {} energy was not computed on needed timestep",
                self.base.id
            )));
        }
        Some(Ok(self.egrav))
    }
}
