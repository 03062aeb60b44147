//! What fix ave/time and fix ave/chunk share (LAMMPS `FixAveTime`, `FixAveChunk`): the
//! Nevery/Nrepeat/Nfreq arguments and the schedule of samples they give, the `c_ID`/`f_ID`/
//! `v_name` values, the `ave one|running|window M` accumulation, the output keywords (`file`,
//! `append`, `overwrite`, `format`, `title1..3`) and the output file kept rewritten in place
//! under `overwrite`. `style` ("fix ave/time", "fix ave/chunk") names the fix in the errors,
//! as LAMMPS's messages do; wording that differs between the two fixes stays in each.
use crate::arginfo::{self, Index, Kind};
use crate::error::Result;
use crate::modify::fix::open_output;
use crate::{args, bail, err};
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};

/// `Nevery Nrepeat Nfreq`, the first three arguments (at least one more must follow).
pub fn frequencies(a: &[String], style: &str) -> Result<(i64, i64, i64)> {
    if a.len() < 4 {
        bail!("Illegal {} command: missing argument(s)", style);
    }
    Ok((
        args::inumeric32(&a[0])?,
        args::inumeric32(&a[1])?,
        args::inumeric32(&a[2])?,
    ))
}

/// A `c_ID`, `c_ID[i]`, `f_ID[i]`, `v_name` … value: (kind, ID, 1-based index or 0); None for
/// a word that is not a reference (the end of the values).
pub fn parse_value(w: &str, style: &str) -> Result<Option<(Kind, String, usize)>> {
    let Some(r) = arginfo::split(w) else {
        return Ok(None);
    };
    let argindex = match r.index {
        Index::None => 0,
        Index::Unclosed => bail!("Illegal {} command: invalid value {}", style, w),
        Index::Bracket(inner) => {
            if inner.contains('*') {
                bail!("{} wildcard {} is not yet implemented in lmp-rs", style, w);
            }
            let k = args::inumeric(inner)?;
            if k <= 0 {
                bail!("Illegal {} command: invalid index in {}", style, w);
            }
            k as usize
        }
    };
    Ok(Some((r.kind, r.id.to_string(), argindex)))
}

/// Word `a[i + k]`, the `k`th argument of keyword `a[i]`.
pub fn need<'a>(a: &'a [String], i: usize, k: usize, style: &str) -> Result<&'a String> {
    a.get(i + k)
        .ok_or_else(|| err!("Illegal {} {} command: missing argument(s)", style, a[i]))
}

#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Ave {
    One,
    Running,
    Window(usize),
}

/// How an `ave` keyword reads; the two failures carry what each fix's message names.
pub enum AveArg<'a> {
    Mode(Ave),
    /// `window M` with M <= 0.
    BadWindow(i64),
    /// Neither one, running nor window.
    Unknown(&'a str),
}

/// `ave one|running|window M` at `a[i]`: the mode and the number of words it takes.
pub fn parse_ave<'a>(a: &'a [String], i: usize, style: &str) -> Result<(AveArg<'a>, usize)> {
    Ok(match need(a, i, 1, style)?.as_str() {
        "one" => (AveArg::Mode(Ave::One), 2),
        "running" => (AveArg::Mode(Ave::Running), 2),
        "window" => {
            let m = args::inumeric(need(a, i, 2, style)?)?;
            if m <= 0 {
                (AveArg::BadWindow(m), 3)
            } else {
                (AveArg::Mode(Ave::Window(m as usize)), 3)
            }
        }
        w => (AveArg::Unknown(w), 2),
    })
}

/// `file F` / `append F`, `overwrite`, `format F`, `title1/2/3 T` as read.
#[derive(Default)]
pub struct OutputArgs {
    pub fp: Option<File>,
    pub overwrite: bool,
    /// The `format` string as given (LAMMPS puts no blank before it).
    pub format: Option<String>,
    pub title: [Option<String>; 3],
}

impl OutputArgs {
    /// Reads the output keyword at `a[i]`: the number of words it takes, None when `a[i]` is
    /// none of them. `append` is refused where the fix does not have it yet.
    pub fn keyword(
        &mut self,
        a: &[String],
        i: usize,
        style: &str,
        append_ok: bool,
    ) -> Result<Option<usize>> {
        let key = a[i].as_str();
        Ok(Some(match key {
            "file" | "append" => {
                if key == "append" && !append_ok {
                    bail!("{} append is not yet implemented in lmp-rs", style);
                }
                self.fp = Some(open_output(need(a, i, 1, style)?, key == "append", style)?);
                2
            }
            "overwrite" => {
                self.overwrite = true;
                1
            }
            "format" => {
                self.format = Some(need(a, i, 1, style)?.clone());
                2
            }
            "title1" | "title2" | "title3" => {
                let k = (key.as_bytes()[5] - b'1') as usize;
                self.title[k] = Some(need(a, i, 1, style)?.clone());
                2
            }
            _ => return Ok(None),
        }))
    }
}

