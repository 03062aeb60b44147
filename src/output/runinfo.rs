//! The text around a run that is not thermo output: the `Neighbor list info ...` block (printed
//! when the neighbor setup changed, as LAMMPS's `Neighbor::init` does), the `Per MPI rank
//! memory allocation` line, and the end-of-run summary of LAMMPS `Finish::end` (spec
//! formats.md §5.3 and §5.7).
//!
//! The `binsize = ..., bins = ...` line is LAMMPS's (the bin size it aims for and the box over
//! it, rounded up). The memory figure is our own: an estimate of the arrays lmp-rs holds.
use crate::fmt::{self, CArg};
use crate::lammps::Lammps;
use crate::neighbor::NeighStyle;

/// What decides whether the neighbor block is printed again: the neighbor style, page
/// settings and the list requests (LAMMPS compares the same things; cutoffs do not count).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NeighSignature {
    pub style: String,
    pub one: i64,
    pub page: i64,
    pub triclinic: bool,
    pub requests: Vec<Request>,
}

/// One neighbor-list request, described as LAMMPS prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// `pair granular`, `compute pair/local`, `command delete_atoms`
    pub owner: String,
    pub perpetual: bool,
    pub full: bool,
    pub size: bool,
    pub history: bool,
}

/// The neighbor-list requests of the current setup: an optional command request (e.g.
/// `delete_atoms overlap`), then the pair style, then computes that need a list.
pub fn requests(lmp: &Lammps, command: Option<&str>) -> Vec<Request> {
    let mut out = vec![];
    if let Some(c) = command {
        out.push(Request {
            owner: format!("command {}", c),
            perpetual: false,
            full: true,
            size: false,
            history: false,
        });
    }
    let granular = match &lmp.pair {
        Some(p) => {
            let size = p.style != crate::force::pair::Style::Zero;
            out.push(Request {
                owner: format!("pair {}", p.style_name),
                perpetual: true,
                full: false,
                size,
                history: p.history_size() > 0,
            });
            size
        }
        None => false,
    };
    for c in &lmp.modify.computes {
        let st = c.style();
        if matches!(st, "pair/local" | "contact/atom" | "coord/atom") {
            out.push(Request {
                owner: format!("compute {}", st),
                perpetual: false,
                full: st == "coord/atom",
                size: st != "coord/atom" && (granular || st == "contact/atom"),
                history: false,
            });
        }
    }
    out
}

pub fn signature(lmp: &Lammps, command: Option<&str>) -> NeighSignature {
    let n = &lmp.neighbor;
    NeighSignature {
        style: format!("{:?}", n.style),
        one: n.one,
        page: n.page,
        triclinic: lmp.domain.triclinic,
        requests: requests(lmp, command),
    }
}

/// Ghost-atom cutoff: the master neighbor cutoff or the user's `comm_modify cutoff`.
pub fn cutghost(lmp: &Lammps) -> f64 {
    lmp.neighbor.cutneighmax.max(lmp.comm.cutghostuser)
}

/// LAMMPS `Neighbor::print_pairwise_info`: the bin size it aims for (the `neigh_modify
/// binsize` if given, else half the master cutoff for style bin or half the smallest type-pair
/// cutoff for style multi; the box's x extent when that is zero) and, per dimension, the
/// extent of the (bounding) box over that size rounded up. In 2d the z count is whatever the
/// box's z extent gives; `bins` are doubles printed with `%g`.
fn bins(lmp: &Lammps) -> (f64, [f64; 3]) {
    let [lo, hi] = lmp.output.neigh_bbox.unwrap_or_else(|| bbox(lmp));
    let bbox = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let n = &lmp.neighbor;
    let mut binsize = if n.binsize_user != 0.0 {
        n.binsize_user
    } else if n.style == NeighStyle::Multi {
        0.5 * cutneighmin(lmp)
    } else {
        0.5 * n.cutneighmax
    };
    if binsize == 0.0 {
        binsize = bbox[0];
    }
    let nb = [
        (bbox[0] / binsize).ceil(),
        (bbox[1] / binsize).ceil(),
        (bbox[2] / binsize).ceil(),
    ];
    (binsize, nb)
}

/// The box LAMMPS bins over: the box, or the bounding box of a triclinic one.
pub fn bbox(lmp: &Lammps) -> [[f64; 3]; 2] {
    let d = &lmp.domain;
    if d.triclinic {
        [d.boxlo_bound, d.boxhi_bound]
    } else {
        [d.boxlo, d.boxhi]
    }
}

