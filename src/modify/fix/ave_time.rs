//! `fix ave/time Nevery Nrepeat Nfreq value ... [mode scalar] [ave one|running|window M]
//! [start S] [off M] [file F | append F] [overwrite] [format F] [title1 T] [title2 T]
//! [title3 T]`: averages of global scalars (`c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`,
//! `v_name`, `v_name[i]`), LAMMPS `FixAveTime` in scalar mode. File format: formats.md §6.
use crate::arginfo::Kind as Which;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::ave_common::{
    self, Ave, AveArg, Averager, OutputArgs, OutputFile, Schedule,
};
use crate::modify::fix::{var_kind, VarKind};
use crate::modify::{Fix, FixBase, END_OF_STEP};
use crate::{args, bail, err};

const STYLE: &str = "fix ave/time";

#[derive(Clone)]
struct Value {
    which: Which,
    id: String,
    /// 1-based index, 0 = the scalar itself.
    argindex: usize,
    /// The argument as written (for the file header).
    word: String,
}

pub struct AveTime {
    base: FixBase,
    sched: Schedule,
    values: Vec<Value>,
    offcol: Vec<bool>,
    out: OutputFile,
    format: String,
    // averaging state
    avg: Averager,
    vector: Vec<f64>,
    vector_total: Vec<f64>,
    vector_list: Vec<Vec<f64>>,
    /// Per value: extensive (a compute's or fix's `extscalar`/`extvector`; variables are
    /// intensive), so that `thermo_modify norm yes` divides it (LAMMPS `extscalar` for one
    /// value, `extlist` for several).
    ext: Vec<bool>,
}

/// `c_ID`, `c_ID[i]`, `f_ID[i]`, `v_name` … → Value; None for a word that is not a value.
fn parse_value(w: &str) -> Result<Option<Value>> {
    let Some((which, id, argindex)) = ave_common::parse_value(w, STYLE)? else {
        return Ok(None);
    };
    if id.is_empty() {
        bail!("Illegal fix ave/time command: invalid value {}", w);
    }
    Ok(Some(Value {
        which,
        id,
        argindex,
        word: w.to_string(),
    }))
}

/// Whether value `v` is extensive: what its compute or fix says of its scalar or vector;
/// a variable is intensive.
fn extensive(lmp: &Lammps, v: &Value) -> bool {
    match v.which {
        Which::Compute => lmp.modify.find_compute(&v.id).is_some_and(|k| {
            let c = &lmp.modify.computes[k];
            if v.argindex == 0 {
                c.extscalar()
            } else {
                c.extvector()
            }
        }),
        Which::Fix => lmp.modify.find_fix(&v.id).is_some_and(|k| {
            lmp.modify.fixes[k].try_borrow().is_ok_and(|b| {
                if v.argindex == 0 {
                    b.extscalar()
                } else {
                    b.extvector_at(v.argindex)
                }
            })
        }),
        _ => false,
    }
}

