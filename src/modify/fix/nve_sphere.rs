//! `fix nve/sphere [disc]`: velocity-Verlet for x, v and ω of spheres (spec granular.md §9).
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, FINAL_INTEGRATE, INITIAL_INTEGRATE};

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
    /// The cached factors of member k (atom i), refreshed if m, r or dt changed.
    #[inline]
    fn factor(
        factors: &mut [Factor],
        k: usize,
        m: f64,
        r: f64,
        dtf: f64,
        dtfrot: f64,
    ) -> (f64, f64) {
        let c = &mut factors[k];
        if c.m.to_bits() != m.to_bits() || c.r.to_bits() != r.to_bits() {
            *c = Factor {
                m,
                r,
                dtfm: dtf / m,
                dtirotate: dtfrot / (r * r * m),
            };
        }
        (c.dtfm, c.dtirotate)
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
        let dt = lmp.update.dt;
        let dtv = dt;
        let dtf = 0.5 * dt * lmp.units.ftm2v;
        let dtfrot = dtf / self.inertia;
        let a = &mut lmp.atom;
        let n = a.group_members(self.base.groupbit, &mut self.members).len();
        self.prepare(n, dtf);
        let members = a.group_members(self.base.groupbit, &mut self.members);
        for (k, &i) in members.iter().enumerate() {
            let i = i as usize;
            let (dtfm, dtirotate) =
                Self::factor(&mut self.factors, k, a.rmass[i], a.radius[i], dtf, dtfrot);
            let v = &mut a.v[i];
            let f = a.f[i];
            v[0] += dtfm * f[0];
            v[1] += dtfm * f[1];
            v[2] += dtfm * f[2];
            let x = &mut a.x[i];
            x[0] += dtv * v[0];
            x[1] += dtv * v[1];
            x[2] += dtv * v[2];
            let t = a.torque[i];
            let w = &mut a.omega[i];
            w[0] += dtirotate * t[0];
            w[1] += dtirotate * t[1];
            w[2] += dtirotate * t[2];
        }
        Ok(())
    }
    fn final_integrate(&mut self, lmp: &mut Lammps) -> Result<()> {
        let dt = lmp.update.dt;
        let dtf = 0.5 * dt * lmp.units.ftm2v;
        let dtfrot = dtf / self.inertia;
        let a = &mut lmp.atom;
        let n = a.group_members(self.base.groupbit, &mut self.members).len();
        self.prepare(n, dtf);
        let members = a.group_members(self.base.groupbit, &mut self.members);
        for (k, &i) in members.iter().enumerate() {
            let i = i as usize;
            let (dtfm, dtirotate) =
                Self::factor(&mut self.factors, k, a.rmass[i], a.radius[i], dtf, dtfrot);
            let f = a.f[i];
            let v = &mut a.v[i];
            v[0] += dtfm * f[0];
            v[1] += dtfm * f[1];
            v[2] += dtfm * f[2];
            let t = a.torque[i];
            let w = &mut a.omega[i];
            w[0] += dtirotate * t[0];
            w[1] += dtirotate * t[1];
            w[2] += dtirotate * t[2];
        }
        Ok(())
    }
}
