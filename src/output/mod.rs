//! Output scheduling (LAMMPS `Output`): when thermo rows and dump snapshots are written,
//! and the end-of-run summary (`Finish`).
pub mod cite;
pub mod dump;
pub mod runinfo;
pub mod thermo;

use crate::error::Result;
use crate::lammps::Lammps;
use crate::{bail, err};
use thermo::{Item, Lost, Thermo, Val};

#[derive(Default)]
pub struct Output {
    pub thermo: Thermo,
    pub dumps: Vec<dump::Dump>,
    pub next: i64,
    pub next_thermo: i64,
    pub last_thermo: i64,
    /// The step of the last thermo row (None before the first; `last_thermo` starts at 0):
    /// `dump yaml ... thermo yes` embeds the thermo data on such steps only.
    pub thermo_step: Option<i64>,
    /// Wall-clock start of the current run (for the cpu keyword).
    pub run_start: Option<std::time::Instant>,
    pub neighbor_info_printed: bool,
    /// `-nocite`, and the citation reminders already printed.
    pub nocite: bool,
    pub cited: Vec<&'static str>,
    /// The neighbor setup last described by a `Neighbor list info` block.
    pub neigh_signature: Option<runinfo::NeighSignature>,
    /// The (bounding) box as `init` found it, before its triclinic wrap cycle: the box
    /// LAMMPS's `Neighbor::init` bins in the `Neighbor list info` block.
    pub neigh_bbox: Option<[[f64; 3]; 2]>,
    /// A full `init` preceded this setup: print the memory line (LAMMPS `Output::setup(1)`).
    pub memflag: bool,
    /// The `Minimization stats:` block of the summary of a `minimize` (set by `crate::min`).
    pub min_stats: Option<String>,
    /// The values of the last thermo row, by column (LAMMPS `Thermo::last_thermo`, for the
    /// library's `last_thermo`); None before the first row.
    pub last_row: Option<Vec<Val>>,
}

pub fn init(lmp: &mut Lammps) -> Result<()> {
    runinfo::neighbor_info(lmp, None);
    lmp.output.memflag = true;
    let box_change = lmp.domain.shrinkwrap_any();
    lmp.output.thermo.set_auto_vol(box_change);
    // validate thermo references now, as LAMMPS does at init
    // (LAMMPS reports these without the input line)
    let th = &lmp.output.thermo;
    for (id, _) in &th.slots {
        if lmp.modify.find_compute(id).is_none() {
            return Err(err!("Could not find thermo compute with ID {}", id).no_last_line());
        }
    }
    let id_of = |k: Option<usize>| k.map(|k| th.slots[k].0.clone());
    let (t, p, e) = (
        id_of(th.temp_slot),
        id_of(th.press_slot.or(th.pressv_slot)),
        id_of(th.pe_slot),
    );
    lmp.output.thermo.init_temp = t;
    lmp.output.thermo.init_press = p;
    lmp.output.thermo.init_pe = e;
    for it in lmp.output.thermo.items.clone() {
        let missing = match &it {
            Item::Fix(id, _) | Item::FixArray(id, _, _) if lmp.modify.find_fix(id).is_none() => {
                Some(format!("Could not find thermo fix ID {}", id))
            }
            Item::Var(name, _) if !lmp.vars.exists(name) => {
                Some(format!("Could not find thermo variable {}", name))
            }
            _ => None,
        };
        if let Some(m) = missing {
            return Err(err!("{}", m).no_last_line());
        }
        // LAMMPS Thermo::init: a fix's global output is current only every global_freq steps
        if let Item::Fix(id, _) | Item::FixArray(id, _, _) = &it {
            if let Some(k) = lmp.modify.find_fix(id) {
                let gf = lmp.modify.fixes[k]
                    .try_borrow()
                    .map(|b| b.global_freq())
                    .unwrap_or(1)
                    .max(1);
                if lmp.output.thermo.every % gf != 0 {
                    return Err(
                        err!("Thermo and fix {} not computed at compatible times", id)
                            .no_last_line(),
                    );
                }
            }
        }
    }
    dump::init(lmp)
}