impl AveTime {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        let (nevery, nrepeat, nfreq) = ave_common::frequencies(a, STYLE)?;
        let mut values = vec![];
        let mut i = 3;
        while i < a.len() {
            match parse_value(&a[i])? {
                Some(v) => values.push(v),
                None => break,
            }
            i += 1;
        }
        if values.is_empty() {
            bail!("No values in fix ave/time command");
        }
        let mut ave = Ave::One;
        let mut startstep = 0;
        let mut offcol = vec![false; values.len()];
        let mut output = OutputArgs::default();
        while i < a.len() {
            let key = a[i].as_str();
            let need = |k: usize| ave_common::need(a, i, k, STYLE);
            match key {
                "ave" => {
                    let (arg, n) = ave_common::parse_ave(a, i, STYLE)?;
                    ave = match arg {
                        AveArg::Mode(m) => m,
                        AveArg::BadWindow(m) => {
                            bail!(
                                "Illegal fix ave/time ave window argument {}; must be > 0",
                                m
                            )
                        }
                        AveArg::Unknown(w) => bail!("Unknown fix ave/time ave keyword {}", w),
                    };
                    i += n;
                }
                "start" => {
                    startstep = args::inumeric(need(1)?)?;
                    i += 2;
                }
                "mode" => {
                    match need(1)?.as_str() {
                        "scalar" => {}
                        "vector" => {
                            bail!("fix ave/time mode vector is not yet implemented in lmp-rs")
                        }
                        w => bail!("Unknown fix ave/time mode {}", w),
                    }
                    i += 2;
                }
                "off" => {
                    let m = args::inumeric(need(1)?)?;
                    if m <= 0 || m as usize > values.len() {
                        bail!("Invalid fix ave/time off column {}", m);
                    }
                    offcol[m as usize - 1] = true;
                    i += 2;
                }
                "colname" => bail!("fix ave/time colname is not yet implemented in lmp-rs"),
                w => match output.keyword(a, i, STYLE, true)? {
                    Some(n) => i += n,
                    None => bail!("Unknown fix ave/time keyword {}", w),
                },
            }
        }
        if nevery <= 0
            || nrepeat <= 0
            || nfreq <= 0
            || nfreq % nevery != 0
            || (nrepeat - 1) * nevery >= nfreq
        {
            bail!("Inconsistent fix ave/time nevery/nrepeat/nfreq values");
        }
        if output.overwrite && ave != Ave::Running {
            bail!("Fix ave/time overwrite keyword requires ave running setting");
        }
        let format = match output.format {
            Some(f) => {
                ave_common::check_format(&f, STYLE)?;
                f
            }
            None => " %g".to_string(),
        };
        if let Ave::Window(m) = ave {
            // LAMMPS allocates nwindow x nvalues doubles up front; refused here past 4 GiB
            // (LAMMPS's memory->create fails where the machine has no room for them)
            let ours = m as f64 * (24.0 + 8.0 * values.len() as f64);
            if ours > (1u64 << 32) as f64 {
                return Err(crate::err_one!(
                    "Failed to allocate {} bytes for array ave/time:vector_list",
                    m as u64 * values.len() as u64 * 8
                ));
            }
        }
        let f = AveTime {
            base,
            sched: Schedule::new(nevery, nrepeat, nfreq, startstep),
            vector: vec![0.0; values.len()],
            vector_total: vec![0.0; values.len()],
            vector_list: match ave {
                Ave::Window(m) => vec![vec![0.0; values.len()]; m],
                _ => vec![],
            },
            ext: vec![false; values.len()],
            values,
            offcol,
            out: OutputFile::new(output.fp, output.overwrite),
            format,
            avg: Averager::new(ave),
        };
        f.check_values(lmp, true)?;
        let mut f = f;
        f.ext = f.values.iter().map(|v| extensive(lmp, v)).collect();
        if f.out.is_open() {
            let title = &output.title;
            let mut head = String::new();
            match &title[0] {
                Some(t) => head.push_str(&format!("{}\n", t)),
                None => head.push_str(&format!("# Time-averaged data for fix {}\n", f.base.id)),
            }
            match &title[1] {
                Some(t) => head.push_str(&format!("{}\n", t)),
                None => {
                    head.push_str("# TimeStep");
                    for v in &f.values {
                        head.push(' ');
                        head.push_str(&v.word);
                    }
                    head.push('\n');
                }
            }
            f.out.header(&head);
        }
        f.sched.nvalid = f.sched.nextvalid(lmp.update.ntimestep);
        Ok(f)
    }

    /// Existence and style checks of the inputs (constructor and init).
    fn check_values(&self, lmp: &Lammps, at_definition: bool) -> Result<()> {
        for v in &self.values {
            match v.which {
                Which::Compute => {
                    if lmp.modify.find_compute(&v.id).is_none() {
                        bail!("Compute ID {} for fix ave/time does not exist", v.id);
                    }
                }
                Which::Fix => {
                    let Some(k) = lmp.modify.find_fix(&v.id) else {
                        bail!("Fix ID {} for fix ave/time does not exist", v.id);
                    };
                    if at_definition {
                        let fx = lmp.modify.fixes[k].borrow();
                        if self.sched.nevery % fx.global_freq().max(1) != 0 {
                            bail!(
                                "Fix {} for fix ave/time not computed at compatible time",
                                v.id
                            );
                        }
                    }
                }
                Which::Variable => match var_kind(lmp, &v.id) {
                    None => bail!("Variable name {} for fix ave/time does not exist", v.id),
                    Some(VarKind::Equal) if v.argindex == 0 => {}
                    Some(VarKind::Vector) if v.argindex > 0 => {}
                    Some(_) if v.argindex == 0 => {
                        bail!("Fix ave/time variable {} is not equal-style variable", v.id)
                    }
                    Some(_) => bail!(
                        "Fix ave/time variable {} is not vector-style variable",
                        v.id
                    ),
                },
            }
        }
        Ok(())
    }

    fn sample(&self, lmp: &Lammps, v: &Value) -> Result<f64> {
        match v.which {
            Which::Compute => {
                let k = lmp
                    .modify
                    .find_compute(&v.id)
                    .ok_or_else(|| err!("Compute ID {} for fix ave/time does not exist", v.id))?;
                let c = lmp.modify.computes[k].clone();
                if v.argindex == 0 {
                    c.scalar(lmp).ok_or_else(|| {
                        err!("Fix ave/time compute {} does not calculate a scalar", v.id)
                    })?
                } else {
                    let vec = c.vector(lmp).ok_or_else(|| {
                        err!("Fix ave/time compute {} does not calculate a vector", v.id)
                    })??;
                    vec.get(v.argindex - 1).copied().ok_or_else(|| {
                        err!(
                            "Fix ave/time compute {} vector is accessed out-of-range",
                            v.id
                        )
                    })
                }
            }
            Which::Fix => {
                let k = lmp
                    .modify
                    .find_fix(&v.id)
                    .ok_or_else(|| err!("Fix ID {} for fix ave/time does not exist", v.id))?;
                let fx = lmp.modify.fixes[k].clone();
                let b = fx
                    .try_borrow()
                    .map_err(|_| err!("Fix ave/time cannot use its own output f_{}", v.id))?;
                if v.argindex == 0 {
                    b.scalar(lmp).ok_or_else(|| {
                        err!("Fix ave/time fix {} does not calculate a scalar", v.id)
                    })?
                } else {
                    if v.argindex > b.vector_len() {
                        bail!("Fix ave/time fix {} vector is accessed out-of-range", v.id);
                    }
                    b.vector(lmp, v.argindex).ok_or_else(|| {
                        err!("Fix ave/time fix {} does not calculate a vector", v.id)
                    })?
                }
            }
            Which::Variable => {
                if v.argindex == 0 {
                    crate::env::equal_variable(lmp, &v.id)
                } else {
                    let vec = lmp.vars.compute_vector(&v.id, lmp)?;
                    Ok(vec.get(v.argindex - 1).copied().unwrap_or(0.0))
                }
            }
        }
    }

    fn write_line(&mut self, ntimestep: i64) {
        if !self.out.is_open() {
            return;
        }
        let fmt = crate::fmt::CFormat::parse(&self.format).expect("validated at definition");
        let mut line = format!("{}", ntimestep);
        let norm = self.avg.norm as f64;
        for t in &self.vector_total {
            fmt.write_f64(&mut line, t / norm);
        }
        line.push('\n');
        self.out.block(&line);
    }
}

