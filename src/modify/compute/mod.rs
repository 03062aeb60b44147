//! Compute styles: ke, erotate/sphere, temp, com, reduce, property/atom, pair/local,
//! contact/atom — and the thermo temperature/pressure they share.
pub mod chunk_atom;

use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::Compute;
use crate::{bail, err};

/// Temperature of a group (LAMMPS `ComputeTemp` with the default extra dof = dimension):
/// returns (T, dof). The atom count behind dof is the one of the last run setup
/// (`Update::dof_counts`), as LAMMPS's computes keep theirs.
pub fn temperature(lmp: &Lammps, groupbit: u32) -> (f64, f64) {
    temperature_with(lmp, groupbit, true)
}

/// Temperature with dof from the atoms now (a compute that is initialised on the spot, as
/// `velocity` makes its own).
pub fn temperature_fresh(lmp: &Lammps, groupbit: u32) -> (f64, f64) {
    temperature_with(lmp, groupbit, false)
}

fn temperature_with(lmp: &Lammps, groupbit: u32, frozen: bool) -> (f64, f64) {
    let a = &lmp.atom;
    let mut t = 0.0;
    let mut count = 0u64;
    for i in 0..a.nlocal() {
        if a.mask[i] & groupbit != 0 {
            let v = a.v[i];
            t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i];
            count += 1;
        }
    }
    let dim = lmp.domain.dimension as f64;
    let (dynamic, extra) = lmp
        .update
        .dof_settings
        .get(&groupbit)
        .copied()
        .unwrap_or((false, dim));
    if frozen && !dynamic {
        count = *lmp
            .update
            .dof_counts
            .borrow_mut()
            .entry(groupbit)
            .or_insert(count);
    }
    let dof = dim * count as f64 - extra;
    let tfactor = if dof > 0.0 {
        lmp.units.mvv2e / (dof * lmp.units.boltz)
    } else {
        0.0
    };
    (t * tfactor, dof)
}

/// Kinetic tensor of a group, sum_i m v_a v_b * mvv2e (xx yy zz xy xz yz), as ComputeTemp::compute_vector.
pub fn ke_tensor(lmp: &Lammps, groupbit: u32) -> [f64; 6] {
    let a = &lmp.atom;
    let mut t = [0.0; 6];
    for i in 0..a.nlocal() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        let m = a.rmass[i];
        let v = a.v[i];
        t[0] += m * v[0] * v[0];
        t[1] += m * v[1] * v[1];
        t[2] += m * v[2] * v[2];
        t[3] += m * v[0] * v[1];
        t[4] += m * v[0] * v[2];
        t[5] += m * v[1] * v[2];
    }
    for x in t.iter_mut() {
        *x *= lmp.units.mvv2e;
    }
    t
}

/// Pressure scalar of ComputePressure::compute_scalar from temperature `t` with `dof`
/// degrees of freedom and the virial.
pub fn pressure_scalar(lmp: &Lammps, t: f64, dof: f64, vir: &[f64; 6]) -> f64 {
    let inv_volume = 1.0 / lmp.domain.volume();
    let nktv2p = lmp.units.nktv2p;
    let boltz = lmp.units.boltz;
    if lmp.domain.dimension == 3 {
        (dof * boltz * t + vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * nktv2p
    } else {
        (dof * boltz * t + vir[0] + vir[1]) / 2.0 * inv_volume * nktv2p
    }
}

/// Pressure tensor of ComputePressure::compute_vector (xx yy zz xy xz yz).
pub fn pressure_tensor(lmp: &Lammps, ke: &[f64; 6], vir: &[f64; 6]) -> [f64; 6] {
    let inv_volume = 1.0 / lmp.domain.volume();
    let nktv2p = lmp.units.nktv2p;
    let mut out = [0.0; 6];
    for k in 0..6 {
        out[k] = (ke[k] + vir[k]) * inv_volume * nktv2p;
    }
    out
}

pub struct Base {
    pub id: String,
    pub style: String,
    pub groupbit: u32,
}

pub struct Ke(Base);
pub struct ERotateSphere(Base);
pub struct Temp(Base);
pub struct Com(Base);
pub struct ContactAtom(Base);

impl Compute for Ke {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        let a = &lmp.atom;
        let mut ke = 0.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.0.groupbit != 0 {
                let v = a.v[i];
                ke += a.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
        Some(Ok(ke * (0.5 * lmp.units.mvv2e)))
    }
}

impl Compute for ERotateSphere {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        let a = &lmp.atom;
        let mut e = 0.0;
        for i in 0..a.nlocal() {
            if a.mask[i] & self.0.groupbit != 0 {
                let w = a.omega[i];
                e += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
                    * a.radius[i]
                    * a.radius[i]
                    * a.rmass[i];
            }
        }
        Some(Ok(e * (0.5 * lmp.units.mvv2e * 0.4)))
    }
}

