//! `fix ID group setforce fx fy fz [region R]` (LAMMPS `FixSetForce`): each component a
//! number, `NULL` (left alone) or `v_name` (equal- or atom-style, evaluated every step).
//! The force components of the group's atoms (in the region) are replaced; the vector output
//! is the group's total force before the change. Also acts in minimization.
//!
//! [`Value`] and [`Values`] are shared with `fix addforce` and `fix aveforce`.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, POST_FORCE};
use crate::{args, bail};

/// One force component as written.
#[derive(Clone, Debug)]
pub enum Value {
    Null,
    Const(f64),
    /// `v_name`; whether equal- or atom-style is decided at init.
    Var(String),
}

impl Value {
    /// `null_ok`: whether `NULL` is accepted (setforce, aveforce; not addforce).
    pub fn parse(w: &str, null_ok: bool) -> Result<Value> {
        if let Some(v) = w.strip_prefix("v_") {
            return Ok(Value::Var(v.to_string()));
        }
        if null_ok && w == "NULL" {
            return Ok(Value::Null);
        }
        Ok(Value::Const(args::numeric(w)?))
    }
}

/// The three components and, per step, their values: `eq` for constants and equal-style
/// variables, `atom[k]` per atom for atom-style ones.
pub struct Values {
    pub v: [Value; 3],
    pub is_atom: [bool; 3],
    pub eq: [f64; 3],
    pub atom: [Vec<f64>; 3],
}

impl Values {
    pub fn new(v: [Value; 3]) -> Values {
        let mut eq = [0.0; 3];
        for k in 0..3 {
            if let Value::Const(c) = v[k] {
                eq[k] = c;
            }
        }
        Values {
            v,
            is_atom: [false; 3],
            eq,
            atom: Default::default(),
        }
    }
    /// LAMMPS `init`: every variable exists and has a usable style (`atom_ok` for the atom
    /// style); the messages name the fix style as LAMMPS's do. `named`: LAMMPS 22 Jul 2025's
    /// setforce and addforce put the variable's name in the message, aveforce does not.
    pub fn init(&mut self, lmp: &Lammps, style: &str, atom_ok: bool, named: bool) -> Result<()> {
        for k in 0..3 {
            if let Value::Var(name) = &self.v[k] {
                let who = if named {
                    format!("Variable {} for fix {}", name, style)
                } else {
                    format!("Variable name for fix {}", style)
                };
                match var_kind(lmp, name) {
                    None => bail!("{} does not exist", who),
                    Some(VarKind::Equal) => self.is_atom[k] = false,
                    Some(VarKind::Atom) if atom_ok => self.is_atom[k] = true,
                    Some(_) => {
                        if named {
                            bail!("{} is invalid style", who)
                        }
                        bail!("Variable for fix {} is invalid style", style)
                    }
                }
            }
        }
        Ok(())
    }
    pub fn constant(&self) -> bool {
        self.v.iter().all(|v| !matches!(v, Value::Var(_)))
    }
    pub fn any_atom(&self) -> bool {
        self.is_atom.iter().any(|&a| a)
    }
    pub fn set(&self, k: usize) -> bool {
        !matches!(self.v[k], Value::Null)
    }
    /// Evaluate the variables of this step, x then y then z (LAMMPS's order).
    pub fn evaluate(&mut self, lmp: &Lammps) -> Result<()> {
        for k in 0..3 {
            if let Value::Var(name) = &self.v[k] {
                if self.is_atom[k] {
                    self.atom[k] = crate::env::atom_variable(lmp, name)?;
                } else {
                    self.eq[k] = crate::env::equal_variable(lmp, name)?;
                }
            }
        }
        Ok(())
    }
    /// Component `k` for local atom `i`.
    pub fn get(&self, k: usize, i: usize) -> f64 {
        if self.is_atom[k] {
            self.atom[k][i]
        } else {
            self.eq[k]
        }
    }
}

/// The `region R` keyword of the force fixes (LAMMPS looks the region up again at each use).
pub fn region_arg(lmp: &Lammps, style: &str, a: &[String], i: usize) -> Result<String> {
    let Some(id) = a.get(i + 1) else {
        bail!("Illegal fix {} region command: missing argument(s)", style);
    };
    if lmp.find_region(id).is_none() {
        bail!("Region {} for fix {} does not exist", id, style);
    }
    Ok(id.clone())
}

/// The `init` check of the force fixes' region (it may have been deleted since).
pub fn region_exists(lmp: &Lammps, region: Option<&str>, style: &str) -> Result<()> {
    if let Some(id) = region {
        if lmp.find_region(id).is_none() {
            bail!("Region {} for fix {} does not exist", id, style);
        }
    }
    Ok(())
}

/// The atoms a force fix acts on this step: in the group and, with `region`, inside it.
pub fn selected(
    lmp: &Lammps,
    groupbit: u32,
    region: Option<&str>,
    style: &str,
) -> Result<Vec<usize>> {
    let reg = match region {
        Some(id) => match crate::env::region_now(lmp, id)? {
            Some(r) => Some(r),
            None => bail!("Region {} for fix {} does not exist", id, style),
        },
        None => None,
    };
    let a = &lmp.atom;
    Ok((0..a.nlocal())
        .filter(|&i| a.mask[i] & groupbit != 0 && reg.as_ref().is_none_or(|r| r.contains(&a.x[i])))
        .collect())
}

pub struct SetForce {
    base: FixBase,
    values: Values,
    region: Option<String>,
    foriginal: [f64; 3],
}

impl SetForce {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 3 {
            bail!("Illegal fix setforce command: missing argument(s)");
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
                    region = Some(region_arg(lmp, "setforce", a, i)?);
                    i += 2;
                }
                w => bail!("Unknown fix setforce keyword: {}", w),
            }
        }
        Ok(SetForce {
            base,
            values: Values::new(v),
            region,
            foriginal: [0.0; 3],
        })
    }
}

impl Fix for SetForce {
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
        self.values.init(lmp, "setforce", true, true)?;
        region_exists(lmp, self.region.as_deref(), "setforce")?;
        Ok(())
    }
    fn min_setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn min_post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.post_force(lmp)
    }
    fn post_force(&mut self, lmp: &mut Lammps) -> Result<()> {
        let sel = selected(lmp, self.base.groupbit, self.region.as_deref(), "setforce")?;
        if !self.values.constant() {
            self.values.evaluate(lmp)?;
        }
        let mut fo = [0.0; 3];
        let f = &mut lmp.atom.f;
        for &i in &sel {
            for k in 0..3 {
                fo[k] += f[i][k];
            }
            for k in 0..3 {
                if self.values.set(k) {
                    f[i][k] = self.values.get(k, i);
                }
            }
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
