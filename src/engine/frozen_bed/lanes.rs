//! A block of fines advanced together, phase by phase, over a window of steps.
//!
//! The block's kinematic state lives in lanes (structure of arrays, one array per
//! component), so that the integrator halves, the rebuild and refresh tests and the per-atom
//! fixes are loops over independent lanes that the compiler vectorises. Each lane's
//! arithmetic is exactly the scalar expression of `crate::physics` (no fused operations), so
//! the results are the same bits for any block size or instruction set. Contacts,
//! candidate refreshes and walls run per lane, on the fine's own records.
use super::fines::{Fine, How, Job, JobOut, Overflow, RefreshLog, Stepper};
use super::plan::Action;
use crate::physics::{gravity_force, viscous_force};

/// Fines per block.
pub const LANES: usize = 32;

/// Relative margin of the no-contact screen on squared distances.
const SCREEN: f64 = 1.0 + 1e-9;

pub type Comp = [[f64; LANES]; 3];

/// The kinematic state of a block, one array per component.
struct Lanes {
    n: usize,
    x: Comp,
    v: Comp,
    w: Comp,
    f: Comp,
    t: Comp,
    xhold: Comp,
    xref: Comp,
    skin2: [f64; LANES],
    dtfm: [f64; LANES],
    dtirot: [f64; LANES],
    m: [f64; LANES],
    r: [f64; LANES],
    /// The no-contact screen's clearance: lane j cannot reach any of its candidates while
    /// it stays closer than `sqrt(gap2[j])` to `xg[j]` (-1: test the candidates).
    xg: Comp,
    gap2: [f64; LANES],
    /// Bit j: lane j touches a frozen atom (its contacts are evaluated whatever the screen).
    touch: u32,
    /// Bit j: lane j has candidates.
    cand: u32,
    /// Bit j: lane j still steps (not stopped, not skipped).
    live: u32,
}

/// The lanes of a bit mask, lowest first.
#[inline(always)]
fn bits(mut m: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        if m == 0 {
            return None;
        }
        let j = m.trailing_zeros() as usize;
        m &= m - 1;
        Some(j)
    })
}

#[inline(always)]
fn get(a: &Comp, l: usize) -> [f64; 3] {
    [a[0][l], a[1][l], a[2][l]]
}

#[inline(always)]
fn put(a: &mut Comp, l: usize, v: [f64; 3]) {
    a[0][l] = v[0];
    a[1][l] = v[1];
    a[2][l] = v[2];
}

/// `a = a + c·b` lane by lane: `physics::kick` (and `physics::drift` with a constant `c`)
/// on components.
#[inline(always)]
fn kick_lanes(a: &mut [f64; LANES], c: &[f64; LANES], b: &[f64; LANES]) {
    for j in 0..LANES {
        a[j] = a[j] + c[j] * b[j];
    }
}

impl Lanes {
    #[inline(always)]
    fn load(work: &[Fine], k0: usize, st: &Stepper, live: &dyn Fn(&Fine) -> bool) -> Box<Lanes> {
        let z = [[0.0; LANES]; 3];
        let mut l = Box::new(Lanes {
            n: work.len(),
            x: z,
            v: z,
            w: z,
            f: z,
            t: z,
            xhold: z,
            xref: z,
            skin2: [0.0; LANES],
            dtfm: [0.0; LANES],
            dtirot: [0.0; LANES],
            m: [0.0; LANES],
            r: [0.0; LANES],
            xg: z,
            gap2: [-1.0; LANES],
            touch: 0,
            cand: 0,
            live: 0,
        });
        for (j, p) in work.iter().enumerate() {
            put(&mut l.x, j, p.x);
            put(&mut l.v, j, p.v);
            put(&mut l.w, j, p.omega);
            put(&mut l.f, j, p.f);
            put(&mut l.t, j, p.torque);
            put(&mut l.xhold, j, p.xhold);
            l.sync_refs(j, p);
            l.dtfm[j] = st.st.dtfm[k0 + j];
            l.dtirot[j] = st.st.dtirotate[k0 + j];
            l.m[j] = st.st.rmass[k0 + j];
            l.r[j] = st.st.radius[k0 + j];
            if p.ntouch > 0 {
                l.touch |= 1 << j;
            }
            if live(p) {
                l.live |= 1 << j;
            }
        }
        l
    }

