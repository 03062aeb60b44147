//! `fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID value ... [keywords]`: per-chunk
//! averages over the chunks of a `compute chunk/atom` (LAMMPS 22 Jul 2025 `FixAveChunk`).
//!
//! Values `vx vy vz fx fy fz density/number density/mass mass temp c_ID c_ID[i] f_ID f_ID[i]
//! v_name`; keywords `norm all|sample|none`, `ave one|running|window M`, `bias`, `adof`,
//! `cdof`, `file`, `overwrite`, `format`, `title1/2/3` (LAMMPS has no `start` here). The
//! file format is formats.md §6; the global array `f_ID[i][j]` has the columns chunk
//! (OrigID with compress), Coord1..ncoord, Ncount, then one per value.
use crate::arginfo::Kind;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::compute::chunk_atom::ChunkAtom;
use crate::modify::compute::{atom_input_values, AtomInput};
use crate::modify::fix::ave_common::{
    self, Ave, AveArg, Averager, OutputArgs, OutputFile, Schedule,
};
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Compute, Fix, FixBase, END_OF_STEP};
use crate::{args, bail, err};
use std::rc::Rc;

const STYLE: &str = "fix ave/chunk";

#[derive(Clone, Copy, PartialEq, Debug)]
enum Which {
    V(usize),
    F(usize),
    DensityNumber,
    DensityMass,
    Mass,
    Temperature,
    Compute,
    Fix,
    Variable,
}

#[derive(Clone, Debug)]
struct Value {
    which: Which,
    id: String,
    /// 1-based column of a per-atom array, 0 = the per-atom vector.
    argindex: usize,
}

#[derive(Clone, Copy, PartialEq)]
enum Norm {
    All,
    Sample,
}

pub struct AveChunk {
    base: FixBase,
    sched: Schedule,
    idchunk: String,
    values: Vec<Value>,
    normflag: Norm,
    /// `norm none`: no division by the atom count (LAMMPS `scaleflag = NOSCALE`).
    noscale: bool,
    adof: f64,
    cdof: f64,
    out: OutputFile,
    format: String,
    densityflag: bool,
    colextra: usize,
    /// The chunk compute as found at definition/init, kept to release its lock on unfix.
    cchunk: Option<Rc<dyn Compute>>,
    lockforever: bool,
    // averaging state
    avg: Averager,
    nchunk: usize,
    maxchunk: usize,
    count_one: Vec<f64>,
    count_many: Vec<f64>,
    count_sum: Vec<f64>,
    count_total: Vec<f64>,
    count_list: Vec<Vec<f64>>,
    values_one: Vec<Vec<f64>>,
    values_many: Vec<Vec<f64>>,
    values_sum: Vec<Vec<f64>>,
    values_total: Vec<Vec<f64>>,
    values_list: Vec<Vec<Vec<f64>>>,
}

/// `si`, `cgs`, `lj`: mass/volume to density is the identity (LAMMPS `force->mv2d`).
fn mv2d(_lmp: &Lammps) -> f64 {
    1.0
}

fn parse_value(w: &str) -> Result<Option<Value>> {
    let simple = |which| {
        Ok(Some(Value {
            which,
            id: String::new(),
            argindex: 0,
        }))
    };
    match w {
        "vx" => return simple(Which::V(0)),
        "vy" => return simple(Which::V(1)),
        "vz" => return simple(Which::V(2)),
        "fx" => return simple(Which::F(0)),
        "fy" => return simple(Which::F(1)),
        "fz" => return simple(Which::F(2)),
        "density/number" => return simple(Which::DensityNumber),
        "density/mass" => return simple(Which::DensityMass),
        "mass" => return simple(Which::Mass),
        "temp" => return simple(Which::Temperature),
        _ => {}
    }
    let Some((kind, id, argindex)) = ave_common::parse_value(w, STYLE)? else {
        return Ok(None);
    };
    let which = match kind {
        Kind::Compute => Which::Compute,
        Kind::Fix => Which::Fix,
        Kind::Variable => Which::Variable,
    };
    if which == Which::Variable && argindex > 0 {
        bail!("Fix ave/chunk variable {} is not atom-style variable", id);
    }
    Ok(Some(Value {
        which,
        id,
        argindex,
    }))
}

