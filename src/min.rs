//! `minimize etol ftol maxiter maxeval`, `min_style`, `min_modify`: energy minimization by
//! conjugate gradients with LAMMPS's line searches (LAMMPS `Minimize`, `Min`, `MinCG`,
//! `MinLineSearch`, 22 Jul 2025).
//!
//! Room: owns the minimizer settings and one minimization: setup (reneighbor, forces, first
//! thermo row), the Polak-Ribiere CG iterations with the line search along the search
//! direction, the final output and the `Minimization stats` block of the run summary. Forces
//! come from the pair style and from fixes that act during minimization (`Fix::min_setup`,
//! `Fix::min_post_force`); the time integrators are not called.
//!
//! Energies: the pair styles of lmp-rs (granular contact models) have no potential energy,
//! and no fix contributes one, so the minimized energy is 0 throughout, as LAMMPS reports for
//! the same input. The line searches then never see an energy decrease and end with
//! "linesearch alpha is zero" or "quadratic factors are zero" after restoring the start
//! positions, exactly as LAMMPS's do.
//!
//! The per-atom vectors of the line search (start positions, gradient, search direction) are
//! kept by atom tag, so a reneighboring sort (which permutes local indices) carries them along
//! as LAMMPS's `FixMinimize` arrays migrate with their atoms. Sums run over atoms in local
//! order, coordinate by coordinate, as LAMMPS's flat `x[0]` loops do.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::modify::FixRef;
use crate::{args, bail};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    Backtrack,
    Quadratic,
    Forcezero,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormStyle {
    Two,
    Max,
    Inf,
}

/// `min_style` and `min_modify` settings.
#[derive(Debug, Clone)]
pub struct MinParams {
    pub style: String,
    pub dmax: f64,
    pub line: LineStyle,
    pub norm: NormStyle,
}

impl Default for MinParams {
    fn default() -> Self {
        MinParams {
            style: "cg".into(),
            dmax: 0.1,
            line: LineStyle::Quadratic,
            norm: NormStyle::Two,
        }
    }
}

/// Why the iterations stopped (LAMMPS's stop conditions, in its order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stop {
    MaxIter,
    MaxEval,
    Etol,
    Ftol,
    Downhill,
    ZeroAlpha,
    ZeroForce,
    ZeroQuad,
    Timeout,
}

impl Stop {
    fn text(self) -> &'static str {
        match self {
            Stop::MaxIter => "max iterations",
            Stop::MaxEval => "max force evaluations",
            Stop::Etol => "energy tolerance",
            Stop::Ftol => "force tolerance",
            Stop::Downhill => "search direction is not downhill",
            Stop::ZeroAlpha => "linesearch alpha is zero",
            Stop::ZeroForce => "forces are zero",
            Stop::ZeroQuad => "quadratic factors are zero",
            Stop::Timeout => "walltime limit reached",
        }
    }
}

const ALPHA_MAX: f64 = 1.0;
const ALPHA_REDUCE: f64 = 0.5;
const BACKTRACK_SLOPE: f64 = 0.4;
const QUADRATIC_TOL: f64 = 0.1;
const EMACH: f64 = 1.0e-8;
const EPS_QUAD: f64 = 1.0e-28;
const EPS_ENERGY: f64 = 1.0e-8;

/// `min_style cg` (the only style lmp-rs has).
pub fn min_style(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() != 1 {
        bail!("Illegal min_style command");
    }
    match words[0].as_str() {
        "cg" => lmp.min.style = "cg".into(),
        s @ ("sd" | "hftn" | "fire" | "quickmin" | "fire/old" | "spin" | "spin/cg"
        | "spin/lbfgs") => bail!("min_style {} is not yet implemented in lmp-rs", s),
        s => bail!("Unrecognized min_style {}", s),
    }
    Ok(())
}

