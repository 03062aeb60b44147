//! The simulation side of the input language's [`Env`]: thermo keywords, atom values, group
//! and region functions, computes and fixes, as formulas see them.
//!
//! Room: read-only views of `Lammps` for formula evaluation. Group-function arithmetic follows
//! LAMMPS's `Group` (sums in local atom order, unwrapped coordinates for centres of mass).
use crate::error::Result;
use crate::input::env::{Env, GroupFn, Provider, Provides, StepInfo};
use crate::lammps::Lammps;
use crate::output::thermo::Val;
use crate::{bail, err};

/// Value of an equal-style variable (as `v_name` sees it).
pub fn equal_variable(lmp: &Lammps, name: &str) -> Result<f64> {
    lmp.vars.compute_equal(name, lmp)
}

/// LAMMPS `Region::prematch`: a copy of region `id` at its current displacement and angle
/// (its move/rotate variables, and its sub-regions', evaluated now); None if there is no
/// such region.
pub fn region_now(lmp: &Lammps, id: &str) -> Result<Option<crate::region::Region>> {
    let Some(r) = lmp.find_region(id) else {
        return Ok(None);
    };
    let mut r = r.clone();
    if r.dynamic {
        let (style, rid) = (r.style.clone(), r.id.clone());
        r.pretransform(&mut |n: &str| {
            use crate::modify::fix::{var_kind, VarKind};
            match var_kind(lmp, n) {
                None => bail!("Variable {} for region {} {} does not exist", n, style, rid),
                Some(VarKind::Equal) => {}
                Some(_) => bail!(
                    "Variable {} for region {} {} is invalid style",
                    n,
                    style,
                    rid
                ),
            }
            equal_variable(lmp, n)
        })?;
    }
    Ok(Some(r))
}

/// Per-atom values of an atom-style variable (zero outside `mask`).
pub fn atom_variable(lmp: &Lammps, name: &str) -> Result<Vec<f64>> {
    lmp.vars.compute_atom(name, lmp, None)
}

struct Sel<'a> {
    lmp: &'a Lammps,
    bit: u32,
    region: Option<crate::region::Region>,
}

impl<'a> Sel<'a> {
    fn new(lmp: &'a Lammps, group: &str, region: Option<&str>) -> Result<Sel<'a>> {
        let bit = lmp
            .groups
            .bit(group)
            .map_err(|_| err!("Group {} in variable formula does not exist", group))?;
        let region = match region {
            Some(r) => Some(
                region_now(lmp, r)?
                    .ok_or_else(|| err!("Region {} in variable formula does not exist", r))?,
            ),
            None => None,
        };
        Ok(Sel { lmp, bit, region })
    }
    fn has(&self, i: usize) -> bool {
        let a = &self.lmp.atom;
        a.mask[i] & self.bit != 0
            && self
                .region
                .as_ref()
                .map(|r| r.contains(&a.x[i]))
                .unwrap_or(true)
    }
    fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.lmp.atom.nlocal()).filter(move |&i| self.has(i))
    }
    fn mass(&self) -> f64 {
        let mut m = 0.0;
        for i in self.iter() {
            m += self.lmp.atom.rmass[i];
        }
        m
    }
    fn xcm(&self) -> [f64; 3] {
        let a = &self.lmp.atom;
        let mut c = [0.0; 3];
        for i in self.iter() {
            let m = a.rmass[i];
            let u = self.lmp.domain.unmap(&a.x[i], &a.image[i]);
            c[0] += u[0] * m;
            c[1] += u[1] * m;
            c[2] += u[2] * m;
        }
        let mt = self.mass();
        if mt > 0.0 {
            c[0] /= mt;
            c[1] /= mt;
            c[2] /= mt;
        }
        c
    }
    fn rel(&self, i: usize, cm: &[f64; 3]) -> [f64; 3] {
        let a = &self.lmp.atom;
        let u = self.lmp.domain.unmap(&a.x[i], &a.image[i]);
        [u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]]
    }
    fn angmom(&self, cm: &[f64; 3]) -> [f64; 3] {
        let a = &self.lmp.atom;
        let mut p = [0.0; 3];
        for i in self.iter() {
            let d = self.rel(i, cm);
            let m = a.rmass[i];
            let v = a.v[i];
            p[0] += m * (d[1] * v[2] - d[2] * v[1]);
            p[1] += m * (d[2] * v[0] - d[0] * v[2]);
            p[2] += m * (d[0] * v[1] - d[1] * v[0]);
        }
        p
    }
    fn inertia(&self, cm: &[f64; 3]) -> [[f64; 3]; 3] {
        let a = &self.lmp.atom;
        let mut t = [[0.0; 3]; 3];
        for i in self.iter() {
            let d = self.rel(i, cm);
            let m = a.rmass[i];
            t[0][0] += m * (d[1] * d[1] + d[2] * d[2]);
            t[1][1] += m * (d[0] * d[0] + d[2] * d[2]);
            t[2][2] += m * (d[0] * d[0] + d[1] * d[1]);
            t[0][1] -= m * d[0] * d[1];
            t[1][2] -= m * d[1] * d[2];
            t[0][2] -= m * d[0] * d[2];
        }
        t[1][0] = t[0][1];
        t[2][1] = t[1][2];
        t[2][0] = t[0][2];
        t
    }
}