impl Compute for Temp {
    fn base(&self) -> &Base {
        &self.0
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(temperature(lmp, self.0.groupbit).0))
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        Some(Ok(ke_tensor(lmp, self.0.groupbit).to_vec()))
    }
    fn temperature_group(&self) -> Option<u32> {
        Some(self.0.groupbit)
    }
}

/// `compute ID all pressure temp-ID|NULL [ke] [pair] [virial]` (LAMMPS `ComputePressure`):
/// the scalar pressure and the tensor (xx yy zz xy xz yz) from the kinetic part of the
/// temperature compute and the pair virial. Without keywords both parts are included;
/// `virial` means every part but ke (here: the pair's).
pub struct Pressure {
    base: Base,
    temp_id: std::cell::RefCell<Option<String>>,
    keflag: bool,
    pairflag: bool,
}

impl Pressure {
    fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<Pressure> {
        if base.groupbit != 1 {
            bail!("Compute pressure must use group all");
        }
        let Some(tid) = rest.first() else {
            bail!("Illegal compute pressure command: missing argument(s)");
        };
        let (mut keflag, mut pairflag) = (true, true);
        if rest.len() > 1 {
            keflag = false;
            pairflag = false;
            for w in &rest[1..] {
                match w.as_str() {
                    "ke" => keflag = true,
                    "pair" => pairflag = true,
                    "virial" => pairflag = true,
                    "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                    "pair/hybrid" => {
                        bail!("compute pressure pair/hybrid is not yet implemented in lmp-rs")
                    }
                    k => bail!("Illegal compute pressure command: unknown keyword {}", k),
                }
            }
        }
        let temp_id = if tid == "NULL" {
            if keflag {
                bail!("Compute pressure requires temperature ID to include kinetic energy");
            }
            None
        } else {
            let k = lmp
                .modify
                .find_compute(tid)
                .ok_or_else(|| err!("Could not find compute pressure temperature ID {}", tid))?;
            if lmp.modify.computes[k].temperature_group().is_none() {
                bail!(
                    "Compute pressure temperature ID {} does not compute temperature",
                    tid
                );
            }
            Some(tid.clone())
        };
        Ok(Pressure {
            base,
            temp_id: std::cell::RefCell::new(temp_id),
            keflag,
            pairflag,
        })
    }

    /// Temperature, its degrees of freedom and kinetic tensor from the temperature compute.
    fn kinetic(&self, lmp: &Lammps) -> Result<(f64, f64, [f64; 6])> {
        if !self.keflag {
            return Ok((0.0, 0.0, [0.0; 6]));
        }
        let id = self.temp_id.borrow().clone().unwrap_or_default();
        let k = lmp
            .modify
            .find_compute(&id)
            .ok_or_else(|| err!("Could not find compute pressure temperature ID {}", id))?;
        let c = lmp.modify.computes[k].clone();
        let group = c.temperature_group().ok_or_else(|| {
            err!(
                "Compute pressure temperature ID {} does not compute temperature",
                id
            )
        })?;
        let t = c
            .scalar(lmp)
            .ok_or_else(|| err!("Compute {} does not compute scalar", id))??;
        let v = c
            .vector(lmp)
            .ok_or_else(|| err!("Compute {} does not compute vector", id))??;
        let mut ke = [0.0; 6];
        ke.copy_from_slice(&v[..6]);
        Ok((t, temperature(lmp, group).1, ke))
    }

    fn virial(&self, lmp: &Lammps) -> Result<[f64; 6]> {
        if !self.pairflag {
            return Ok([0.0; 6]);
        }
        let Some(p) = lmp.pair.as_ref() else {
            return Ok([0.0; 6]);
        };
        // the Verlet loop skips the virial on steps nothing should read it
        // (`crate::force::vflag`); a read there means that rule missed a reader
        if lmp.update.run_active && lmp.update.vflag_global != lmp.update.ntimestep {
            bail!("Virial was not tallied on needed timestep");
        }
        Ok(p.virial)
    }
}

impl Compute for Pressure {
    fn base(&self) -> &Base {
        &self.base
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        Some(self.kinetic(lmp).and_then(|(t, dof, _)| {
            let vir = self.virial(lmp)?;
            Ok(pressure_scalar(lmp, t, dof, &vir))
        }))
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        Some(self.kinetic(lmp).and_then(|(_, _, ke)| {
            let vir = self.virial(lmp)?;
            Ok(pressure_tensor(lmp, &ke, &vir).to_vec())
        }))
    }
    fn reset_temperature(&self, id: &str) -> bool {
        *self.temp_id.borrow_mut() = Some(id.to_string());
        true
    }
}