/// `min_modify dmax D | line backtrack|quadratic|forcezero | norm two|max|inf`; the damped
/// dynamics parameters (fire/quickmin) are refused since those styles are not available.
pub fn min_modify(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.is_empty() {
        bail!("Illegal min_modify command");
    }
    let mut i = 0;
    while i < words.len() {
        let v = match words.get(i + 1) {
            Some(v) => v.as_str(),
            None => bail!("Illegal min_modify command"),
        };
        match words[i].as_str() {
            "dmax" => lmp.min.dmax = args::numeric(v)?,
            "line" => {
                lmp.min.line = match v {
                    "backtrack" => LineStyle::Backtrack,
                    "quadratic" => LineStyle::Quadratic,
                    "forcezero" => LineStyle::Forcezero,
                    "spin_cubic" | "spin_none" => {
                        bail!("min_modify line {} is not yet implemented in lmp-rs", v)
                    }
                    _ => bail!("Illegal min_modify command"),
                }
            }
            "norm" => {
                lmp.min.norm = match v {
                    "two" => NormStyle::Two,
                    "max" => NormStyle::Max,
                    "inf" => NormStyle::Inf,
                    _ => bail!("Illegal min_modify command"),
                }
            }
            "delaystep" | "dtgrow" | "dtshrink" | "alpha0" | "alphashrink" | "tmax" | "tmin"
            | "halfstepback" | "initialdelay" | "vdfmax" | "integrator" | "abcfire"
            | "discrete_factor" | "alpha_damp" => bail!(
                "min_modify {} (damped dynamics minimizers) is not yet implemented in lmp-rs",
                words[i]
            ),
            w => bail!("Illegal min_modify command: {}", w),
        }
        i += 2;
    }
    Ok(())
}

/// One minimization's working state (LAMMPS `Min` + `MinLineSearch` members).
struct Minimizer {
    dmax: f64,
    line: LineStyle,
    norm: NormStyle,
    normflag: bool,
    natoms: f64,
    /// Line-search vectors by atom tag: start positions, gradient, search direction.
    x0: Vec<[f64; 3]>,
    g: Vec<[f64; 3]>,
    h: Vec<[f64; 3]>,
    ecurrent: f64,
    eprevious: f64,
    alpha_final: f64,
    niter: i64,
    neval: i64,
    max_eval: i64,
    etol: f64,
    ftol: f64,
    fixes: Vec<FixRef>,
}

/// Sum over owned atoms in local order, coordinate by coordinate.
fn dot_local(lmp: &Lammps, mut term: impl FnMut(usize, usize) -> f64) -> f64 {
    let mut s = 0.0;
    for i in 0..lmp.atom.nlocal() {
        for d in 0..3 {
            s += term(i, d);
        }
    }
    s
}

impl Minimizer {
    fn slot(lmp: &Lammps, i: usize) -> usize {
        lmp.atom.tag[i] as usize
    }

    fn ensure_len(&mut self, lmp: &Lammps) {
        let n = lmp.atom.tag.iter().copied().max().unwrap_or(0).max(0) as usize + 1;
        if self.x0.len() < n {
            self.x0.resize(n, [0.0; 3]);
            self.g.resize(n, [0.0; 3]);
            self.h.resize(n, [0.0; 3]);
        }
    }

    /// The potential energy (none for the granular pair styles; see the module doc).
    fn energy(&self) -> f64 {
        let e = 0.0;
        if self.normflag {
            e / self.natoms
        } else {
            e
        }
    }

    /// LAMMPS `Min::energy_force`: reneighbor if due, forces, minimization fixes.
    fn energy_force(&mut self, lmp: &mut Lammps, resetflag: bool) -> Result<f64> {
        // every force evaluation of a minimization tallies the energy
        lmp.update.eflag_global = lmp.update.ntimestep;
        let nflag = lmp.neighbor.decide(&lmp.atom.x);
        if nflag {
            crate::run::reneighbor(lmp, false)?;
        }
        lmp.atom.clear_forces();
        crate::force::pair::compute(lmp, true)?;
        for f in &self.fixes {
            f.borrow_mut().min_post_force(lmp)?;
        }
        let energy = self.energy();
        if nflag {
            self.ensure_len(lmp);
            if resetflag {
                self.reset_coords(lmp);
            }
        }
        Ok(energy)
    }