/// Value of a thermo keyword (also used by formulas). None: not a thermo keyword.
pub fn keyword_value(lmp: &Lammps, kw: &str) -> Option<Result<Val>> {
    let d = &lmp.domain;
    let u = &lmp.update;
    let natoms = lmp.atom.natoms();
    let norm = lmp.output.thermo.norm.unwrap_or(lmp.units.style == "lj");
    let ext = |x: f64| {
        if norm && natoms > 0 {
            x / natoms as f64
        } else {
            x
        }
    };
    let v = match kw {
        "step" => Val::I(u.ntimestep),
        "elapsed" => Val::I(u.ntimestep - u.firststep),
        "elaplong" => Val::I(u.ntimestep - u.beginstep),
        "dt" => Val::F(u.dt),
        "time" => Val::F(u.time()),
        "cpu" | "tpcpu" | "spcpu" | "cpuremain" => Val::F(thermo::cpu_keyword(lmp, kw)),
        "timeremain" => Val::F(0.0),
        "part" => Val::I(0),
        "atoms" => Val::I(natoms as i64),
        "temp" => match thermo_temperature(lmp, kw) {
            Ok((t, _)) => Val::F(t),
            Err(e) => return Some(Err(e)),
        },
        "ke" | "etotal" | "econserve" => {
            let mut pe = 0.0;
            if kw != "ke" {
                match thermo_pe(lmp, kw) {
                    Ok(v) => pe = v,
                    Err(e) => return Some(Err(e)),
                }
            }
            // Thermo::compute_ke: T * dof/2 * kB of the thermo temperature compute; etotal
            // = pe + ke (granular pair styles tally no energy)
            let (t, dof) = match thermo_temperature(lmp, kw) {
                Ok(v) => v,
                Err(e) => return Some(Err(e)),
            };
            let ke = t * (0.5 * dof * lmp.units.boltz);
            // LAMMPS Thermo::compute_etotal: the normalised pe plus the normalised ke
            Val::F(if kw == "ke" {
                ext(ke)
            } else {
                ext(pe) + ext(ke)
            })
        }
        "pe" => match thermo_pe(lmp, kw) {
            Ok(v) => Val::F(ext(v)),
            Err(e) => return Some(Err(e)),
        },
        "evdwl" | "ecoul" | "epair" | "ebond" | "eangle" | "edihed" | "eimp" | "emol" | "elong" => {
            match thermo_pe(lmp, kw) {
                Ok(_) => Val::F(0.0),
                Err(e) => return Some(Err(e)),
            }
        }
        "etail" | "ecouple" => Val::F(0.0),
        "enthalpy" => {
            return Some(Err(err!(
                "thermo keyword enthalpy is not yet implemented in lmp-rs"
            )))
        }
        "press" => match thermo_pressure(lmp, kw, None) {
            Ok(p) => Val::F(p),
            Err(e) => return Some(Err(e)),
        },
        "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
            let k = ["pxx", "pyy", "pzz", "pxy", "pxz", "pyz"]
                .iter()
                .position(|s| *s == kw)
                .unwrap_or(0);
            match thermo_pressure(lmp, kw, Some(k)) {
                Ok(p) => Val::F(p),
                Err(e) => return Some(Err(e)),
            }
        }
        "vol" => Val::F(d.volume()),
        "density" => {
            let m: f64 = lmp.atom.rmass.iter().sum();
            Val::F(m / d.volume())
        }
        "lx" => Val::F(d.prd[0]),
        "ly" => Val::F(d.prd[1]),
        "lz" => Val::F(d.prd[2]),
        "xlo" => Val::F(d.boxlo[0]),
        "xhi" => Val::F(d.boxhi[0]),
        "ylo" => Val::F(d.boxlo[1]),
        "yhi" => Val::F(d.boxhi[1]),
        "zlo" => Val::F(d.boxlo[2]),
        "zhi" => Val::F(d.boxhi[2]),
        "xy" => Val::F(d.xy),
        "xz" => Val::F(d.xz),
        "yz" => Val::F(d.yz),
        "xlat" => Val::F(lmp.lattice.spacing[0]),
        "ylat" => Val::F(lmp.lattice.spacing[1]),
        "zlat" => Val::F(lmp.lattice.spacing[2]),
        "bonds" | "angles" | "dihedrals" | "impropers" => Val::I(0),
        "fmax" => {
            let mut m: f64 = 0.0;
            for f in &lmp.atom.f {
                m = m.max(f[0].abs()).max(f[1].abs()).max(f[2].abs());
            }
            Val::F(m)
        }
        "fnorm" => {
            let mut s = 0.0;
            for f in &lmp.atom.f {
                s += f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            }
            Val::F(s.sqrt())
        }
        "nbuild" => Val::I(lmp.neighbor.ncalls),
        "ndanger" => Val::I(lmp.neighbor.ndanger),
        "cella" => Val::F(d.prd[0]),
        "cellb" | "cellc" | "cellalpha" | "cellbeta" | "cellgamma" if d.triclinic => {
            // LAMMPS Thermo::compute_cell*: lengths and angles of the tilted edge vectors
            let h = &d.h;
            let lb = (h[1] * h[1] + h[5] * h[5]).sqrt();
            let lc = (h[2] * h[2] + h[3] * h[3] + h[4] * h[4]).sqrt();
            let deg = |c: f64| c.acos() * 180.0 / std::f64::consts::PI;
            Val::F(match kw {
                "cellb" => lb,
                "cellc" => lc,
                "cellalpha" => deg((h[5] * h[4] + h[1] * h[3])
                    / ((h[1] * h[1] + h[5] * h[5]) * (h[2] * h[2] + h[3] * h[3] + h[4] * h[4]))
                        .sqrt()),
                "cellbeta" => deg(h[4] / lc),
                _ => deg(h[5] / lb),
            })
        }
        "cellb" => Val::F(d.prd[1]),
        "cellc" => Val::F(d.prd[2]),
        "cellalpha" | "cellbeta" | "cellgamma" => Val::F(90.0),
        _ => return None,
    };
    if !d.box_exist {
        return Some(Err(err!(
            "Variable evaluation before simulation box is defined"
        )));
    }
    Some(Ok(v))
}