/// LAMMPS's check of a user `format` string.
pub fn check_format(f: &str, style: &str) -> Result<()> {
    crate::fmt::CFormat::parse(f).map_err(|e| err!("Invalid {} format: {}", style, e))?;
    Ok(())
}

/// The output file: a header once, then one block per Nfreq step, which `overwrite` writes
/// over the previous one (the file ends after the latest block).
pub struct OutputFile {
    fp: Option<File>,
    overwrite: bool,
    filepos: u64,
}

impl OutputFile {
    pub fn new(fp: Option<File>, overwrite: bool) -> Self {
        OutputFile {
            fp,
            overwrite,
            filepos: 0,
        }
    }

    pub fn is_open(&self) -> bool {
        self.fp.is_some()
    }

    /// Writes the header; the blocks start after it.
    pub fn header(&mut self, head: &str) {
        if let Some(fp) = self.fp.as_mut() {
            let _ = fp.write_all(head.as_bytes());
            let _ = fp.flush();
            self.filepos = fp.stream_position().unwrap_or(0);
        }
    }

    pub fn block(&mut self, text: &str) {
        let Some(fp) = self.fp.as_mut() else {
            return;
        };
        if self.overwrite {
            let _ = fp.seek(SeekFrom::Start(self.filepos));
        }
        let _ = fp.write_all(text.as_bytes());
        let _ = fp.flush();
        if self.overwrite {
            if let Ok(end) = fp.stream_position() {
                let _ = fp.set_len(end);
            }
        }
    }
}

/// The steps at which the fix samples: Nrepeat samples Nevery apart, ending on each multiple
/// of Nfreq (not before `startstep`).
pub struct Schedule {
    pub nevery: i64,
    pub nrepeat: i64,
    pub nfreq: i64,
    pub startstep: i64,
    /// Samples taken toward the next Nfreq step.
    pub irepeat: i64,
    /// The next step to sample.
    pub nvalid: i64,
    pub nvalid_last: i64,
}

impl Schedule {
    pub fn new(nevery: i64, nrepeat: i64, nfreq: i64, startstep: i64) -> Self {
        Schedule {
            nevery,
            nrepeat,
            nfreq,
            startstep,
            irepeat: 0,
            nvalid: 0,
            nvalid_last: -1,
        }
    }

    /// First step at or after `ntimestep` that starts work toward an Nfreq output.
    pub fn nextvalid(&self, ntimestep: i64) -> i64 {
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

    /// LAMMPS `init()`: a sample step already past restarts the schedule.
    pub fn init(&mut self, ntimestep: i64) {
        if self.nvalid < ntimestep {
            self.irepeat = 0;
            self.nvalid = self.nextvalid(ntimestep);
        }
    }

    /// Whether `ntimestep` is a sample step (an error if the timestep was reset past the
    /// schedule).
    pub fn due(&mut self, ntimestep: i64, style: &str) -> Result<bool> {
        if ntimestep < self.nvalid_last || ntimestep > self.nvalid {
            bail!("Invalid timestep reset for {}", style);
        }
        if ntimestep != self.nvalid {
            return Ok(false);
        }
        self.nvalid_last = self.nvalid;
        Ok(true)
    }

    /// Counts the sample just taken: true when it completes the Nrepeat samples of this Nfreq
    /// step (the schedule then moves to the next one).
    pub fn sampled(&mut self, ntimestep: i64) -> bool {
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return false;
        }
        self.irepeat = 0;
        self.nvalid = ntimestep + self.nfreq - (self.nrepeat - 1) * self.nevery;
        true
    }
}

/// `ave one|running|window M`: folds each Nfreq step's averages into the totals, which the
/// fix divides by `norm`.
pub struct Averager {
    pub ave: Ave,
    iwindow: usize,
    window_limit: bool,
    /// How many Nfreq averages the totals hold.
    pub norm: usize,
}

impl Averager {
    pub fn new(ave: Ave) -> Self {
        Averager {
            ave,
            iwindow: 0,
            window_limit: false,
            norm: 0,
        }
    }

    /// The window slot this Nfreq step fills.
    pub fn slot(&self) -> usize {
        self.iwindow
    }

    /// Folds `new` into `total`; `old` is this step's window slot (`ave window` only), whose
    /// value of M steps ago leaves the total once the window is full.
    pub fn fold(&self, total: &mut [f64], new: &[f64], old: Option<&mut Vec<f64>>) {
        match self.ave {
            Ave::One => total.copy_from_slice(new),
            Ave::Running => {
                for k in 0..total.len() {
                    total[k] += new[k];
                }
            }
            Ave::Window(_) => {
                let old = old.expect("window slots allocated with ave window");
                for k in 0..total.len() {
                    total[k] += new[k];
                    if self.window_limit {
                        total[k] -= old[k];
                    }
                    old[k] = new[k];
                }
            }
        }
    }

    /// After every fold of this Nfreq step: the next slot and the new `norm`.
    pub fn advance(&mut self) {
        match self.ave {
            Ave::One => self.norm = 1,
            Ave::Running => self.norm += 1,
            Ave::Window(nwindow) => {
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
    }
}