/// A compute referenced by a formula, once a run has initialised it (LAMMPS's rule).
fn formula_compute<'a>(
    lmp: &'a Lammps,
    id: &str,
) -> Result<&'a std::rc::Rc<dyn crate::modify::Compute>> {
    let k = lmp
        .modify
        .find_compute(id)
        .ok_or_else(|| err!("Invalid compute ID '{}' in variable formula", id))?;
    if !lmp.update.first_run_done {
        bail!("Variable formula compute cannot be invoked before initialization by a run");
    }
    Ok(&lmp.modify.computes[k])
}

/// A fix referenced by a formula.
fn formula_fix<'a>(lmp: &'a Lammps, id: &str) -> Result<&'a crate::modify::FixRef> {
    let k = lmp
        .modify
        .find_fix(id)
        .ok_or_else(|| err!("Invalid fix ID '{}' in variable formula", id))?;
    Ok(&lmp.modify.fixes[k])
}

/// Omega of a (nearly) singular inertia tensor as LAMMPS's `Group::omega`: principal axes by
/// Jacobi rotations, moments below 1e-6 of the largest taken as zero (no spin about them), the
/// body-frame angular momentum divided by the others and rotated back.
fn omega_principal(l: &[f64; 3], inertia: &[[f64; 3]; 3]) -> Result<[f64; 3]> {
    let (mut idiag, ev) = crate::math_eigen::jacobi3(inertia)
        .map_err(|_| err!("Insufficient Jacobi rotations for group::omega"))?;
    let ex = [ev[0][0], ev[1][0], ev[2][0]];
    let ey = [ev[0][1], ev[1][1], ev[2][1]];
    // the right-handedness flip of ez in LAMMPS negates exactly and cancels in the result
    let ez = [ev[0][2], ev[1][2], ev[2][2]];
    let max = idiag[0].max(idiag[1]).max(idiag[2]);
    for d in idiag.iter_mut() {
        if *d < 1.0e-6 * max {
            *d = 0.0;
        }
    }
    let proj = |e: &[f64; 3], d: f64| {
        if d == 0.0 {
            0.0
        } else {
            (l[0] * e[0] + l[1] * e[1] + l[2] * e[2]) / d
        }
    };
    let wb = [
        proj(&ex, idiag[0]),
        proj(&ey, idiag[1]),
        proj(&ez, idiag[2]),
    ];
    let mut w = [0.0; 3];
    for k in 0..3 {
        w[k] = wb[0] * ex[k] + wb[1] * ey[k] + wb[2] * ez[k];
    }
    Ok(w)
}

fn dim_index(arg: Option<&str>) -> Result<usize> {
    match arg {
        Some("x") => Ok(0),
        Some("y") => Ok(1),
        Some("z") => Ok(2),
        _ => bail!("Invalid group function dimension in variable formula"),
    }
}

impl Env for Lammps {
    fn step_info(&self) -> StepInfo {
        let u = &self.update;
        StepInfo {
            ntimestep: u.ntimestep,
            beginstep: u.beginstep,
            endstep: u.endstep,
            firststep: u.firststep,
            laststep: u.laststep,
            dt: u.dt,
            atime: u.atime,
            atimestep: u.atimestep,
            run_active: u.run_active,
            box_exists: self.domain.box_exist,
        }
    }

    fn thermo_keyword(&self, word: &str) -> Option<Result<f64>> {
        let r = crate::output::keyword_value(self, word)?;
        Some(r.map(|v| match v {
            Val::I(i) => i as f64,
            Val::F(x) => x,
        }))
    }

