//! `read_restart`: the header, the pair's coefficients, fix information and the per-atom
//! records, checked as LAMMPS checks them; fix data waits in `RestartState` to be claimed.
use crate::atom::AtomStyle;
use crate::domain::Face;
use crate::error::Result;
use crate::force::granular::damping::DampingSpec;
use crate::force::granular::normal::NormalSpec;
use crate::force::granular::rolling::RollingSpec;
use crate::force::granular::tangential::TangentialSpec;
use crate::force::granular::twisting::TwistingSpec;
use crate::force::granular::{ContactKind, ModelSpec};
use crate::lammps::Lammps;
use crate::restart::face_of;
use crate::restart::flag;
use crate::restart::unpack_image;
use crate::restart::unubuf;
use crate::restart::PendingFix;
use crate::restart::ENDIAN;
use crate::restart::FORMAT_REVISION;
use crate::restart::MAGIC;
use crate::restart::NEIGH_ID;
use crate::restart::SPHERE_RECORD;
use crate::restart::VERSION_STRING;
use crate::{bail, err, err_one};

// ------------------------------------------------------------------------------ reading

struct In<'a> {
    b: &'a [u8],
    at: usize,
}

fn corrupt() -> crate::error::LmpError {
    err!("Incomplete or corrupted LAMMPS restart file")
}

