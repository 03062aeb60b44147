//! The moving atoms ("fines") of a frozen-bed run: their state, their candidate frozen
//! atoms and contact history, and the fused per-atom step.
//!
//! One step of one fine is exactly the exact engine's step for that atom, in its order
//! (spec granular.md §2): nve/sphere's initial half ([`Stepper::first_half`]); then, after
//! the rebuild decision, forces cleared, every touching frozen atom's contact summed
//! (ascending frozen-atom tag), the post-force fixes in definition order, and nve/sphere's
//! final half ([`Stepper::second_half`]). Fines never touch each other, so each one's
//! arithmetic depends only on itself and the static bed.
use super::bed::Bed;
use super::plan::{Action, NWALL};
use crate::force::granular::real::{F4, W};
use crate::force::granular::{
    compute_contact, compute_contacts, pair_contact, ClassicPair, ContactInput, GranularModel,
    MAX_HISTORY,
};
use crate::modify::fix::wall_gran::wall_input;
use crate::neighbor::ghost_rule::{GhostRule, Site};
use crate::physics::flat_wall_gap;

/// Candidate frozen atoms (images) a fine keeps; a crowded neighbourhood shrinks the fine's
/// own skin instead.
pub const CAP: usize = 8;
/// Frozen atoms a fine may touch at once.
pub const TCAP: usize = 6;
const H: usize = MAX_HISTORY;

/// The history of one touching contact, keyed by the frozen atom's tag.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    pub tag: i64,
    /// Stored as the exact engine's list holds it: seen from the fine, or (`under_bed`)
    /// seen from the frozen atom. A change of order multiplies by the transfer factors, as
    /// the exact engine's rebuild does, so even the signs of zeros agree.
    pub under_bed: bool,
    pub hist: [f64; H],
}

/// Per-fine state that changes during a step (copied per window: see `super::run`). The
/// fields every step reads come first (`repr(C)`), the contact records after them.
#[derive(Debug, Clone)]
#[repr(C)]
pub struct Fine {
    pub x: [f64; 3],
    pub v: [f64; 3],
    pub omega: [f64; 3],
    pub f: [f64; 3],
    pub torque: [f64; 3],
    /// Position at the last (emulated) neighbor rebuild: the rebuild trigger's reference.
    pub xhold: [f64; 3],
    /// Position where the candidates were gathered, and their skin.
    pub xref: [f64; 3],
    pub skin: f64,
    /// Step at which the fine stopped after its initial half (a rebuild step), or -1.
    pub stopped: i64,
    /// The first step of the current span on which the fine triggers the exact engine's
    /// rebuild (moved more than half the skin from `xhold` on an eligible step), or -1.
    pub trig: i64,
    /// The last step on which the fine's candidates were gathered again, or -1.
    pub refreshed_at: i64,
    /// Selects the fine for a replay.
    pub mark: bool,
    /// The step of the window-start copy this fine replays from (the window's first step
    /// minus one, or a rebuild step inside the window after which it was replayed).
    pub base: i64,
    pub image: [i32; 3],
    /// Steps (so far in this run) on which the fine touched three or more frozen atoms at
    /// once: from then on the order of its contact sum may differ from the exact engine's.
    pub multi: u32,
    pub ncand: u8,
    pub ntouch: u8,
    pub refresh: bool,
    pub wall_live: [bool; NWALL],
    /// Bit c: candidate c is an image whose pair the exact engine's list keeps under the
    /// frozen atom, with the image of the fine (see `crate::neighbor::ghost_rule`).
    pub rep: u16,
    pub cand: [u32; CAP],
    /// Each candidate's position (the image's) and squared contact distance
    /// `(r_fine + r_frozen)²`, copied at the refresh so that a step reads only the fine's
    /// own records.
    pub cx: [[f64; 3]; CAP],
    pub ccut2: [f64; CAP],
    pub touch: [Contact; TCAP],
    pub wall: [[f64; H]; NWALL],
}

impl Fine {
    pub fn new(x: [f64; 3], v: [f64; 3], omega: [f64; 3], f: [f64; 3], torque: [f64; 3]) -> Fine {
        Fine {
            x,
            v,
            omega,
            f,
            torque,
            image: [0; 3],
            xhold: x,
            xref: x,
            skin: 0.0,
            refresh: true,
            ncand: 0,
            cand: [0; CAP],
            cx: [[0.0; 3]; CAP],
            ccut2: [0.0; CAP],
            rep: 0,
            ntouch: 0,
            touch: [Contact {
                tag: 0,
                under_bed: false,
                hist: [0.0; H],
            }; TCAP],
            wall: [[0.0; H]; NWALL],
            wall_live: [false; NWALL],
            stopped: -1,
            trig: -1,
            refreshed_at: -1,
            mark: false,
            base: -1,
            multi: 0,
        }
    }