    fn atom_index(&self, id: i64) -> Result<Option<usize>> {
        if !self.atom.map_user {
            bail!("Indexed per-atom vector in variable formula without atom map");
        }
        if id > self.atom.max_tag() {
            bail!("Variable atom ID is too large");
        }
        Ok(self.atom.map(id))
    }

    fn atom_vector_allocated(&self, name: &str) -> bool {
        name != "radius" || self.atom.has_attr("radius")
    }

    fn atom_vector(&self, name: &str) -> Result<Vec<f64>> {
        crate::modify::compute::atom_attr(self, name)
    }

    fn nlocal(&self) -> usize {
        self.atom.nlocal()
    }

    fn group_function(
        &self,
        func: GroupFn,
        group: &str,
        arg: Option<&str>,
        region: Option<&str>,
    ) -> Result<f64> {
        let s = Sel::new(self, group, region)?;
        let a = &self.atom;
        Ok(match func {
            GroupFn::Count => s.iter().count() as f64,
            GroupFn::Mass => s.mass(),
            GroupFn::Charge => 0.0,
            GroupFn::Xcm => s.xcm()[dim_index(arg)?],
            GroupFn::Vcm => {
                let k = dim_index(arg)?;
                let mut p = 0.0;
                for i in s.iter() {
                    p += a.v[i][k] * a.rmass[i];
                }
                let mt = s.mass();
                if mt > 0.0 {
                    p / mt
                } else {
                    p
                }
            }
            GroupFn::Fcm => {
                let k = dim_index(arg)?;
                let mut f = 0.0;
                for i in s.iter() {
                    f += a.f[i][k];
                }
                f
            }
            GroupFn::Bound => {
                let (k, max) = match arg {
                    Some("xmin") => (0, false),
                    Some("xmax") => (0, true),
                    Some("ymin") => (1, false),
                    Some("ymax") => (1, true),
                    Some("zmin") => (2, false),
                    Some("zmax") => (2, true),
                    _ => bail!("Invalid group function in variable formula"),
                };
                // LAMMPS Group::bounds starts from BIG = 1e20 (what an empty group gives)
                let mut v: f64 = if max { -1.0e20 } else { 1.0e20 };
                for i in s.iter() {
                    v = if max {
                        v.max(a.x[i][k])
                    } else {
                        v.min(a.x[i][k])
                    };
                }
                v
            }
            GroupFn::Gyration => {
                let cm = s.xcm();
                let mut rg = 0.0;
                for i in s.iter() {
                    let d = s.rel(i, &cm);
                    rg += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * a.rmass[i];
                }
                let mt = s.mass();
                if mt > 0.0 {
                    (rg / mt).sqrt()
                } else {
                    0.0
                }
            }
            GroupFn::Ke => {
                let mut e = 0.0;
                for i in s.iter() {
                    let v = a.v[i];
                    e += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i];
                }
                e * (0.5 * self.units.mvv2e)
            }
            GroupFn::Angmom => s.angmom(&s.xcm())[dim_index(arg)?],
            GroupFn::Torque => {
                let cm = s.xcm();
                let mut t = [0.0; 3];
                for i in s.iter() {
                    let d = s.rel(i, &cm);
                    let f = a.f[i];
                    t[0] += d[1] * f[2] - d[2] * f[1];
                    t[1] += d[2] * f[0] - d[0] * f[2];
                    t[2] += d[0] * f[1] - d[1] * f[0];
                }
                t[dim_index(arg)?]
            }
            GroupFn::Inertia => {
                let t = s.inertia(&s.xcm());
                match arg {
                    Some("xx") => t[0][0],
                    Some("yy") => t[1][1],
                    Some("zz") => t[2][2],
                    Some("xy") => t[0][1],
                    Some("yz") => t[1][2],
                    Some("xz") => t[0][2],
                    _ => bail!("Invalid group function in variable formula"),
                }
            }
            GroupFn::Omega => {
                let cm = s.xcm();
                let l = s.angmom(&cm);
                let i = s.inertia(&cm);
                let det = i[0][0] * i[1][1] * i[2][2]
                    + i[0][1] * i[1][2] * i[2][0]
                    + i[0][2] * i[1][0] * i[2][1]
                    - i[0][0] * i[1][2] * i[2][1]
                    - i[0][1] * i[1][0] * i[2][2]
                    - i[2][0] * i[1][1] * i[0][2];
                let mut w = [0.0; 3];
                if det > 1.0e-6 {
                    let mut inv = [[0.0; 3]; 3];
                    inv[0][0] = i[1][1] * i[2][2] - i[1][2] * i[2][1];
                    inv[0][1] = -(i[0][1] * i[2][2] - i[0][2] * i[2][1]);
                    inv[0][2] = i[0][1] * i[1][2] - i[0][2] * i[1][1];
                    inv[1][0] = -(i[1][0] * i[2][2] - i[1][2] * i[2][0]);
                    inv[1][1] = i[0][0] * i[2][2] - i[0][2] * i[2][0];
                    inv[1][2] = -(i[0][0] * i[1][2] - i[0][2] * i[1][0]);
                    inv[2][0] = i[1][0] * i[2][1] - i[1][1] * i[2][0];
                    inv[2][1] = -(i[0][0] * i[2][1] - i[0][1] * i[2][0]);
                    inv[2][2] = i[0][0] * i[1][1] - i[0][1] * i[1][0];
                    for r in inv.iter_mut() {
                        for x in r.iter_mut() {
                            *x /= det;
                        }
                    }
                    for k in 0..3 {
                        w[k] = inv[k][0] * l[0] + inv[k][1] * l[1] + inv[k][2] * l[2];
                    }
                } else {
                    w = omega_principal(&l, &i)?;
                }
                w[dim_index(arg)?]
            }
        })
    }

    fn group_mask(&self, group: &str) -> Result<Vec<bool>> {
        let bit = self
            .groups
            .bit(group)
            .map_err(|_| err!("Group {} in variable formula does not exist", group))?;
        Ok(self.atom.mask.iter().map(|m| m & bit != 0).collect())
    }

    fn region_mask(&self, region: &str) -> Result<Vec<bool>> {
        let r = region_now(self, region)?
            .ok_or_else(|| err!("Region {} in variable formula does not exist", region))?;
        Ok(self.atom.x.iter().map(|x| r.contains(x)).collect())
    }

    fn provides(&self, kind: Provider, id: &str) -> Option<Provides> {
        match kind {
            Provider::Compute => {
                let c = &self.modify.computes[self.modify.find_compute(id)?];
                let scalar = c.scalar(self).is_some();
                let vector = c.vector(self).and_then(|v| v.ok()).map(|v| v.len());
                let peratom = c.peratom(self, None).is_some().then(|| c.peratom_cols());
                Some(Provides {
                    scalar,
                    vector,
                    array: None,
                    peratom,
                })
            }
            Provider::Fix => {
                let f = &self.modify.fixes[self.modify.find_fix(id)?];
                let b = f.try_borrow().ok()?;
                let scalar = b.scalar(self).is_some();
                let vector = (b.vector_len() > 0).then(|| b.vector_len());
                let peratom = b.peratom(self, None).is_some().then_some(0);
                Some(Provides {
                    scalar,
                    vector,
                    array: b.array_size(),
                    peratom,
                })
            }
        }
    }

    fn scalar(&self, kind: Provider, id: &str) -> Result<f64> {
        match kind {
            Provider::Compute => {
                let c = formula_compute(self, id)?;
                c.scalar(self)
                    .ok_or_else(|| err!("Mismatched compute in variable formula"))?
            }
            Provider::Fix => {
                let f = formula_fix(self, id)?;
                let b = f
                    .try_borrow()
                    .map_err(|_| err!("Fix {} in variable is busy", id))?;
                b.scalar(self)
                    .ok_or_else(|| err!("Mismatched fix in variable formula"))?
            }
        }
    }

    fn vector_element(&self, kind: Provider, id: &str, i: usize) -> Result<f64> {
        match kind {
            Provider::Compute => {
                let v = self.global_vector(kind, id, None)?;
                v.get(i.wrapping_sub(1))
                    .copied()
                    .ok_or_else(|| err!("Variable formula compute vector is accessed out-of-range"))
            }
            Provider::Fix => {
                let f = formula_fix(self, id)?;
                let b = f
                    .try_borrow()
                    .map_err(|_| err!("Fix {} in variable is busy", id))?;
                b.vector(self, i)
                    .ok_or_else(|| err!("Variable formula fix vector is accessed out-of-range"))?
            }
        }
    }

    fn array_element(&self, kind: Provider, id: &str, i: usize, j: usize) -> Result<f64> {
        match kind {
            Provider::Compute => bail!(
                "Global arrays of {} {} are not available in lmp-rs",
                kind.word(),
                id
            ),
            Provider::Fix => {
                let f = formula_fix(self, id)?;
                let b = f
                    .try_borrow()
                    .map_err(|_| err!("Fix {} in variable is busy", id))?;
                // LAMMPS: a fix's global output is current only on its global_freq steps
                if self.update.run_active && self.update.ntimestep % b.global_freq().max(1) != 0 {
                    return Err(err!("{}", crate::input::env::FIX_NOT_CURRENT));
                }
                b.array(self, i, j)
                    .ok_or_else(|| err!("Mismatched fix in variable formula"))?
            }
        }
    }

    fn global_vector(&self, kind: Provider, id: &str, col: Option<usize>) -> Result<Vec<f64>> {
        if col.is_some() {
            bail!(
                "Global arrays of {} {} are not available in lmp-rs",
                kind.word(),
                id
            );
        }
        match kind {
            Provider::Compute => {
                let c = formula_compute(self, id)?;
                c.vector(self)
                    .ok_or_else(|| err!("Mismatched compute in variable formula"))?
            }
            Provider::Fix => {
                let f = formula_fix(self, id)?;
                let b = f
                    .try_borrow()
                    .map_err(|_| err!("Fix {} in variable is busy", id))?;
                let n = b.vector_len();
                (1..=n)
                    .map(|i| {
                        b.vector(self, i)
                            .unwrap_or_else(|| Err(err!("Mismatched fix in variable formula")))
                    })
                    .collect()
            }
        }
    }

    fn peratom(&self, kind: Provider, id: &str, col: Option<usize>) -> Result<Vec<f64>> {
        let inp = match kind {
            Provider::Compute => crate::modify::compute::AtomInput::Compute(id.to_string(), col),
            Provider::Fix => crate::modify::compute::AtomInput::Fix(id.to_string(), col),
        };
        crate::modify::compute::atom_input_values(self, &inp)
    }

    fn is_defined(&self, category: &str, id: &str) -> Result<bool> {
        Ok(match category {
            "compute" => self.modify.find_compute(id).is_some(),
            "fix" => self.modify.find_fix(id).is_some(),
            "group" => self.groups.find(id).is_some(),
            "region" => self.find_region(id).is_some(),
            "dump" => self.output.dumps.iter().any(|d| d.id == id),
            _ => bail!(
                "Invalid is_defined() argument in variable formula: {}",
                category
            ),
        })
    }

    fn is_active(&self, category: &str, name: &str) -> Result<bool> {
        Ok(match category {
            "package" => false,
            "newton" => match name {
                "pair" | "any" => self.newton_pair,
                "bond" => true,
                _ => bail!(
                    "Invalid is_active() argument in variable formula: newton {}",
                    name
                ),
            },
            "pair" => false,
            "comm_style" => name == "brick",
            "min_style" => false,
            "run_style" => name == "verlet",
            "atom_style" => name == self.atom.style_name(),
            "pair_style" => self
                .pair
                .as_ref()
                .map(|p| p.style_name == name)
                .unwrap_or(false),
            _ => bail!(
                "Invalid is_active() argument in variable formula: {}",
                category
            ),
        })
    }

    fn is_available(&self, category: &str, name: &str) -> Result<bool> {
        Ok(match category {
            "command" => {
                crate::commands::find(name).is_some() || crate::input::is_input_command(name)
            }
            "fix" => crate::modify::fix::FIX_STYLES
                .iter()
                .any(|f| f.name == name),
            "pair_style" => matches!(
                name,
                "granular" | "gran/hooke" | "gran/hooke/history" | "gran/hertz/history" | "zero"
            ),
            "feature" => false,
            _ => false,
        })
    }

    fn extract_setting(&self, name: &str) -> Option<f64> {
        Some(match name {
            "world_rank" => self.vars.place().world.rank() as f64,
            "world_size" => self.vars.place().world.size() as f64,
            "nthreads" => 1.0,
            "universe_rank" => self.vars.place().universe_rank as f64,
            "universe_size" => self.vars.place().universe_size as f64,
            "dimension" => self.domain.dimension as f64,
            "box_exist" => self.domain.box_exist as i32 as f64,
            "triclinic" => self.domain.triclinic as i32 as f64,
            "nlocal" => self.atom.nlocal() as f64,
            "ntypes" => self.atom.ntypes as f64,
            _ => return None,
        })
    }
}
