//! The `rerun` command (LAMMPS `Rerun`): re-evaluate dump snapshots with `read_dump`'s
//! machinery (`super::read_dump`), one minimal setup per snapshot.
use crate::commands::read_dump::process;
use crate::commands::read_dump::reset_timestep;
use crate::commands::read_dump::ReadDump;
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify;
use crate::{args, bail, err};
use std::time::Instant;

/// `Verlet::setup_minimal(1)`: wrap, exchange, neighbor build, forces (no history update),
/// fix setup; no atom sort and nothing printed.
fn setup_minimal(lmp: &mut Lammps) -> Result<()> {
    let sortfreq = lmp.atom.sortfreq;
    lmp.atom.sortfreq = 0;
    let r = crate::run::reneighbor(lmp, true);
    lmp.atom.sortfreq = sortfreq;
    r?;
    lmp.neighbor.ncalls = 0;
    lmp.atom.clear_forces();
    let fixes = lmp.modify.fixes.clone();
    for f in &fixes {
        let mut b = f.borrow_mut();
        if b.mask() & modify::PRE_FORCE != 0 {
            b.setup_pre_force(lmp)?;
        }
    }
    crate::force::pair::compute(lmp, false)?;
    for f in &fixes {
        f.borrow_mut().setup(lmp)?;
    }
    Ok(())
}

/// `rerun file1 file2 ... [first N] [last N] [every N] [skip N] [start N] [stop N]
/// [post yes|no] dump field ... [keyword value ...]`.
pub fn rerun(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Rerun command before simulation box is defined");
    }
    if w.len() < 2 {
        bail!("Illegal rerun command: missing argument(s)");
    }
    const KEYS: &[&str] = &[
        "first", "last", "every", "skip", "start", "stop", "post", "dump",
    ];
    let nfile = w
        .iter()
        .position(|s| KEYS.contains(&s.as_str()))
        .unwrap_or(w.len());
    if nfile == 0 || nfile == w.len() {
        bail!("Illegal rerun command");
    }
    let mut first = 0i64;
    let mut last = i64::MAX - 1;
    let mut nevery = 0i64;
    let mut nskip = 1i64;
    let mut start: Option<i64> = None;
    let mut stop: Option<i64> = None;
    let mut post = false;
    let mut iarg = nfile;
    while iarg < w.len() {
        if w[iarg] == "dump" {
            break;
        }
        let v = w
            .get(iarg + 1)
            .ok_or_else(|| err!("Illegal rerun {} command: missing argument(s)", w[iarg]))?;
        match w[iarg].as_str() {
            "first" => {
                first = args::inumeric(v)?;
                if first < 0 {
                    bail!("Illegal rerun first value: {}", first);
                }
            }
            "last" => {
                last = args::inumeric(v)?;
                if last < 0 {
                    bail!("Illegal rerun last value: {}", last);
                }
            }
            "every" => {
                nevery = args::inumeric(v)?;
                if nevery < 0 {
                    bail!("Illegal rerun every value: {}", nevery);
                }
            }
            "skip" => {
                nskip = args::inumeric(v)?;
                if nskip <= 0 {
                    bail!("Illegal rerun skip value: {}", nskip);
                }
            }
            "start" => {
                let s = args::inumeric(v)?;
                if s < 0 {
                    bail!("Illegal rerun start value: {}", s);
                }
                start = Some(s);
            }
            "stop" => {
                let s = args::inumeric(v)?;
                if s < 0 {
                    bail!("Illegal rerun stop value: {}", s);
                }
                stop = Some(s);
            }
            "post" => post = args::logical(v)?,
            k => bail!("Unknown rerun keyword: {}", k),
        }
        iarg += 2;
    }
    let nremain = w.len().saturating_sub(iarg + 1);
    if iarg >= w.len() || nremain == 0 {
        bail!("Illegal rerun command: missing dump keyword and fields");
    }
    if first > last {
        bail!("Illegal rerun command: first > last");
    }
    if let (Some(a), Some(b)) = (start, stop) {
        if a > b {
            bail!("Illegal rerun command: start > stop");
        }
    }
    let mut rd = ReadDump::parse(lmp, w[..nfile].to_vec(), &w[iarg + 1..])?;
    let u = &mut lmp.update;
    u.firststep = start.unwrap_or(first);
    u.beginstep = u.firststep;
    u.laststep = stop.unwrap_or(last);
    u.endstep = u.laststep;
    // rerun's init is a run's (Update::whichflag set): Verlet::init warns as for a run
    crate::output::runinfo::init_warnings(lmp);
    crate::run::init(lmp)?;
    let t0 = Instant::now();
    let Some(mut frame) = rd.seek(first, false)? else {
        bail!("Rerun dump file does not contain requested snapshot");
    };
    // LAMMPS keeps contact history in per-atom arrays filled at the end of the last run
    // (fix neigh/history post_run) and does not refill them during setup, so every
    // snapshot starts from the history of the end of the previous run.
    let history = lmp.neighbor.list.clone();
    let mut ndump = 0i64;
    let mut firstflag = true;
    crate::run::exact_on_one_rank(lmp, "rerun runs on the exact engine")?;
    crate::run::begin_run(lmp, crate::run::Moving::All);
    let r = (|| -> Result<()> {
        loop {
            ndump += 1;
            let lay = rd.layout(lmp, &frame)?;
            let step = frame.timestep;
            reset_timestep(lmp, step, true)?;
            process(lmp, &rd, &frame, &lay)?;
            let fixes = lmp.modify.fixes.clone();
            for f in &fixes {
                f.borrow_mut().init(lmp)?;
            }
            lmp.neighbor.list = history.clone();
            setup_minimal(lmp)?;
            // LAMMPS Rerun: modify->addstep_compute_all(step) makes every compute current
            // on each snapshot, so setup_minimal's ev_set tallies energy (default thermo)
            lmp.update.eflag_global = step;
            for f in &fixes {
                let every = f.borrow().nevery();
                if f.borrow().mask() & modify::END_OF_STEP != 0 && every > 0 && step % every == 0 {
                    f.borrow_mut().end_of_step(lmp)?;
                }
            }
            if firstflag {
                crate::output::setup(lmp)?;
                lmp.update.first_run_done = true;
            } else {
                crate::output::write(lmp)?;
            }
            firstflag = false;
            match rd.next(step, last, nevery, nskip)? {
                Some(f) => {
                    if let Some(s) = stop.filter(|&s| f.timestep > s) {
                        bail!(
                            "Read rerun dump file timestep {} > specified stop {}",
                            f.timestep,
                            s
                        );
                    }
                    frame = f;
                }
                None => break,
            }
        }
        // thermo output on the last snapshot
        let ts = lmp.update.ntimestep;
        if lmp.output.last_thermo != ts {
            lmp.output.next_thermo = ts;
            crate::output::write(lmp)?;
        }
        Ok(())
    })();
    lmp.update.run_active = false;
    r?;
    crate::run::post_run(lmp)?;
    let timing = crate::run::Timing {
        total: t0.elapsed().as_secs_f64(),
        ..Default::default()
    };
    crate::output::finish(lmp, ndump, &timing, post)?;
    crate::run::end_run(lmp);
    Ok(())
}