    /// LAMMPS `FixMinimize::reset_coords`: start positions of atoms wrapped by the periodic
    /// boundaries move by the same period.
    fn reset_coords(&mut self, lmp: &Lammps) {
        for i in 0..lmp.atom.nlocal() {
            let k = Self::slot(lmp, i);
            let x = lmp.atom.x[i];
            let x0 = self.x0[k];
            let d0 = [x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]];
            let mut d = d0;
            lmp.domain.minimum_image(&mut d);
            for c in 0..3 {
                if d[c] != d0[c] {
                    self.x0[k][c] = x[c] - d[c];
                }
            }
        }
    }

    fn fnorm_sqr(&self, lmp: &Lammps) -> f64 {
        let f = &lmp.atom.f;
        dot_local(lmp, |i, d| f[i][d] * f[i][d])
    }

    /// Largest squared force component (LAMMPS `fnorm_inf`).
    fn fnorm_inf(&self, lmp: &Lammps) -> f64 {
        let mut m: f64 = 0.0;
        for f in &lmp.atom.f {
            for c in f {
                m = (c * c).max(m);
            }
        }
        m
    }

    /// Largest squared per-atom force (LAMMPS `fnorm_max`).
    fn fnorm_max(&self, lmp: &Lammps) -> f64 {
        let mut m: f64 = 0.0;
        for f in &lmp.atom.f {
            let s = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            m = s.max(m);
        }
        m
    }

    fn f_dot_h(&self, lmp: &Lammps) -> f64 {
        let f = &lmp.atom.f;
        dot_local(lmp, |i, d| f[i][d] * self.h[Self::slot(lmp, i)][d])
    }

    /// LAMMPS `alpha_step`: positions = start + alpha * h, then energy and forces.
    fn alpha_step(&mut self, lmp: &mut Lammps, alpha: f64, resetflag: bool) -> Result<f64> {
        for i in 0..lmp.atom.nlocal() {
            let k = Self::slot(lmp, i);
            lmp.atom.x[i] = self.x0[k];
        }
        if alpha > 0.0 {
            for i in 0..lmp.atom.nlocal() {
                let k = Self::slot(lmp, i);
                for d in 0..3 {
                    lmp.atom.x[i][d] += alpha * self.h[k][d];
                }
            }
        }
        self.neval += 1;
        self.energy_force(lmp, resetflag)
    }

    /// Projection of the force on the search direction, normalized as thermo does, and the
    /// step bound from `dmax`; stores the start positions. `Err(stop)` for the early exits.
    fn start_line(&mut self, lmp: &Lammps) -> std::result::Result<(f64, f64, f64), Stop> {
        let mut fdothall = self.f_dot_h(lmp);
        if self.normflag {
            fdothall /= self.natoms;
        }
        if fdothall <= 0.0 {
            return Err(Stop::Downhill);
        }
        let mut hmaxall: f64 = 0.0;
        for i in 0..lmp.atom.nlocal() {
            for c in self.h[Self::slot(lmp, i)] {
                hmaxall = hmaxall.max(c.abs());
            }
        }
        let alphamax = ALPHA_MAX.min(self.dmax / hmaxall);
        if hmaxall == 0.0 {
            return Err(Stop::ZeroForce);
        }
        for i in 0..lmp.atom.nlocal() {
            let k = Self::slot(lmp, i);
            self.x0[k] = lmp.atom.x[i];
        }
        Ok((fdothall, hmaxall, alphamax))
    }

    /// LAMMPS `linemin_quadratic`: backtracking with a secant projection on the projected
    /// force once the quadratic model fits. Returns the stop condition on failure.
    fn linemin_quadratic(&mut self, lmp: &mut Lammps, eoriginal: f64) -> Result<Option<Stop>> {
        let (fdothall, _hmax, alphamax) = match self.start_line(lmp) {
            Ok(v) => v,
            Err(s) => return Ok(Some(s)),
        };
        let mut alpha = alphamax;
        let mut fhprev = fdothall;
        let mut engprev = eoriginal;
        let mut alphaprev = 0.0;
        loop {
            self.alpha_final = alpha;
            self.ecurrent = self.alpha_step(lmp, alpha, true)?;
            let mut fh = self.f_dot_h(lmp);
            if self.normflag {
                fh /= self.natoms;
            }
            let delfh = fh - fhprev;
            if fh.abs() < EPS_QUAD || delfh.abs() < EPS_QUAD {
                self.ecurrent = self.alpha_step(lmp, 0.0, false)?;
                return Ok(Some(Stop::ZeroQuad));
            }
            let relerr =
                (1.0 - (0.5 * (alpha - alphaprev) * (fh + fhprev) + self.ecurrent) / engprev).abs();
            let alpha0 = alpha - (alpha - alphaprev) * fh / delfh;
            if relerr <= QUADRATIC_TOL && alpha0 > 0.0 && alpha0 < alphamax {
                self.ecurrent = self.alpha_step(lmp, alpha0, true)?;
                if self.ecurrent - eoriginal < EMACH {
                    return Ok(None);
                }
            }
            let de_ideal = -BACKTRACK_SLOPE * alpha * fdothall;
            let de = self.ecurrent - eoriginal;
            if de <= de_ideal {
                return Ok(None);
            }
            fhprev = fh;
            engprev = self.ecurrent;
            alphaprev = alpha;
            alpha *= ALPHA_REDUCE;
            self.alpha_final = alpha;
            if alpha <= 0.0 || de_ideal >= -EMACH {
                self.ecurrent = self.alpha_step(lmp, 0.0, false)?;
                return Ok(Some(Stop::ZeroAlpha));
            }
        }
    }

    /// LAMMPS `linemin_backtrack`.
    fn linemin_backtrack(&mut self, lmp: &mut Lammps, eoriginal: f64) -> Result<Option<Stop>> {
        let (fdothall, _hmax, alphamax) = match self.start_line(lmp) {
            Ok(v) => v,
            Err(s) => return Ok(Some(s)),
        };
        let mut alpha = alphamax;
        loop {
            self.alpha_final = alpha;
            self.ecurrent = self.alpha_step(lmp, alpha, true)?;
            let de_ideal = -BACKTRACK_SLOPE * alpha * fdothall;
            let de = self.ecurrent - eoriginal;
            if de <= de_ideal {
                return Ok(None);
            }
            alpha *= ALPHA_REDUCE;
            self.alpha_final = alpha;
            if alpha <= 0.0 || de_ideal >= -EMACH {
                self.ecurrent = self.alpha_step(lmp, 0.0, false)?;
                return Ok(Some(if de < 0.0 {
                    Stop::Etol
                } else {
                    Stop::ZeroAlpha
                }));
            }
        }
    }

    /// LAMMPS `MinCG::iterate`: Polak-Ribiere conjugate gradients.
    fn iterate(&mut self, lmp: &mut Lammps, maxiter: i64) -> Result<Stop> {
        let ndof = 3 * lmp.atom.nlocal() as i64;
        let nlimit = ndof.min(i32::MAX as i64);
        for i in 0..lmp.atom.nlocal() {
            let k = Self::slot(lmp, i);
            self.h[k] = lmp.atom.f[i];
            self.g[k] = lmp.atom.f[i];
        }
        let mut gg = self.fnorm_sqr(lmp);
        for _ in 0..maxiter {
            if lmp.modify.timeout {
                return Ok(Stop::Timeout);
            }
            lmp.update.ntimestep += 1;
            let ts = lmp.update.ntimestep;
            self.niter += 1;
            self.eprevious = self.ecurrent;
            let e0 = self.ecurrent;
            let fail = match self.line {
                LineStyle::Quadratic => self.linemin_quadratic(lmp, e0)?,
                LineStyle::Backtrack => self.linemin_backtrack(lmp, e0)?,
                LineStyle::Forcezero => {
                    bail!("min_modify line forcezero is not yet implemented in lmp-rs")
                }
            };
            if let Some(s) = fail {
                return Ok(s);
            }
            if self.neval >= self.max_eval {
                return Ok(Stop::MaxEval);
            }
            let (ec, ep) = (self.ecurrent, self.eprevious);
            if (ec - ep).abs() < self.etol * 0.5 * (ec.abs() + ep.abs() + EPS_ENERGY) {
                return Ok(Stop::Etol);
            }
            let f = &lmp.atom.f;
            let ff = dot_local(lmp, |i, d| f[i][d] * f[i][d]);
            let fg = dot_local(lmp, |i, d| f[i][d] * self.g[Self::slot(lmp, i)][d]);
            if self.ftol > 0.0 {
                let fdotf = match self.norm {
                    NormStyle::Max => self.fnorm_max(lmp),
                    NormStyle::Inf => self.fnorm_inf(lmp),
                    NormStyle::Two => ff,
                };
                if fdotf < self.ftol * self.ftol {
                    return Ok(Stop::Ftol);
                }
            }
            let mut beta = 0.0f64.max((ff - fg) / gg);
            if (self.niter + 1) % nlimit == 0 {
                beta = 0.0;
            }
            gg = ff;
            for i in 0..lmp.atom.nlocal() {
                let k = Self::slot(lmp, i);
                for d in 0..3 {
                    self.g[k][d] = lmp.atom.f[i][d];
                    self.h[k][d] = self.g[k][d] + beta * self.h[k][d];
                }
            }
            let gh = dot_local(lmp, |i, d| {
                let k = Self::slot(lmp, i);
                self.g[k][d] * self.h[k][d]
            });
            if gh <= 0.0 {
                for i in 0..lmp.atom.nlocal() {
                    let k = Self::slot(lmp, i);
                    self.h[k] = self.g[k];
                }
            }
            if lmp.output.next == ts {
                crate::output::write(lmp)?;
            }
        }
        Ok(Stop::MaxIter)
    }
}