    /// The candidate reference of fine `p` (after a refresh); a pending refresh makes the
    /// skin negative so that the next test asks for it.
    fn sync_refs(&mut self, j: usize, p: &Fine) {
        put(&mut self.xref, j, p.xref);
        self.skin2[j] = if p.refresh { -1.0 } else { p.skin * p.skin };
        self.gap2[j] = -1.0;
        if p.ncand > 0 {
            self.cand |= 1 << j;
        } else {
            self.cand &= !(1 << j);
        }
    }

    fn store(&self, j: usize, p: &mut Fine) {
        p.x = get(&self.x, j);
        p.v = get(&self.v, j);
        p.omega = get(&self.w, j);
        p.f = get(&self.f, j);
        p.torque = get(&self.t, j);
    }

    /// nve/sphere's initial integrate on every lane (kick, drift, kick); the spin kick
    /// only with `spin` (see [`Spin`]).
    #[inline(always)]
    fn first_half(&mut self, dtv: f64, spin: bool) {
        let dtv = [dtv; LANES];
        for d in 0..3 {
            kick_lanes(&mut self.v[d], &self.dtfm, &self.f[d]);
            kick_lanes(&mut self.x[d], &dtv, &self.v[d]);
            if spin {
                kick_lanes(&mut self.w[d], &self.dtirot, &self.t[d]);
            }
        }
    }

    /// nve/sphere's final integrate on every lane; the spin kick only with `spin`.
    #[inline(always)]
    fn final_half(&mut self, spin: bool) {
        for d in 0..3 {
            kick_lanes(&mut self.v[d], &self.dtfm, &self.f[d]);
            if spin {
                kick_lanes(&mut self.w[d], &self.dtirot, &self.t[d]);
            }
        }
    }
}

/// When a block's spin kicks `w + dtirot·t` may be skipped: with every torque `+0.0` the kick
/// adds `+0.0`, which leaves every `w` as it is except `-0.0` (it becomes `+0.0`), so once
/// one such kick has been made, the next ones change no bit until a torque is set again.
#[derive(Default)]
struct Spin {
    /// Every lane's torque is `+0.0` (cleared, and nothing added since).
    tzero: bool,
    /// The last spin kick added `+0.0` to every lane (no `w` is `-0.0`).
    clean: bool,
}

impl Spin {
    /// Whether this kick must be made (and what it leaves).
    #[inline(always)]
    fn kick(&mut self) -> bool {
        let need = !(self.tzero && self.clean);
        if need {
            self.clean = self.tzero;
        }
        need
    }
}

/// Bit j: lane j of `x` is farther than `lim` (squared) from `r[j]`
/// (`Neighbor::check_distance`'s expression).
#[inline(always)]
fn beyond(x: &Comp, r: &Comp, lim: f64) -> u32 {
    let mut m = 0u32;
    for j in 0..LANES {
        let dx = x[0][j] - r[0][j];
        let dy = x[1][j] - r[1][j];
        let dz = x[2][j] - r[2][j];
        m |= ((dx * dx + dy * dy + dz * dz > lim) as u32) << j;
    }
    m
}

/// Bit j: lane j moved beyond its candidates' skin (`skin2`), or must gather again
/// (`skin2` < 0).
#[inline(always)]
fn moved(x: &Comp, r: &Comp, skin2: &[f64; LANES]) -> u32 {
    let mut m = 0u32;
    for j in 0..LANES {
        let dx = x[0][j] - r[0][j];
        let dy = x[1][j] - r[1][j];
        let dz = x[2][j] - r[2][j];
        let d2 = dx * dx + dy * dy + dz * dz;
        m |= ((d2 > skin2[j] || skin2[j] < 0.0) as u32) << j;
    }
    m
}

