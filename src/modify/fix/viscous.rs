//! `fix viscous gamma [scale type ratio ...]`: drag force F = −γ_type·v on the group at
//! post_force (and setup), γ_type = gamma·ratio (LAMMPS `FixViscous`).
use crate::args;
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};

pub struct Viscous {
    base: FixBase,
    /// Drag coefficient per atom type (index 0 unused).
    gamma: Vec<f64>,
}

impl Viscous {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.is_empty() {
            bail!("Illegal fix viscous command");
        }
        let gamma_one = args::numeric(&a[0])?;
        let ntypes = lmp.atom.ntypes;
        let mut gamma = vec![gamma_one; ntypes + 1];
        let mut i = 1;
        while i < a.len() {
            match a[i].as_str() {
                "scale" => {
                    if i + 3 > a.len() {
                        bail!("Illegal fix viscous command");
                    }
                    let itype = args::inumeric(&a[i + 1])?;
                    let ratio = args::numeric(&a[i + 2])?;
                    if itype <= 0 || itype as usize > ntypes {
                        bail!("Illegal fix viscous command");
                    }
                    gamma[itype as usize] = gamma_one * ratio;
                    i += 3;
                }
                _ => bail!("Illegal fix viscous command"),
            }
        }
        Ok(Viscous { base, gamma })
    }
}

impl Fix for Viscous {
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
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        crate::engine::forms::MobileForm::Viscous {
            gamma: self.gamma.clone(),
        }
    }
    /// LAMMPS `FixViscous::min_setup`/`min_post_force`: the drag also acts in minimization.
    fn min_setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn min_post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let a = &mut lmp.atom;
        let g = self.base.groupbit;
        for i in 0..a.nlocal() {
            if a.mask[i] & g != 0 {
                let drag = self.gamma[a.type_[i]];
                a.f[i] = crate::physics::viscous_force(a.f[i], drag, a.v[i]);
            }
        }
        Ok(())
    }
}