/// `minimize etol ftol maxiter maxeval` (LAMMPS `Minimize::command`).
pub fn minimize(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.len() != 4 {
        bail!("Illegal minimize command");
    }
    if !lmp.domain.box_exist {
        bail!("Minimize command before simulation box is defined");
    }
    if lmp.modify.timeout || lmp.update.skiprun {
        return Ok(());
    }
    let etol = args::numeric(&words[0])?;
    let ftol = args::numeric(&words[1])?;
    let maxiter = args::inumeric(&words[2])?;
    let max_eval = args::inumeric(&words[3])?;
    if etol < 0.0 || ftol < 0.0 {
        bail!("Illegal minimize command");
    }
    let first = lmp.update.ntimestep;
    let last = first + maxiter;
    if last < first {
        bail!("Too many iterations");
    }
    {
        let u = &mut lmp.update;
        u.nsteps = maxiter;
        u.firststep = first;
        u.beginstep = first;
        u.laststep = last;
        u.endstep = last;
    }

    // Min::init: minimization checks for reneighboring on every force evaluation; the
    // settings come back after the minimization
    let nb = &lmp.neighbor;
    let saved = (nb.every, nb.delay, nb.check);
    if nb.every != 1 || nb.delay != 0 || !nb.check {
        lmp.console.print(
            "Switching to 'neigh_modify every 1 delay 0 check yes' setting during minimization\n",
        );
    }
    lmp.neighbor.every = 1;
    lmp.neighbor.delay = 0;
    lmp.neighbor.check = true;
    let r = minimize_body(lmp, etol, ftol, maxiter, max_eval, saved);
    lmp.neighbor.every = saved.0;
    lmp.neighbor.delay = saved.1;
    lmp.neighbor.check = saved.2;
    crate::run::end_run(lmp);
    r
}