/// `compute ID all pe`: the potential energy. Every interaction lmp-rs has (the granular and
/// zero pair styles, granular walls, gravity as a force) tallies no energy in LAMMPS either,
/// so the value is 0 there too.
pub struct Pe(Base);

impl Compute for Pe {
    fn base(&self) -> &Base {
        &self.0
    }
    fn extscalar(&self) -> bool {
        true
    }
    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        Some(Ok(0.0))
    }
}

/// Unwrapped centre of mass of a group (LAMMPS `Group::xcm`).
pub fn xcm(lmp: &Lammps, groupbit: u32, region: Option<&crate::region::Region>) -> [f64; 3] {
    let a = &lmp.atom;
    let mut c = [0.0; 3];
    let mut mt = 0.0;
    for i in 0..a.nlocal() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        if let Some(r) = region {
            if !r.contains(&a.x[i]) {
                continue;
            }
        }
        let m = a.rmass[i];
        let u = lmp.domain.unmap(&a.x[i], &a.image[i]);
        c[0] += u[0] * m;
        c[1] += u[1] * m;
        c[2] += u[2] * m;
        mt += m;
    }
    if mt > 0.0 {
        for x in c.iter_mut() {
            *x /= mt;
        }
    }
    c
}

impl Compute for Com {
    fn base(&self) -> &Base {
        &self.0
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        Some(Ok(xcm(lmp, self.0.groupbit, None).to_vec()))
    }
}

impl Compute for ContactAtom {
    fn base(&self) -> &Base {
        &self.0
    }
    fn peratom_cols(&self) -> usize {
        0
    }
    fn peratom(&self, lmp: &Lammps, _col: Option<usize>) -> Option<Result<Vec<f64>>> {
        // LAMMPS compute contact/atom: count pairs of the current list with
        // |dx| <= ri + rj for both atoms; with newton on, counts on ghosts go to their atoms
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let nb = &lmp.neighbor;
        let list = &nb.list;
        let mut c = vec![0.0; nlocal];
        if !list.fits(nlocal) || nb.ghosts.nlocal != nlocal {
            return Some(Ok(c));
        }
        let gx = nb.ghosts.positions(&a.x);
        let mut cg = vec![0.0; gx.len()];
        let bit = self.0.groupbit;
        for i in 0..nlocal {
            let gi = a.mask[i] & bit != 0;
            for k in list.range(i) {
                let j = list.pairs[k] as usize;
                let (xj, jo) = if j < nlocal {
                    (a.x[j], j)
                } else {
                    (gx[j - nlocal], nb.ghosts.owner[j - nlocal] as usize)
                };
                let gj = a.mask[jo] & bit != 0;
                if !gi && !gj {
                    continue;
                }
                let dx = a.x[i][0] - xj[0];
                let dy = a.x[i][1] - xj[1];
                let dz = a.x[i][2] - xj[2];
                let rsq = dx * dx + dy * dy + dz * dz;
                let radsum = a.radius[i] + a.radius[jo];
                if rsq <= radsum * radsum {
                    if gi {
                        c[i] += 1.0;
                    }
                    if gj {
                        if j < nlocal {
                            c[j] += 1.0;
                        } else {
                            cg[j - nlocal] += 1.0;
                        }
                    }
                }
            }
        }
        if list.newton {
            nb.ghosts.reverse_scalar(&mut c, &mut cg);
        }
        Some(Ok(c))
    }
}

/// One input of compute reduce / property/atom: an atom attribute or a reference.
#[derive(Debug, Clone)]
pub enum AtomInput {
    Attr(String),
    Compute(String, Option<usize>),
    Fix(String, Option<usize>),
    Var(String),
}

pub fn parse_atom_input(w: &str) -> AtomInput {
    use crate::arginfo::Kind;
    match crate::arginfo::parse(w) {
        Some((Kind::Compute, id, i)) => AtomInput::Compute(id, i),
        Some((Kind::Fix, id, i)) => AtomInput::Fix(id, i),
        Some((_, id, _)) => AtomInput::Var(id),
        None => AtomInput::Attr(w.to_string()),
    }
}

/// Whether the per-atom attribute `name` exists in this atom style (radius, diameter, omega
/// and torque components are sphere-only).
pub fn sphere_attr_ok(lmp: &Lammps, name: &str) -> bool {
    let sphere_only = matches!(
        name,
        "radius" | "diameter" | "omegax" | "omegay" | "omegaz" | "tqx" | "tqy" | "tqz"
    );
    !sphere_only || lmp.atom.has_attr("radius")
}