    /// The contact record for frozen atom `tag`, if the pair touches.
    pub fn contact(&self, tag: i64) -> Option<&Contact> {
        self.touch[..self.ntouch as usize]
            .iter()
            .find(|c| c.tag == tag)
    }

    /// Adds (or replaces) a touching contact's history (seen from the fine, or from the
    /// frozen atom when `under_bed`); false when full.
    pub fn set_contact(&mut self, tag: i64, under_bed: bool, hist: &[f64]) -> bool {
        let n = self.ntouch as usize;
        let k = match self.touch[..n].iter().position(|c| c.tag == tag) {
            Some(k) => k,
            None if n < TCAP => {
                self.ntouch += 1;
                n
            }
            None => return false,
        };
        self.touch[k].tag = tag;
        self.touch[k].under_bed = under_bed;
        self.touch[k].hist = [0.0; H];
        self.touch[k].hist[..hist.len()].copy_from_slice(hist);
        true
    }

    /// The record of touching frozen atom `tag` in the order `under_bed`, made (zeroed)
    /// if new, turned to that order (× `transfer`) if it was held the other way.
    #[inline]
    fn slot(
        &mut self,
        tag: i64,
        own: i64,
        under_bed: bool,
        transfer: &[f64],
    ) -> Result<usize, Overflow> {
        let n = self.ntouch as usize;
        if let Some(s) = self.touch[..n].iter().position(|c| c.tag == tag) {
            let c = &mut self.touch[s];
            if c.under_bed != under_bed {
                for (m, h) in c.hist.iter_mut().enumerate().take(transfer.len()) {
                    *h *= transfer[m];
                }
                c.under_bed = under_bed;
            }
            return Ok(s);
        }
        if n == TCAP {
            return Err(Overflow {
                tag: own,
                touching: true,
            });
        }
        self.touch[n] = Contact {
            tag,
            under_bed,
            hist: [0.0; H],
        };
        self.ntouch += 1;
        Ok(n)
    }

    fn drop_contact(&mut self, tag: i64) {
        let n = self.ntouch as usize;
        if let Some(k) = self.touch[..n].iter().position(|c| c.tag == tag) {
            self.touch[k] = self.touch[n - 1];
            self.ntouch -= 1;
        }
    }
}

/// Refreshes logged per fine and window (more make the fine's trajectory depend on the
/// window's rebuild steps: it is replayed).
pub const RLOG: usize = 3;

/// A candidate refresh during a window: when, the candidates, and the list order assumed
/// for them (from the trigger reference of that moment, which a rebuild found later in the
/// window may change).
#[derive(Debug, Clone, Copy, Default)]
pub struct Refresh {
    pub t: i64,
    pub rep: u16,
    pub ncand: u8,
    pub cand: [u32; CAP],
}

/// The refreshes of one fine in the current window (`n` > [`RLOG`]: some not kept).
#[derive(Debug, Clone, Copy, Default)]
pub struct RefreshLog {
    pub n: u8,
    pub e: [Refresh; RLOG],
}

impl RefreshLog {
    #[inline]
    pub fn push(&mut self, t: i64, p: &Fine) {
        let n = self.n as usize;
        if n < RLOG {
            self.e[n] = Refresh {
                t,
                rep: p.rep,
                ncand: p.ncand,
                cand: p.cand,
            };
        }
        self.n = self.n.saturating_add(1);
    }
}

/// Per-fine constants of a run.
#[derive(Debug, Clone, Default)]
pub struct FineStatic {
    pub tag: Vec<i64>,
    /// Bit of the fine's (type, mask) class, for the exclusions of `Bed::allow`.
    pub class: Vec<u32>,
    pub coll: Vec<usize>,
    pub mask: Vec<u32>,
    pub type_: Vec<usize>,
    pub radius: Vec<f64>,
    pub rmass: Vec<f64>,
    pub dtfm: Vec<f64>,
    pub dtirotate: Vec<f64>,
}

/// A fine had more neighbours than its fixed storage holds.
#[derive(Debug, Clone, Copy)]
pub struct Overflow {
    pub tag: i64,
    pub touching: bool,
}