/// The chunk/atom compute `id`, or LAMMPS's error.
fn find_chunk(lmp: &Lammps, id: &str) -> Result<Rc<dyn Compute>> {
    let c = lmp
        .modify
        .find_compute(id)
        .map(|k| lmp.modify.computes[k].clone());
    match c {
        Some(c) if as_chunk(&c).is_some() => Ok(c),
        _ => bail!(
            "Chunk/atom compute {} does not exist or is incorrect style for fix ave/chunk",
            id
        ),
    }
}

fn as_chunk(c: &Rc<dyn Compute>) -> Option<&ChunkAtom> {
    c.as_any().and_then(|a| a.downcast_ref::<ChunkAtom>())
}

impl AveChunk {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        let (nevery, nrepeat, nfreq) = ave_common::frequencies(a, STYLE)?;
        let idchunk = a[3].clone();
        let mut values = vec![];
        let mut words = vec![];
        let mut i = 4;
        while i < a.len() {
            match parse_value(&a[i])? {
                Some(v) => {
                    values.push(v);
                    words.push(a[i].clone());
                }
                None => break,
            }
            i += 1;
        }
        if values.is_empty() {
            bail!("No values from computes, fixes, or variables used in fix ave/chunk command");
        }
        let densityflag = values
            .iter()
            .any(|v| matches!(v.which, Which::DensityNumber | Which::DensityMass));
        let mut normflag = Norm::All;
        let mut noscale = false;
        let mut ave = Ave::One;
        let mut bias: Option<String> = None;
        let mut adof = lmp.domain.dimension as f64;
        let mut cdof = 0.0;
        let mut output = OutputArgs::default();
        while i < a.len() {
            let key = a[i].as_str();
            let need = |k: usize| ave_common::need(a, i, k, STYLE);
            match key {
                "norm" => {
                    (normflag, noscale) = match need(1)?.as_str() {
                        "all" => (Norm::All, false),
                        "sample" => (Norm::Sample, false),
                        "none" => (Norm::Sample, true),
                        w => bail!("Unknown fix ave/chunk norm mode: {}", w),
                    };
                    i += 2;
                }
                "ave" => {
                    let (arg, n) = ave_common::parse_ave(a, i, STYLE)?;
                    ave = match arg {
                        AveArg::Mode(m) => m,
                        AveArg::BadWindow(m) => {
                            bail!("Illegal fix ave/chunk number of windows: {}", m)
                        }
                        AveArg::Unknown(w) => bail!("Unknown fix ave/chunk ave mode: {}", w),
                    };
                    i += n;
                }
                "bias" => {
                    bias = Some(need(1)?.clone());
                    i += 2;
                }
                "adof" => {
                    adof = args::numeric(need(1)?)?;
                    i += 2;
                }
                "cdof" => {
                    cdof = args::numeric(need(1)?)?;
                    i += 2;
                }
                w => match output.keyword(a, i, STYLE, false)? {
                    Some(n) => {
                        // ave/chunk checks its format at once, ave/time after all keywords
                        if let (Some(f), "format") = (&output.format, w) {
                            ave_common::check_format(f, STYLE)?;
                        }
                        i += n;
                    }
                    None => bail!("Unknown fix ave/chunk keyword: {}", w),
                },
            }
        }
        if nevery <= 0 {
            bail!("Illegal fix ave/chunk nevery value: {}", nevery);
        }
        if nrepeat <= 0 {
            bail!("Illegal fix ave/chunk nrepeat value: {}", nrepeat);
        }
        if nfreq <= 0 {
            bail!("Illegal fix ave/chunk nfreq value: {}", nfreq);
        }
        if nfreq % nevery != 0 || nrepeat * nevery > nfreq {
            bail!("Inconsistent fix ave/chunk nevery/nrepeat/nfreq values");
        }
        if ave != Ave::Running && output.overwrite {
            bail!("Fix ave/chunk overwrite keyword requires ave running setting");
        }
        if let Some(b) = &bias {
            check_bias(lmp, b)?;
        }
        check_values(lmp, &values)?;
        let cchunk = find_chunk(lmp, &idchunk)?;
        let ch = as_chunk(&cchunk).expect("checked by find_chunk");
        if nrepeat > 1 || ave != Ave::One {
            ch.add_lock_user();
        }
        let (compress, ncoord) = (ch.compress, ch.ncoord);
        let mut out = OutputFile::new(output.fp, output.overwrite);
        if out.is_open() {
            let title = &output.title;
            let mut head = String::new();
            match &title[0] {
                Some(t) => head.push_str(&format!("{}\n", t)),
                None => head.push_str(&format!(
                    "# Chunk-averaged data for fix {} and group {}\n",
                    base.id, base.group
                )),
            }
            match &title[1] {
                Some(t) => head.push_str(&format!("{}\n", t)),
                None => head.push_str("# Timestep Number-of-chunks Total-count\n"),
            }
            match &title[2] {
                Some(t) => head.push_str(&format!("{}\n", t)),
                None => {
                    head.push_str("# Chunk");
                    if compress {
                        head.push_str(" OrigID");
                    }
                    for k in 0..ncoord {
                        head.push_str(&format!(" Coord{}", k + 1));
                    }
                    head.push_str(" Ncount");
                    for w in &words {
                        head.push(' ');
                        head.push_str(w);
                    }
                    head.push('\n');
                }
            }
            out.header(&head);
        }
        let mut f = AveChunk {
            base,
            sched: Schedule::new(nevery, nrepeat, nfreq, 0),
            idchunk,
            values,
            normflag,
            noscale,
            adof,
            cdof,
            out,
            format: output.format.unwrap_or_else(|| " %g".to_string()),
            densityflag,
            colextra: compress as usize + ncoord,
            cchunk: Some(cchunk),
            lockforever: false,
            avg: Averager::new(ave),
            nchunk: 1,
            maxchunk: 0,
            count_one: vec![],
            count_many: vec![],
            count_sum: vec![],
            count_total: vec![],
            count_list: vec![],
            values_one: vec![],
            values_many: vec![],
            values_sum: vec![],
            values_total: vec![],
            values_list: vec![],
        };
        f.allocate();
        f.sched.nvalid = f.sched.nextvalid(lmp.update.ntimestep);
        Ok(f)
    }

    /// LAMMPS `allocate()`: grow the per-chunk arrays; regrown totals restart from zero.
    fn allocate(&mut self) {
        let n = self.nchunk;
        if n > self.maxchunk {
            self.maxchunk = n;
            let nv = self.values.len();
            self.count_one.resize(n, 0.0);
            self.count_many.resize(n, 0.0);
            self.count_sum.resize(n, 0.0);
            self.count_total.resize(n, 0.0);
            for arr in [
                &mut self.values_one,
                &mut self.values_many,
                &mut self.values_sum,
                &mut self.values_total,
            ] {
                arr.resize(n, vec![0.0; nv]);
            }
            if let Ave::Window(m) = self.avg.ave {
                self.count_list = vec![vec![0.0; n]; m];
                self.values_list = vec![vec![vec![0.0; nv]; n]; m];
            }
            for m in 0..n {
                self.values_total[m].iter_mut().for_each(|x| *x = 0.0);
                self.count_total[m] = 0.0;
            }
        }
    }

    /// One value's per-atom contributions (local order).
    fn per_atom(&self, lmp: &Lammps, v: &Value) -> Result<Vec<f64>> {
        let col = (v.argindex > 0).then_some(v.argindex);
        match v.which {
            Which::Compute => atom_input_values(lmp, &AtomInput::Compute(v.id.clone(), col)),
            Which::Fix => atom_input_values(lmp, &AtomInput::Fix(v.id.clone(), col)),
            Which::Variable => crate::env::atom_variable(lmp, &v.id),
            _ => unreachable!("attribute values are summed directly"),
        }
    }

    fn write_output(&mut self, ntimestep: i64, ch: &ChunkAtom) {
        if !self.out.is_open() {
            return;
        }
        let fmt = crate::fmt::CFormat::parse(&self.format).expect("validated at definition");
        let g = |buf: &mut String, x: f64| {
            buf.push(' ');
            crate::fmt::write_g(buf, x, 6);
        };
        let nchunk = self.nchunk;
        let norm = self.avg.norm as f64;
        let mut count = 0.0;
        for m in 0..nchunk {
            count += self.count_total[m];
        }
        // the total count is written as {fmt}'s "{}" (shortest round trip), not %g
        let mut out = format!("{} {} ", ntimestep, nchunk);
        crate::fmt::write_shortest(&mut out, count);
        out.push('\n');
        for m in 0..nchunk {
            out.push_str(&format!("  {}", m + 1));
            let c = if ch.compress {
                let j = ch.chunk_id(m);
                out.push_str(&format!(" {}", j));
                ch.coord((j - 1).max(0) as usize)
            } else {
                ch.coord(m)
            };
            for x in c.iter().take(ch.ncoord) {
                g(&mut out, *x);
            }
            g(&mut out, self.count_total[m] / norm);
            for k in 0..self.values.len() {
                fmt.write_f64(&mut out, self.values_total[m][k] / norm);
            }
            out.push('\n');
        }
        self.out.block(&out);
    }
}