/// LAMMPS `cutneighmin`: the smallest (pair cutoff + skin) over all type pairs.
fn cutneighmin(lmp: &Lammps) -> f64 {
    let t = &lmp.neighbor.cutneighsq;
    let nt1 = (t.len() as f64).sqrt() as usize;
    let mut m = f64::INFINITY;
    for i in 1..nt1 {
        for j in 1..nt1 {
            m = m.min(t[i * nt1 + j].sqrt());
        }
    }
    if m.is_finite() {
        m
    } else {
        lmp.neighbor.cutneighmax
    }
}

/// Print the `Neighbor list info ...` block if the neighbor setup changed since the last one.
/// `command` names a command that builds its own occasional list (`delete_atoms`).
pub fn neighbor_info(lmp: &mut Lammps, command: Option<&str>) {
    let sig = signature(lmp, command);
    if lmp.output.neigh_signature.as_ref() == Some(&sig) {
        return;
    }
    // LAMMPS archives the requests of this setup, a command's own list included: the next
    // run, without that list, differs and prints the block again
    lmp.output.neigh_signature = Some(sig.clone());
    if sig.requests.is_empty() {
        return;
    }
    let n = &lmp.neighbor;
    let yn = |b: bool| if b { "yes" } else { "no" };
    let mut s = String::from("Neighbor list info ...\n");
    s.push_str(&format!(
        "  update: every = {} steps, delay = {} steps, check = {}\n",
        n.every,
        n.delay,
        yn(n.check)
    ));
    s.push_str(&format!(
        "  max neighbors/atom: {}, page size: {}\n",
        n.one, n.page
    ));
    s.push_str(&format!(
        "  master list distance cutoff = {}\n",
        fmt::fmt_g(n.cutneighmax, 8)
    ));
    s.push_str(&format!(
        "  ghost atom cutoff = {}\n",
        fmt::fmt_g(cutghost(lmp), 8)
    ));
    if n.style != NeighStyle::Nsq {
        let (bs, nb) = bins(lmp);
        s.push_str(&format!(
            "  binsize = {}, bins = {} {} {}\n",
            fmt::fmt_g(bs, 8),
            fmt::fmt_g(nb[0], 6),
            fmt::fmt_g(nb[1], 6),
            fmt::fmt_g(nb[2], 6)
        ));
    }
    let nperp = sig.requests.iter().filter(|r| r.perpetual).count();
    s.push_str(&format!(
        "  {} neighbor lists, perpetual/occasional/extra = {} {} 0\n",
        sig.requests.len(),
        nperp,
        sig.requests.len() - nperp
    ));
    let newton = lmp.newton_pair;
    let dim = if lmp.domain.dimension == 2 {
        "2d"
    } else {
        "3d"
    };
    let tri = if lmp.domain.triclinic { "/tri" } else { "" };
    for (k, r) in sig.requests.iter().enumerate() {
        let mut attr = String::from(if r.full { "full" } else { "half" });
        attr.push_str(if newton {
            ", newton on"
        } else {
            ", newton off"
        });
        if r.size {
            attr.push_str(", size");
        }
        if r.history {
            attr.push_str(", history");
        }
        let half = if r.full { "full" } else { "half" };
        let size = if r.size { "/size" } else { "" };
        let (method, bin) = match n.style {
            NeighStyle::Bin => ("bin", "standard"),
            NeighStyle::Multi => ("multi", "multi"),
            NeighStyle::Nsq => ("nsq", "none"),
        };
        let atomonly = if n.style == NeighStyle::Nsq {
            ""
        } else {
            "/atomonly"
        };
        let nt = if r.full {
            ""
        } else if newton {
            "/newton"
        } else {
            "/newtoff"
        };
        let stencil = if n.style == NeighStyle::Nsq {
            "none".to_string()
        } else {
            // a half list with newton off is built from a full stencil (LAMMPS's NStencil choice)
            let st = if r.full || !newton { "full" } else { half };
            format!("{}/{}/{}{}", st, method, dim, tri)
        };
        s.push_str(&format!(
            "  ({}) {}, {}\n      attributes: {}\n      pair build: {}{}/{}{}{}{}\n      stencil: {}\n      bin: {}\n",
            k + 1,
            r.owner,
            if r.perpetual { "perpetual" } else { "occasional" },
            attr,
            half,
            size,
            method,
            atomonly,
            nt,
            tri,
            stencil,
            bin
        ));
    }
    lmp.console.print(&s);
}