/// The read-only context of a step.
/// Who holds a queued contact in the exact engine's list: the fine (as i), or the frozen
/// atom (the fine is j: it receives −F and the torque on j), through a ghost image
/// (`UnderShifted`: added as `0 − F` from the ghost's buffers).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    Own,
    Under,
    UnderShifted,
}

/// A touching contact queued for [`Stepper::evaluate`]: its fine's lane and record, and
/// the kernel's inputs in the list's order (i, j).
#[derive(Debug, Clone, Copy)]
pub struct Job {
    pub lane: u8,
    pub slot: u8,
    pub how: How,
    pub model: u32,
    pub tag: i64,
    pub dx: [f64; 3],
    pub vi: [f64; 3],
    pub vj: [f64; 3],
    pub wi: [f64; 3],
    pub wj: [f64; 3],
    pub ri: f64,
    pub rj: f64,
    pub meff: f64,
}

impl Job {
    fn input(&self, dt: f64) -> ContactInput {
        ContactInput {
            dx: self.dx,
            vi: self.vi,
            vj: self.vj,
            omegai: self.wi,
            omegaj: self.wj,
            ri: self.ri,
            rj: self.rj,
            meff: self.meff,
            dt,
            history_update: true,
        }
    }
}

/// A queued contact's result (zero force where it did not touch).
#[derive(Debug, Clone, Copy, Default)]
pub struct JobOut {
    pub touch: bool,
    pub f: [f64; 3],
    pub ti: [f64; 3],
    pub tj: [f64; 3],
}

pub struct Stepper<'a> {
    pub bed: &'a Bed,
    pub st: &'a FineStatic,
    /// Pair models per ordered type pair (`ti * nt1 + tj`).
    pub models: &'a [Option<GranularModel>],
    /// Per type pair, the first with an equal model (`models[same[i]] == models[i]`).
    pub same: &'a [u32],
    pub nt1: usize,
    pub actions: &'a [Action],
    pub dt: f64,
    pub dtv: f64,
    /// The neighbor skin: candidates within contact + skin are kept.
    pub skin: f64,
    /// Squared displacement that triggers the exact engine's rebuild, (skin/2)².
    pub triggersq: f64,
    pub hsize: usize,
    pub rule: &'a GhostRule,
    /// History transfer factors (±1) between the two orders of a pair.
    pub transfer: &'a [f64],
    /// Local atom index of each fine.
    pub atom_of: &'a [usize],
    /// The classic pair style's own kernel (`gran/hooke` ...), if any.
    pub classic: Option<&'a ClassicPair>,
}