fn minimize_body(
    lmp: &mut Lammps,
    etol: f64,
    ftol: f64,
    maxiter: i64,
    max_eval: i64,
    neigh_saved: (i64, i64, bool),
) -> Result<()> {
    crate::run::init(lmp)?;
    let p = lmp.min.clone();
    let normflag = lmp.output.thermo.norm.unwrap_or(lmp.units.style == "lj");
    let mut m = Minimizer {
        dmax: p.dmax,
        line: p.line,
        norm: p.norm,
        normflag,
        natoms: lmp.atom.natoms() as f64,
        x0: vec![],
        g: vec![],
        h: vec![],
        ecurrent: 0.0,
        eprevious: 0.0,
        alpha_final: 0.0,
        niter: 0,
        neval: 0,
        max_eval,
        etol,
        ftol,
        fixes: lmp.modify.fixes.clone(),
    };

    // Min::setup
    lmp.console.screen(&format!(
        "Setting up {} style minimization ...\n  Unit style    : {}\n  Current step  : {}\n",
        p.style, lmp.units.style, lmp.update.ntimestep
    ));
    // every atom moves during minimization
    crate::run::exact_on_one_rank(lmp, "minimize runs on the exact engine")?;
    crate::run::begin_run(lmp, crate::run::Moving::All);
    crate::run::reneighbor(lmp, true)?;
    lmp.neighbor.ncalls = 0;
    lmp.neighbor.ndanger = 0;
    m.ensure_len(lmp);
    lmp.atom.clear_forces();
    crate::force::pair::compute(lmp, false)?;
    lmp.update.eflag_global = lmp.update.ntimestep;
    for f in &m.fixes {
        f.borrow_mut().min_setup(lmp)?;
    }
    crate::output::setup(lmp)?;
    m.ecurrent = m.energy();
    let einitial = m.ecurrent;
    let fnorm2_init = m.fnorm_sqr(lmp).sqrt();
    let fnorminf_init = m.fnorm_inf(lmp).sqrt();

    // Min::run
    let t0 = std::time::Instant::now();
    let stop = m.iterate(lmp, maxiter)?;
    if stop != Stop::MaxIter {
        lmp.update.nsteps = m.niter;
        let ts = lmp.update.ntimestep;
        for d in &mut lmp.output.dumps {
            d.next = ts;
        }
        lmp.output.next_thermo = ts;
        m.ecurrent = m.energy_force(lmp, false)?;
        crate::output::write(lmp)?;
    }
    let timing = crate::run::Timing {
        total: t0.elapsed().as_secs_f64(),
        ..Default::default()
    };

    // Min::cleanup
    crate::run::post_run(lmp)?;
    let efinal = m.ecurrent;
    let fnorm2_final = m.fnorm_sqr(lmp).sqrt();
    let fnorminf_final = m.fnorm_inf(lmp).sqrt();
    (lmp.neighbor.every, lmp.neighbor.delay, lmp.neighbor.check) = neigh_saved;
    let u = &mut lmp.update;
    u.atime += (u.ntimestep - u.atimestep) as f64 * u.dt;
    u.atimestep = u.ntimestep;

    // Finish with minflag
    let g8 = |v: f64| crate::fmt::fmt_g(v, 8);
    let e15 = |v: f64| format!("{:>18}", crate::fmt::fmt_g(v, 15));
    let stats = format!(
        "Minimization stats:\n  Stopping criterion = {}\n  Energy initial, next-to-last, final = \n    {} {} {}\n  Force two-norm initial, final = {} {}\n  Force max component initial, final = {} {}\n  Final line search alpha, max atom move = {} {}\n  Iterations, force evaluations = {} {}\n\n",
        stop.text(),
        e15(einitial),
        e15(m.eprevious),
        e15(efinal),
        g8(fnorm2_init),
        g8(fnorm2_final),
        g8(fnorminf_init),
        g8(fnorminf_final),
        g8(m.alpha_final),
        g8(m.alpha_final * fnorminf_final),
        m.niter,
        m.neval
    );
    lmp.output.min_stats = Some(stats);
    let nsteps = lmp.update.nsteps;
    let r = crate::output::finish(lmp, nsteps, &timing, true);
    lmp.output.min_stats = None;
    r
}