/// Bit j: lane j of `x` is closer than `sqrt(gap2[j])` to `xg[j]`.
#[inline(always)]
fn within(x: &Comp, xg: &Comp, gap2: &[f64; LANES]) -> u32 {
    let mut m = 0u32;
    for j in 0..LANES {
        let dx = x[0][j] - xg[0][j];
        let dy = x[1][j] - xg[1][j];
        let dz = x[2][j] - xg[2][j];
        m |= ((dx * dx + dy * dy + dz * dz < gap2[j]) as u32) << j;
    }
    m
}

/// The screen of one fine at `x`: `None` if a candidate is within the screen's reach
/// (`SCREEN` on squared distances, far above the round-off between the two copies of a
/// pair across a boundary: the exact test follows), else the squared clearance — a
/// distance it can move from `x` and still be out of every candidate's contact distance,
/// with relative margins of 1e-6 (round-off is ~1e-15); -1 when there is none.
#[inline]
fn screen(p: &Fine, x: [f64; 3]) -> Option<f64> {
    let mut gmin = f64::INFINITY;
    for c in 0..p.ncand as usize {
        let q = p.cx[c];
        let dx = x[0] - q[0];
        let dy = x[1] - q[1];
        let dz = x[2] - q[2];
        let d2 = dx * dx + dy * dy + dz * dz;
        if d2 < p.ccut2[c] * SCREEN {
            return None;
        }
        gmin = gmin.min(d2.sqrt() - p.ccut2[c].sqrt() * (1.0 + 1e-6));
    }
    let g = gmin * (1.0 - 1e-6);
    Some(if g > 0.0 { g * g } else { -1.0 })
}

/// The first step `t` in `from..=to` with `eligible[t - from]` on which lane `j` of a
/// block (bit `j` of `search`) is farther than the trigger distance from `xhold[j]`, from
/// the block's recorded positions (`rec[t - rec_first]`); -1 where there is none. The
/// arithmetic is the lane loop's trigger test.
#[allow(clippy::too_many_arguments)]
pub fn first_triggers(
    rec: &[Comp],
    rec_first: i64,
    xhold: &Comp,
    mut search: u32,
    from: i64,
    to: i64,
    eligible: &[bool],
    triggersq: f64,
) -> [i64; LANES] {
    let mut out = [-1i64; LANES];
    for t in from..=to {
        if search == 0 {
            break;
        }
        if !eligible[(t - from) as usize] {
            continue;
        }
        let r = &rec[(t - rec_first) as usize];
        let mut hit = 0u32;
        for j in 0..LANES {
            let dx = r[0][j] - xhold[0][j];
            let dy = r[1][j] - xhold[1][j];
            let dz = r[2][j] - xhold[2][j];
            hit |= ((dx * dx + dy * dy + dz * dz > triggersq) as u32) << j;
        }
        hit &= search;
        for j in bits(hit) {
            out[j] = t;
        }
        search &= !hit;
    }
    out
}

/// One block's fines and what a run writes for them: the fines (starting at fine `k0`), their
/// pair virials (empty: not tallied), the recorded positions (`rec[t - rec_first]`, empty:
/// not recorded) and their refresh logs.
pub struct Block<'a> {
    pub work: &'a mut [Fine],
    pub k0: usize,
    pub vir: &'a mut [[f64; 6]],
    pub rec: &'a mut [Comp],
    pub rec_first: i64,
    pub log: &'a mut [RefreshLog],
}

/// How a block run starts and stops.
pub struct Span<'a> {
    /// The steps run: `first..=last`.
    pub first: i64,
    pub last: i64,
    /// Per step of the span: the exact engine tests for a rebuild on it.
    pub eligible: &'a [bool],
    /// Stop every fine after the initial half of `last` (the rebuild happens there).
    pub stop_at_last: bool,
    /// The first step starts after its initial half (the fines stopped there).
    pub resume: bool,
    /// The step whose virial is tallied.
    pub tally: Option<i64>,
}

