//! Writing a restart file: the header, the pair's coefficients, fix information, the per-atom
//! records (with the pair's contact history by tag), in LAMMPS's order and byte layout.
use crate::atom::AtomStyle;
use crate::bail;
use crate::domain::Face;
use crate::error::Result;
use crate::force::granular::ModelSpec;
use crate::force::pair::Style;
use crate::lammps::Lammps;
use crate::restart::face_code;
use crate::restart::flag;
use crate::restart::pack_image;
use crate::restart::ubuf;
use crate::restart::ENDIAN;
use crate::restart::FORMAT_REVISION;
use crate::restart::MAGIC;
use crate::restart::NEIGH_ID;
use crate::restart::NEIGH_STYLE;
use crate::restart::SPHERE_RECORD;
use crate::restart::VERSION_STRING;
use std::collections::HashMap;

// ------------------------------------------------------------------------------ writing

struct Out {
    b: Vec<u8>,
}

impl Out {
    fn i32(&mut self, v: i32) {
        self.b.extend_from_slice(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.b.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.b.extend_from_slice(&v.to_le_bytes());
    }
    /// A C string with its terminating NUL, preceded by its length.
    fn cstr(&mut self, s: &str) {
        self.i32(s.len() as i32 + 1);
        self.b.extend_from_slice(s.as_bytes());
        self.b.push(0);
    }
    fn flag_int(&mut self, f: i32, v: i32) {
        self.i32(f);
        self.i32(v);
    }
    fn flag_bigint(&mut self, f: i32, v: i64) {
        self.i32(f);
        self.i64(v);
    }
    fn flag_double(&mut self, f: i32, v: f64) {
        self.i32(f);
        self.f64(v);
    }
    fn flag_string(&mut self, f: i32, s: &str) {
        self.i32(f);
        self.cstr(s);
    }
    fn flag_int_vec(&mut self, f: i32, v: &[i32]) {
        self.i32(f);
        self.i32(v.len() as i32);
        v.iter().for_each(|&x| self.i32(x));
    }
    fn flag_double_vec(&mut self, f: i32, v: &[f64]) {
        self.i32(f);
        self.i32(v.len() as i32);
        v.iter().for_each(|&x| self.f64(x));
    }
}

/// The raw (name, coefficients) of each of the six sub-models, as LAMMPS's
/// `GranularModel::write_restart` stores them (NULL is -1).
fn submodels(spec: &ModelSpec) -> Result<Vec<(&'static str, Vec<f64>)>> {
    // NULL is written as -1, as LAMMPS stores it
    let c = |co: Vec<Option<f64>>| co.into_iter().map(|v| v.unwrap_or(-1.0)).collect();
    let Some(t) = spec.tangential else {
        bail!("write_restart: a pair granular model without a tangential model");
    };
    Ok(vec![
        (spec.normal.name(), c(spec.normal.coeffs())),
        (spec.damping.name(), vec![]),
        (t.name(), c(t.coeffs())),
        (spec.rolling.name(), c(spec.rolling.coeffs())),
        (spec.twisting.name(), c(spec.twisting.coeffs())),
        ("none", vec![]),
    ])
}

/// Pair granular's restart data: the distinct explicit models, then per type pair i <= j
/// the set flag, cutoff (-1 = none) and model index.
fn write_pair_granular(o: &mut Out, lmp: &Lammps) -> Result<()> {
    let p = lmp.pair.as_ref().expect("caller checked");
    let n = p.ntypes;
    let mut models: Vec<ModelSpec> = vec![];
    let mut index = vec![0i32; (n + 1) * (n + 1)];
    for i in 1..=n {
        for j in i..=n {
            let k = i * (n + 1) + j;
            if let Some(s) = p.spec[k] {
                let mut s0 = s;
                s0.cutoff = None;
                let m = match models.iter().position(|m| *m == s0) {
                    Some(m) => m,
                    None => {
                        models.push(s0);
                        models.len() - 1
                    }
                };
                index[k] = m as i32;
            }
        }
    }
    o.i32(models.len() as i32);
    for m in &models {
        for (name, co) in submodels(m)? {
            o.i32(name.len() as i32);
            o.b.extend_from_slice(name.as_bytes());
            o.i32(co.len() as i32);
            co.iter().for_each(|&v| o.f64(v));
        }
        o.i32(m.limit_damping as i32);
    }
    for i in 1..=n {
        for j in i..=n {
            let k = i * (n + 1) + j;
            match p.spec[k] {
                Some(s) => {
                    o.i32(1);
                    o.f64(s.cutoff.unwrap_or(-1.0));
                    o.i32(index[k]);
                }
                None => o.i32(0),
            }
        }
    }
    Ok(())
}

/// Per-atom contact history as LAMMPS `FixNeighHistory::pre_exchange` leaves it: for every
/// touching pair, the partner and its values on atom i, and the partner i with the values
/// seen from j (transfer factors) on atom j. Keyed by tag, partners in LAMMPS's order
/// (owned partners while looping over the list, ghost partners after).
fn partners_by_tag(lmp: &Lammps) -> HashMap<i64, Vec<(i64, Vec<f64>)>> {
    let mut out: HashMap<i64, Vec<(i64, Vec<f64>)>> = HashMap::new();
    let Some(p) = lmp.pair.as_ref() else {
        return out;
    };
    let l = &lmp.neighbor.list;
    let hs = l.hsize;
    if hs == 0 || hs != p.hsize || l.firstneigh.is_empty() {
        return out;
    }
    let transfer = p.transfer_factors();
    let flip = |h: &[f64]| -> Vec<f64> {
        h.iter()
            .enumerate()
            .map(|(m, &v)| transfer.get(m).copied().unwrap_or(-1.0) * v)
            .collect()
    };
    let nlocal = l.nlocal;
    let mut ghost_side: Vec<(i64, i64, Vec<f64>)> = vec![];
    for i in 0..nlocal {
        let ti = l.itag[i];
        for k in l.range(i) {
            if !l.touch[k] {
                continue;
            }
            let h = &l.history[k * hs..(k + 1) * hs];
            let tj = l.jtag[k];
            out.entry(ti).or_default().push((tj, h.to_vec()));
            if (l.pairs[k] as usize) < nlocal {
                out.entry(tj).or_default().push((ti, flip(h)));
            } else if l.newton {
                ghost_side.push((tj, ti, flip(h)));
            }
        }
    }
    for (tj, ti, v) in ghost_side {
        out.entry(tj).or_default().push((ti, v));
    }
    out
}

/// The whole restart file (LAMMPS `WriteRestart::write`).
pub fn restart_bytes(lmp: &Lammps) -> Result<Vec<u8>> {
    let a = &lmp.atom;
    let d = &lmp.domain;
    let nlocal = a.nlocal();
    if nlocal as u64 != a.natoms_total
        && lmp.output.thermo.lost == crate::output::thermo::Lost::Error
    {
        bail!("Atom count is inconsistent, cannot write restart file");
    }
    let pair_style = match lmp.pair.as_ref() {
        None => None,
        Some(p) if p.style == Style::Granular => Some(p.style_name.as_str()),
        Some(p) => bail!(
            "write_restart with pair style {} is not yet implemented in lmp-rs (only granular)",
            p.style_name
        ),
    };
    let mut o = Out { b: Vec::new() };
    o.b.extend_from_slice(MAGIC);
    o.i32(ENDIAN);
    o.i32(FORMAT_REVISION);
    // header
    o.flag_string(flag::VERSION, VERSION_STRING);
    o.flag_int(flag::SMALLINT, 4);
    o.flag_int(flag::IMAGEINT, 4);
    o.flag_int(flag::TAGINT, 4);
    o.flag_int(flag::BIGINT, 8);
    o.flag_string(flag::UNITS, lmp.units.style);
    o.flag_bigint(flag::NTIMESTEP, lmp.update.ntimestep);
    o.flag_int(flag::DIMENSION, d.dimension as i32);
    o.flag_int(flag::NPROCS, 1);
    o.flag_int_vec(flag::PROCGRID, &[1, 1, 1]);
    o.flag_int(flag::NEWTON_PAIR, lmp.newton_pair as i32);
    o.flag_int(flag::NEWTON_BOND, 1);
    o.flag_int(flag::XPERIODIC, d.periodic[0] as i32);
    o.flag_int(flag::YPERIODIC, d.periodic[1] as i32);
    o.flag_int(flag::ZPERIODIC, d.periodic[2] as i32);
    let mut faces = [0i32; 6];
    for k in 0..3 {
        faces[2 * k] = face_code(d.boundary[k][0]);
        faces[2 * k + 1] = face_code(d.boundary[k][1]);
    }
    o.flag_int_vec(flag::BOUNDARY, &faces);
    // LAMMPS keeps a minimum extent only for `m` faces (0 otherwise)
    let mut minb = [0.0; 6];
    for k in 0..3 {
        if d.boundary[k][0] == Face::M {
            minb[2 * k] = d.minlo[k];
        }
        if d.boundary[k][1] == Face::M {
            minb[2 * k + 1] = d.minhi[k];
        }
    }
    o.flag_double_vec(flag::BOUNDMIN, &minb);
    o.flag_string(flag::ATOM_STYLE, "sphere");
    match a.style {
        Some(AtomStyle::Sphere { dynamic: true }) => {
            o.i32(1);
            o.cstr("1");
        }
        _ => o.i32(0),
    }
    o.flag_bigint(flag::NATOMS, nlocal as i64);
    o.flag_int(flag::NTYPES, a.ntypes as i32);
    for f in [
        flag::NBONDS,
        flag::NANGLES,
        flag::NDIHEDRALS,
        flag::NIMPROPERS,
    ] {
        o.flag_bigint(f, 0);
        o.flag_int(f + 1, 0);
        o.flag_int(f + 2, 0);
    }
    o.flag_int(flag::TRICLINIC, d.triclinic as i32);
    o.flag_double_vec(flag::BOXLO, &d.boxlo);
    o.flag_double_vec(flag::BOXHI, &d.boxhi);
    o.flag_double(flag::XY, d.xy);
    o.flag_double(flag::XZ, d.xz);
    o.flag_double(flag::YZ, d.yz);
    o.flag_int(flag::TRICLINIC_GENERAL, 0);
    o.flag_double_vec(flag::SPECIAL_LJ, &[0.0; 3]);
    o.flag_double_vec(flag::SPECIAL_COUL, &[0.0; 3]);
    o.flag_double(flag::TIMESTEP, lmp.update.dt);
    o.flag_int(flag::ATOM_ID, 1);
    o.flag_int(flag::ATOM_MAP_STYLE, if a.map_user { 1 } else { 0 });
    o.flag_int(flag::ATOM_MAP_USER, if a.map_user { 1 } else { 0 });
    o.flag_int(flag::ATOM_SORTFREQ, a.sortfreq as i32);
    o.flag_double(flag::ATOM_SORTBIN, a.sortbin);
    o.flag_int(flag::COMM_MODE, lmp.comm.mode_multi as i32);
    o.flag_double(flag::COMM_CUTOFF, lmp.comm.cutghostuser);
    o.flag_int(flag::COMM_VEL, lmp.comm.ghost_velocity as i32);
    for f in flag::EXTRA_BOND_PER_ATOM..=flag::EXTRA_IMPROPER_PER_ATOM {
        o.flag_int(f, 0);
    }
    o.flag_int(flag::ATOM_MAXSPECIAL, 1);
    o.flag_int(flag::FLAG75, 0);
    for f in flag::NELLIPSOIDS..=flag::NBODIES {
        o.flag_bigint(f, 0);
    }
    o.flag_bigint(flag::ATIMESTEP, lmp.update.atimestep);
    o.flag_double(flag::ATIME, lmp.update.atime);
    o.i32(-1);
    // groups: the count, then names in slot order up to the last defined one
    let names = &lmp.groups.names;
    let ngroup = names.iter().filter(|n| n.is_some()).count();
    o.i32(ngroup as i32);
    let last = names.iter().rposition(|n| n.is_some()).unwrap_or(0);
    for n in &names[..=last] {
        match n {
            Some(s) => o.cstr(s),
            None => o.i32(0),
        }
    }
    // per-type arrays: none for atom_style sphere
    o.i32(-1);
    // force field
    if let Some(name) = pair_style {
        o.i32(flag::PAIR);
        o.cstr(name);
        write_pair_granular(&mut o, lmp)?;
    }
    o.i32(-1);
    // fixes: global, then per-atom
    let hsize = lmp.pair.as_ref().map(|p| p.hsize).unwrap_or(0);
    let history = pair_style.is_some() && hsize > 0;
    let partners = if history {
        partners_by_tag(lmp)
    } else {
        HashMap::new()
    };
    if history {
        o.i32(1);
        o.cstr(NEIGH_ID);
        o.cstr(NEIGH_STYLE);
        o.i32(0);
    } else {
        o.i32(0);
    }
    let fixes: Vec<_> = lmp
        .modify
        .fixes
        .iter()
        .filter(|f| f.borrow().restart_peratom_size() > 0)
        .cloned()
        .collect();
    o.i32(fixes.len() as i32 + history as i32);
    if history {
        o.cstr(NEIGH_ID);
        o.cstr(NEIGH_STYLE);
        let maxp = partners.values().map(|v| v.len()).max().unwrap_or(0);
        o.i32(((hsize + 1) * maxp + 2) as i32);
    }
    for f in &fixes {
        let b = f.borrow();
        o.cstr(&b.base().id);
        o.cstr(&b.base().style);
        o.i32(b.restart_peratom_size() as i32);
    }
    // file layout
    o.flag_int(flag::MULTIPROC, 0);
    o.i32(-1);
    // atoms
    let mut buf: Vec<f64> = Vec::with_capacity(nlocal * SPHERE_RECORD);
    for i in 0..nlocal {
        let start = buf.len();
        buf.push(0.0);
        buf.extend_from_slice(&a.x[i]);
        buf.push(ubuf(a.tag[i]));
        buf.push(ubuf(a.type_[i] as i64));
        buf.push(ubuf(a.mask[i] as i32 as i64));
        buf.push(ubuf(pack_image(a.image[i])));
        buf.extend_from_slice(&a.v[i]);
        buf.push(a.radius[i]);
        buf.push(a.rmass[i]);
        buf.extend_from_slice(&a.omega[i]);
        if history {
            let np = partners.get(&a.tag[i]).map(|v| v.as_slice()).unwrap_or(&[]);
            buf.push((2 + np.len() * (hsize + 1)) as f64);
            buf.push(np.len() as f64);
            for (t, v) in np {
                buf.push(ubuf(*t));
                buf.extend_from_slice(v);
            }
        }
        for f in &fixes {
            let b = f.borrow();
            let v = b.pack_restart(a.tag[i]);
            buf.push((v.len() + 1) as f64);
            buf.extend_from_slice(&v);
        }
        buf[start] = (buf.len() - start) as f64;
    }
    o.flag_int(flag::PERPROC, buf.len() as i32);
    buf.iter().for_each(|&v| o.f64(v));
    o.b.extend_from_slice(MAGIC);
    Ok(o.b)
}