impl Stepper<'_> {
    /// Which candidates the exact engine evaluates under the frozen atom (bits of
    /// [`Fine::rep`]), decided from the positions of the last rebuild as the list build does.
    pub fn reps(&self, k: usize, p: &Fine) -> u16 {
        self.reps_of(k, p.xhold, &p.cand[..p.ncand as usize])
    }

    /// [`Self::reps`] for candidates `cand` and the trigger reference `xhold`.
    pub fn reps_of(&self, k: usize, xhold: [f64; 3], cand: &[u32]) -> u16 {
        let mut m = 0u16;
        let fine = Site {
            x: xhold,
            tag: self.st.tag[k],
            coll: self.st.coll[k],
            index: self.atom_of[k],
            ghost: false,
        };
        for (c, &img) in cand.iter().enumerate() {
            let img = img as usize;
            let bed = Site {
                x: self.bed.x[img],
                tag: self.bed.tag[img],
                coll: self.bed.coll[img],
                index: self.bed.owner[img] as usize,
                ghost: self.bed.shifted[img],
            };
            if !self.rule.kept_under(&fine, &bed) {
                m |= 1 << c;
            }
        }
        m
    }

    /// Gathers the candidates around the current position, shrinking the skin while there
    /// are more than [`CAP`].
    fn refresh(&self, k: usize, p: &mut Fine, buf: &mut Vec<u32>) -> Result<(), Overflow> {
        let r = self.st.radius[k];
        let mut skin = self.skin;
        loop {
            buf.clear();
            self.bed
                .query(&p.x, r, skin * 1.000001, self.st.class[k], buf);
            if buf.len() <= CAP {
                break;
            }
            if skin < 1e-9 * self.skin.max(r) {
                return Err(Overflow {
                    tag: self.st.tag[k],
                    touching: false,
                });
            }
            skin *= 0.5;
            super::stat_add(super::Stat::Halvings, 1);
        }
        super::stat_add(super::Stat::Refreshes, 1);
        super::stat_add(super::Stat::Cands, buf.len() as i64);
        p.ncand = buf.len() as u8;
        p.cand[..buf.len()].copy_from_slice(buf);
        for (c, &img) in buf.iter().enumerate() {
            let radsum = r + self.bed.radius[img as usize];
            p.cx[c] = self.bed.x[img as usize];
            p.ccut2[c] = radsum * radsum;
        }
        p.skin = skin;
        p.xref = p.x;
        p.refresh = false;
        p.rep = self.reps(k, p);
        Ok(())
    }

    /// Gathers the candidates again when the fine has moved more than their skin (or a
    /// wrap asked for it).
    #[inline(always)]
    pub fn refresh_if_moved(
        &self,
        k: usize,
        p: &mut Fine,
        x: [f64; 3],
        buf: &mut Vec<u32>,
    ) -> Result<(), Overflow> {
        let d = [x[0] - p.xref[0], x[1] - p.xref[1], x[2] - p.xref[2]];
        if p.refresh || d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > p.skin * p.skin {
            p.x = x;
            self.refresh(k, p, buf)?;
        }
        Ok(())
    }

    /// The contacts of a step on fine `k` at `x` with velocity `v` and spin `w`, first half:
    /// walks its candidates in order (separations drop their records, touches get one, in
    /// the order the exact engine's list holds the pair: seen from the fine, or under the
    /// frozen atom with the fine's image as j) and queues each touching contact in `jobs`
    /// for [`Self::evaluate`]; lane `lane` receives its force.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn gather(
        &self,
        k: usize,
        p: &mut Fine,
        lane: usize,
        x: [f64; 3],
        v: [f64; 3],
        w: [f64; 3],
        jobs: &mut Vec<Job>,
    ) -> Result<(), Overflow> {
        let st = self.st;
        let bed = self.bed;
        let (ri, mi, ti) = (st.radius[k], st.rmass[k], st.type_[k]);
        let first = jobs.len();
        for c in 0..p.ncand as usize {
            let img = p.cand[c] as usize;
            let tag = bed.tag[img];
            let under = p.rep & (1 << c) != 0;
            let (dx, rsq, cut2) = if under {
                let sh = bed.shift[img];
                let g = [x[0] + -sh[0], x[1] + -sh[1], x[2] + -sh[2]];
                let xb = bed.base[img];
                let dx = [xb[0] - g[0], xb[1] - g[1], xb[2] - g[2]];
                let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                let radsum = bed.radius[img] + ri;
                (dx, rsq, radsum * radsum)
            } else {
                let q = p.cx[c];
                let dx = [x[0] - q[0], x[1] - q[1], x[2] - q[2]];
                let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                (dx, rsq, p.ccut2[c])
            };
            if rsq >= cut2 {
                if p.ntouch > 0 {
                    p.drop_contact(tag);
                }
                continue;
            }
            p.slot(tag, st.tag[k], under, self.transfer)?;
            let (rb, tb) = (bed.radius[img], bed.type_[img]);
            let (model, how, input) = if under {
                let how = if bed.shifted[img] {
                    How::UnderShifted
                } else {
                    How::Under
                };
                (tb * self.nt1 + ti, how, [bed.v[img], v, bed.omega[img], w])
            } else {
                (
                    ti * self.nt1 + tb,
                    How::Own,
                    [v, bed.v[img], w, bed.omega[img]],
                )
            };
            let (r_i, r_j) = if under { (rb, ri) } else { (ri, rb) };
            jobs.push(Job {
                lane: lane as u8,
                slot: 0,
                how,
                model: self.same[model],
                tag,
                dx,
                vi: input[0],
                vj: input[1],
                wi: input[2],
                wj: input[3],
                ri: r_i,
                rj: r_j,
                meff: mi,
            });
        }
        // the records' places, now that this step's separations have been dropped
        for jb in &mut jobs[first..] {
            jb.slot = p.touch[..p.ntouch as usize]
                .iter()
                .position(|c| c.tag == jb.tag)
                .expect("invariant: a queued contact has its record") as u8;
        }
        if p.ntouch >= 3 {
            p.multi += 1;
        }
        Ok(())
    }

    /// Evaluates the queued contacts of a block's fines (`work[lane]`), four at a time in
    /// lanes where consecutive ones share a model (one at a time with a classic pair
    /// style's own kernel) (the kernel's arithmetic in each lane,
    /// bit for bit), editing their histories; `out[i]` receives job `i`'s result.
    #[inline(always)]
    pub fn evaluate(&self, jobs: &[Job], work: &mut [Fine], out: &mut Vec<JobOut>) {
        out.clear();
        out.resize(jobs.len(), JobOut::default());
        super::stat_add(super::Stat::Contacts, jobs.len() as i64);
        let mut i = 0;
        while i < jobs.len() {
            let model = jobs[i].model;
            let mut n = 1;
            // (two contacts on one record, two images of one frozen atom in a tiny box,
            // stay in order: the second sees the first's history)
            while n < W
                && self.classic.is_none()
                && i + n < jobs.len()
                && jobs[i + n].model == model
                && !jobs[i..i + n]
                    .iter()
                    .any(|o| o.lane == jobs[i + n].lane && o.slot == jobs[i + n].slot)
            {
                n += 1;
            }
            let m = self.models[model as usize]
                .as_ref()
                .expect("models derived at init");
            let hs = m.history_size();
            super::stat_add(super::Stat::Packets, 1);
            if n == 1 {
                let jb = &jobs[i];
                let inp = jb.input(self.dt);
                let h = &mut work[jb.lane as usize].touch[jb.slot as usize].hist[..hs];
                if let Some(o) = pair_contact(m, self.classic, &inp, h) {
                    out[i] = JobOut {
                        touch: true,
                        f: o.f,
                        ti: o.torque_i,
                        tj: o.torque_j,
                    };
                }
                i += 1;
                continue;
            }
            // lanes beyond n repeat the first contact (their results are not used)
            let mut inp = ContactInput::<F4> {
                dx: [F4([0.0; W]); 3],
                vi: [F4([0.0; W]); 3],
                vj: [F4([0.0; W]); 3],
                omegai: [F4([0.0; W]); 3],
                omegaj: [F4([0.0; W]); 3],
                ri: F4([0.0; W]),
                rj: F4([0.0; W]),
                meff: F4([0.0; W]),
                dt: self.dt,
                history_update: true,
            };
            let mut h = [F4([0.0; W]); H];
            for l in 0..W {
                let jb = &jobs[i + if l < n { l } else { 0 }];
                for d in 0..3 {
                    inp.dx[d].0[l] = jb.dx[d];
                    inp.vi[d].0[l] = jb.vi[d];
                    inp.vj[d].0[l] = jb.vj[d];
                    inp.omegai[d].0[l] = jb.wi[d];
                    inp.omegaj[d].0[l] = jb.wj[d];
                }
                inp.ri.0[l] = jb.ri;
                inp.rj.0[l] = jb.rj;
                inp.meff.0[l] = jb.meff;
                let rec = &work[jb.lane as usize].touch[jb.slot as usize].hist;
                for s in 0..hs {
                    h[s].0[l] = rec[s];
                }
            }
            let (touch, o) = compute_contacts(m, &inp, &mut h[..hs]);
            for l in 0..n {
                let jb = &jobs[i + l];
                let rec = &mut work[jb.lane as usize].touch[jb.slot as usize].hist;
                for s in 0..hs {
                    rec[s] = h[s].0[l];
                }
                if touch.0[l] != 0 {
                    let g = |v: &[F4; 3]| [v[0].0[l], v[1].0[l], v[2].0[l]];
                    out[i + l] = JobOut {
                        touch: true,
                        f: g(&o.f),
                        ti: g(&o.torque_i),
                        tj: g(&o.torque_j),
                    };
                }
            }
            i += n;
        }
    }

    /// Fix wall/gran's flat wall `slot` on fine `k`: adds its force and torque.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn wall(
        &self,
        k: usize,
        p: &mut Fine,
        slot: usize,
        model: &GranularModel,
        dim: usize,
        lo: f64,
        hi: f64,
        x: [f64; 3],
        v: [f64; 3],
        w: [f64; 3],
        f: &mut [f64; 3],
        t: &mut [f64; 3],
    ) {
        let (ri, mi) = (self.st.radius[k], self.st.rmass[k]);
        let dd = flat_wall_gap(x[dim], lo, hi);
        if !(dd * dd < ri * ri) {
            if p.wall_live[slot] {
                p.wall[slot] = [0.0; H];
                p.wall_live[slot] = false;
            }
            return;
        }
        let mut dxw = [0.0f64; 3];
        dxw[dim] = dd;
        p.wall_live[slot] = true;
        let inp = wall_input(dxw, 0.0, [0.0; 3], v, w, ri, mi, self.dt, true);
        let hs = model.history_size();
        if let Some(o) = compute_contact(model, &inp, &mut p.wall[slot][..hs]) {
            for n in 0..3 {
                f[n] += o.f[n];
                t[n] += o.torque_i[n];
            }
        }
    }
}