fn check_bias(lmp: &Lammps, id: &str) -> Result<()> {
    let Some(k) = lmp.modify.find_compute(id) else {
        bail!("Could not find compute ID {} for temperature bias", id);
    };
    if lmp.modify.computes[k].style() != "temp" {
        bail!("Bias compute {} does not calculate temperature", id);
    }
    // compute temp (the only temperature compute of lmp-rs) removes no velocity bias
    bail!("Bias compute {} does not calculate a velocity bias", id);
}

fn check_values(lmp: &Lammps, values: &[Value]) -> Result<()> {
    for v in values {
        match v.which {
            Which::Compute => {
                let Some(k) = lmp.modify.find_compute(&v.id) else {
                    bail!("Compute ID {} for fix ave/chunk does not exist", v.id);
                };
                let c = lmp.modify.computes[k].clone();
                let chunk = as_chunk(&c).is_some();
                if !chunk && c.peratom(lmp, None).is_none() {
                    bail!(
                        "Fix ave/chunk compute {} does not calculate per-atom values",
                        v.id
                    );
                }
                let cols = if chunk { 0 } else { c.peratom_cols() };
                if v.argindex == 0 && cols != 0 {
                    bail!(
                        "Fix ave/chunk compute {} does not calculate a per-atom vector",
                        v.id
                    );
                }
                if v.argindex > 0 && cols == 0 {
                    bail!(
                        "Fix ave/chunk compute {} does not calculate a per-atom array",
                        v.id
                    );
                }
                if v.argindex > cols {
                    bail!(
                        "Fix ave/chunk compute {} vector is accessed out-of-range",
                        v.id
                    );
                }
            }
            Which::Fix => {
                let Some(k) = lmp.modify.find_fix(&v.id) else {
                    bail!("Fix ID {} for fix ave/chunk does not exist", v.id);
                };
                let f = lmp.modify.fixes[k].clone();
                let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", v.id))?;
                if b.peratom(lmp, None).is_none() {
                    bail!(
                        "Fix ave/chunk fix {} does not calculate per-atom values",
                        v.id
                    );
                }
            }
            Which::Variable => match var_kind(lmp, &v.id) {
                None => bail!("Variable name {} for fix ave/chunk does not exist", v.id),
                Some(VarKind::Atom) => {}
                Some(_) => bail!("Fix ave/chunk variable {} is not atom-style variable", v.id),
            },
            _ => {}
        }
    }
    Ok(())
}