fn needs_init(kw: &str, what: &str) -> crate::error::LmpError {
    err!(
        "Thermo keyword {} in variable requires thermo to use/init {}",
        kw,
        what
    )
}

/// The compute a thermo keyword uses, as the last run's init set it (`ptr`); `what` names it
/// in LAMMPS's error for a keyword whose compute thermo does not use.
fn keyword_compute(
    lmp: &Lammps,
    ptr: &Option<String>,
    kw: &str,
    what: &str,
) -> Result<crate::modify::ComputeRef> {
    let id = ptr.as_deref().ok_or_else(|| needs_init(kw, what))?;
    let k = lmp
        .modify
        .find_compute(id)
        .ok_or_else(|| err!("Could not find thermo compute with ID {}", id))?;
    Ok(lmp.modify.computes[k].clone())
}

/// The thermo temperature compute (the style's temperature slot, see `thermo_modify temp`):
/// (T, dof).
fn thermo_temperature(lmp: &Lammps, kw: &str) -> Result<(f64, f64)> {
    let c = keyword_compute(lmp, &lmp.output.thermo.init_temp, kw, "temperature")?;
    let id = c.id().to_string();
    let group = c.temperature_group().ok_or_else(|| {
        err!(
            "Thermo temperature compute {} does not compute temperature",
            id
        )
    })?;
    let t = c
        .scalar(lmp)
        .ok_or_else(|| err!("Thermo compute {} does not compute scalar", id))??;
    Ok((t, crate::modify::compute::temperature(lmp, group).1))
}

/// The thermo pressure compute: its scalar, or element `k` (0-based) of its tensor.
fn thermo_pressure(lmp: &Lammps, kw: &str, k: Option<usize>) -> Result<f64> {
    let c = keyword_compute(lmp, &lmp.output.thermo.init_press, kw, "press")?;
    let id = c.id().to_string();
    match k {
        None => c
            .scalar(lmp)
            .ok_or_else(|| err!("Thermo compute {} does not compute scalar", id))?,
        Some(k) => {
            let v = c
                .vector(lmp)
                .ok_or_else(|| err!("Thermo compute {} does not compute vector", id))??;
            v.get(k)
                .copied()
                .ok_or_else(|| err!("Thermo compute vector is accessed out-of-range"))
        }
    }
}

/// The energy keywords need the thermo potential-energy compute: its scalar (the pair
/// styles lmp-rs has tally no energy; the fixes with `fix_modify energy yes` add theirs).
fn thermo_pe(lmp: &Lammps, kw: &str) -> Result<f64> {
    if lmp.update.eflag_global != lmp.update.ntimestep {
        bail!("Energy was not tallied on needed timestep");
    }
    let id = lmp
        .output
        .thermo
        .init_pe
        .as_ref()
        .ok_or_else(|| needs_init(kw, "potential energy"))?;
    match lmp.modify.find_compute(id) {
        Some(k) => lmp.modify.computes[k]
            .clone()
            .scalar(lmp)
            .unwrap_or(Ok(0.0)),
        None => Ok(0.0),
    }
}