impl In<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        if self.at + n > self.b.len() {
            return Err(corrupt());
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn i32(&mut self) -> Result<i32> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn i64(&mut self) -> Result<i64> {
        Ok(i64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn count(&mut self) -> Result<usize> {
        let n = self.i32()?;
        if n < 0 || n as usize > self.b.len() {
            return Err(corrupt());
        }
        Ok(n as usize)
    }
    /// A length-prefixed string; the stored NUL (if any) is dropped.
    fn string(&mut self) -> Result<String> {
        let n = self.count()?;
        let s = self.take(n)?;
        let s = s.strip_suffix(&[0]).unwrap_or(s);
        Ok(String::from_utf8_lossy(s).into_owned())
    }
    fn int_vec(&mut self) -> Result<Vec<i32>> {
        let n = self.count()?;
        (0..n).map(|_| self.i32()).collect()
    }
    fn double_vec(&mut self) -> Result<Vec<f64>> {
        let n = self.count()?;
        (0..n).map(|_| self.f64()).collect()
    }
}

/// What the header says.
#[derive(Default)]
struct Header {
    version: String,
    units: String,
    ntimestep: i64,
    dimension: usize,
    nprocs: usize,
    newton_pair: bool,
    boundary: Vec<i32>,
    boundmin: Vec<f64>,
    atom_style: String,
    atom_args: Vec<String>,
    natoms: i64,
    ntypes: usize,
    triclinic: bool,
    boxlo: Vec<f64>,
    boxhi: Vec<f64>,
    dt: Option<f64>,
    map_user: bool,
    sortfreq: Option<i64>,
    sortbin: Option<f64>,
    comm_multi: bool,
    comm_cutoff: f64,
    comm_vel: bool,
    atime: f64,
    atimestep: i64,
    bonds: bool,
}

fn read_header(r: &mut In) -> Result<Header> {
    let mut h = Header {
        dimension: 3,
        nprocs: 1,
        newton_pair: true,
        ..Default::default()
    };
    loop {
        let f = r.i32()?;
        match f {
            -1 => break,
            flag::VERSION => h.version = r.string()?,
            flag::SMALLINT | flag::IMAGEINT | flag::TAGINT => {
                if r.i32()? != 4 {
                    bail!("Restart file was written with incompatible integer sizes (smallint, imageint, tagint); lmp-rs reads only the default LAMMPS build");
                }
            }
            flag::BIGINT => {
                if r.i32()? != 8 {
                    bail!("Bigint in restart file is not compatible with current LAMMPS");
                }
            }
            flag::UNITS => h.units = r.string()?,
            flag::NTIMESTEP => h.ntimestep = r.i64()?,
            flag::DIMENSION => h.dimension = r.i32()? as usize,
            flag::NPROCS => h.nprocs = r.i32()?.max(1) as usize,
            flag::PROCGRID | flag::BOUNDARY => {
                let v = r.int_vec()?;
                if f == flag::BOUNDARY {
                    h.boundary = v;
                }
            }
            flag::NEWTON_PAIR => h.newton_pair = r.i32()? != 0,
            flag::NEWTON_BOND | flag::XPERIODIC | flag::YPERIODIC | flag::ZPERIODIC => {
                r.i32()?;
            }
            flag::BOUNDMIN => h.boundmin = r.double_vec()?,
            flag::ATOM_STYLE => {
                h.atom_style = r.string()?;
                let n = r.count()?;
                for _ in 0..n {
                    h.atom_args.push(r.string()?);
                }
            }
            flag::NATOMS => h.natoms = r.i64()?,
            flag::NTYPES => h.ntypes = r.i32()?.max(0) as usize,
            flag::NBONDS | flag::NANGLES | flag::NDIHEDRALS | flag::NIMPROPERS => {
                h.bonds |= r.i64()? != 0;
            }
            flag::NBONDTYPES..=flag::IMPROPER_PER_ATOM => {
                r.i32()?;
            }
            flag::TRICLINIC => h.triclinic = r.i32()? != 0,
            flag::BOXLO => h.boxlo = r.double_vec()?,
            flag::BOXHI => h.boxhi = r.double_vec()?,
            flag::XY
            | flag::XZ
            | flag::YZ
            | flag::ATOM_SORTBIN
            | flag::COMM_CUTOFF
            | flag::TIMESTEP
            | flag::ATIME => {
                let v = r.f64()?;
                match f {
                    flag::TIMESTEP => h.dt = Some(v),
                    flag::ATOM_SORTBIN => h.sortbin = Some(v),
                    flag::COMM_CUTOFF => h.comm_cutoff = v,
                    flag::ATIME => h.atime = v,
                    _ => {}
                }
            }
            flag::SPECIAL_LJ | flag::SPECIAL_COUL | flag::ROTATE_G2R => {
                r.double_vec()?;
            }
            flag::ATOM_ID | flag::ATOM_MAP_STYLE | flag::NO_PAIR | flag::TRICLINIC_GENERAL => {
                let v = r.i32()?;
                if f == flag::TRICLINIC_GENERAL && v != 0 {
                    bail!(
                        "read_restart of a general triclinic box is not yet implemented in lmp-rs"
                    );
                }
            }
            flag::ATOM_MAP_USER => h.map_user = r.i32()? != 0,
            flag::ATOM_SORTFREQ => h.sortfreq = Some(r.i32()? as i64),
            flag::COMM_MODE => h.comm_multi = r.i32()? != 0,
            flag::COMM_VEL => h.comm_vel = r.i32()? != 0,
            flag::EXTRA_BOND_PER_ATOM..=flag::ATOM_MAXSPECIAL | flag::FLAG75 => {
                r.i32()?;
            }
            flag::NELLIPSOIDS..=flag::NBODIES | flag::ATIMESTEP => {
                let v = r.i64()?;
                if f == flag::ATIMESTEP {
                    h.atimestep = v;
                }
            }
            flag::LABELMAP => bail!("read_restart of type labels is not yet implemented in lmp-rs"),
            _ => bail!("Invalid flag in header section of restart file"),
        }
    }
    Ok(h)
}

/// Every header field checked before it sets or sizes anything (issue 16): a value that no
/// LAMMPS run writes is a corrupted file, named field by field; LAMMPS's own checks of the
/// same settings (box bounds, periodic pairs, 2d with a non-periodic z) with its messages.
/// `room` is the file's length: counts that could not fit in it are corrupt too.
fn check_header(h: &Header, room: usize) -> Result<()> {
    let bad =
        |what: &str, v: &dyn std::fmt::Display| Err(err!("Invalid {} {} in restart file", what, v));
    if h.ntimestep < 0 {
        return bad("timestep", &h.ntimestep);
    }
    if h.dimension != 2 && h.dimension != 3 {
        return bad("dimension", &(h.dimension as i64 as i32));
    }
    if h.nprocs > room / 8 {
        return bad("number of processors", &h.nprocs);
    }
    let mut b = [Face::P; 6];
    for (k, &c) in h.boundary.iter().enumerate() {
        b[k] = face_of(c)?;
    }
    for k in 0..3 {
        if (b[2 * k] == Face::P) != (b[2 * k + 1] == Face::P) {
            bail!("Both sides of boundary must be periodic");
        }
    }
    if h.dimension == 2 && b[4] != Face::P {
        bail!("Cannot run 2d simulation with nonperiodic Z dimension");
    }
    // only the `m` faces use their minimum (the others may hold anything)
    if !h.boundmin.is_empty()
        && (h.boundmin.len() != 6 || (0..6).any(|k| b[k] == Face::M && !h.boundmin[k].is_finite()))
    {
        return bad("boundary minimum", &format!("{:?}", h.boundmin));
    }
    // each atom's record holds at least its length and the 16 sphere fields
    if h.natoms < 0 || h.natoms as u64 > (room / (8 * (SPHERE_RECORD + 1))) as u64 {
        return bad("number of atoms", &h.natoms);
    }
    if h.ntypes == 0 {
        return bad("number of atom types", &h.ntypes);
    }
    if (0..3)
        .any(|k| !(h.boxlo[k].is_finite() && h.boxhi[k].is_finite() && h.boxlo[k] < h.boxhi[k]))
    {
        return Err(crate::err_one!("Box bounds are invalid or missing"));
    }
    if let Some(dt) = h.dt.filter(|dt| !dt.is_finite()) {
        return bad("timestep size", &dt);
    }
    if let Some(f) = h.sortfreq.filter(|&f| f < 0) {
        return bad("atom sort frequency", &f);
    }
    if let Some(bin) = h.sortbin.filter(|b| !(b.is_finite() && *b >= 0.0)) {
        return bad("atom sort bin size", &bin);
    }
    if !(h.comm_cutoff.is_finite() && h.comm_cutoff >= 0.0) {
        return bad("communication cutoff", &h.comm_cutoff);
    }
    if !h.atime.is_finite() {
        return bad("elapsed time", &h.atime);
    }
    if h.atimestep < 0 {
        return bad("timestep of the elapsed time", &h.atimestep);
    }
    Ok(())
}

/// Whether LAMMPS keeps an atom of the file at `x`: one process owns the box, and in a
/// non-periodic dimension an atom outside `[lo, hi)` is on no process (dropped; the count
/// check then fails, as in LAMMPS). An infinite coordinate in a periodic dimension cannot be
/// wrapped (LAMMPS hangs there): dropped too. NaN in a periodic dimension is kept, as LAMMPS
/// keeps it.
fn owned(d: &crate::domain::Domain, x: [f64; 3]) -> bool {
    (0..3).all(|k| {
        if d.periodic[k] {
            !x[k].is_infinite()
        } else {
            x[k] >= d.boxlo[k] && x[k] < d.boxhi[k]
        }
    })
}

/// One granular model of the PAIR section (LAMMPS `GranularModel::read_restart`).
fn read_model(r: &mut In) -> Result<ModelSpec> {
    let mut subs: Vec<(String, Vec<f64>)> = vec![];
    for _ in 0..6 {
        let n = r.count()?;
        let name = String::from_utf8_lossy(r.take(n)?).into_owned();
        let nc = r.count()?;
        let co = (0..nc).map(|_| r.f64()).collect::<Result<Vec<f64>>>()?;
        // pair_coeff reads its numbers as text, which never gives inf or NaN
        if let Some(v) = co.iter().find(|v| !v.is_finite()) {
            bail!(
                "Invalid coefficient {} of the {} model in restart file",
                v,
                name
            );
        }
        subs.push((name, co));
    }
    let limit_damping = r.i32()? != 0;
    // a sub-model through its names↔coefficients table: None for a name lmp-rs does not
    // implement; a wrong coefficient count is a corrupt file; `null` maps a stored value
    // to the spec's (LAMMPS stores NULL as -1)
    fn sub_model<T>(
        (name, co): &(String, Vec<f64>),
        num: fn(&str) -> Option<usize>,
        from: fn(&str, &[Option<f64>]) -> Option<T>,
        null: impl Fn(usize, f64) -> Option<f64>,
    ) -> Result<Option<T>> {
        let Some(n) = num(name) else {
            return Ok(None);
        };
        if from(name, &vec![None; n]).is_none() {
            return Ok(None);
        }
        if n > 0 && co.len() != n {
            bail!("Incomplete or corrupted LAMMPS restart file");
        }
        let co: Vec<Option<f64>> = co.iter().enumerate().map(|(m, &v)| null(m, v)).collect();
        Ok(from(name, &co))
    }
    let normal = sub_model(
        &subs[0],
        NormalSpec::num_coeffs,
        NormalSpec::from_name,
        |_, v| Some(v),
    )?
    .ok_or_else(|| {
        err!(
            "Normal model {} (from restart file) is not yet implemented in lmp-rs",
            subs[0].0
        )
    })?;
    let damping = DampingSpec::from_name(&subs[1].0).ok_or_else(|| {
        err!(
            "Damping model {} (from restart file) is not yet implemented in lmp-rs",
            subs[1].0
        )
    })?;
    let tname = subs[2].0.as_str();
    let mindlin = tname.starts_with("mindlin") && tname != "mindlin_classic";
    let tangential = sub_model(
        &subs[2],
        TangentialSpec::num_coeffs,
        TangentialSpec::from_name,
        |m, v| {
            if mindlin && m == 0 && v == -1.0 {
                None
            } else {
                Some(v)
            }
        },
    )?
    .ok_or_else(|| {
        err!(
            "Tangential model {} (from restart file) is not yet implemented in lmp-rs",
            tname
        )
    })?;
    let rolling = sub_model(
        &subs[3],
        RollingSpec::num_coeffs,
        RollingSpec::from_name,
        |_, v| Some(v),
    )?
    .ok_or_else(|| {
        err!(
            "Rolling model {} (from restart file) is not yet implemented in lmp-rs",
            subs[3].0
        )
    })?;
    let twisting = sub_model(
        &subs[4],
        TwistingSpec::num_coeffs,
        TwistingSpec::from_name,
        |_, v| Some(v),
    )?
    .ok_or_else(|| {
        err!(
            "Twisting model {} (from restart file) is not yet implemented in lmp-rs",
            subs[4].0
        )
    })?;
    if subs[5].0 != "none" {
        bail!("Heat models are not yet implemented in lmp-rs");
    }
    Ok(ModelSpec {
        normal,
        damping,
        tangential: Some(tangential),
        rolling,
        twisting,
        limit_damping,
        synchronized_verlet: false,
        cutoff: None,
    })
}

/// `read_restart file [remap]`.
pub fn read_restart(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.is_empty() {
        bail!("Illegal read_restart command: missing argument(s)");
    }
    if lmp.domain.box_exist {
        bail!("Cannot read_restart after simulation box is defined");
    }
    let mut remap = false;
    for k in &w[1..] {
        match k.as_str() {
            "remap" => remap = true,
            _ => bail!("Illegal read_restart command: {}", k),
        }
    }
    let t0 = std::time::Instant::now();
    lmp.console.println("Reading restart file ...");
    let mut file = w[0].clone();
    if file.contains('*') {
        file = newest_match(&file)?;
    }
    if file.contains('%') {
        bail!("read_restart of per-processor restart files (% in the name) is not yet implemented in lmp-rs");
    }
    let bytes = std::fs::read(&file).map_err(|e| {
        err_one!(
            "Cannot open restart file {}: {}",
            file,
            crate::error::sys_error(&e)
        )
    })?;
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        bail!("Invalid LAMMPS restart file");
    }
    if bytes.len() < 2 * MAGIC.len() || &bytes[bytes.len() - MAGIC.len()..] != MAGIC {
        return Err(corrupt());
    }
    let mut r = In {
        b: &bytes[..bytes.len() - MAGIC.len()],
        at: MAGIC.len(),
    };
    let endian = r.i32()?;
    if endian == 0x1000 {
        bail!("Restart file byte ordering is swapped");
    }
    if endian != ENDIAN {
        bail!("Restart file byte ordering is not recognized");
    }
    let revision = r.i32()?;
    if revision != FORMAT_REVISION {
        bail!("Restart file format revision incompatible with current LAMMPS version");
    }
    let h = read_header(&mut r)?;
    lmp.console.println(&format!(
        "  restart file = {}, LAMMPS = {}",
        h.version, VERSION_STRING
    ));
    if h.version != VERSION_STRING {
        crate::warning!(
            lmp.console,
            "Restart file version does not match LAMMPS version"
        );
    }
    if h.atom_style != "sphere" {
        bail!(
            "read_restart of atom style {} is not supported by lmp-rs (only sphere)",
            h.atom_style
        );
    }
    if h.bonds {
        bail!("read_restart of a system with bonds is not supported by lmp-rs");
    }
    if h.triclinic {
        bail!("read_restart of a triclinic box is not yet implemented in lmp-rs");
    }
    if h.boxlo.len() != 3 || h.boxhi.len() != 3 || h.boundary.len() != 6 {
        return Err(corrupt());
    }
    check_header(&h, r.b.len())?;
    // units first: they reset timestep and skin, which the file then overrides
    let u = crate::units::Units::new(&h.units)?;
    lmp.units = u;
    lmp.update.dt = u.dt;
    lmp.update.dt_default = true;
    lmp.neighbor.skin = u.skin;
    if let Some(dt) = h.dt {
        lmp.update.dt = dt;
        lmp.update.dt_default = false;
    }
    lmp.update.ntimestep = h.ntimestep;
    lmp.update.atime = h.atime;
    lmp.update.atimestep = h.atimestep;
    lmp.newton_pair = h.newton_pair;
    let dynamic = match h.atom_args.first().map(|s| s.as_str()) {
        None | Some("0") => false,
        Some("1") => true,
        Some(x) => bail!("Illegal atom_style sphere command: {}", x),
    };
    lmp.atom.style = Some(AtomStyle::Sphere { dynamic });
    lmp.console
        .println("  restoring atom style sphere from restart");
    lmp.atom.ntypes = h.ntypes;
    lmp.atom.map_user = h.map_user;
    if let Some(f) = h.sortfreq {
        lmp.atom.sortfreq = f;
    }
    if let Some(b) = h.sortbin {
        lmp.atom.sortbin = b;
    }
    lmp.comm.mode_multi = h.comm_multi;
    lmp.comm.cutghostuser = h.comm_cutoff;
    lmp.comm.ghost_velocity = h.comm_vel;
    {
        let d = &mut lmp.domain;
        d.dimension = h.dimension;
        let mut b = [[Face::P; 2]; 3];
        for k in 0..3 {
            b[k] = [face_of(h.boundary[2 * k])?, face_of(h.boundary[2 * k + 1])?];
        }
        d.set_boundary(b);
        for k in 0..3 {
            d.boxlo[k] = h.boxlo[k];
            d.boxhi[k] = h.boxhi[k];
        }
        if h.boundmin.len() == 6 {
            for k in 0..3 {
                if b[k][0] == Face::M {
                    d.minlo[k] = h.boundmin[2 * k];
                }
                if b[k][1] == Face::M {
                    d.minhi[k] = h.boundmin[2 * k + 1];
                }
            }
        }
    }
    let t = lmp.domain.box_text();
    lmp.console.println(&format!("  orthogonal box = {}", t));
    lmp.domain.set_initial_box(false);
    lmp.domain.set_global_box();
    lmp.domain.box_exist = true;
    let grid = crate::output::runinfo::procgrid_line(lmp)?;
    lmp.console.println(&grid);
    // groups
    let ngroup = r.count()?;
    let mut names: Vec<Option<String>> = vec![None; lmp.groups.names.len()];
    let mut found = 0;
    let mut slot = 0;
    while found < ngroup {
        if slot >= names.len() {
            return Err(corrupt());
        }
        let n = r.count()?;
        if n > 0 {
            let s = r.take(n)?;
            let s = s.strip_suffix(&[0]).unwrap_or(s);
            names[slot] = Some(String::from_utf8_lossy(s).into_owned());
            found += 1;
        }
        slot += 1;
    }
    if names[0].as_deref() != Some("all") {
        return Err(corrupt());
    }
    lmp.groups.names = names;
    // per-type arrays
    loop {
        match r.i32()? {
            -1 => break,
            flag::MASS => bail!("Per-type masses are not supported by atom_style sphere"),
            _ => bail!("Invalid flag in type arrays section of restart file"),
        }
    }
    // force field
    loop {
        match r.i32()? {
            -1 => break,
            flag::PAIR => {
                let style = r.string()?;
                if style != "granular" {
                    bail!(
                        "read_restart of pair style {} is not yet implemented in lmp-rs (only granular)",
                        style
                    );
                }
                lmp.console
                    .println(&format!("  restoring pair style {} from restart", style));
                let nmodels = r.count()?;
                let models = (0..nmodels)
                    .map(|_| read_model(&mut r))
                    .collect::<Result<Vec<_>>>()?;
                crate::force::pair::pair_style(lmp, &["granular".to_string()])?;
                let n = lmp.atom.ntypes;
                let p = lmp.pair.as_mut().expect("just defined");
                // LAMMPS does not store the global cutoff; the restored style has 0, so
                // type pairs without their own cutoff get a zero cutoff (its init_one)
                p.global_cutoff = Some(0.0);
                for i in 1..=n {
                    for j in i..=n {
                        if r.i32()? != 0 {
                            let cut = r.f64()?;
                            if !cut.is_finite() {
                                bail!("Invalid pair cutoff {} in restart file", cut);
                            }
                            let m = r.i32()?;
                            let mut s = *models
                                .get(m.max(0) as usize)
                                .filter(|_| m >= 0)
                                .ok_or_else(corrupt)?;
                            s.cutoff = (cut > 0.0).then_some(cut);
                            s.derive(ContactKind::Pair).map_err(|e| err!("{}", e))?;
                            p.spec[i * (n + 1) + j] = Some(s);
                            p.set[i * (n + 1) + j] = true;
                        }
                    }
                }
            }
            flag::BOND..=43 => {
                bail!("read_restart of bonded interactions is not supported by lmp-rs")
            }
            _ => bail!("Invalid flag in force field section of restart file"),
        }
    }
    // fix information
    let nglobal = r.count()?;
    let mut global = vec![];
    for _ in 0..nglobal {
        let id = r.string()?;
        let style = r.string()?;
        let size = r.count()?;
        r.take(size)?;
        global.push(PendingFix {
            id,
            style,
            ..Default::default()
        });
    }
    let nperatom = r.count()?;
    let mut peratom = vec![];
    for _ in 0..nperatom {
        let id = r.string()?;
        let style = r.string()?;
        r.i32()?;
        peratom.push(PendingFix {
            id,
            style,
            ..Default::default()
        });
    }
    // file layout
    loop {
        match r.i32()? {
            -1 => break,
            flag::MULTIPROC => {
                if r.i32()? != 0 {
                    bail!("read_restart of per-processor restart files is not yet implemented in lmp-rs");
                }
            }
            flag::MPIIO => {
                bail!("Reading from MPI-IO filename when MPIIO package is not installed")
            }
            flag::PROCSPERFILE => {
                r.i32()?;
            }
            _ => bail!("Invalid flag in layout section of restart file"),
        }
    }
    // atoms: one chunk per processor that wrote the file
    for _ in 0..h.nprocs {
        if r.i32()? != flag::PERPROC {
            return Err(corrupt());
        }
        let n = r.count()?;
        let buf = (0..n).map(|_| r.f64()).collect::<Result<Vec<f64>>>()?;
        unpack_atoms(lmp, &buf, &mut peratom)?;
    }
    if r.at != r.b.len() {
        return Err(corrupt());
    }
    // LAMMPS prints the count it assigned, then checks it and the IDs
    lmp.console
        .println(&format!("  {} atoms", lmp.atom.nlocal()));
    let a = &mut lmp.atom;
    if a.nlocal() as i64 != h.natoms {
        bail!("Did not assign all restart atoms correctly");
    }
    crate::commands::read_data::tag_check(lmp)?;
    let a = &mut lmp.atom;
    a.natoms_total = a.nlocal() as u64;
    a.rebuild_map();
    if remap {
        let a = &mut lmp.atom;
        for i in 0..a.nlocal() {
            lmp.domain.remap(&mut a.x[i], &mut a.image[i]);
        }
    }
    // the pair history goes straight to the neighbor list's first build
    if let Some(k) = peratom.iter().position(|f| f.id == NEIGH_ID) {
        let hist = &peratom[k].peratom;
        let mut keyed = vec![];
        for i in 0..lmp.atom.nlocal() {
            let t = lmp.atom.tag[i];
            if let Some(v) = hist.get(&t) {
                keyed.push((t, v.clone()));
            }
        }
        lmp.neighbor.restart_history = keyed;
    }
    lmp.restart.global = global;
    lmp.restart.peratom = peratom;
    lmp.restart.report_due = !lmp.restart.global.is_empty() || !lmp.restart.peratom.is_empty();
    lmp.console.println(&format!(
        "  read_restart CPU = {:.3} seconds",
        t0.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// `file*`: the restart file with the largest timestep in place of `*`.
fn newest_match(pattern: &str) -> Result<String> {
    let path = std::path::Path::new(pattern);
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let k = name.find('*').expect("caller checked");
    let (pre, post) = (&name[..k], &name[k + 1..]);
    let mut best: Option<(i64, String)> = None;
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let f = e.file_name().to_string_lossy().into_owned();
            if f.len() > pre.len() + post.len() && f.starts_with(pre) && f.ends_with(post) {
                let mid = &f[pre.len()..f.len() - post.len()];
                if let Ok(n) = mid.parse::<i64>() {
                    if best.as_ref().map(|b| n > b.0).unwrap_or(true) {
                        best = Some((n, f));
                    }
                }
            }
        }
    }
    match best {
        Some((_, f)) => Ok(dir.join(f).to_string_lossy().into_owned()),
        None => bail!("Found no restart file matching pattern"),
    }
}

/// The per-atom records of one PERPROC chunk (LAMMPS `AtomVec::unpack_restart`; what follows
/// the sphere fields is each per-atom fix's data, in the order of the fix list).
fn unpack_atoms(lmp: &mut Lammps, buf: &[f64], peratom: &mut [PendingFix]) -> Result<()> {
    let mut m = 0;
    while m < buf.len() {
        let len = buf[m];
        // compared as doubles: a huge length must not overflow `m + len`
        if !(len >= SPHERE_RECORD as f64) || len > (buf.len() - m) as f64 || len.fract() != 0.0 {
            return Err(corrupt());
        }
        let rec = &buf[m..m + len as usize];
        m += len as usize;
        // a tagint (32 bits) in the ubuf, as LAMMPS's default build reads it
        let tag = unubuf(rec[4]) as i32 as i64;
        let itype = unubuf(rec[5]);
        if itype < 1 || itype as usize > lmp.atom.ntypes {
            bail!("Invalid atom type {} in restart file", itype);
        }
        if !owned(&lmp.domain, [rec[1], rec[2], rec[3]]) {
            continue;
        }
        let a = &mut lmp.atom;
        a.add(
            tag,
            itype as usize,
            [rec[1], rec[2], rec[3]],
            unpack_image(unubuf(rec[7])),
        );
        let i = a.nlocal() - 1;
        a.mask[i] = unubuf(rec[6]) as u32;
        a.v[i] = [rec[8], rec[9], rec[10]];
        a.radius[i] = rec[11];
        a.rmass[i] = rec[12];
        a.omega[i] = [rec[13], rec[14], rec[15]];
        let mut e = SPHERE_RECORD;
        for f in peratom.iter_mut() {
            let Some(&n) = rec.get(e) else {
                return Err(corrupt());
            };
            if !(n >= 1.0) || n > (rec.len() - e) as f64 || n.fract() != 0.0 {
                return Err(corrupt());
            }
            let vals = &rec[e + 1..e + n as usize];
            e += n as usize;
            f.peratom.insert(tag, vals.to_vec());
        }
    }
    Ok(())
}
