//! `fix ID group addforce fx fy fz [every N] [region R] [energy v_name]` (LAMMPS
//! `FixAddForce`): adds a force to each atom of the group (in the region) on steps that are
//! multiples of N; components are numbers or `v_name` (equal or atom style). Scalar = the
//! potential energy of the added force, −x·f over unwrapped positions (with variable forces
//! the atom-style `energy` variable's sum when given); vector = the group's force before the
//! addition. Neither enters thermo energy or virial (LAMMPS's `fix_modify` defaults; lmp-rs
//! has no `fix_modify`). Also acts in minimization.
use super::setforce::{region_arg, region_exists, selected, Value, Values};
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::{args, bail};

pub struct AddForce {
    base: FixBase,
    values: Values,
    nevery: i64,
    region: Option<String>,
    energy: Option<String>,
    /// [energy, fx, fy, fz] of the last application.
    foriginal: [f64; 4],
}

impl AddForce {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 3 {
            bail!("Illegal fix addforce command: missing argument(s)");
        }
        let v = [
            Value::parse(&a[0], false)?,
            Value::parse(&a[1], false)?,
            Value::parse(&a[2], false)?,
        ];
        let mut nevery = 1;
        let mut region = None;
        let mut energy = None;
        let mut i = 3;
        while i < a.len() {
            let arg = |k: usize| -> Result<&String> {
                a.get(i + k).ok_or_else(|| {
                    crate::err!("Illegal fix addforce {} command: missing argument(s)", a[i])
                })
            };
            match a[i].as_str() {
                "every" => {
                    let w = arg(1)?;
                    nevery = args::inumeric(w)?;
                    if nevery <= 0 {
                        bail!("Invalid fix addforce every argument: {}", w);
                    }
                    i += 2;
                }
                "region" => {
                    region = Some(region_arg(lmp, "addforce", a, i)?);
                    i += 2;
                }
                "energy" => {
                    let w = arg(1)?;
                    match w.strip_prefix("v_") {
                        Some(name) => energy = Some(name.to_string()),
                        None => bail!("Invalid fix addforce energy argument: {}", w),
                    }
                    i += 2;
                }
                w => bail!("Unknown fix addforce keyword: {}", w),
            }
        }
        Ok(AddForce {
            base,
            values: Values::new(v),
            nevery,
            region,
            energy,
            foriginal: [0.0; 4],
        })
    }
}

impl Fix for AddForce {
    /// LAMMPS `extscalar = 1`: divided by the atom count with `thermo_modify norm yes`.
    fn extscalar(&self) -> bool {
        true
    }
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
        self.values.init(lmp, "addforce", true, true)?;
        if let Some(name) = &self.energy {
            match var_kind(lmp, name) {
                None => bail!("Variable {} for fix addforce does not exist", name),
                Some(VarKind::Atom) => {}
                Some(_) => bail!("Variable {} for fix addforce is invalid style", name),
            }
        }
        region_exists(lmp, self.region.as_deref(), "addforce")?;
        if self.values.constant() && self.energy.is_some() {
            bail!("Cannot use variable energy with constant force in fix addforce");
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
        if lmp.update.ntimestep % self.nevery != 0 {
            return Ok(());
        }
        let sel = selected(lmp, self.base.groupbit, self.region.as_deref(), "addforce")?;
        let constant = self.values.constant();
        let mut evals = vec![];
        if !constant {
            self.values.evaluate(lmp)?;
            if let Some(name) = &self.energy {
                evals = crate::env::atom_variable(lmp, name)?;
            }
        }
        let mut fo = [0.0; 4];
        let a = &mut lmp.atom;
        let d = &lmp.domain;
        for &i in &sel {
            let u = d.unmap(&a.x[i], &a.image[i]);
            let (fx, fy, fz) = (
                self.values.get(0, i),
                self.values.get(1, i),
                self.values.get(2, i),
            );
            if constant {
                fo[0] -= fx * u[0] + fy * u[1] + fz * u[2];
            } else if self.energy.is_some() {
                fo[0] += evals[i];
            } else {
                // LAMMPS subtracts the three terms one by one here
                fo[0] -= fx * u[0];
                fo[0] -= fy * u[1];
                fo[0] -= fz * u[2];
            }
            let f = &mut a.f[i];
            fo[1] += f[0];
            fo[2] += f[1];
            fo[3] += f[2];
            f[0] += fx;
            f[1] += fy;
            f[2] += fz;
        }
        self.foriginal = fo;
        Ok(())
    }
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(self.foriginal[0]))
    }
    fn vector(&self, _lmp: &Lammps, i: usize) -> Option<Result<f64>> {
        match i {
            1..=3 => Some(Ok(self.foriginal[i])),
            _ => None,
        }
    }
    fn vector_len(&self) -> usize {
        3
    }
}
