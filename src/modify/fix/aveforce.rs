//! `fix ID group aveforce fx fy fz [region R]` (LAMMPS `FixAveForce`): every atom of the
//! group (in the region) gets the group's average force plus the given component; `NULL`
//! leaves a component alone, `v_name` is an equal-style variable. Vector = the group's total
//! force before the change. Also acts in minimization.
use super::setforce::{region_exists, selected, Value, Values};
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::{Fix, FixBase, POST_FORCE};

pub struct AveForce {
    base: FixBase,
    values: Values,
    region: Option<String>,
    foriginal: [f64; 3],
}

impl AveForce {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 3 {
            bail!("Illegal fix aveforce command");
        }
        let v = [
            Value::parse(&a[0], true)?,
            Value::parse(&a[1], true)?,
            Value::parse(&a[2], true)?,
        ];
        let mut region = None;
        let mut i = 3;
        while i < a.len() {
            match a[i].as_str() {
                "region" => {
                    let Some(id) = a.get(i + 1) else {
                        bail!("Illegal fix aveforce command");
                    };
                    if lmp.find_region(id).is_none() {
                        bail!("Region {} for fix aveforce does not exist", id);
                    }
                    region = Some(id.clone());
                    i += 2;
                }
                _ => bail!("Illegal fix aveforce command"),
            }
        }
        Ok(AveForce {
            base,
            values: Values::new(v),
            region,
            foriginal: [0.0; 3],
        })
    }
}

impl Fix for AveForce {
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
    fn dynamic_group_allow(&self) -> bool {
        true
    }
    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.values.init(lmp, "aveforce", false, false)?;
        region_exists(lmp, self.region.as_deref(), "aveforce")?;
        Ok(())
    }
    fn min_setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn min_post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let sel = selected(lmp, self.base.groupbit, self.region.as_deref(), "aveforce")?;
        let mut fo = [0.0; 4];
        for &i in &sel {
            let f = lmp.atom.f[i];
            fo[0] += f[0];
            fo[1] += f[1];
            fo[2] += f[2];
            fo[3] += 1.0;
        }
        self.foriginal = [fo[0], fo[1], fo[2]];
        let ncount = fo[3] as i64;
        if ncount == 0 {
            return Ok(());
        }
        if !self.values.constant() {
            self.values.evaluate(lmp)?;
        }
        let n = ncount as f64;
        let fave = [
            fo[0] / n + self.values.get(0, 0),
            fo[1] / n + self.values.get(1, 0),
            fo[2] / n + self.values.get(2, 0),
        ];
        let f = &mut lmp.atom.f;
        for &i in &sel {
            for k in 0..3 {
                if self.values.set(k) {
                    f[i][k] = fave[k];
                }
            }
        }
        Ok(())
    }
    fn vector(&self, _lmp: &Lammps, i: usize) -> Option<Result<f64>> {
        self.foriginal.get(i.wrapping_sub(1)).map(|v| Ok(*v))
    }
    fn vector_len(&self) -> usize {
        3
    }
}
