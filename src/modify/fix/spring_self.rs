//! `fix ID group spring/self K [xyz|xy|xz|yz|x|y|z]` (LAMMPS `FixSpringSelf`): tethers each
//! group atom to its unwrapped position at the time the fix was defined with a spring of
//! stiffness K (a number, or `v_name` of an equal- or atom-style variable evaluated every
//! step), F = −K·(x − x0) in the chosen dimensions. Scalar = the springs' energy Σ ½K·dx²,
//! extensive; it enters the potential energy with `fix_modify ID energy yes`. The original
//! positions are kept by atom tag (0 for atoms not in the group at definition, as LAMMPS)
//! and stored in restart files. Also acts in minimization.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::{args, bail};
use std::collections::HashMap;

enum Stiffness {
    Const(f64),
    /// `v_name`; atom-style when the flag is set at init.
    Var(String, bool),
}

pub struct SpringSelf {
    base: FixBase,
    k: Stiffness,
    flags: [bool; 3],
    xoriginal: HashMap<i64, [f64; 3]>,
    espring: f64,
    thermo_energy: bool,
}

impl SpringSelf {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.is_empty() || a.len() > 2 {
            bail!("Illegal fix spring/self command");
        }
        let k = match a[0].strip_prefix("v_") {
            Some(name) => Stiffness::Var(name.to_string(), false),
            None => {
                let k = args::numeric(&a[0])?;
                if k <= 0.0 {
                    bail!("Illegal force constant for fix spring/self command");
                }
                Stiffness::Const(k)
            }
        };
        let flags = match a.get(1).map(|s| s.as_str()) {
            None | Some("xyz") => [true, true, true],
            Some("xy") => [true, true, false],
            Some("xz") => [true, false, true],
            Some("yz") => [false, true, true],
            Some("x") => [true, false, false],
            Some("y") => [false, true, false],
            Some("z") => [false, false, true],
            Some(_) => bail!("Illegal fix spring/self command"),
        };
        let at = &lmp.atom;
        let mut xoriginal = HashMap::new();
        for i in 0..at.nlocal() {
            if at.mask[i] & base.groupbit != 0 {
                xoriginal.insert(at.tag[i], lmp.domain.unmap(&at.x[i], &at.image[i]));
            }
        }
        Ok(SpringSelf {
            base,
            k,
            flags,
            xoriginal,
            espring: 0.0,
            thermo_energy: false,
        })
    }
}

impl Fix for SpringSelf {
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
        if let Stiffness::Var(name, atom) = &mut self.k {
            match var_kind(lmp, name) {
                None => bail!("Variable {} for fix spring/self does not exist", name),
                Some(VarKind::Equal) => *atom = false,
                Some(VarKind::Atom) => *atom = true,
                Some(_) => bail!("Variable {} for fix spring/self is invalid style", name),
            }
        }
        Ok(())
    }
    fn min_setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn min_post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let (kc, katom) = match &self.k {
            Stiffness::Const(k) => (*k, None),
            Stiffness::Var(name, false) => (crate::env::equal_variable(lmp, name)?, None),
            Stiffness::Var(name, true) => (0.0, Some(crate::env::atom_variable(lmp, name)?)),
        };
        let a = &mut lmp.atom;
        let d = &lmp.domain;
        let mut e = 0.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.base.groupbit == 0 {
                continue;
            }
            let u = d.unmap(&a.x[i], &a.image[i]);
            let x0 = self.xoriginal.get(&a.tag[i]).copied().unwrap_or([0.0; 3]);
            let mut dx = [u[0] - x0[0], u[1] - x0[1], u[2] - x0[2]];
            for (k, &on) in self.flags.iter().enumerate() {
                if !on {
                    dx[k] = 0.0;
                }
            }
            let k = katom.as_ref().map_or(kc, |v| v[i]);
            a.f[i][0] -= k * dx[0];
            a.f[i][1] -= k * dx[1];
            a.f[i][2] -= k * dx[2];
            e += k * (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
        }
        self.espring = e * 0.5;
        Ok(())
    }
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(self.espring))
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn energy_global(&self) -> bool {
        true
    }
    fn thermo_energy(&self) -> bool {
        self.thermo_energy
    }
    fn set_thermo_energy(&mut self, on: bool) {
        self.thermo_energy = on;
    }
    fn restart_peratom_size(&self) -> usize {
        4
    }
    fn pack_restart(&self, tag: i64) -> Vec<f64> {
        self.xoriginal
            .get(&tag)
            .copied()
            .unwrap_or([0.0; 3])
            .to_vec()
    }
    fn unpack_restart(&mut self, tag: i64, values: &[f64]) {
        if values.len() >= 3 {
            self.xoriginal
                .insert(tag, [values[0], values[1], values[2]]);
        }
    }
}