/// Advances the fines of block `b` over `span`; fines for which
/// `live` is false are left as they are. Each fine's position after the initial half of
/// step `t` is recorded in `rec[t - rec_first]` (steps outside `rec` are not recorded); the
/// first eligible step on which a fine triggers the exact engine's rebuild goes to
/// `Fine::trig` (the fine goes on); returns the earliest such step.
///
/// The lane loops are compiled three times (AVX-512, AVX2, the baseline); AVX2 is used when
/// the processor has it (see `simd_level`): only the vector width differs, never the
/// arithmetic (no fused multiply-add is ever formed), so every variant gives the same bits.
pub fn run(
    st: &Stepper,
    b: Block,
    span: &Span,
    live: &dyn Fn(&Fine) -> bool,
) -> Result<Option<i64>, Overflow> {
    #[cfg(target_arch = "x86_64")]
    {
        if simd_level() >= 2 {
            // SAFETY: the processor has AVX-512F (checked at run time by simd_level)
            return unsafe { run_avx512(st, b, span, live) };
        }
        if simd_level() == 1 {
            // SAFETY: the processor has AVX2 (checked at run time by simd_level)
            return unsafe { run_avx2(st, b, span, live) };
        }
    }
    run_lanes(st, b, span, live)
}

/// 2: AVX-512F, 1: AVX2, 0: baseline. AVX2 unless `LMP_RS_SIMD=0|1|2` says otherwise
/// (AVX-512 only when asked: on the Xeon of BENCHMARKS.md its lane loops ran ~1.6x slower
/// than AVX2's, the wider registers lowering the clock more than they gain).
#[cfg(target_arch = "x86_64")]
fn simd_level() -> u8 {
    static L: std::sync::OnceLock<u8> = std::sync::OnceLock::new();
    *L.get_or_init(|| {
        let have = if std::arch::is_x86_feature_detected!("avx512f") {
            2
        } else if std::arch::is_x86_feature_detected!("avx2") {
            1
        } else {
            0
        };
        let cap = std::env::var("LMP_RS_SIMD")
            .ok()
            .and_then(|v| v.parse::<u8>().ok())
            .unwrap_or(1);
        have.min(cap)
    })
}

/// `run_lanes` compiled with a target feature (the caller checks the processor has it).
macro_rules! with_feature {
    ($name:ident, $feature:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        unsafe fn $name(
            st: &Stepper,
            b: Block,
            span: &Span,
            live: &dyn Fn(&Fine) -> bool,
        ) -> Result<Option<i64>, Overflow> {
            run_lanes(st, b, span, live)
        }
    };
}
with_feature!(run_avx512, "avx512f");
with_feature!(run_avx2, "avx2");