/// LAMMPS `Output::Output`: the computes thermo output uses, created at start-up (and again
/// after `clear`), as if the script began with
/// `compute thermo_temp all temp`, `compute thermo_press all pressure thermo_temp`,
/// `compute thermo_pe all pe`.
pub fn create_default_computes(lmp: &mut Lammps) -> Result<()> {
    for line in [
        "thermo_temp all temp",
        "thermo_press all pressure thermo_temp",
        "thermo_pe all pe",
    ] {
        let w: Vec<String> = line.split(' ').map(String::from).collect();
        let c = crate::modify::compute::create(lmp, &w)?;
        lmp.modify.computes.push(crate::modify::Cached::wrap(c));
    }
    Ok(())
}

fn item_value(lmp: &Lammps, it: &Item) -> Result<Val> {
    match it {
        Item::Keyword(kw) => {
            keyword_value(lmp, kw).unwrap_or_else(|| Err(err!("Unknown thermo keyword {}", kw)))
        }
        Item::Compute(slot, idx) => {
            let id = &lmp.output.thermo.slots[*slot].0;
            let k = lmp
                .modify
                .find_compute(id)
                .ok_or_else(|| err!("Could not find thermo compute with ID {}", id))?;
            let c = lmp.modify.computes[k].clone();
            let v = match idx {
                None => c
                    .scalar(lmp)
                    .ok_or_else(|| err!("Thermo compute {} does not compute scalar", id))??,
                Some(i) => {
                    let v = c
                        .vector(lmp)
                        .ok_or_else(|| err!("Thermo compute {} does not compute vector", id))??;
                    *v.get(i - 1)
                        .ok_or_else(|| err!("Thermo compute vector is accessed out-of-range"))?
                }
            };
            let natoms = lmp.atom.natoms();
            let norm = lmp.output.thermo.norm.unwrap_or(lmp.units.style == "lj");
            Ok(Val::F(
                if norm
                    && natoms > 0
                    && if idx.is_none() {
                        c.extscalar()
                    } else {
                        c.extvector()
                    }
                {
                    v / natoms as f64
                } else {
                    v
                },
            ))
        }
        Item::Fix(id, idx) => {
            let k = lmp
                .modify
                .find_fix(id)
                .ok_or_else(|| err!("Could not find thermo fix ID {}", id))?;
            let f = lmp.modify.fixes[k].clone();
            let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
            let v = match idx {
                None => b
                    .scalar(lmp)
                    .ok_or_else(|| err!("Thermo fix {} does not compute scalar", id))??,
                Some(i) => b
                    .vector(lmp, *i)
                    .ok_or_else(|| err!("Thermo fix {} does not compute vector", id))??,
            };
            let natoms = lmp.atom.natoms();
            let norm = lmp.output.thermo.norm.unwrap_or(lmp.units.style == "lj");
            Ok(Val::F(
                if norm
                    && natoms > 0
                    && match idx {
                        None => b.extscalar(),
                        Some(i) => b.extvector_at(*i),
                    }
                {
                    v / natoms as f64
                } else {
                    v
                },
            ))
        }
        Item::FixArray(id, i, j) => {
            let k = lmp
                .modify
                .find_fix(id)
                .ok_or_else(|| err!("Could not find thermo fix ID {}", id))?;
            let f = lmp.modify.fixes[k].clone();
            let b = f.try_borrow().map_err(|_| err!("Fix {} is busy", id))?;
            let v = b
                .array(lmp, *i, *j)
                .ok_or_else(|| err!("Thermo fix {} does not compute array", id))??;
            Ok(Val::F(v))
        }
        Item::Var(name, idx) => {
            if let Some(i) = idx {
                // LAMMPS's Thermo::compute_variable: an index past the end gives 0
                let v = lmp.vars.compute_vector(name, lmp)?;
                return Ok(Val::F(v.get(i.wrapping_sub(1)).copied().unwrap_or(0.0)));
            }
            Ok(Val::F(crate::env::equal_variable(lmp, name)?))
        }
    }
}

/// The values of the thermo columns now, as a thermo row would print them (for `dump yaml`
/// with `thermo yes`).
pub fn thermo_values(lmp: &Lammps) -> Result<Vec<Val>> {
    let items = lmp.output.thermo.items.clone();
    items.iter().map(|it| item_value(lmp, it)).collect()
}