/// Warnings of LAMMPS's `Verlet::init`, printed at the very start of a run's init.
pub fn init_warnings(lmp: &mut Lammps) {
    let integrating = lmp.modify.fixes.iter().any(|f| {
        f.borrow().mask() & (crate::modify::INITIAL_INTEGRATE | crate::modify::FINAL_INTEGRATE) != 0
    });
    if !integrating {
        crate::warning!(
            lmp.console,
            "No fixes with time integration, atoms won't move"
        );
    }
}

/// Warnings of the setup pass (`Atom::setup_sort_bins`, `Comm::setup`), which LAMMPS prints
/// between `Setting up Verlet run ...` and the memory line.
pub fn setup_warnings(lmp: &mut Lammps) {
    if lmp.atom.sortfreq > 0 && lmp.atom.sortbin == 0.0 && lmp.neighbor.cutneighmax == 0.0 {
        crate::warning!(
            lmp.console,
            "No pairwise cutoff or binsize set. Atom sorting therefore disabled."
        );
        // as in LAMMPS, sorting stays off from now on
        lmp.atom.sortfreq = 0;
    }
    if cutghost(lmp) == 0.0 {
        crate::warning!(
            lmp.console,
            "Communication cutoff is 0.0. No ghost atoms will be generated. Energies and forces may be wrong and atoms may get lost."
        );
    }
}

/// Bytes lmp-rs holds for atoms, the neighbor list with its history, and dumps' buffers.
pub fn memory_bytes(lmp: &Lammps) -> f64 {
    let a = &lmp.atom;
    // x v f omega torque (3 doubles each), radius rmass (1 double), tag (i64), type (usize),
    // mask (u32), image (3 i32)
    let per_atom = 5.0 * 24.0 + 16.0 + 8.0 + 8.0 + 4.0 + 12.0;
    let nmax = a.x.capacity().max(a.nlocal()) as f64;
    let l = &lmp.neighbor.list;
    let g = &lmp.neighbor.ghosts;
    let pairs = l.pairs.capacity() as f64 * 4.0
        + l.firstneigh.capacity() as f64 * 4.0
        + l.history.capacity() as f64 * 8.0
        + l.touch.capacity() as f64
        + (l.itag.capacity() + l.jtag.capacity()) as f64 * 8.0
        + g.x.capacity() as f64 * 72.0
        + g.src.capacity() as f64 * 8.0;
    let xhold = lmp.neighbor.xhold.capacity() as f64 * 24.0;
    nmax * per_atom + pairs + xhold
}

/// `Per MPI rank memory allocation (min/avg/max) = X | X | X Mbytes`.
pub fn memory_line(lmp: &mut Lammps) {
    let mb = memory_bytes(lmp) / 1024.0 / 1024.0;
    let g = fmt::fmt_g(mb, 4);
    lmp.console.print(&format!(
        "Per MPI rank memory allocation (min/avg/max) = {} | {} | {} Mbytes\n",
        g, g, g
    ));
}

/// Number of ghost atoms of the last neighbor build: the images `Comm::borders` made (per
/// collection cutoffs in comm mode multi), none without a pair style.
pub fn nghost(lmp: &Lammps) -> usize {
    if lmp.neighbor.xhold.is_empty() || lmp.pair.is_none() {
        return 0;
    }
    lmp.neighbor.nghost()
}

/// `Performance:` line of LAMMPS `Finish::end` for `units lj` (LAMMPS prints none for si and
/// cgs, the other unit styles lmp-rs has).
fn performance(lmp: &Lammps, nsteps: i64, loop_time: f64) -> String {
    let t_step = loop_time / nsteps as f64;
    let step_t = 1.0 / t_step;
    let tau_day = 24.0 * 3600.0 / t_step * lmp.update.dt;
    let aps = step_t * lmp.atom.natoms() as f64;
    let (v, unit) = if aps < 10000.0 {
        (aps, "atom-step/s")
    } else if aps < 10000000.0 {
        (aps / 1000.0, "katom-step/s")
    } else if aps < 10000000000.0 {
        (aps / 1000000.0, "Matom-step/s")
    } else {
        (aps / 1000000000.0, "Gatom-step/s")
    };
    format!(
        "Performance: {} tau/day, {} timesteps/s, {} {}\n",
        fmt::fmt_f(tau_day, 3),
        fmt::fmt_f(step_t, 3),
        fmt::fmt_f(v, 3),
        unit
    )
}