#[inline(always)]
fn run_lanes(
    st: &Stepper,
    b: Block,
    span: &Span,
    live: &dyn Fn(&Fine) -> bool,
) -> Result<Option<i64>, Overflow> {
    let Block {
        work,
        k0,
        vir,
        rec,
        rec_first,
        log,
    } = b;
    debug_assert!(work.len() <= LANES);
    let mut ln = Lanes::load(work, k0, st, live);
    let n = ln.n;
    let _ = n;
    let mut first: Option<i64> = None;
    let mut triggered = 0u32;
    let mut buf = Vec::with_capacity(64);
    let mut spin = Spin::default();
    let mut jobs: Vec<Job> = Vec::with_capacity(LANES * 2);
    let mut outs: Vec<JobOut> = Vec::with_capacity(LANES * 2);
    let all: u32 = if n == LANES {
        u32::MAX
    } else {
        (1u32 << n) - 1
    };
    // per action: the lanes in its group (all of them, usually)
    let groups: Vec<Option<[bool; LANES]>> = st
        .actions
        .iter()
        .map(|a| {
            let bit = a.bit();
            let mut g = [false; LANES];
            for (j, gj) in g.iter_mut().enumerate().take(n) {
                *gj = st.st.mask[k0 + j] & bit != 0;
            }
            if g[..n].iter().all(|&b| b) {
                None
            } else {
                Some(g)
            }
        })
        .collect();
    // gravity on every fine is the only post-force fix, and (`fgrav`) the block's forces are
    // gravity's alone, `0.0 + m·g` on every lane
    let only_gravity = matches!(
        (st.actions, &groups[..]),
        ([Action::Gravity { .. }], [None])
    );
    let mut fgrav = false;
    for t in span.first..=span.last {
        if ln.live == 0 {
            break;
        }
        let last = t == span.last;
        if !(span.resume && t == span.first) {
            let k = spin.kick();
            ln.first_half(st.dtv, k);
            if let Some(r) = usize::try_from(t - rec_first)
                .ok()
                .and_then(|i| rec.get_mut(i))
            {
                // the live lanes only (the others hold a replay's stale values)
                let live = ln.live;
                if live == all {
                    *r = ln.x;
                } else {
                    for d in 0..3 {
                        for j in 0..LANES {
                            if live & (1 << j) != 0 {
                                r[d][j] = ln.x[d][j];
                            }
                        }
                    }
                }
            }
            let el = span.eligible[(t - span.first) as usize];
            if last && span.stop_at_last {
                for j in bits(ln.live) {
                    ln.store(j, &mut work[j]);
                    work[j].stopped = t;
                }
                ln.live = 0;
                continue;
            }
            if el && ln.live & !triggered != 0 {
                let hit = beyond(&ln.x, &ln.xhold, st.triggersq) & ln.live & !triggered;
                if hit != 0 {
                    first = Some(first.map_or(t, |f| f.min(t)));
                    for j in bits(hit) {
                        work[j].trig = t;
                    }
                    triggered |= hit;
                }
            }
        }
        // candidates of the fines that moved beyond their skin
        let moved = moved(&ln.x, &ln.xref, &ln.skin2);
        for j in bits(moved & ln.live) {
            let p = &mut work[j];
            st.refresh_if_moved(k0 + j, p, get(&ln.x, j), &mut buf)?;
            p.refreshed_at = t;
            if let Some(l) = log.get_mut(j) {
                l.push(t, p);
            }
            ln.sync_refs(j, p);
        }
        // forces: contacts (per fine), then the post-force fixes in definition order
        // with gravity the only post-force fix, a block without contacts on this step and
        // the last one keeps its forces: they are `0.0 + m·g` already, the same bits
        let mut kept = only_gravity && fgrav;
        if !kept {
            ln.f = [[0.0; LANES]; 3];
        }
        fgrav = only_gravity;
        if !spin.tzero {
            ln.t = [[0.0; LANES]; 3];
            spin.tzero = true;
        }
        let tally = span.tally == Some(t);
        if tally {
            for j in bits(ln.live) {
                if let Some(v) = vir.get_mut(j) {
                    *v = [0.0; 6];
                }
            }
        }
        // most fines touch nothing: the contacts of those that do, or that come within the
        // screen's reach of a candidate (tested when a fine leaves its clearance)
        let busy = ln.live & ln.cand;
        let mut go = busy & ln.touch;
        let test = busy & !ln.touch;
        if test != 0 {
            for j in bits(test & !within(&ln.x, &ln.xg, &ln.gap2)) {
                let x = get(&ln.x, j);
                match screen(&work[j], x) {
                    None => {
                        go |= 1 << j;
                        ln.gap2[j] = -1.0;
                    }
                    Some(g2) => {
                        ln.gap2[j] = g2;
                        put(&mut ln.xg, j, x);
                    }
                }
            }
        }
        // the touching contacts of all lanes, through the kernel four at a time, then each
        // lane's sum in its list order (and its pair virial on a tally step)
        jobs.clear();
        for j in bits(go) {
            let p = &mut work[j];
            st.gather(
                k0 + j,
                p,
                j,
                get(&ln.x, j),
                get(&ln.v, j),
                get(&ln.w, j),
                &mut jobs,
            )?;
            if p.ntouch > 0 {
                ln.touch |= 1 << j;
            } else {
                ln.touch &= !(1 << j);
            }
        }
        st.evaluate(&jobs, work, &mut outs);
        if !jobs.is_empty() {
            spin.tzero = false;
            fgrav = false;
            if kept {
                ln.f = [[0.0; LANES]; 3];
                kept = false;
            }
        }
        for (jb, o) in jobs.iter().zip(&outs) {
            if !o.touch {
                continue;
            }
            let l = jb.lane as usize;
            for d in 0..3 {
                match jb.how {
                    How::Own => {
                        ln.f[d][l] += o.f[d];
                        ln.t[d][l] += o.ti[d];
                    }
                    How::Under => {
                        ln.f[d][l] -= o.f[d];
                        ln.t[d][l] += o.tj[d];
                    }
                    How::UnderShifted => {
                        ln.f[d][l] += 0.0 - o.f[d];
                        ln.t[d][l] += 0.0 + o.tj[d];
                    }
                }
            }
            if tally {
                if let Some(v) = vir.get_mut(l) {
                    let v6 = crate::physics::virial_terms(jb.dx, o.f);
                    for n in 0..6 {
                        v[n] += v6[n];
                    }
                }
            }
        }
        for (a, g) in st.actions.iter().zip(&groups) {
            match a {
                Action::Gravity { acc, .. } => match g {
                    // gravity_force's expression, component by component
                    None if kept => {}
                    None => {
                        for d in 0..3 {
                            let c = acc[d];
                            for j in 0..LANES {
                                ln.f[d][j] = ln.f[d][j] + ln.m[j] * c;
                            }
                        }
                    }
                    Some(g) => {
                        for j in 0..n {
                            if g[j] {
                                let f = gravity_force(get(&ln.f, j), ln.m[j], *acc);
                                put(&mut ln.f, j, f);
                            }
                        }
                    }
                },
                Action::Viscous { gamma, .. } => {
                    for j in 0..n {
                        if g.as_ref().is_none_or(|g| g[j]) {
                            let gm = gamma[st.st.type_[k0 + j]];
                            let f = viscous_force(get(&ln.f, j), gm, get(&ln.v, j));
                            put(&mut ln.f, j, f);
                        }
                    }
                }
                Action::Wall {
                    slot,
                    model,
                    dim,
                    lo,
                    hi,
                    ..
                } => {
                    // the fines within reach of the wall (the wall's own touch test), and
                    // those whose contact with it just ended (their history is cleared)
                    let mut near = 0u32;
                    for j in 0..LANES {
                        let dd = crate::physics::flat_wall_gap(ln.x[*dim][j], *lo, *hi);
                        near |= ((dd * dd < ln.r[j] * ln.r[j]) as u32) << j;
                    }
                    for j in bits(ln.live) {
                        if !g.as_ref().is_none_or(|g| g[j]) {
                            continue;
                        }
                        if near & (1 << j) == 0 && !work[j].wall_live[*slot] {
                            continue;
                        }
                        let (mut f, mut tq) = (get(&ln.f, j), get(&ln.t, j));
                        spin.tzero = false;
                        st.wall(
                            k0 + j,
                            &mut work[j],
                            *slot,
                            model,
                            *dim,
                            *lo,
                            *hi,
                            get(&ln.x, j),
                            get(&ln.v, j),
                            get(&ln.w, j),
                            &mut f,
                            &mut tq,
                        );
                        put(&mut ln.f, j, f);
                        put(&mut ln.t, j, tq);
                    }
                }
            }
        }
        let k = spin.kick();
        ln.final_half(k);
    }
    for j in bits(ln.live) {
        ln.store(j, &mut work[j]);
    }
    Ok(first)
}