/// Per-atom attribute by name (`x`, `vx`, `radius`, `diameter`, `mass`, `omegax`, `tqx`, ...).
pub fn atom_attr(lmp: &Lammps, name: &str) -> Result<Vec<f64>> {
    let a = &lmp.atom;
    let d = &lmp.domain;
    let n = a.nlocal();
    let col3 = |v: &Vec<[f64; 3]>, k: usize| -> Vec<f64> { v.iter().map(|p| p[k]).collect() };
    Ok(match name {
        "id" => a.tag.iter().map(|&t| t as f64).collect(),
        "type" => a.type_.iter().map(|&t| t as f64).collect(),
        "mass" => a.rmass.clone(),
        "radius" => a.radius.clone(),
        "diameter" => a.radius.iter().map(|r| 2.0 * r).collect(),
        "x" => col3(&a.x, 0),
        "y" => col3(&a.x, 1),
        "z" => col3(&a.x, 2),
        "xu" | "yu" | "zu" if d.triclinic => {
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n).map(|i| d.unmap(&a.x[i], &a.image[i])[k]).collect()
        }
        "xs" | "ys" | "zs" if d.triclinic => {
            // LAMMPS pack_xs_triclinic: the lamda coordinate
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n).map(|i| d.x2lamda(&a.x[i])[k]).collect()
        }
        "xsu" | "ysu" | "zsu" if d.triclinic => {
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n)
                .map(|i| d.x2lamda(&a.x[i])[k] + (a.image[i][k] + 512) as f64 - 512.0)
                .collect()
        }
        "xu" | "yu" | "zu" => {
            let k = (name.as_bytes()[0] - b'x') as usize;
            (0..n)
                .map(|i| a.x[i][k] + a.image[i][k] as f64 * d.prd[k])
                .collect()
        }
        "xs" | "ys" | "zs" => {
            // LAMMPS multiplies by the inverse box length
            let k = (name.as_bytes()[0] - b'x') as usize;
            let inv = 1.0 / d.prd[k];
            (0..n).map(|i| (a.x[i][k] - d.boxlo[k]) * inv).collect()
        }
        "xsu" | "ysu" | "zsu" => {
            // scaled position plus the image count, added as LAMMPS does: the image flag
            // still carries its IMGMAX offset (512) when it meets the double
            const IMGMAX: i32 = 512;
            let k = (name.as_bytes()[0] - b'x') as usize;
            let inv = 1.0 / d.prd[k];
            (0..n)
                .map(|i| {
                    (a.x[i][k] - d.boxlo[k]) * inv + (a.image[i][k] + IMGMAX) as f64 - IMGMAX as f64
                })
                .collect()
        }
        // the type; a dump writes it as its element name (dump_modify element)
        "element" => a.type_.iter().map(|&t| t as f64).collect(),
        "ix" | "iy" | "iz" => {
            let k = (name.as_bytes()[1] - b'x') as usize;
            a.image.iter().map(|im| im[k] as f64).collect()
        }
        "vx" => col3(&a.v, 0),
        "vy" => col3(&a.v, 1),
        "vz" => col3(&a.v, 2),
        "fx" => col3(&a.f, 0),
        "fy" => col3(&a.f, 1),
        "fz" => col3(&a.f, 2),
        "omegax" => col3(&a.omega, 0),
        "omegay" => col3(&a.omega, 1),
        "omegaz" => col3(&a.omega, 2),
        "tqx" => col3(&a.torque, 0),
        "tqy" => col3(&a.torque, 1),
        "tqz" => col3(&a.torque, 2),
        "mol" | "q" => vec![0.0; n],
        "proc" => vec![0.0; n],
        "procp1" => vec![1.0; n],
        _ => bail!("Invalid keyword {} for a per-atom attribute", name),
    })
}