fn g10(x: f64) -> String {
    fmt::sprintf("%-10.5g", &[CArg::Float(x)]).unwrap_or_default()
}

/// Timers of one run, in seconds.
pub use crate::run::Timing;

/// Threads of this world's contact loop in the run now ending (and the count starts over for
/// the next run): the most that one force computation used. lmp-rs's threads are rayon's
/// (`RAYON_NUM_THREADS`), used only for neighbor lists of at least
/// `LMP_RS_PARALLEL_MIN_PAIRS` pairs, so a small system reports 1 whatever the pool size,
/// as it ran; LAMMPS reports its OpenMP threads here.
fn threads_used(lmp: &mut Lammps) -> usize {
    match lmp.pair.as_mut() {
        Some(p) => std::mem::take(&mut p.scratch.threads_used).max(1),
        None => 1,
    }
}

/// `  PX by PY by PZ MPI processor grid`, the line `create_box`, `read_data` and
/// `read_restart` print: LAMMPS's choice (`ProcMap::onelevel_grid`) of the grid over this
/// world's ranks that has the least inter-processor surface for the box (first best in
/// LAMMPS's factor order; pz = 1 in 2d); the ranks of a world the frozen-bed engine spreads
/// its runs over count (`mpiexec -np 2 lmp-rs`: 2).
/// A `processors` grid that does not fit the world's ranks is LAMMPS's error here.
pub fn procgrid_line(lmp: &Lammps) -> crate::error::Result<String> {
    let n = lmp.vars.place().world.size().max(1);
    let d = &lmp.domain;
    let (lx, ly, lz) = (
        d.boxhi[0] - d.boxlo[0],
        d.boxhi[1] - d.boxlo[1],
        d.boxhi[2] - d.boxlo[2],
    );
    let user = lmp.comm.user_procgrid;
    let Some((px, py, pz)) = procgrid_user(n, [lx * ly, lx * lz, ly * lz], d.dimension == 2, user)
    else {
        crate::bail!("Could not create 3d grid of processors");
    };
    Ok(format!("  {} by {} by {} MPI processor grid", px, py, pz))
}

#[cfg(test)]
fn procgrid(n: usize, area: [f64; 3], two_d: bool) -> (usize, usize, usize) {
    procgrid_user(n, area, two_d, [0; 3]).expect("a free grid always fits")
}

/// The best grid among those that match the user's `processors` values (0 = any).
fn procgrid_user(
    n: usize,
    area: [f64; 3],
    two_d: bool,
    user: [usize; 3],
) -> Option<(usize, usize, usize)> {
    let fits = |v: usize, u: usize| u == 0 || v == u;
    let mut best = None;
    let mut bestsurf = f64::INFINITY;
    for i in (1..=n).filter(|i| n % i == 0) {
        let nyz = n / i;
        for j in (1..=nyz).filter(|j| nyz % j == 0) {
            let k = nyz / j;
            if (two_d && k != 1) || !fits(i, user[0]) || !fits(j, user[1]) || !fits(k, user[2]) {
                continue;
            }
            let surf =
                area[0] / (i * j) as f64 + area[1] / (i * k) as f64 + area[2] / (j * k) as f64;
            if best.is_none() || surf < bestsurf {
                bestsurf = surf;
                best = Some((i, j, k));
            }
        }
    }
    best
}

#[cfg(test)]
mod grid_tests {
    #[test]
    fn grids_as_lammps() {
        let cube = [1.0, 1.0, 1.0];
        assert_eq!(super::procgrid(1, cube, false), (1, 1, 1));
        assert_eq!(super::procgrid(8, cube, false), (2, 2, 2));
        assert_eq!(super::procgrid(2, cube, false), (1, 1, 2));
        // long in x: cut x
        assert_eq!(super::procgrid(2, [4.0, 4.0, 1.0], false), (2, 1, 1));
        assert_eq!(super::procgrid(4, cube, true), (2, 2, 1));
    }
}

