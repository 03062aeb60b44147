//! `fix freeze`: zero force and torque of the group at post_force (and setup); the group
//! counts as infinitely heavy in pair granular (spec granular.md §10).
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};

pub struct Freeze {
    base: FixBase,
    foriginal: [f64; 3],
    members: crate::atom::GroupCache,
}

impl Freeze {
    pub fn new(lmp: &mut Lammps, base: FixBase, args: &[String]) -> Result<Self> {
        if !lmp.atom.has_attr("torque") {
            bail!("Fix freeze requires atom attribute torque");
        }
        if !args.is_empty() {
            bail!("Illegal fix freeze command: unexpected argument(s)");
        }
        let others = lmp
            .modify
            .fixes
            .iter()
            .filter(|f| f.borrow().is_freeze() && f.borrow().base().id != base.id)
            .count();
        if others > 0 {
            bail!("More than one fix freeze");
        }
        Ok(Freeze {
            base,
            foriginal: [0.0; 3],
            members: Default::default(),
        })
    }
}

impl Fix for Freeze {
    /// LAMMPS `extvector = 1`: divided by the atom count with `thermo_modify norm yes`.
    fn extvector(&self) -> bool {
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
    fn is_freeze(&self) -> bool {
        true
    }
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        crate::engine::forms::MobileForm::Freeze
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let a = &mut lmp.atom;
        let mut fo = [0.0; 3];
        let members = a.group_members(self.base.groupbit, &mut self.members);
        for &i in members {
            let i = i as usize;
            for d in 0..3 {
                fo[d] += a.f[i][d];
            }
            a.f[i] = [0.0; 3];
            a.torque[i] = [0.0; 3];
        }
        self.foriginal = fo;
        Ok(())
    }
    fn vector(&self, _lmp: &Lammps, i: usize) -> Option<Result<f64>> {
        self.foriginal.get(i.wrapping_sub(1)).map(|v| Ok(*v))
    }
    fn vector_len(&self) -> usize {
        3
    }
}
