//! `fix ave/time Nevery Nrepeat Nfreq value ... [mode scalar] [ave one|running|window M]
//! [start S] [off M] [file F | append F] [overwrite] [format F] [title1 T] [title2 T]
//! [title3 T]`: averages of global scalars (`c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`,
//! `v_name`, `v_name[i]`), LAMMPS `FixAveTime` in scalar mode. File format: formats.md §6.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::fix::{open_output, var_kind, VarKind};
use crate::modify::{Fix, FixBase, END_OF_STEP};
use crate::{args, bail, err};
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};

#[derive(Clone, Copy, PartialEq)]
enum Which {
    Compute,
    Fix,
    Variable,
}

#[derive(Clone)]
struct Value {
    which: Which,
    id: String,
    /// 1-based index, 0 = the scalar itself.
    argindex: usize,
    /// The argument as written (for the file header).
    word: String,
}

#[derive(Clone, Copy, PartialEq)]
enum Ave {
    One,
    Running,
    Window(usize),
}

pub struct AveTime {
    base: FixBase,
    nevery: i64,
    nrepeat: i64,
    nfreq: i64,
    values: Vec<Value>,
    ave: Ave,
    startstep: i64,
    offcol: Vec<bool>,
    fp: Option<File>,
    overwrite: bool,
    filepos: u64,
    format: String,
    // averaging state
    irepeat: i64,
    nvalid: i64,
    nvalid_last: i64,
    vector: Vec<f64>,
    vector_total: Vec<f64>,
    vector_list: Vec<Vec<f64>>,
    iwindow: usize,
    window_limit: bool,
    norm: usize,
}

/// `c_ID`, `c_ID[i]`, `f_ID[i]`, `v_name` … → Value; None for a word that is not a value.
fn parse_value(w: &str) -> Result<Option<Value>> {
    let which = if w.starts_with("c_") {
        Which::Compute
    } else if w.starts_with("f_") {
        Which::Fix
    } else if w.starts_with("v_") {
        Which::Variable
    } else {
        return Ok(None);
    };
    let rest = &w[2..];
    let (id, argindex) = match rest.find('[') {
        Some(p) => {
            let Some(inner) = rest[p + 1..].strip_suffix(']') else {
                bail!("Illegal fix ave/time command: invalid value {}", w);
            };
            if inner.contains('*') {
                bail!(
                    "fix ave/time wildcard {} is not yet implemented in lmp-rs",
                    w
                );
            }
            let k = args::inumeric(inner)?;
            if k <= 0 {
                bail!("Illegal fix ave/time command: invalid index in {}", w);
            }
            (&rest[..p], k as usize)
        }
        None => (rest, 0),
    };
    if id.is_empty() {
        bail!("Illegal fix ave/time command: invalid value {}", w);
    }
    Ok(Some(Value {
        which,
        id: id.to_string(),
        argindex,
        word: w.to_string(),
    }))
}