impl Drop for AveChunk {
    /// LAMMPS's destructor: a fix that locked the chunk compute releases it.
    fn drop(&mut self) {
        if self.sched.nrepeat > 1 || self.avg.ave != Ave::One {
            if let Some(c) = self.cchunk.as_ref() {
                if let Some(ch) = as_chunk(c) {
                    if self.avg.ave != Ave::One {
                        ch.unlock(&self.base.id);
                    }
                    ch.remove_lock_user();
                }
            }
        }
    }
}

impl Fix for AveChunk {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mobile_form(&self, _lmp: &Lammps) -> crate::engine::forms::MobileForm {
        crate::engine::forms::MobileForm::EndOfStep
    }
    fn mask(&self) -> u32 {
        END_OF_STEP
    }
    fn nevery(&self) -> i64 {
        self.sched.nevery
    }
    fn global_freq(&self) -> i64 {
        self.sched.nfreq
    }
    fn time_depend(&self) -> bool {
        true
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        let c = find_chunk(lmp, &self.idchunk)?;
        self.cchunk = Some(c);
        check_values(lmp, &self.values)?;
        self.sched.init(lmp.update.ntimestep);
        Ok(())
    }

    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.end_of_step(lmp)
    }

    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        let ntimestep = lmp.update.ntimestep;
        if !self.sched.due(ntimestep, STYLE)? {
            return Ok(());
        }
        let crc = find_chunk(lmp, &self.idchunk)?;
        let ch = as_chunk(&crc).expect("checked by find_chunk");
        let lmp: &Lammps = lmp;

        if self.sched.irepeat == 0 {
            self.nchunk = ch.setup_chunks(lmp)?;
            self.allocate();
            let (nrepeat, nevery) = (self.sched.nrepeat, self.sched.nevery);
            if nrepeat > 1 && self.avg.ave == Ave::One {
                ch.lock(&self.base.id, ntimestep, ntimestep + (nrepeat - 1) * nevery)?;
            } else if self.avg.ave != Ave::One && !self.lockforever {
                ch.lock(&self.base.id, ntimestep, -1)?;
                self.lockforever = true;
            }
            for m in 0..self.nchunk {
                self.count_many[m] = 0.0;
                self.count_sum[m] = 0.0;
                self.values_many[m].iter_mut().for_each(|x| *x = 0.0);
            }
        } else if self.densityflag {
            ch.setup_chunks(lmp)?;
        }
        let nchunk = self.nchunk;
        let nv = self.values.len();
        for m in 0..nchunk {
            self.count_one[m] = 0.0;
            self.values_one[m].iter_mut().for_each(|x| *x = 0.0);
        }

        ch.compute_ichunk(lmp)?;
        let ichunk = ch.ichunk();
        let a = &lmp.atom;
        let bit = self.base.groupbit;
        let n = a.nlocal();
        let inside = |i: usize| a.mask[i] & bit != 0 && ichunk[i] > 0;
        for i in 0..n {
            if inside(i) {
                self.count_one[ichunk[i] as usize - 1] += 1.0;
            }
        }
        for m in 0..nv {
            let v = self.values[m].clone();
            match v.which {
                Which::V(k) | Which::F(k) => {
                    let attr = if matches!(v.which, Which::V(_)) {
                        &a.v
                    } else {
                        &a.f
                    };
                    for i in 0..n {
                        if inside(i) {
                            self.values_one[ichunk[i] as usize - 1][m] += attr[i][k];
                        }
                    }
                }
                Which::DensityNumber => {
                    for i in 0..n {
                        if inside(i) {
                            self.values_one[ichunk[i] as usize - 1][m] += 1.0;
                        }
                    }
                }
                Which::DensityMass | Which::Mass => {
                    for i in 0..n {
                        if inside(i) {
                            self.values_one[ichunk[i] as usize - 1][m] += a.rmass[i];
                        }
                    }
                }
                Which::Temperature => {
                    for i in 0..n {
                        if inside(i) {
                            let w = a.v[i];
                            self.values_one[ichunk[i] as usize - 1][m] +=
                                (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * a.rmass[i];
                        }
                    }
                }
                Which::Compute | Which::Fix | Which::Variable => {
                    let vals = self.per_atom(lmp, &v)?;
                    for i in 0..n {
                        if inside(i) {
                            self.values_one[ichunk[i] as usize - 1][m] += vals[i];
                        }
                    }
                }
            }
        }

        let mvv2e = lmp.units.mvv2e;
        let mv2d = mv2d(lmp);
        let boltz = lmp.units.boltz;
        let (vol_scalar, vol_vec) = ch.volumes();
        let vol = |m: usize| match &vol_vec {
            Some(v) => v[m],
            None => vol_scalar,
        };
        match self.normflag {
            Norm::All => {
                for m in 0..nchunk {
                    self.count_many[m] += self.count_one[m];
                    for j in 0..nv {
                        self.values_many[m][j] += self.values_one[m][j];
                    }
                }
            }
            Norm::Sample => {
                for m in 0..nchunk {
                    self.count_many[m] = self.count_one[m];
                    let cm = self.count_many[m];
                    if cm > 0.0 {
                        for j in 0..nv {
                            let one = self.values_one[m][j];
                            match self.values[j].which {
                                Which::Temperature => {
                                    self.values_many[m][j] +=
                                        mvv2e * one / ((self.cdof + self.adof * cm) * boltz);
                                }
                                Which::DensityNumber => {
                                    let x = one / vol(m);
                                    self.values_one[m][j] = x;
                                    self.values_many[m][j] += x;
                                }
                                Which::DensityMass => {
                                    let x = one / vol(m);
                                    self.values_one[m][j] = x;
                                    self.values_many[m][j] += mv2d * x;
                                }
                                _ if self.noscale => self.values_many[m][j] += one,
                                _ => self.values_many[m][j] += one / cm,
                            }
                        }
                    }
                    self.count_sum[m] += cm;
                }
            }
        }

        if !self.sched.sampled(ntimestep) {
            return Ok(());
        }
        if self.sched.nrepeat > 1 && self.avg.ave == Ave::One {
            ch.unlock(&self.base.id);
        }

        let repeat = self.sched.nrepeat as f64;
        match self.normflag {
            Norm::All => {
                for m in 0..nchunk {
                    self.count_sum[m] = self.count_many[m];
                    self.values_sum[m].copy_from_slice(&self.values_many[m]);
                }
                for m in 0..nchunk {
                    let cs = self.count_sum[m];
                    if cs > 0.0 {
                        for j in 0..nv {
                            let s = &mut self.values_sum[m][j];
                            match self.values[j].which {
                                Which::Temperature => {
                                    *s *= mvv2e / ((self.cdof + self.adof * cs) * boltz);
                                }
                                Which::DensityNumber => {
                                    *s /= vol(m);
                                    *s /= repeat;
                                }
                                Which::DensityMass => {
                                    *s /= vol(m);
                                    *s *= mv2d / repeat;
                                }
                                _ if self.noscale => *s /= repeat,
                                _ => *s /= cs,
                            }
                        }
                    }
                    self.count_sum[m] /= repeat;
                }
            }
            Norm::Sample => {
                for m in 0..nchunk {
                    self.values_sum[m].copy_from_slice(&self.values_many[m]);
                    for j in 0..nv {
                        self.values_sum[m][j] /= repeat;
                    }
                    self.count_sum[m] /= repeat;
                }
            }
        }

        let slot = self.avg.slot();
        for m in 0..nchunk {
            self.avg.fold(
                &mut self.values_total[m],
                &self.values_sum[m],
                self.values_list.get_mut(slot).map(|l| &mut l[m]),
            );
        }
        self.avg.fold(
            &mut self.count_total[..nchunk],
            &self.count_sum[..nchunk],
            self.count_list.get_mut(slot),
        );
        self.avg.advance();
        self.write_output(ntimestep, ch);
        Ok(())
    }

    fn array(&self, _lmp: &Lammps, i: usize, j: usize) -> Option<Result<f64>> {
        let ch = self.cchunk.as_ref().and_then(as_chunk)?;
        if i == 0 || j == 0 {
            return Some(Ok(0.0));
        }
        let (i, j) = (i - 1, j - 1);
        if i >= self.nchunk || i >= self.values_total.len() {
            return Some(Ok(0.0));
        }
        if j < self.colextra {
            return Some(Ok(if ch.compress {
                if j == 0 {
                    ch.chunk_id(i) as f64
                } else {
                    ch.coord(i)[j - 1]
                }
            } else {
                ch.coord(i)[j]
            }));
        }
        if self.avg.norm == 0 {
            return Some(Ok(0.0));
        }
        let norm = self.avg.norm as f64;
        let k = j - self.colextra;
        Some(Ok(if k == 0 {
            self.count_total[i] / norm
        } else {
            self.values_total[i][k - 1] / norm
        }))
    }

    fn array_size(&self) -> Option<(usize, usize)> {
        Some((usize::MAX, self.colextra + 1 + self.values.len()))
    }
}