/// Compute and print one thermo row.
pub fn thermo_compute(lmp: &mut Lammps) -> Result<()> {
    lost_check(lmp)?;
    let items = lmp.output.thermo.items.clone();
    let mut vals = Vec::with_capacity(items.len());
    for it in &items {
        vals.push(item_value(lmp, it)?);
    }
    let cpu = thermo::elapsed(lmp);
    thermo::row(lmp, &vals, cpu);
    lmp.output.last_row = Some(vals);
    lmp.output.last_thermo = lmp.update.ntimestep;
    lmp.output.thermo_step = Some(lmp.update.ntimestep);
    lmp.output.thermo.firstflag.set(false);
    Ok(())
}

fn lost_check(lmp: &mut Lammps) -> Result<()> {
    let cur = lmp.atom.nlocal() as u64;
    let orig = lmp.atom.natoms_total;
    if cur == orig {
        return Ok(());
    }
    match lmp.output.thermo.lost {
        Lost::Error => {
            return Err(crate::error::LmpError::all(
                format!("Lost atoms: original {} current {}", orig, cur),
                file!(),
                line!(),
            )
            .no_last_line());
        }
        // LAMMPS Thermo::lost_check: one warning; later losses only update the count
        Lost::Warn if !lmp.output.thermo.lostbefore => {
            crate::warning!(lmp.console, "Lost atoms: original {} current {}", orig, cur);
            lmp.output.thermo.lostbefore = true;
        }
        Lost::Warn => {}
        Lost::Ignore => {}
    }
    lmp.atom.natoms_total = cur;
    Ok(())
}

fn next_multiple(ts: i64, every: i64) -> i64 {
    (ts / every) * every + every
}

/// LAMMPS `Output::setup`: thermo header and first row, dumps due on this step.
pub fn setup(lmp: &mut Lammps) -> Result<()> {
    lmp.output.run_start = Some(std::time::Instant::now());
    let ts = lmp.update.ntimestep;
    let last = lmp.update.laststep;
    if std::mem::take(&mut lmp.output.memflag) {
        runinfo::setup_warnings(lmp);
        runinfo::memory_line(lmp);
    }
    // LAMMPS 22 Jul 2025 computes the thermo row before it writes the dumps (seen with a
    // `random()` variable used by both: thermo draws first), so dumps see its computes
    // invoked on this step (dump extxyz's Temperature, dump yaml's thermo block)
    lmp.output.thermo.firstflag.set(true);
    lmp.output
        .thermo
        .cpu_at_start
        .set(thermo::process_cpu_seconds());
    thermo::header(lmp);
    thermo_compute(lmp)?;
    dump::setup(lmp)?;
    let every = lmp.output.thermo.every;
    lmp.output.next_thermo = if every > 0 {
        next_multiple(ts, every).min(last)
    } else {
        last
    };
    crate::restart::output_setup(lmp);
    recompute_next(lmp);
    Ok(())
}

fn recompute_next(lmp: &mut Lammps) {
    let mut next = lmp.output.next_thermo;
    if let Some(r) = crate::restart::output_next(lmp) {
        next = next.min(r);
    }
    for d in &lmp.output.dumps {
        next = next.min(d.next);
    }
    lmp.output.next = next;
}

/// LAMMPS `Output::write`: called on the step `next`.
pub fn write(lmp: &mut Lammps) -> Result<()> {
    let ts = lmp.update.ntimestep;
    // thermo first, then dumps (see `setup`)
    let thermo_due = lmp.output.next_thermo == ts;
    if thermo_due {
        thermo_compute(lmp)?;
    }
    dump::write_due(lmp)?;
    crate::restart::output_write(lmp)?;
    if thermo_due {
        let every = lmp.output.thermo.every;
        let last = lmp.update.laststep;
        lmp.output.next_thermo = if every > 0 {
            next_multiple(ts, every).min(last)
        } else {
            last
        };
    }
    recompute_next(lmp);
    Ok(())
}

/// End-of-run summary (LAMMPS `Finish::end`), see [`runinfo::finish`].
pub fn finish(lmp: &mut Lammps, nsteps: i64, t: &crate::run::Timing, full: bool) -> Result<()> {
    if lmp.output.thermo.line == thermo::LineStyle::Yaml {
        lmp.console.print("...\n");
    }
    let wall = t.total;
    let cpu = thermo::process_cpu_seconds() - lmp.output.thermo.cpu_at_start.get();
    let pct = if wall > 0.0 { cpu / wall * 100.0 } else { 0.0 };
    runinfo::finish(lmp, nsteps, t, full, pct);
    Ok(())
}