impl AveTime {
    pub fn new(lmp: &mut Lammps, base: FixBase, a: &[String]) -> Result<Self> {
        if a.len() < 4 {
            bail!("Illegal fix ave/time command: missing argument(s)");
        }
        let nevery = args::inumeric(&a[0])?;
        let nrepeat = args::inumeric(&a[1])?;
        let nfreq = args::inumeric(&a[2])?;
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
        let mut fp = None;
        let mut overwrite = false;
        let mut format_user: Option<String> = None;
        let mut title = [None, None, None];
        while i < a.len() {
            let key = a[i].as_str();
            let need = |k: usize| -> Result<&String> {
                a.get(i + k).ok_or_else(|| {
                    err!("Illegal fix ave/time {} command: missing argument(s)", key)
                })
            };
            match key {
                "file" | "append" => {
                    fp = Some(open_output(need(1)?, key == "append", "fix ave/time")?);
                    i += 2;
                }
                "ave" => {
                    ave = match need(1)?.as_str() {
                        "one" => Ave::One,
                        "running" => Ave::Running,
                        "window" => {
                            let m = args::inumeric(need(2)?)?;
                            if m <= 0 {
                                bail!(
                                    "Illegal fix ave/time ave window argument {}; must be > 0",
                                    m
                                );
                            }
                            i += 1;
                            Ave::Window(m as usize)
                        }
                        w => bail!("Unknown fix ave/time ave keyword {}", w),
                    };
                    i += 2;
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
                "overwrite" => {
                    overwrite = true;
                    i += 1;
                }
                "format" => {
                    format_user = Some(need(1)?.clone());
                    i += 2;
                }
                "title1" | "title2" | "title3" => {
                    let k = (key.as_bytes()[5] - b'1') as usize;
                    title[k] = Some(need(1)?.clone());
                    i += 2;
                }
                "colname" => bail!("fix ave/time colname is not yet implemented in lmp-rs"),
                w => bail!("Unknown fix ave/time keyword {}", w),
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
        if overwrite && ave != Ave::Running {
            bail!("Fix ave/time overwrite keyword requires ave running setting");
        }
        let format = match format_user {
            Some(f) => {
                crate::fmt::CFormat::parse(&f)
                    .map_err(|e| err!("Invalid fix ave/time format: {}", e))?;
                f
            }
            None => " %g".to_string(),
        };
        let f = AveTime {
            base,
            nevery,
            nrepeat,
            nfreq,
            vector: vec![0.0; values.len()],
            vector_total: vec![0.0; values.len()],
            vector_list: match ave {
                Ave::Window(m) => vec![vec![0.0; values.len()]; m],
                _ => vec![],
            },
            values,
            ave,
            startstep,
            offcol,
            fp,
            overwrite,
            filepos: 0,
            format,
            irepeat: 0,
            nvalid: 0,
            nvalid_last: -1,
            iwindow: 0,
            window_limit: false,
            norm: 0,
        };
        f.check_values(lmp, true)?;
        let mut f = f;
        if let Some(fp) = f.fp.as_mut() {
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
            let _ = fp.write_all(head.as_bytes());
            let _ = fp.flush();
            f.filepos = fp.stream_position().unwrap_or(0);
        }
        f.nvalid = f.nextvalid(lmp.update.ntimestep);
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
                        if self.nevery % fx.global_freq().max(1) != 0 {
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

    /// First step at or after the current one that starts work toward an Nfreq output.
    fn nextvalid(&self, ntimestep: i64) -> i64 {
        let mut nvalid = (ntimestep / self.nfreq) * self.nfreq + self.nfreq;
        while nvalid < self.startstep {
            nvalid += self.nfreq;
        }
        if nvalid - self.nfreq == ntimestep && self.nrepeat == 1 {
            nvalid = ntimestep;
        } else {
            nvalid -= (self.nrepeat - 1) * self.nevery;
        }
        if nvalid < ntimestep {
            nvalid += self.nfreq;
        }
        nvalid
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
        let Some(fp) = self.fp.as_mut() else {
            return;
        };
        let fmt = crate::fmt::CFormat::parse(&self.format).expect("validated at definition");
        let mut line = format!("{}", ntimestep);
        let norm = self.norm as f64;
        for t in &self.vector_total {
            fmt.write_f64(&mut line, t / norm);
        }
        line.push('\n');
        if self.overwrite {
            let _ = fp.seek(SeekFrom::Start(self.filepos));
        }
        let _ = fp.write_all(line.as_bytes());
        let _ = fp.flush();
        if self.overwrite {
            if let Ok(end) = fp.stream_position() {
                let _ = fp.set_len(end);
            }
        }
    }
}

impl Fix for AveTime {
    fn base(&self) -> &FixBase {
        &self.base
    }
    fn mask(&self) -> u32 {
        END_OF_STEP
    }
    fn nevery(&self) -> i64 {
        self.nevery
    }
    fn global_freq(&self) -> i64 {
        self.nfreq
    }
    fn time_depend(&self) -> bool {
        true
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn init(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.check_values(lmp, false)?;
        let ts = lmp.update.ntimestep;
        if self.nvalid < ts {
            self.irepeat = 0;
            self.nvalid = self.nextvalid(ts);
        }
        Ok(())
    }

    fn setup(&mut self, lmp: &mut Lammps) -> Result<()> {
        self.end_of_step(lmp)
    }

    fn end_of_step(&mut self, lmp: &mut Lammps) -> Result<()> {
        let ntimestep = lmp.update.ntimestep;
        if ntimestep < self.nvalid_last || ntimestep > self.nvalid {
            bail!("Invalid timestep reset for fix ave/time");
        }
        if ntimestep != self.nvalid {
            return Ok(());
        }
        self.nvalid_last = self.nvalid;
        if self.irepeat == 0 {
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
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return Ok(());
        }
        self.irepeat = 0;
        self.nvalid = ntimestep + self.nfreq - (self.nrepeat - 1) * self.nevery;

        let repeat = self.nrepeat as f64;
        let n = self.values.len();
        for k in 0..n {
            if !self.offcol[k] {
                self.vector[k] /= repeat;
            }
        }
        match self.ave {
            Ave::One => {
                self.vector_total.copy_from_slice(&self.vector);
                self.norm = 1;
            }
            Ave::Running => {
                for k in 0..n {
                    self.vector_total[k] += self.vector[k];
                }
                self.norm += 1;
            }
            Ave::Window(nwindow) => {
                for k in 0..n {
                    self.vector_total[k] += self.vector[k];
                    if self.window_limit {
                        self.vector_total[k] -= self.vector_list[self.iwindow][k];
                    }
                    self.vector_list[self.iwindow][k] = self.vector[k];
                }
                self.iwindow += 1;
                if self.iwindow == nwindow {
                    self.iwindow = 0;
                    self.window_limit = true;
                }
                self.norm = if self.window_limit {
                    nwindow
                } else {
                    self.iwindow
                };
            }
        }
        let norm = self.norm as f64;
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
        Some(Ok(if self.norm > 0 {
            self.vector_total[0] / self.norm as f64
        } else {
            0.0
        }))
    }

    fn vector(&self, _lmp: &Lammps, i: usize) -> Option<Result<f64>> {
        if self.values.len() < 2 || i == 0 || i > self.values.len() {
            return None;
        }
        Some(Ok(if self.norm > 0 {
            self.vector_total[i - 1] / self.norm as f64
        } else {
            0.0
        }))
    }

    fn vector_len(&self) -> usize {
        if self.values.len() > 1 {
            self.values.len()
        } else {
            0
        }
    }
}
