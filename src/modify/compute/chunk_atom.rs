//! `compute ID group chunk/atom STYLE args [keywords]`: assigns every atom a chunk ID
//! (1..Nchunk, 0 = in no chunk), as LAMMPS 22 Jul 2025's `ComputeChunkAtom`.
//!
//! Styles `bin/1d`, `bin/2d`, `bin/3d` (dim origin delta; origin `lower|center|upper|value`),
//! `bin/sphere`, `bin/cylinder`, `type`, and `c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`, `v_name`;
//! `molecule` is refused as LAMMPS refuses it for atom_style sphere (no molecule IDs).
//! Keywords `region`, `nchunk once|every`, `limit N [max|exact]`, `ids once|nfreq|every`,
//! `compress`, `discard yes|no|mixed`, `bound dim lo hi`, `pbc`, `units box|lattice`
//! (`units reduced` and so triclinic boxes are not yet implemented: LAMMPS maps the atoms
//! to lamda coordinates and back in place, which this read-only compute cannot mirror).
//!
//! Room: the per-step state (bins, nchunk, per-atom IDs, lock) lives in a `RefCell`, because
//! computes are shared read-only; `fix ave/chunk` drives [`ChunkAtom::setup_chunks`] and
//! [`ChunkAtom::compute_ichunk`] directly, like LAMMPS's fixes do.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::{atom_input_values, AtomInput, Base};
use crate::modify::Compute;
use crate::{args, bail, err};
use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Origin {
    Lower,
    Center,
    Upper,
    Coord,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Freq {
    Once,
    Nfreq,
    Every,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Discard {
    No,
    Mixed,
    Yes,
}

#[derive(Clone, Debug)]
enum Style {
    Bin1d,
    Bin2d,
    Bin3d,
    Sphere,
    Cylinder,
    Type,
    Input(AtomInput),
}

/// Per-run state (LAMMPS's `invoked_*`, bins, chunk arrays, lock).
struct State {
    nchunkflag: Freq,
    nchunk: usize,
    invoked_setup: i64,
    invoked_ichunk: i64,
    offset: [f64; 3],
    nlayers: [usize; 3],
    coord: Vec<[f64; 3]>,
    chunk_volume_scalar: f64,
    chunk_volume_vec: Option<Vec<f64>>,
    ichunk: Vec<i32>,
    exclude: Vec<bool>,
    /// Compressed IDs: original ID -> 1..Nchunk, in ascending original order.
    hash: BTreeMap<i32, i32>,
    chunk_id: Vec<i32>,
    /// Holder of the lock (fix ID) and its [start, stop] steps.
    lock: Option<(String, i64, i64)>,
    /// Persistent chunk IDs by atom tag (LAMMPS's internal fix STORE).
    store: Option<HashMap<i64, i32>>,
    /// Number of fixes that will lock this compute (LAMMPS `lockcount`).
    lockcount: usize,
    // sphere / cylinder radii in box units
    sorigin: [f64; 3],
    sradmin: f64,
    sradmax: f64,
    sinvrad: f64,
    corigin: [f64; 3],
    cradmin: f64,
    cradmax: f64,
    cinvrad: f64,
    ncplane: usize,
}

pub struct ChunkAtom {
    base: Base,
    style: Style,
    /// Number of coordinates per chunk in the fix ave/chunk output (LAMMPS `ncoord`).
    pub ncoord: usize,
    ndim: usize,
    dim: [usize; 3],
    originflag: [Origin; 3],
    origin: [f64; 3],
    delta: [f64; 3],
    invdelta: [f64; 3],
    minflag: [Origin; 3],
    maxflag: [Origin; 3],
    minvalue: [f64; 3],
    maxvalue: [f64; 3],
    // sphere / cylinder (user units, scaled)
    sorigin_user: [f64; 3],
    sradmin_user: f64,
    sradmax_user: f64,
    nsbin: usize,
    corigin_user: [f64; 3],
    cradmin_user: f64,
    cradmax_user: f64,
    ncbin: usize,
    cdim1: usize,
    cdim2: usize,
    region: Option<String>,
    nchunksetflag: bool,
    limit: usize,
    limit_exact: bool,
    limitfirst: bool,
    pub idsflag: Freq,
    pub compress: bool,
    discard: Discard,
    pbcflag: bool,
    binflag: bool,
    state: RefCell<State>,
}

fn parse_dim(w: &str) -> Result<usize> {
    Ok(match w {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => bail!("Illegal compute chunk/atom dimension {}", w),
    })
}

impl ChunkAtom {
    pub fn new(lmp: &Lammps, base: Base, a: &[String]) -> Result<ChunkAtom> {
        if a.is_empty() {
            bail!("Illegal compute chunk/atom command: missing argument(s)");
        }
        let mut c = ChunkAtom {
            base,
            style: Style::Type,
            ncoord: 0,
            ndim: 0,
            dim: [0; 3],
            originflag: [Origin::Lower; 3],
            origin: [0.0; 3],
            delta: [0.0; 3],
            invdelta: [0.0; 3],
            minflag: [Origin::Lower; 3],
            maxflag: [Origin::Upper; 3],
            minvalue: [0.0; 3],
            maxvalue: [0.0; 3],
            sorigin_user: [0.0; 3],
            sradmin_user: 0.0,
            sradmax_user: 0.0,
            nsbin: 0,
            corigin_user: [0.0; 3],
            cradmin_user: 0.0,
            cradmax_user: 0.0,
            ncbin: 0,
            cdim1: 0,
            cdim2: 0,
            region: None,
            nchunksetflag: false,
            limit: 0,
            limit_exact: false,
            limitfirst: false,
            idsflag: Freq::Every,
            compress: false,
            discard: Discard::Mixed,
            pbcflag: false,
            binflag: false,
            state: RefCell::new(State {
                nchunkflag: Freq::Every,
                nchunk: 0,
                invoked_setup: -1,
                invoked_ichunk: -1,
                offset: [0.0; 3],
                nlayers: [0; 3],
                coord: vec![],
                chunk_volume_scalar: 1.0,
                chunk_volume_vec: None,
                ichunk: vec![],
                exclude: vec![],
                hash: BTreeMap::new(),
                chunk_id: vec![],
                lock: None,
                store: None,
                lockcount: 0,
                sorigin: [0.0; 3],
                sradmin: 0.0,
                sradmax: 0.0,
                sinvrad: 0.0,
                corigin: [0.0; 3],
                cradmin: 0.0,
                cradmax: 0.0,
                cinvrad: 0.0,
                ncplane: 0,
            }),
        };
        let dimension = lmp.domain.dimension;
        let readdim = |c: &mut ChunkAtom, i: usize, m: usize| -> Result<()> {
            if a.len() < i + 3 {
                bail!("Illegal compute chunk/atom command: missing argument(s)");
            }
            c.dim[m] = parse_dim(&a[i])?;
            if c.dim[m] == 2 && dimension == 2 {
                bail!("Cannot use compute chunk/atom bin z for 2d model");
            }
            c.originflag[m] = match a[i + 1].as_str() {
                "lower" => Origin::Lower,
                "center" => Origin::Center,
                "upper" => Origin::Upper,
                w => {
                    c.origin[m] = args::numeric(w)?;
                    Origin::Coord
                }
            };
            c.delta[m] = args::numeric(&a[i + 2])?;
            Ok(())
        };
        let mut iarg;
        match a[0].as_str() {
            "bin/1d" => {
                c.style = Style::Bin1d;
                c.binflag = true;
                c.ncoord = 1;
                readdim(&mut c, 1, 0)?;
                iarg = 4;
            }
            "bin/2d" => {
                c.style = Style::Bin2d;
                c.binflag = true;
                c.ncoord = 2;
                readdim(&mut c, 1, 0)?;
                readdim(&mut c, 4, 1)?;
                iarg = 7;
            }
            "bin/3d" => {
                c.style = Style::Bin3d;
                c.binflag = true;
                c.ncoord = 3;
                readdim(&mut c, 1, 0)?;
                readdim(&mut c, 4, 1)?;
                readdim(&mut c, 7, 2)?;
                iarg = 10;
            }
            "bin/sphere" => {
                c.style = Style::Sphere;
                c.binflag = true;
                c.ncoord = 1;
                if a.len() < 7 {
                    bail!("Illegal compute chunk/atom command: missing argument(s)");
                }
                for k in 0..3 {
                    c.sorigin_user[k] = args::numeric(&a[1 + k])?;
                }
                c.sradmin_user = args::numeric(&a[4])?;
                c.sradmax_user = args::numeric(&a[5])?;
                let n = args::inumeric(&a[6])?;
                c.nsbin = if n < 1 { 0 } else { n as usize };
                iarg = 7;
            }
            "bin/cylinder" => {
                c.style = Style::Cylinder;
                c.binflag = true;
                c.ncoord = 2;
                readdim(&mut c, 1, 0)?;
                (c.cdim1, c.cdim2) = match c.dim[0] {
                    0 => (1, 2),
                    1 => (0, 2),
                    _ => (0, 1),
                };
                if a.len() < 9 {
                    bail!("Illegal compute chunk/atom command: missing argument(s)");
                }
                c.corigin_user[c.dim[0]] = 0.0;
                c.corigin_user[c.cdim1] = args::numeric(&a[4])?;
                c.corigin_user[c.cdim2] = args::numeric(&a[5])?;
                c.cradmin_user = args::numeric(&a[6])?;
                c.cradmax_user = args::numeric(&a[7])?;
                let n = args::inumeric(&a[8])?;
                c.ncbin = if n < 1 { 0 } else { n as usize };
                iarg = 9;
            }
            "type" => {
                c.style = Style::Type;
                iarg = 1;
            }
            "molecule" => {
                // atom_style sphere carries no molecule IDs
                bail!("Compute chunk/atom molecule for non-molecular system");
            }
            w => {
                let inp = crate::modify::compute::parse_atom_input(w);
                if matches!(inp, AtomInput::Attr(_)) {
                    bail!("Illegal compute chunk/atom command: unknown style {}", w);
                }
                c.style = Style::Input(inp);
                iarg = 1;
            }
        }

        let mut discardsetflag = false;
        let mut scale_lattice = true;
        while iarg < a.len() {
            let key = a[iarg].as_str();
            let arg1 = || -> Result<&String> {
                a.get(iarg + 1).ok_or_else(|| {
                    err!(
                        "Illegal compute chunk/atom {} command: missing argument(s)",
                        key
                    )
                })
            };
            match key {
                "region" => {
                    let r = arg1()?;
                    if lmp.find_region(r).is_none() {
                        bail!("Region {} for compute chunk/atom does not exist", r);
                    }
                    c.region = Some(r.clone());
                    iarg += 2;
                }
                "nchunk" => {
                    c.state.get_mut().nchunkflag = match arg1()?.as_str() {
                        "once" => Freq::Once,
                        "every" => Freq::Every,
                        w => bail!("Unknown compute chunk/atom nchunk argument {}", w),
                    };
                    c.nchunksetflag = true;
                    iarg += 2;
                }
                "limit" => {
                    let n = args::inumeric(arg1()?)?;
                    if n < 0 {
                        bail!("Illegal compute chunk/atom limit {}", n);
                    }
                    c.limit = n as usize;
                    if c.limit > 0 && !c.compress {
                        c.limitfirst = true;
                    }
                    iarg += 2;
                    if c.limit > 0 {
                        c.limit_exact = match a.get(iarg).map(|s| s.as_str()) {
                            Some("max") => false,
                            Some("exact") => true,
                            Some(w) => bail!("Unknown compute chunk/atom limit argument {}", w),
                            None => bail!(
                                "Illegal compute chunk/atom limit command: missing argument(s)"
                            ),
                        };
                        iarg += 1;
                    }
                }
                "ids" => {
                    c.idsflag = match arg1()?.as_str() {
                        "once" => Freq::Once,
                        "nfreq" => Freq::Nfreq,
                        "every" => Freq::Every,
                        w => bail!("Unknown compute chunk/atom ids argument {}", w),
                    };
                    iarg += 2;
                }
                "compress" => {
                    c.compress = args::logical(arg1()?)?;
                    iarg += 2;
                }
                "discard" => {
                    c.discard = match arg1()?.as_str() {
                        "mixed" => Discard::Mixed,
                        "no" => Discard::No,
                        "yes" => Discard::Yes,
                        w => bail!("Unknown compute chunk/atom discard argument {}", w),
                    };
                    discardsetflag = true;
                    iarg += 2;
                }
                "bound" => {
                    if iarg + 4 > a.len() {
                        bail!("Illegal compute chunk/atom bound command: missing argument(s)");
                    }
                    let d = parse_dim(&a[iarg + 1])?;
                    c.minflag[d] = Origin::Coord;
                    if a[iarg + 2] == "lower" {
                        c.minflag[d] = Origin::Lower;
                    } else {
                        c.minvalue[d] = args::numeric(&a[iarg + 2])?;
                    }
                    c.maxflag[d] = Origin::Coord;
                    if a[iarg + 3] == "upper" {
                        c.maxflag[d] = Origin::Upper;
                    } else {
                        c.maxvalue[d] = args::numeric(&a[iarg + 3])?;
                    }
                    iarg += 4;
                }
                "units" => {
                    scale_lattice = match arg1()?.as_str() {
                        "box" => false,
                        "lattice" => true,
                        "reduced" => bail!(
                            "compute chunk/atom units reduced is not yet implemented in lmp-rs"
                        ),
                        w => bail!("Unknown compute chunk/atom units argument {}", w),
                    };
                    iarg += 2;
                }
                "pbc" => {
                    c.pbcflag = args::logical(arg1()?)?;
                    iarg += 2;
                }
                w => bail!("Unknown compute chunk/atom keyword {}", w),
            }
        }

        // defaults that depend on the style
        if !c.nchunksetflag {
            let st = c.state.get_mut();
            if c.binflag {
                st.nchunkflag = Freq::Every;
            }
            if matches!(c.style, Style::Type) {
                st.nchunkflag = Freq::Once;
            }
            if c.compress {
                st.nchunkflag = Freq::Every;
            }
        }
        if !discardsetflag {
            c.discard = if c.binflag {
                Discard::Mixed
            } else {
                Discard::Yes
            };
        }

        if !c.binflag && c.discard == Discard::Mixed {
            bail!("Compute chunk/atom without bins cannot use discard mixed");
        }
        match c.style {
            Style::Bin1d if c.delta[0] <= 0.0 => {
                bail!("Illegal compute chunk/atom bin/1d command")
            }
            Style::Bin2d if c.delta[0] <= 0.0 || c.delta[1] <= 0.0 || c.dim[0] == c.dim[1] => {
                bail!("Illegal compute chunk/atom bin/2d command")
            }
            Style::Bin3d
                if c.delta[0] <= 0.0
                    || c.delta[1] <= 0.0
                    || c.delta[2] <= 0.0
                    || c.dim[0] == c.dim[1]
                    || c.dim[1] == c.dim[2]
                    || c.dim[0] == c.dim[2] =>
            {
                bail!("Illegal compute chunk/atom bin/3d command")
            }
            Style::Sphere => {
                if dimension == 2 && c.sorigin_user[2] != 0.0 {
                    bail!("Compute chunk/atom sphere z origin must be 0.0 for 2d");
                }
                if c.sradmin_user < 0.0 || c.sradmin_user >= c.sradmax_user || c.nsbin < 1 {
                    bail!("Illegal compute chunk/atom bin/sphere command");
                }
            }
            Style::Cylinder => {
                if c.delta[0] <= 0.0 {
                    bail!("Illegal compute chunk/atom bin/cylinder command");
                }
                if dimension == 2 && c.dim[0] != 2 {
                    bail!("Compute chunk/atom cylinder axis must be z for 2d");
                }
                if c.cradmin_user < 0.0 || c.cradmin_user >= c.cradmax_user || c.ncbin < 1 {
                    bail!("Illegal compute chunk/atom bin/cylinder command");
                }
            }
            _ => {}
        }
        if let Style::Input(inp) = &c.style {
            check_input(lmp, inp)?;
        }
        if c.binflag && lmp.domain.triclinic {
            bail!("Compute chunk/atom for triclinic boxes requires units reduced");
        }

        // scale lengths by the lattice spacings (LAMMPS indexes the bound values by the
        // bin number m here, while it reads them by dimension when binning)
        let sc = if scale_lattice {
            lmp.lattice.spacing
        } else {
            [1.0; 3]
        };
        if c.binflag {
            match c.style {
                Style::Bin1d | Style::Bin2d | Style::Bin3d | Style::Cylinder => {
                    c.ndim = match c.style {
                        Style::Bin2d => 2,
                        Style::Bin3d => 3,
                        _ => 1,
                    };
                    for m in 0..c.ndim {
                        let scale = sc[c.dim[m]];
                        c.delta[m] *= scale;
                        c.invdelta[m] = 1.0 / c.delta[m];
                        if c.originflag[m] == Origin::Coord {
                            c.origin[m] *= scale;
                        }
                        if c.minflag[m] == Origin::Coord {
                            c.minvalue[m] *= scale;
                        }
                        if c.maxflag[m] == Origin::Coord {
                            c.maxvalue[m] *= scale;
                        }
                    }
                }
                _ => {}
            }
            match c.style {
                Style::Sphere => {
                    for k in 0..3 {
                        c.sorigin_user[k] *= sc[k];
                    }
                    c.sradmin_user *= sc[0];
                    c.sradmax_user *= sc[0];
                }
                Style::Cylinder => {
                    let (d1, d2) = (c.cdim1, c.cdim2);
                    c.corigin_user[d1] *= sc[d1];
                    c.corigin_user[d2] *= sc[d2];
                    c.cradmin_user *= sc[d1];
                    c.cradmax_user *= sc[d1];
                }
                _ => {}
            }
        }
        Ok(c)
    }

    pub fn binflag(&self) -> bool {
        self.binflag
    }

    /// LAMMPS `init()`: the default nchunk of binning styles follows whether the box size can
    /// change during the run; `ids once` needs a fixed nchunk.
    pub fn init_chunks(&self, lmp: &Lammps) -> Result<()> {
        if let Some(r) = &self.region {
            if lmp.find_region(r).is_none() {
                bail!("Region {} for compute chunk/atom does not exist", r);
            }
        }
        if let Style::Input(inp) = &self.style {
            check_input(lmp, inp)?;
        }
        let mut st = self.state.borrow_mut();
        if self.binflag && !self.nchunksetflag && !self.compress {
            if !box_change_size(lmp) {
                if st.nchunkflag == Freq::Every && st.invoked_setup >= 0 {
                    st.invoked_setup = -1;
                }
                st.nchunkflag = Freq::Once;
            } else {
                st.nchunkflag = Freq::Every;
            }
        }
        if self.idsflag == Freq::Once && st.nchunkflag != Freq::Once {
            bail!("Compute chunk/atom ids once but nchunk is not once");
        }
        if (self.idsflag == Freq::Once || st.lockcount > 0) && st.store.is_none() {
            st.store = Some(HashMap::new());
        }
        if self.idsflag != Freq::Once && st.lockcount == 0 {
            st.store = None;
        }
        Ok(())
    }

    /// LAMMPS `setup()`: chunks fixed once are set up when the run starts.
    pub fn setup_run(&self, lmp: &Lammps) -> Result<()> {
        if self.state.borrow().nchunkflag == Freq::Once {
            self.setup_chunks(lmp)?;
        }
        if self.idsflag == Freq::Once {
            self.compute_ichunk(lmp)?;
        } else {
            self.state.borrow_mut().invoked_ichunk = -1;
        }
        Ok(())
    }

    pub fn nchunk(&self) -> usize {
        self.state.borrow().nchunk
    }
    /// Bin centres (ncoord values per chunk).
    pub fn coord(&self, m: usize) -> [f64; 3] {
        self.state
            .borrow()
            .coord
            .get(m)
            .copied()
            .unwrap_or([0.0; 3])
    }
    /// Original (uncompressed) ID of compressed chunk m (0-based).
    pub fn chunk_id(&self, m: usize) -> i32 {
        self.state.borrow().chunk_id.get(m).copied().unwrap_or(0)
    }
    /// The chunk volumes: (scalar, per-chunk vector if the chunks differ).
    pub fn volumes(&self) -> (f64, Option<Vec<f64>>) {
        let st = self.state.borrow();
        (st.chunk_volume_scalar, st.chunk_volume_vec.clone())
    }
    /// Per-atom chunk IDs of the last `compute_ichunk`, local order.
    pub fn ichunk(&self) -> Vec<i32> {
        self.state.borrow().ichunk.clone()
    }
    pub fn add_lock_user(&self) {
        self.state.borrow_mut().lockcount += 1;
    }
    pub fn remove_lock_user(&self) {
        let mut st = self.state.borrow_mut();
        st.lockcount = st.lockcount.saturating_sub(1);
    }

    /// LAMMPS `lock()`: keep nchunk fixed from `start` to `stop` (-1: forever).
    pub fn lock(&self, fix: &str, start: i64, stop: i64) -> Result<()> {
        let mut st = self.state.borrow_mut();
        match &st.lock {
            None => {
                st.lock = Some((fix.to_string(), start, stop));
            }
            Some((_, s, e)) => {
                if start != *s || stop != *e {
                    bail!("Two fix commands using same compute chunk/atom command in incompatible ways");
                }
                st.lock = Some((fix.to_string(), start, stop));
            }
        }
        Ok(())
    }

    pub fn unlock(&self, fix: &str) {
        let mut st = self.state.borrow_mut();
        if st.lock.as_ref().map(|l| l.0 == fix).unwrap_or(false) {
            st.lock = None;
        }
    }

    /// LAMMPS `setup_chunks()`: (re)build the chunks; returns nchunk.
    pub fn setup_chunks(&self, lmp: &Lammps) -> Result<usize> {
        let ts = lmp.update.ntimestep;
        {
            let st = self.state.borrow();
            if st.invoked_setup == ts {
                return Ok(st.nchunk);
            }
            if st.lock.is_some() || (st.nchunkflag == Freq::Once && st.invoked_setup >= 0) {
                return Ok(st.nchunk);
            }
        }
        self.state.borrow_mut().invoked_setup = ts;
        if self.binflag {
            let n = match self.style {
                Style::Sphere => self.setup_sphere_bins(lmp)?,
                Style::Cylinder => self.setup_cylinder_bins(lmp)?,
                _ => self.setup_xyz_bins(lmp)?,
            };
            self.state.borrow_mut().nchunk = n;
            self.bin_volumes(lmp);
        } else {
            let d = &lmp.domain;
            let mut v = d.prd[0] * d.prd[1];
            if d.dimension == 3 {
                v *= d.prd[2];
            }
            self.state.borrow_mut().chunk_volume_scalar = v;
        }
        self.assign_chunk_ids(lmp)?;

        let mut st = self.state.borrow_mut();
        if matches!(self.style, Style::Type) {
            st.nchunk = lmp.atom.ntypes;
        } else if !self.binflag {
            let mut hi: i32 = -1;
            for i in 0..st.ichunk.len() {
                if !st.exclude[i] && st.ichunk[i] > hi {
                    hi = st.ichunk[i];
                }
            }
            st.nchunk = if hi <= 0 { 1 } else { hi as usize };
        }
        if self.limit > 0 && !self.binflag {
            if !self.compress {
                if self.limit_exact {
                    st.nchunk = self.limit;
                } else {
                    st.nchunk = st.nchunk.min(self.limit);
                }
            } else if self.limitfirst {
                st.nchunk = st.nchunk.min(self.limit);
            }
        }
        if self.compress {
            // populated IDs in ascending order become 1..N
            let mut hash = BTreeMap::new();
            for i in 0..st.ichunk.len() {
                if !st.exclude[i] {
                    hash.insert(st.ichunk[i], 0);
                }
            }
            let mut ids = vec![];
            for (k, (key, v)) in hash.iter_mut().enumerate() {
                ids.push(*key);
                *v = k as i32 + 1;
            }
            st.nchunk = hash.len();
            st.hash = hash;
            st.chunk_id = ids;
        }
        if self.limit > 0 && !self.binflag && self.compress {
            if self.limit_exact {
                st.nchunk = self.limit;
            } else {
                st.nchunk = st.nchunk.min(self.limit);
            }
        }
        Ok(st.nchunk)
    }

    /// LAMMPS `compute_ichunk()`: the per-atom chunk IDs of this step.
    pub fn compute_ichunk(&self, lmp: &Lammps) -> Result<()> {
        let ts = lmp.update.ntimestep;
        let a = &lmp.atom;
        let n = a.nlocal();
        {
            let mut st = self.state.borrow_mut();
            if st.invoked_ichunk == ts && st.ichunk.len() == n {
                return Ok(());
            }
            let mut restore = self.idsflag == Freq::Once && st.invoked_ichunk >= 0;
            if self.idsflag == Freq::Nfreq {
                if let Some((_, start, _)) = &st.lock {
                    if ts > *start {
                        restore = true;
                    }
                }
            }
            if restore {
                st.invoked_ichunk = ts;
                let store = st.store.clone().unwrap_or_default();
                st.ichunk = (0..n)
                    .map(|i| store.get(&a.tag[i]).copied().unwrap_or(0))
                    .collect();
                return Ok(());
            }
        }
        let need_assign = {
            let st = self.state.borrow();
            ts > st.invoked_setup || st.invoked_ichunk < 0 || st.ichunk.len() != n
        };
        if need_assign {
            self.assign_chunk_ids(lmp)?;
        }
        let mut st = self.state.borrow_mut();
        st.invoked_ichunk = ts;
        let nchunk = st.nchunk as i32;
        let st = &mut *st;
        if self.compress {
            for i in 0..n {
                if st.exclude[i] {
                    continue;
                }
                match st.hash.get(&st.ichunk[i]) {
                    Some(&k) => st.ichunk[i] = k,
                    None => {
                        if !self.binflag && self.discard == Discard::No {
                            st.ichunk[i] = nchunk;
                        } else {
                            st.exclude[i] = true;
                        }
                    }
                }
            }
        } else if self.discard == Discard::No {
            for i in 0..n {
                if !st.exclude[i] && (st.ichunk[i] < 1 || st.ichunk[i] > nchunk) {
                    st.ichunk[i] = nchunk;
                }
            }
        } else {
            for i in 0..n {
                if !st.exclude[i] && (st.ichunk[i] < 1 || st.ichunk[i] > nchunk) {
                    st.exclude[i] = true;
                }
            }
        }
        for i in 0..n {
            if st.exclude[i] {
                st.ichunk[i] = 0;
            }
        }
        let keep = self.idsflag == Freq::Once || (self.idsflag == Freq::Nfreq && st.lock.is_some());
        if keep {
            let mut store = HashMap::new();
            for i in 0..n {
                store.insert(a.tag[i], st.ichunk[i]);
            }
            st.store = Some(store);
        }
        Ok(())
    }

    /// LAMMPS `assign_chunk_ids()`: exclude atoms outside the group/region, then the
    /// style's raw chunk ID (the binning styles apply their discard rule here).
    fn assign_chunk_ids(&self, lmp: &Lammps) -> Result<()> {
        let a = &lmp.atom;
        let n = a.nlocal();
        let region = match &self.region {
            Some(r) => Some(
                crate::env::region_now(lmp, r)?
                    .ok_or_else(|| err!("Region {} for compute chunk/atom does not exist", r))?,
            ),
            None => None,
        };
        let input = match &self.style {
            Style::Input(inp) => Some(atom_input_values(lmp, inp)?),
            _ => None,
        };
        let mut st = self.state.borrow_mut();
        let st = &mut *st;
        st.ichunk = vec![0; n];
        st.exclude = (0..n)
            .map(|i| {
                !(a.mask[i] & self.base.groupbit != 0
                    && region.as_ref().map(|r| r.contains(&a.x[i])).unwrap_or(true))
            })
            .collect();
        match &self.style {
            Style::Bin1d | Style::Bin2d | Style::Bin3d => self.atom2bin(lmp, st),
            Style::Sphere => self.atom2binsphere(lmp, st),
            Style::Cylinder => self.atom2bincylinder(lmp, st),
            Style::Type => {
                for i in 0..n {
                    if !st.exclude[i] {
                        st.ichunk[i] = a.type_[i] as i32;
                    }
                }
            }
            Style::Input(_) => {
                let v = input.unwrap_or_default();
                for i in 0..n {
                    if !st.exclude[i] {
                        // C's static_cast<int>: truncation toward zero
                        st.ichunk[i] = v.get(i).copied().unwrap_or(0.0) as i32;
                    }
                }
            }
        }
        Ok(())
    }

    fn setup_xyz_bins(&self, lmp: &Lammps) -> Result<usize> {
        let d = &lmp.domain;
        let mut binlo = d.boxlo;
        let mut binhi = d.boxhi;
        for k in 0..3 {
            if self.minflag[k] == Origin::Coord {
                binlo[k] = self.minvalue[k];
            }
            if self.maxflag[k] == Origin::Coord {
                binhi[k] = self.maxvalue[k];
            }
        }
        let mut st = self.state.borrow_mut();
        let mut nbins = 1usize;
        let mut origin = self.origin;
        for m in 0..self.ndim {
            let idim = self.dim[m];
            match self.originflag[m] {
                Origin::Lower => origin[m] = binlo[idim],
                Origin::Upper => origin[m] = binhi[idim],
                Origin::Center => origin[m] = 0.5 * (binlo[idim] + binhi[idim]),
                Origin::Coord => {}
            }
            let (delta, invdelta) = (self.delta[m], self.invdelta[m]);
            let lo;
            let hi;
            if origin[m] < binlo[idim] {
                let n = ((binlo[idim] - origin[m]) * invdelta).cast_int();
                lo = origin[m] + n as f64 * delta;
            } else {
                let n = ((origin[m] - binlo[idim]) * invdelta).cast_int();
                let mut l = origin[m] - n as f64 * delta;
                if l > binlo[idim] {
                    l -= delta;
                }
                lo = l;
            }
            if origin[m] < binhi[idim] {
                let n = ((binhi[idim] - origin[m]) * invdelta).cast_int();
                let mut h = origin[m] + n as f64 * delta;
                if h < binhi[idim] {
                    h += delta;
                }
                hi = h;
            } else {
                let n = ((origin[m] - binhi[idim]) * invdelta).cast_int();
                hi = origin[m] - n as f64 * delta;
            }
            if lo > hi {
                bail!("Invalid bin bounds in compute chunk/atom");
            }
            st.offset[m] = lo;
            let nl = ((hi - lo) * invdelta + 0.5).cast_int();
            if nl < 0 {
                // LAMMPS's int overflows here; it would allocate a negative count
                bail!("Invalid bin bounds in compute chunk/atom");
            }
            st.nlayers[m] = nl as usize;
            nbins *= st.nlayers[m];
        }
        let mut coord = Vec::with_capacity(nbins);
        let (off, nl, dl) = (st.offset, st.nlayers, self.delta);
        match self.ndim {
            1 => {
                for i in 0..nl[0] {
                    coord.push([off[0] + (i as f64 + 0.5) * dl[0], 0.0, 0.0]);
                }
            }
            2 => {
                for i in 0..nl[0] {
                    let c1 = off[0] + (i as f64 + 0.5) * dl[0];
                    for j in 0..nl[1] {
                        coord.push([c1, off[1] + (j as f64 + 0.5) * dl[1], 0.0]);
                    }
                }
            }
            _ => {
                for i in 0..nl[0] {
                    let c1 = off[0] + (i as f64 + 0.5) * dl[0];
                    for j in 0..nl[1] {
                        let c2 = off[1] + (j as f64 + 0.5) * dl[1];
                        for k in 0..nl[2] {
                            coord.push([c1, c2, off[2] + (k as f64 + 0.5) * dl[2]]);
                        }
                    }
                }
            }
        }
        st.coord = coord;
        Ok(nbins)
    }

    fn setup_sphere_bins(&self, lmp: &Lammps) -> Result<usize> {
        let d = &lmp.domain;
        let mut st = self.state.borrow_mut();
        st.sorigin = self.sorigin_user;
        st.sradmin = self.sradmin_user;
        st.sradmax = self.sradmax_user;
        if self.pbcflag {
            let half = [0.5 * d.prd[0], 0.5 * d.prd[1], 0.5 * d.prd[2]];
            let mut flag = false;
            for k in 0..d.dimension.min(3) {
                if d.periodic[k] && st.sradmax > half[k] {
                    flag = true;
                }
            }
            if flag {
                bail!("Compute chunk/atom bin/sphere radius is too large for periodic box");
            }
        }
        let nsbin = self.nsbin;
        st.sinvrad = nsbin as f64 / (st.sradmax - st.sradmin);
        let (rmin, rmax) = (st.sradmin, st.sradmax);
        st.coord = (0..nsbin)
            .map(|i| {
                let rlo = rmin + i as f64 * (rmax - rmin) / nsbin as f64;
                let mut rhi = rmin + (i + 1) as f64 * (rmax - rmin) / nsbin as f64;
                if i == nsbin - 1 {
                    rhi = rmax;
                }
                [0.5 * (rlo + rhi), 0.0, 0.0]
            })
            .collect();
        Ok(nsbin)
    }

    fn setup_cylinder_bins(&self, lmp: &Lammps) -> Result<usize> {
        let ncplane = self.setup_xyz_bins(lmp)?;
        let d = &lmp.domain;
        let mut st = self.state.borrow_mut();
        st.ncplane = ncplane;
        let (d1, d2) = (self.cdim1, self.cdim2);
        st.corigin[d1] = self.corigin_user[d1];
        st.corigin[d2] = self.corigin_user[d2];
        st.cradmin = self.cradmin_user;
        st.cradmax = self.cradmax_user;
        if self.pbcflag {
            // LAMMPS compares the sphere radius here (sradmax), which is 0 for cylinders
            let half = [0.5 * d.prd[0], 0.5 * d.prd[1], 0.5 * d.prd[2]];
            let sradmax = st.sradmax;
            if (d.periodic[d1] && sradmax > half[d1]) || (d.periodic[d2] && sradmax > half[d2]) {
                bail!("Compute chunk/atom bin/cylinder radius is too large for periodic box");
            }
        }
        let ncbin = self.ncbin;
        st.cinvrad = ncbin as f64 / (st.cradmax - st.cradmin);
        let (rmin, rmax) = (st.cradmin, st.cradmax);
        let axis: Vec<f64> = st.coord.iter().map(|c| c[0]).collect();
        let mut coord = Vec::with_capacity(ncbin * ncplane);
        for i in 0..ncbin {
            let rlo = rmin + i as f64 * (rmax - rmin) / ncbin as f64;
            let mut rhi = rmin + (i + 1) as f64 * (rmax - rmin) / ncbin as f64;
            if i == ncbin - 1 {
                rhi = rmax;
            }
            let rc = 0.5 * (rlo + rhi);
            for &ax in axis.iter().take(ncplane) {
                coord.push([rc, ax, 0.0]);
            }
        }
        st.coord = coord;
        Ok(ncbin * ncplane)
    }

    fn bin_volumes(&self, lmp: &Lammps) {
        let d = &lmp.domain;
        let mut st = self.state.borrow_mut();
        match self.style {
            Style::Bin1d | Style::Bin2d | Style::Bin3d => {
                let mut v = if d.dimension == 3 {
                    d.prd[0] * d.prd[1] * d.prd[2]
                } else {
                    d.prd[0] * d.prd[1]
                };
                for m in 0..self.ndim {
                    v *= self.delta[m] / d.prd[self.dim[m]];
                }
                st.chunk_volume_scalar = v;
            }
            Style::Sphere => {
                let nchunk = st.nchunk;
                let (rmin, rmax) = (st.sradmin, st.sradmax);
                let nsbin = self.nsbin as f64;
                let vols = (0..nchunk)
                    .map(|i| {
                        let rlo = rmin + i as f64 * (rmax - rmin) / nsbin;
                        let mut rhi = rmin + (i + 1) as f64 * (rmax - rmin) / nsbin;
                        if i == nchunk - 1 {
                            rhi = rmax;
                        }
                        let vollo = 4.0 / 3.0 * std::f64::consts::PI * rlo * rlo * rlo;
                        let volhi = 4.0 / 3.0 * std::f64::consts::PI * rhi * rhi * rhi;
                        volhi - vollo
                    })
                    .collect();
                st.chunk_volume_vec = Some(vols);
            }
            Style::Cylinder => {
                let nchunk = st.nchunk;
                let slabthick = d.prd[self.dim[0]] * self.delta[0] / d.prd[self.dim[0]];
                let (rmin, rmax) = (st.cradmin, st.cradmax);
                let ncbin = self.ncbin;
                let ncplane = st.ncplane.max(1);
                let vols = (0..nchunk)
                    .map(|i| {
                        let ir = i / ncplane;
                        let rlo = rmin + ir as f64 * (rmax - rmin) / ncbin as f64;
                        let mut rhi = rmin + (ir + 1) as f64 * (rmax - rmin) / ncbin as f64;
                        if ir == ncbin - 1 {
                            rhi = rmax;
                        }
                        let arealo = std::f64::consts::PI * rlo * rlo;
                        let areahi = std::f64::consts::PI * rhi * rhi;
                        (areahi - arealo) * slabthick
                    })
                    .collect();
                st.chunk_volume_vec = Some(vols);
            }
            _ => {}
        }
    }

    /// One coordinate's bin index with LAMMPS's remap, truncation and discard rule;
    /// None = the atom is discarded.
    fn bin_index(&self, lmp: &Lammps, st: &State, m: usize, x: f64) -> Option<i32> {
        let d = &lmp.domain;
        let idim = self.dim[m];
        let mut xr = x;
        if d.periodic[idim] {
            if xr < d.boxlo[idim] {
                xr += d.prd[idim];
            }
            if xr >= d.boxhi[idim] {
                xr -= d.prd[idim];
            }
        }
        let top = st.nlayers[m] as i32 - 1;
        let mut ibin = ((xr - st.offset[m]) * self.invdelta[m]) as i32;
        if xr < st.offset[m] {
            ibin -= 1;
        }
        match self.discard {
            Discard::Mixed => {
                if self.minflag[idim] == Origin::Lower {
                    ibin = ibin.max(0);
                } else if ibin < 0 {
                    return None;
                }
                if self.maxflag[idim] == Origin::Upper {
                    ibin = ibin.min(top);
                } else if ibin > top {
                    return None;
                }
            }
            Discard::No => {
                ibin = ibin.max(0).min(top);
            }
            Discard::Yes => {
                if ibin < 0 || ibin > top {
                    return None;
                }
            }
        }
        Some(ibin)
    }

    fn atom2bin(&self, lmp: &Lammps, st: &mut State) {
        let a = &lmp.atom;
        let nl = st.nlayers;
        for i in 0..a.nlocal() {
            if st.exclude[i] {
                continue;
            }
            let mut b = [0i32; 3];
            let mut ok = true;
            for m in 0..self.ndim {
                match self.bin_index(lmp, st, m, a.x[i][self.dim[m]]) {
                    Some(k) => b[m] = k,
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            if !ok {
                st.exclude[i] = true;
                continue;
            }
            let ibin = match self.ndim {
                1 => b[0],
                2 => b[0] * nl[1] as i32 + b[1],
                _ => b[0] * nl[1] as i32 * nl[2] as i32 + b[1] * nl[2] as i32 + b[2],
            };
            st.ichunk[i] = ibin + 1;
        }
    }

    fn atom2binsphere(&self, lmp: &Lammps, st: &mut State) {
        let a = &lmp.atom;
        let d = &lmp.domain;
        let half = [0.5 * d.prd[0], 0.5 * d.prd[1], 0.5 * d.prd[2]];
        let nchunk = st.nchunk as i32;
        for i in 0..a.nlocal() {
            if st.exclude[i] {
                continue;
            }
            let mut xr = a.x[i];
            for k in 0..3 {
                if d.periodic[k] {
                    while xr[k] < d.boxlo[k] {
                        xr[k] += d.prd[k];
                    }
                    while xr[k] >= d.boxhi[k] {
                        xr[k] -= d.prd[k];
                    }
                }
            }
            let mut dx = [
                xr[0] - st.sorigin[0],
                xr[1] - st.sorigin[1],
                xr[2] - st.sorigin[2],
            ];
            if self.pbcflag {
                for k in 0..3 {
                    if d.periodic[k] {
                        while dx[k].abs() > half[k] {
                            if dx[k] < 0.0 {
                                dx[k] += d.prd[k];
                            } else {
                                dx[k] -= d.prd[k];
                            }
                        }
                    }
                }
            }
            let r = (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]).sqrt();
            let mut ibin = ((r - st.sradmin) * st.sinvrad) as i32;
            if r < st.sradmin {
                ibin -= 1;
            }
            if self.discard == Discard::Mixed || self.discard == Discard::No {
                ibin = ibin.max(0).min(nchunk - 1);
            } else if ibin < 0 || ibin >= nchunk {
                st.exclude[i] = true;
                continue;
            }
            st.ichunk[i] = ibin + 1;
        }
    }

    fn atom2bincylinder(&self, lmp: &Lammps, st: &mut State) {
        // axis bins first (bin/1d along the axis)
        self.atom2bin(lmp, st);
        let a = &lmp.atom;
        let d = &lmp.domain;
        let (c1, c2) = (self.cdim1, self.cdim2);
        let half = [0.5 * d.prd[0], 0.5 * d.prd[1], 0.5 * d.prd[2]];
        let ncbin = self.ncbin as i32;
        for i in 0..a.nlocal() {
            if st.exclude[i] {
                continue;
            }
            let kbin = st.ichunk[i] - 1;
            let mut r1 = a.x[i][c1];
            if d.periodic[c1] {
                if r1 < d.boxlo[c1] {
                    r1 += d.prd[c1];
                }
                if r1 >= d.boxhi[c1] {
                    r1 -= d.prd[c1];
                }
            }
            let mut r2 = a.x[i][c2];
            if d.periodic[c2] {
                if r2 < d.boxlo[c2] {
                    r2 += d.prd[c2];
                }
                if r2 >= d.boxhi[c2] {
                    r2 -= d.prd[c2];
                }
            }
            let mut d1 = r1 - st.corigin[c1];
            let mut d2 = r2 - st.corigin[c2];
            if self.pbcflag {
                if d.periodic[c1] && d1.abs() > half[c1] {
                    if d1 < 0.0 {
                        d1 += d.prd[c1];
                    } else {
                        d1 -= d.prd[c1];
                    }
                }
                if d.periodic[c2] && d2.abs() > half[c2] {
                    if d2 < 0.0 {
                        d2 += d.prd[c2];
                    } else {
                        d2 -= d.prd[c2];
                    }
                }
            }
            let r = (d1 * d1 + d2 * d2).sqrt();
            let mut rbin = ((r - st.cradmin) * st.cinvrad) as i32;
            if r < st.cradmin {
                rbin -= 1;
            }
            if self.discard == Discard::Mixed || self.discard == Discard::No {
                rbin = rbin.max(0).min(ncbin - 1);
            } else if rbin < 0 || rbin >= ncbin {
                st.exclude[i] = true;
                continue;
            }
            st.ichunk[i] = rbin * st.ncplane as i32 + kbin + 1;
        }
    }
}

/// Whether the box size may change during the run (LAMMPS `domain->box_change_size`):
/// shrink-wrapped boundaries or a fix deform.
fn box_change_size(lmp: &Lammps) -> bool {
    lmp.domain.shrinkwrap_any()
        || lmp.modify.fixes.iter().any(|f| {
            f.try_borrow()
                .map(|b| b.base().style == "deform")
                .unwrap_or(true)
        })
}

/// The checks of a `c_ID` / `f_ID` / `v_name` chunk style.
fn check_input(lmp: &Lammps, inp: &AtomInput) -> Result<()> {
    match inp {
        AtomInput::Compute(id, col) => {
            let Some(k) = lmp.modify.find_compute(id) else {
                bail!("Compute ID {} for compute chunk/atom does not exist", id);
            };
            let c = &lmp.modify.computes[k];
            let chunk = c.as_any().map(|x| x.is::<ChunkAtom>()).unwrap_or(false);
            if !chunk && c.peratom(lmp, None).is_none() {
                bail!(
                    "Compute chunk/atom compute {} does not calculate per-atom values",
                    id
                );
            }
            let cols = if chunk { 0 } else { c.peratom_cols() };
            match col {
                None if cols != 0 => bail!(
                    "Compute chunk/atom compute {} does not calculate a per-atom vector",
                    id
                ),
                Some(_) if cols == 0 => bail!(
                    "Compute chunk/atom compute {} does not calculate a per-atom array",
                    id
                ),
                Some(j) if *j > cols => {
                    bail!(
                        "Compute chunk/atom compute {} array is accessed out-of-range",
                        id
                    )
                }
                _ => {}
            }
        }
        AtomInput::Fix(id, _) => {
            let Some(k) = lmp.modify.find_fix(id) else {
                bail!("Fix ID {} for compute chunk/atom does not exist", id);
            };
            let f = lmp.modify.fixes[k].clone();
            let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
            if b.peratom(lmp, None).is_none() {
                bail!(
                    "Compute chunk/atom fix {} does not calculate per-atom values",
                    id
                );
            }
        }
        AtomInput::Var(name) => match crate::modify::fix::var_kind(lmp, name) {
            None => bail!(
                "Variable name {} for compute chunk/atom does not exist",
                name
            ),
            Some(crate::modify::fix::VarKind::Atom) => {}
            Some(_) => bail!(
                "Compute chunk/atom variable {} is not atom-style variable",
                name
            ),
        },
        AtomInput::Attr(w) => bail!("Illegal compute chunk/atom command: unknown style {}", w),
    }
    Ok(())
}

impl Compute for ChunkAtom {
    fn base(&self) -> &Base {
        &self.base
    }
    /// Number of chunks (LAMMPS evaluates the per-atom IDs first).
    fn scalar(&self, lmp: &Lammps) -> Option<Result<f64>> {
        Some(
            self.peratom(lmp, None)
                .unwrap_or_else(|| Ok(vec![]))
                .map(|_| self.nchunk() as f64),
        )
    }
    fn peratom(&self, lmp: &Lammps, col: Option<usize>) -> Option<Result<Vec<f64>>> {
        if col.is_some() {
            return Some(Err(err!(
                "Compute chunk/atom {} does not calculate a per-atom array",
                self.base.id
            )));
        }
        let r = (|| -> Result<Vec<f64>> {
            self.setup_chunks(lmp)?;
            self.compute_ichunk(lmp)?;
            Ok(self
                .state
                .borrow()
                .ichunk
                .iter()
                .map(|&c| c as f64)
                .collect())
        })();
        Some(r)
    }
    fn init(&self, lmp: &Lammps) -> Result<()> {
        self.init_chunks(lmp)
    }
    fn setup(&self, lmp: &Lammps) -> Result<()> {
        self.setup_run(lmp)
    }
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}

/// C's `static_cast<int>` of a double as x86 does it: out of range (or NaN) gives INT_MIN,
/// so huge bin counts fail LAMMPS's bound checks instead of saturating to 2^31-1.
trait CastInt {
    fn cast_int(self) -> i32;
}

impl CastInt for f64 {
    fn cast_int(self) -> i32 {
        if self > -2147483649.0 && self < 2147483648.0 {
            self as i32
        } else {
            i32::MIN
        }
    }
}
