//! `fix nve/sphere [disc]`: velocity-Verlet for x, v and ω of spheres (spec granular.md §9).
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, FINAL_INTEGRATE, INITIAL_INTEGRATE};
use crate::physics::{drift, kick};

pub struct NveSphere {
    base: FixBase,
    inertia: f64,
    members: crate::atom::GroupCache,
    /// Per member: the (mass, radius) the factors were computed from and the factors
    /// dtf/m and dtfrot/(r*r*m) — computed with exactly LAMMPS's expressions, so caching them
    /// changes no bit; recomputed when dt, the mass or the radius changes (fix adapt).
    factors: Vec<Factor>,
    factors_dtf: f64,
}

#[derive(Clone, Copy)]
struct Factor {
    m: f64,
    r: f64,
    dtfm: f64,
    dtirotate: f64,
}

impl NveSphere {
    /// The cached factors of one member, refreshed if m, r or dt changed.
    #[inline]
    fn factor(c: &mut Factor, m: f64, r: f64, dtf: f64, dtfrot: f64) -> (f64, f64) {
        if c.m.to_bits() != m.to_bits() || c.r.to_bits() != r.to_bits() {
            let (dtfm, dtirotate) = crate::physics::sphere_factors_from(dtf, dtfrot, m, r);
            *c = Factor {
                m,
                r,
                dtfm,
                dtirotate,
            };
        }
        (c.dtfm, c.dtirotate)
    }

    /// One half step of velocity Verlet for the group (LAMMPS `FixNVESphere`): v and omega
    /// by half a step of force and torque; in the initial half (`INITIAL`) x by a full step
    /// of the new v.
    fn half_step<const INITIAL: bool>(&mut self, lmp: &mut Lammps) {
        let dt = lmp.update.dt;
        let dtv = dt;
        let dtf = 0.5 * dt * lmp.units.ftm2v;
        let dtfrot = dtf / self.inertia;
        let a = &mut lmp.atom;
        let n = a.group_members(self.base.groupbit, &mut self.members).len();
        self.prepare(n, dtf);
        let members = a.group_members(self.base.groupbit, &mut self.members);
        // every per-atom array cut to nlocal, so that one index test covers them all
        let nl = a.nlocal();
        let (x, v, f) = (&mut a.x[..nl], &mut a.v[..nl], &a.f[..nl]);
        let (omega, torque) = (&mut a.omega[..nl], &a.torque[..nl]);
        let (rmass, radius) = (&a.rmass[..nl], &a.radius[..nl]);
        let factors = &mut self.factors[..members.len()];
        for (c, &i) in factors.iter_mut().zip(members) {
            let i = i as usize;
            if i >= nl {
                continue;
            }
            let (dtfm, dtirotate) = Self::factor(c, rmass[i], radius[i], dtf, dtfrot);
            let vi = kick(v[i], dtfm, f[i]);
            v[i] = vi;
            if INITIAL {
                x[i] = drift(x[i], dtv, vi);
            }
            omega[i] = kick(omega[i], dtirotate, torque[i]);
        }
    }

    fn prepare(&mut self, n: usize, dtf: f64) {
        if self.factors.len() != n || self.factors_dtf.to_bits() != dtf.to_bits() {
            self.factors.clear();
            self.factors.resize(
                n,
                Factor {
                    m: f64::NAN,
                    r: f64::NAN,
                    dtfm: 0.0,
                    dtirotate: 0.0,
                },
            );
            self.factors_dtf = dtf;
        }
    }
}

impl NveSphere {
    pub fn new(lmp: &mut Lammps, base: FixBase, args: &[String]) -> Result<Self> {
        if !lmp.atom.has_attr("omega") {
            bail!("Fix nve/sphere requires atom attribute omega");
        }
        let mut inertia = 0.4;
        let mut i = 0;
        while i < args.len() {
            match args[i].as_str() {
                "disc" => {
                    if lmp.domain.dimension != 2 {
                        bail!("Fix nve/sphere disc requires 2d simulation");
                    }
                    inertia = 0.5;
                    i += 1;
                }
                "update" => {
                    bail!("fix nve/sphere update dipole is not supported by lmp-rs (no dipoles)")
                }
                w => bail!("Illegal fix nve/sphere command: {}", w),
            }
        }
        Ok(NveSphere {
            base,
            inertia,
            members: Default::default(),
            factors: vec![],
            factors_dtf: f64::NAN,
        })
    }
}

impl Fix for NveSphere {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        INITIAL_INTEGRATE | FINAL_INTEGRATE
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        crate::engine::forms::MobileForm::Integrator {
            inertia: self.inertia,
        }
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        let a = &lmp.atom;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.base.groupbit != 0 && a.radius[i] == 0.0 {
                bail!("Fix nve/sphere requires extended particles");
            }
        }
        Ok(())
    }
    fn initial_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.half_step::<true>(lmp);
        Ok(())
    }
    fn final_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.half_step::<false>(lmp);
        Ok(())
    }
}