/// End-of-run summary (LAMMPS `Finish::end`). `full = false` (`run N post no`): only the
/// `Loop time` line.
pub fn finish(lmp: &mut Lammps, nsteps: i64, t: &Timing, full: bool, cpu_pct: f64) {
    let natoms = lmp.atom.natoms();
    let tasks = lmp.vars.place().world.size();
    let threads = threads_used(lmp);
    let mut s = format!(
        "Loop time of {} on {} procs for {} steps with {} atoms\n\n",
        fmt::fmt_g(t.total, 6),
        tasks * threads,
        nsteps,
        natoms
    );
    if !full {
        lmp.console.print(&s);
        return;
    }
    if nsteps > 0 && t.total > 0.0 && lmp.units.style == "lj" {
        s.push_str(&performance(lmp, nsteps, t.total));
    }
    s.push_str(&format!(
        "{}% CPU use with {} MPI tasks x {} OpenMP threads\n\n",
        fmt::fmt_f(cpu_pct, 1),
        tasks,
        threads
    ));
    if let Some(m) = &lmp.output.min_stats {
        s.push_str(m);
    }
    s.push_str("MPI task timing breakdown:\n");
    s.push_str("Section |  min time  |  avg time  |  max time  |%varavg| %total\n");
    s.push_str("---------------------------------------------------------------\n");
    let other = (t.total - t.pair - t.neigh - t.comm - t.output - t.modify).max(0.0);
    let pct = |v: f64| {
        if t.total > 0.0 {
            v / t.total * 100.0
        } else {
            0.0
        }
    };
    // over the ranks of the world (every rank calls this): min, average, max, and the
    // spread about the average in percent (LAMMPS's %varavg)
    let world = lmp.vars.place().world.clone();
    let secs = [t.pair, t.neigh, t.comm, t.output, t.modify];
    let (mut lo, mut hi, mut sum) = (secs.to_vec(), secs.to_vec(), secs.to_vec());
    let mut sq: Vec<f64> = secs.iter().map(|v| v * v).collect();
    if world.size() > 1 {
        world.min_f64(&mut lo);
        world.max_f64(&mut hi);
        world.sum_f64(&mut sum);
        world.sum_f64(&mut sq);
    }
    let nr = world.size().max(1) as f64;
    for (k, name) in ["Pair", "Neigh", "Comm", "Output", "Modify"]
        .iter()
        .enumerate()
    {
        let (avg, avg_sq) = (sum[k] / nr, sq[k] / nr);
        let var = if avg > 0.0 && avg_sq > avg * avg {
            100.0 * (avg_sq - avg * avg).sqrt() / avg
        } else {
            0.0
        };
        s.push_str(&format!(
            "{:<8}| {} | {} | {} |{:>6} |{:>6}\n",
            name,
            g10(lo[k]),
            g10(avg),
            g10(hi[k]),
            fmt::fmt_f(var, 1),
            fmt::fmt_f(pct(avg), 2)
        ));
    }
    s.push_str(&format!(
        "Other   |            | {} |            |       |{:>6}\n\n",
        g10(other),
        fmt::fmt_f(pct(other), 2)
    ));
    let nlocal = lmp.atom.nlocal();
    let npairs = lmp.neighbor.list.pairs.len();
    let stat = |name: &str, v: f64| -> String {
        let vs = fmt::fmt_g(v, 8);
        format!(
            "{}{:>w$} ave {:>11} max {:>11} min\nHistogram: 1 0 0 0 0 0 0 0 0 0\n",
            name,
            vs,
            vs,
            vs,
            w = 22 - name.len()
        )
    };
    s.push_str(&stat("Nlocal:", nlocal as f64));
    s.push_str(&stat("Nghost:", nghost(lmp) as f64));
    s.push_str(&stat("Neighs:", npairs as f64));
    s.push('\n');
    s.push_str(&format!("Total # of neighbors = {}\n", npairs));
    if natoms > 0 {
        let ave = npairs as f64 / natoms as f64;
        s.push_str(&format!("Ave neighs/atom = {}\n", fmt::fmt_g(ave, 8)));
    }
    s.push_str(&format!("Neighbor list builds = {}\n", lmp.neighbor.ncalls));
    if lmp.neighbor.check {
        s.push_str(&format!("Dangerous builds = {}\n", lmp.neighbor.ndanger));
    } else {
        s.push_str("Dangerous builds not checked\n");
    }
    lmp.console.print(&s);
}