pub fn atom_input_values(lmp: &Lammps, inp: &AtomInput) -> Result<Vec<f64>> {
    match inp {
        AtomInput::Attr(a) => atom_attr(lmp, a),
        AtomInput::Compute(id, col) => {
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Compute ID {} does not exist", id))?;
            let c = lmp.modify.computes[k].clone();
            c.peratom(lmp, *col)
                .ok_or_else(|| err!("Compute {} does not calculate per-atom values", id))?
        }
        AtomInput::Fix(id, col) => {
            let k = lmp
                .modify
                .find_fix(id)
                .ok_or_else(|| err!("Fix ID {} does not exist", id))?;
            let f = lmp.modify.fixes[k].clone();
            let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
            b.peratom(lmp, *col)
                .ok_or_else(|| err!("Fix {} does not calculate per-atom values", id))?
        }
        AtomInput::Var(name) => crate::env::atom_variable(lmp, name),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ReduceMode {
    Sum,
    Min,
    Max,
    Ave,
    SumSq,
    AveSq,
    SumAbs,
    AveAbs,
}

pub struct Reduce {
    base: Base,
    mode: ReduceMode,
    inputs: Vec<AtomInput>,
    /// `inputs local`: reduce the rows of a local compute (e.g. pair/local) instead of atoms.
    local: bool,
}

impl Compute for Reduce {
    fn base(&self) -> &Base {
        &self.base
    }
    fn extscalar(&self) -> bool {
        matches!(
            self.mode,
            ReduceMode::Sum | ReduceMode::SumSq | ReduceMode::SumAbs
        )
    }
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        if self.inputs.len() != 1 {
            return None;
        }
        Some(self.reduce_one(lmp, &self.inputs[0]))
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        if self.inputs.len() < 2 {
            return None;
        }
        Some(
            self.inputs
                .iter()
                .map(|i| self.reduce_one(lmp, i))
                .collect(),
        )
    }
}

impl Reduce {
    /// The values of one input: every group atom's, or every row of a local compute.
    fn values(&self, lmp: &Lammps, inp: &AtomInput) -> Result<Vec<f64>> {
        if self.local {
            let AtomInput::Compute(id, col) = inp else {
                bail!("compute reduce inputs local needs a compute");
            };
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Compute ID {} for compute reduce does not exist", id))?;
            let rows = lmp.modify.computes[k].local(lmp).ok_or_else(|| {
                err!(
                    "Compute reduce compute {} does not calculate local values",
                    id
                )
            })??;
            let c = col.unwrap_or(1) - 1;
            return rows
                .iter()
                .map(|r| {
                    r.get(c).copied().ok_or_else(|| {
                        err!("Compute reduce compute array is accessed out-of-range")
                    })
                })
                .collect();
        }
        let vals = atom_input_values(lmp, inp)?;
        let a = &lmp.atom;
        Ok((0..a.nlocal())
            .filter(|&i| a.mask[i] & self.base.groupbit != 0)
            .map(|i| vals[i])
            .collect())
    }

    fn reduce_one(&self, lmp: &Lammps, inp: &AtomInput) -> Result<f64> {
        let vals = self.values(lmp, inp)?;
        // LAMMPS starts min/max from BIG = 1e20 (what an empty selection returns)
        let mut acc = match self.mode {
            ReduceMode::Min => 1.0e20,
            ReduceMode::Max => -1.0e20,
            _ => 0.0,
        };
        let mut count = 0u64;
        for &v in &vals {
            count += 1;
            match self.mode {
                ReduceMode::Sum | ReduceMode::Ave => acc += v,
                ReduceMode::SumSq | ReduceMode::AveSq => acc += v * v,
                ReduceMode::SumAbs | ReduceMode::AveAbs => acc += v.abs(),
                ReduceMode::Min => acc = acc.min(v),
                ReduceMode::Max => acc = acc.max(v),
            }
        }
        if matches!(
            self.mode,
            ReduceMode::Ave | ReduceMode::AveSq | ReduceMode::AveAbs
        ) {
            if count > 0 {
                acc /= count as f64;
            } else {
                acc = 0.0;
            }
        }
        Ok(acc)
    }
}

pub struct PropertyAtom {
    base: Base,
    inputs: Vec<String>,
}

impl Compute for PropertyAtom {
    fn base(&self) -> &Base {
        &self.base
    }
    fn peratom_cols(&self) -> usize {
        if self.inputs.len() == 1 {
            0
        } else {
            self.inputs.len()
        }
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        let k = match col {
            None => 0,
            Some(c) => c.saturating_sub(1),
        };
        let name = self.inputs.get(k)?;
        let mut v = match atom_attr(lmp, name) {
            Ok(v) => v,
            Err(e) => return Some(Err(e)),
        };
        for (i, x) in v.iter_mut().enumerate() {
            if lmp.atom.mask[i] & self.base.groupbit == 0 {
                *x = 0.0;
            }
        }
        Some(Ok(v))
    }
}

/// `compute pair/local dist eng force fx fy fz pN ... [cutoff type|radius]`: one row per
/// neighbor-list pair of group atoms within the cutoff, values from the pair style's
/// `single()` (LAMMPS: fforce = Fnormal/r, p1..p12 = fs, |fs|, fr, |fr|, twist, dx).
/// Unlike LAMMPS (whose `single` can rescale a sliding contact's stored history, and looks the
/// history up in the pair style's own list, which for some ghost pairs finds another slot),
/// the evaluation works on a copy of this pair's own history.
pub struct PairLocal {
    base: Base,
    values: Vec<PairValue>,
    cut_radius: bool,
}

#[derive(Debug, Clone, Copy)]
enum PairValue {
    Dist,
    Eng,
    Force,
    Fx,
    Fy,
    Fz,
    P(usize),
}

impl Compute for PairLocal {
    fn base(&self) -> &Base {
        &self.base
    }
    fn local(&self, lmp: &Lammps) -> Option<Result<Vec<Vec<f64>>>> {
        Some(self.rows(lmp))
    }
    fn peratom_cols(&self) -> usize {
        self.values.len()
    }
}

impl PairLocal {
    fn rows(&self, lmp: &Lammps) -> Result<Vec<Vec<f64>>> {
        use crate::force::granular::{compute_contact, ContactInput};
        let Some(pair) = lmp.pair.as_ref() else {
            bail!("No pair style is defined for compute pair/local");
        };
        let a = &lmp.atom;
        let nlocal = a.nlocal();
        let nb = &lmp.neighbor;
        let list = &nb.list;
        let g = self.base.groupbit;
        let mut rows = vec![];
        if !list.fits(nlocal) || nb.ghosts.nlocal != nlocal {
            return Ok(rows);
        }
        let gx = nb.ghosts.positions(&a.x);
        for (i, k) in (0..nlocal).flat_map(|i| list.range(i).map(move |k| (i, k))) {
            let jraw = list.pairs[k] as usize;
            let (xj, j) = if jraw < nlocal {
                (a.x[jraw], jraw)
            } else {
                (gx[jraw - nlocal], nb.ghosts.owner[jraw - nlocal] as usize)
            };
            if a.mask[i] & g == 0 || a.mask[j] & g == 0 {
                continue;
            }
            let dx = [a.x[i][0] - xj[0], a.x[i][1] - xj[1], a.x[i][2] - xj[2]];
            let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
            let (ti, tj) = (a.type_[i], a.type_[j]);
            if self.cut_radius {
                let rs = a.radius[i] + a.radius[j];
                if rsq >= rs * rs {
                    continue;
                }
            } else {
                let c = pair.cut[ti * (pair.ntypes + 1) + tj];
                if rsq >= c * c {
                    continue;
                }
            }
            let mut fpair = 0.0;
            let mut sv = [0.0; 12];
            if let Some(m) = pair.model(ti, tj) {
                let mut hist: Vec<f64> = if list.hsize > 0 {
                    list.history[k * list.hsize..k * list.hsize + m.history_size()].to_vec()
                } else {
                    vec![]
                };
                let (mi, mj) = (a.rmass[i], a.rmass[j]);
                let mut meff = mi * mj / (mi + mj);
                if a.mask[i] & pair.freeze_bit != 0 {
                    meff = mj;
                }
                if a.mask[j] & pair.freeze_bit != 0 {
                    meff = mi;
                }
                // a ghost's velocity is the one forward communication gave it this step
                let vj = if jraw >= nlocal && !nb.ghosts.v.is_empty() {
                    nb.ghosts.v[jraw - nlocal]
                } else {
                    a.v[j]
                };
                let omegaj = if jraw >= nlocal && !nb.ghosts.omega.is_empty() {
                    nb.ghosts.omega[jraw - nlocal]
                } else {
                    a.omega[j]
                };
                let inp = ContactInput {
                    dx,
                    vi: a.v[i],
                    vj,
                    omegai: a.omega[i],
                    omegaj,
                    ri: a.radius[i],
                    rj: a.radius[j],
                    meff,
                    dt: lmp.update.dt,
                    history_update: false,
                };
                if let Some(o) = compute_contact(m, &inp, &mut hist) {
                    // 22 Jul 2025: single() returns the total normal force (with damping)
                    // times rinv = 1/r, as the kernel computes rinv
                    fpair = o.fn_tot * (1.0 / rsq.sqrt());
                    let fsm = (o.fs[0] * o.fs[0] + o.fs[1] * o.fs[1] + o.fs[2] * o.fs[2]).sqrt();
                    sv = [
                        o.fs[0], o.fs[1], o.fs[2], fsm, o.fr[0], o.fr[1], o.fr[2], o.fr_mag,
                        o.twist, dx[0], dx[1], dx[2],
                    ];
                }
            }
            let r = rsq.sqrt();
            rows.push(
                self.values
                    .iter()
                    .map(|v| match v {
                        PairValue::Dist => r,
                        PairValue::Eng => 0.0,
                        PairValue::Force => r * fpair,
                        PairValue::Fx => dx[0] * fpair,
                        PairValue::Fy => dx[1] * fpair,
                        PairValue::Fz => dx[2] * fpair,
                        PairValue::P(n) => sv[n - 1],
                    })
                    .collect(),
            );
        }
        Ok(rows)
    }
}

/// The compute styles [`create`] knows (for `-help` and "Did you mean").
pub const STYLES: &[&str] = &[
    "chunk/atom",
    "com",
    "contact/atom",
    "erotate/sphere",
    "ke",
    "msd",
    "pair/local",
    "pe",
    "pressure",
    "property/atom",
    "reduce",
    "temp",
];

/// `compute msd [com yes|no] [average no]`: mean-squared displacement of the group from the
/// unwrapped positions at definition (LAMMPS `ComputeMSD`): [<dx²>, <dy²>, <dz²>, <dr²>],
/// averaged over the atoms in the group at definition; with `com yes` positions are taken
/// relative to the group's centre of mass (then and now). Reference positions are kept by tag.
pub struct Msd {
    base: Base,
    com: bool,
    origin: std::collections::HashMap<i64, [f64; 3]>,
}

impl Msd {
    fn new(lmp: &Lammps, base: Base, rest: &[String]) -> Result<Msd> {
        let mut com = false;
        let mut i = 0;
        while i < rest.len() {
            let v = rest
                .get(i + 1)
                .ok_or_else(|| err!("Illegal compute msd command: missing argument"))?;
            match rest[i].as_str() {
                "com" => com = crate::args::logical(v)?,
                "average" => {
                    if crate::args::logical(v)? {
                        bail!("compute msd average yes is not yet implemented in lmp-rs");
                    }
                }
                k => bail!("Illegal compute msd command: unknown keyword {}", k),
            }
            i += 2;
        }
        let cm = if com {
            xcm(lmp, base.groupbit, None)
        } else {
            [0.0; 3]
        };
        let a = &lmp.atom;
        let prd = lmp.domain.prd;
        let mut origin = std::collections::HashMap::new();
        for k in 0..a.nlocal() {
            if a.mask[k] & base.groupbit != 0 {
                let im = a.image[k];
                let u = [
                    a.x[k][0] + im[0] as f64 * prd[0] - cm[0],
                    a.x[k][1] + im[1] as f64 * prd[1] - cm[1],
                    a.x[k][2] + im[2] as f64 * prd[2] - cm[2],
                ];
                origin.insert(a.tag[k], u);
            }
        }
        Ok(Msd { base, com, origin })
    }
}

impl Compute for Msd {
    fn base(&self) -> &Base {
        &self.base
    }
    fn vector(&self, lmp: &Lammps) -> Option<Result<Vec<f64>>> {
        let cm = if self.com {
            xcm(lmp, self.base.groupbit, None)
        } else {
            [0.0; 3]
        };
        let a = &lmp.atom;
        let prd = lmp.domain.prd;
        let mut msd = [0.0; 4];
        // LAMMPS divides by the group's atom count (taken at init)
        let mut count = 0usize;
        for k in 0..a.nlocal() {
            if a.mask[k] & self.base.groupbit == 0 {
                continue;
            }
            count += 1;
            let Some(o) = self.origin.get(&a.tag[k]) else {
                continue;
            };
            let im = a.image[k];
            let dx = a.x[k][0] + im[0] as f64 * prd[0] - cm[0] - o[0];
            let dy = a.x[k][1] + im[1] as f64 * prd[1] - cm[1] - o[1];
            let dz = a.x[k][2] + im[2] as f64 * prd[2] - cm[2] - o[2];
            msd[0] += dx * dx;
            msd[1] += dy * dy;
            msd[2] += dz * dz;
            msd[3] += dx * dx + dy * dy + dz * dz;
        }
        if count > 0 {
            for m in msd.iter_mut() {
                *m /= count as f64;
            }
        }
        Some(Ok(msd.to_vec()))
    }
}

/// `compute ID group style args` → a compute object.
pub fn create(lmp: &Lammps, words: &[String]) -> Result<std::rc::Rc<dyn Compute>> {
    if words.len() < 3 {
        bail!("Illegal compute command: missing argument(s)");
    }
    let id = words[0].clone();
    if !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        bail!("Compute ID must be alphanumeric or underscore characters");
    }
    if lmp.modify.find_compute(&id).is_some() {
        bail!("Reuse of compute ID '{}'", id);
    }
    let groupbit = lmp.groups.bit(&words[1])?;
    let style = words[2].clone();
    let base = Base {
        id,
        style: style.clone(),
        groupbit,
    };
    let rest = &words[3..];
    Ok(match style.as_str() {
        "ke" => std::rc::Rc::new(Ke(base)),
        "erotate/sphere" => {
            if !lmp.atom.has_attr("omega") {
                bail!("Compute erotate/sphere requires atom attribute omega");
            }
            std::rc::Rc::new(ERotateSphere(base))
        }
        "temp" => std::rc::Rc::new(Temp(base)),
        "pressure" => std::rc::Rc::new(Pressure::new(lmp, base, rest)?),
        "pe" => std::rc::Rc::new(Pe(base)),
        "com" => std::rc::Rc::new(Com(base)),
        "msd" => std::rc::Rc::new(Msd::new(lmp, base, rest)?),
        "chunk/atom" => std::rc::Rc::new(chunk_atom::ChunkAtom::new(lmp, base, rest)?),
        "contact/atom" => {
            if !lmp.atom.has_attr("radius") {
                bail!("Compute contact/atom requires atom attribute radius");
            }
            if !rest.is_empty() {
                bail!("compute contact/atom group2 is not yet implemented in lmp-rs");
            }
            std::rc::Rc::new(ContactAtom(base))
        }
        "reduce" => {
            if rest.len() < 2 {
                bail!("Illegal compute reduce command: missing argument(s)");
            }
            let mode = match rest[0].as_str() {
                "sum" => ReduceMode::Sum,
                "min" => ReduceMode::Min,
                "max" => ReduceMode::Max,
                "ave" => ReduceMode::Ave,
                "sumsq" => ReduceMode::SumSq,
                "avesq" => ReduceMode::AveSq,
                "sumabs" => ReduceMode::SumAbs,
                "aveabs" => ReduceMode::AveAbs,
                m => bail!("Unknown compute reduce mode {}", m),
            };
            let mut inputs = vec![];
            let mut local = false;
            let mut k = 1;
            while k < rest.len() {
                let w = &rest[k];
                if w == "inputs" {
                    local = match rest.get(k + 1).map(|s| s.as_str()) {
                        Some("peratom") => false,
                        Some("local") => true,
                        _ => bail!("Illegal compute reduce inputs keyword"),
                    };
                    k += 2;
                    continue;
                }
                if w == "replace" {
                    bail!("compute reduce keyword replace is not yet implemented in lmp-rs");
                }
                let inp = parse_atom_input(w);
                if local && !matches!(inp, AtomInput::Compute(..)) {
                    bail!("compute reduce inputs local takes compute local values (c_ID[N]) in lmp-rs");
                }
                if let AtomInput::Var(name) = &inp {
                    use crate::input::variable::Style as VS;
                    if let Some(s) = lmp.vars.style_of(name) {
                        if !matches!(s, VS::Atom | VS::AtomFile) {
                            bail!(
                                "Compute reduce variable {} is not atom-style variable",
                                name
                            );
                        }
                    }
                }
                inputs.push(inp);
                k += 1;
            }
            std::rc::Rc::new(Reduce {
                base,
                mode,
                inputs,
                local,
            })
        }
        "pair/local" => {
            let mut values = vec![];
            let mut cut_radius = false;
            let mut i = 0;
            while i < rest.len() {
                let w = rest[i].as_str();
                let v = match w {
                    "dist" => PairValue::Dist,
                    "eng" => PairValue::Eng,
                    "force" => PairValue::Force,
                    "fx" => PairValue::Fx,
                    "fy" => PairValue::Fy,
                    "fz" => PairValue::Fz,
                    "cutoff" => {
                        cut_radius = match rest.get(i + 1).map(|s| s.as_str()) {
                            Some("type") => false,
                            Some("radius") => true,
                            _ => bail!("Illegal compute pair/local cutoff keyword"),
                        };
                        i += 2;
                        continue;
                    }
                    _ => match w.strip_prefix('p').and_then(|n| n.parse::<usize>().ok()) {
                        Some(n) if (1..=12).contains(&n) => PairValue::P(n),
                        Some(_) => bail!("Invalid keyword {} in compute pair/local command", w),
                        None => bail!("Invalid keyword {} in compute pair/local command", w),
                    },
                };
                values.push(v);
                i += 1;
            }
            if values.is_empty() {
                bail!("Illegal compute pair/local command: no values");
            }
            std::rc::Rc::new(PairLocal {
                base,
                values,
                cut_radius,
            })
        }
        "property/atom" => {
            if rest.is_empty() {
                bail!("Illegal compute property/atom command: missing argument(s)");
            }
            for w in rest {
                if w == "element" {
                    // a dump-only column
                    bail!("Compute property/atom {} is not available", w);
                }
                if w == "rmass" && !lmp.atom.has_attr("rmass") {
                    bail!(
                        "Invalid keyword {} for atom style {} in compute property/atom command ",
                        w,
                        lmp.atom.style_name()
                    );
                }
                if !sphere_attr_ok(lmp, w) {
                    bail!("Compute property/atom {} is not available", w);
                }
                atom_attr(lmp, w)
                    .map_err(|_| err!("Compute property/atom {} is not available", w))?;
            }
            std::rc::Rc::new(PropertyAtom {
                base,
                inputs: rest.to_vec(),
            })
        }
        s => return Err(err!("Unrecognized compute style '{}'", s).suggest(s, STYLES.to_vec())),
    })
}