impl Fix for AveTime {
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
    fn dynamic_group_allow(&self) -> bool {
        true
    }

    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.check_values(lmp, false)?;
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
        if self.sched.irepeat == 0 {
            self.vector.iter_mut().for_each(|x| *x = 0.0);
        }
        for k in 0..self.values.len() {
            let s = self.sample(lmp, &self.values[k])?;
            if self.offcol[k] {
                self.vector[k] = s;
            } else {
                self.vector[k] += s;
            }
        }
        if !self.sched.sampled(ntimestep) {
            return Ok(());
        }

        let repeat = self.sched.nrepeat as f64;
        let n = self.values.len();
        for k in 0..n {
            if !self.offcol[k] {
                self.vector[k] /= repeat;
            }
        }
        let slot = self.avg.slot();
        self.avg.fold(
            &mut self.vector_total,
            &self.vector,
            self.vector_list.get_mut(slot),
        );
        self.avg.advance();
        let norm = self.avg.norm as f64;
        for k in 0..n {
            if self.offcol[k] {
                self.vector_total[k] = norm * self.vector[k];
            }
        }
        self.write_line(ntimestep);
        Ok(())
    }

    fn scalar(&self, _lmp: &Lammps) -> Option<Result<f64>> {
        if self.values.len() != 1 {
            return None;
        }
        Some(Ok(if self.avg.norm > 0 {
            self.vector_total[0] / self.avg.norm as f64
        } else {
            0.0
        }))
    }

    fn vector(&self, _lmp: &Lammps, i: usize) -> Option<Result<f64>> {
        if self.values.len() < 2 || i == 0 || i > self.values.len() {
            return None;
        }
        Some(Ok(if self.avg.norm > 0 {
            self.vector_total[i - 1] / self.avg.norm as f64
        } else {
            0.0
        }))
    }

    fn extscalar(&self) -> bool {
        self.values.len() == 1 && self.ext[0]
    }

    fn extvector_at(&self, i: usize) -> bool {
        self.values.len() > 1 && i >= 1 && self.ext.get(i - 1).copied().unwrap_or(false)
    }

    fn vector_len(&self) -> usize {
        if self.values.len() > 1 {
            self.values.len()
        } else {
            0
        }
    }
}
