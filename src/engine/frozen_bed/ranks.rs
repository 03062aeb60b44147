//! The ranks of the partition a frozen-bed run is spread over (`mpiexec -np N lmp-rs` with
//! the `mpi` feature; one rank otherwise, where everything here is the identity).
//!
//! Every rank holds the whole atom state and the whole frozen bed (all ranks read the same
//! script and data); rank `r` of `n` advances the contiguous share
//! [`block(nblocks, r, n)`](crate::universe::comm::block) of the blocks of fines. A fine's
//! arithmetic depends only on itself and the static bed, so the share never changes a bit.
//! What the serial engine decides from all fines is agreed here, at the points where the
//! threaded engine combines its blocks: the earliest rebuild trigger (the minimum), lost
//! atoms (their sum; first, as the serial engine checks them before it replays), else the
//! first error in fine order (the lowest rank's). One collective per window pass and one per
//! rebuild: every rank wraps and replays its own fines, and only a rebuild that sorts the
//! atoms gathers every position. Per-fine values that other code reads (positions for the
//! sort, the atoms' state at a synchronisation, the virial terms, the contact histories at
//! the end) are gathered in fine order: the
//! concatenation of the ranks' contiguous shares is the serial order, so sums over it give
//! the serial bits.
use super::fines::Overflow;
use crate::universe::comm::{block, Comm};
use std::ops::Range;
use std::sync::Arc;

/// A rank's own failure, agreed across the ranks before anyone reports it.
#[derive(Debug, Clone, Copy)]
pub enum Local {
    Overflow(Overflow),
    /// A replay did not reproduce a fine's recorded position (an invariant; the atom's tag).
    Replay(i64),
    /// Fines outside the box after a rebuild's wrap: (atoms in the system, how many lost).
    Lost(u64, u64),
}

impl From<Overflow> for Local {
    fn from(o: Overflow) -> Local {
        Local::Overflow(o)
    }
}

/// This rank's share of a run's fines.
pub struct Ranks {
    comm: Arc<dyn Comm>,
    /// Own blocks of `LANES` fines, and the fines they hold.
    pub blocks: Range<usize>,
    pub fines: Range<usize>,
}

impl Ranks {
    /// The share of `nf` fines in blocks of `lanes` on this rank of `comm`.
    pub fn new(comm: Arc<dyn Comm>, nf: usize, lanes: usize) -> Ranks {
        let nblocks = nf.div_ceil(lanes);
        let blocks = block(nblocks, comm.rank(), comm.size());
        let fines = (blocks.start * lanes).min(nf)..(blocks.end * lanes).min(nf);
        Ranks {
            comm,
            blocks,
            fines,
        }
    }

    /// One rank: nothing to exchange.
    pub fn alone(&self) -> bool {
        self.comm.size() <= 1
    }

    /// `per` values of every fine, in fine order, on every rank: `pack(f, out)` appends fine
    /// `f`'s values; each rank packs its own fines.
    pub fn all_fines(
        &self,
        nf: usize,
        per: usize,
        pack: &dyn Fn(usize, &mut Vec<f64>),
    ) -> Vec<f64> {
        let range = if self.alone() {
            0..nf
        } else {
            self.fines.clone()
        };
        let mut mine = Vec::with_capacity(range.len() * per);
        for f in range {
            pack(f, &mut mine);
        }
        debug_assert_eq!(mine.len() % per.max(1), 0);
        if self.alone() {
            mine
        } else {
            self.comm.allgatherv_f64(&mine)
        }
    }

    /// The ranks' local results agreed: the first failure in fine order (the lowest failing
    /// rank's; each rank's own is its first in fine order), else the earliest trigger.
    pub fn agree(
        &self,
        local: std::result::Result<Option<i64>, Local>,
    ) -> std::result::Result<Option<i64>, Local> {
        if self.alone() {
            return local;
        }
        let mine = match local {
            Ok(t) => [0.0, 0.0, 0.0, t.map_or(-1.0, |t| t as f64)],
            Err(Local::Lost(n, lost)) => [3.0, n as f64, lost as f64, -1.0],
            Err(Local::Overflow(o)) => [1.0, o.tag as f64, f64::from(u8::from(o.touching)), -1.0],
            Err(Local::Replay(tag)) => [2.0, tag as f64, 0.0, -1.0],
        };
        let all = self.comm.allgatherv_f64(&mine);
        let lost: Vec<&[f64]> = all.chunks(4).filter(|r| r[0] == 3.0).collect();
        if let Some(r) = lost.first() {
            let n = lost.iter().map(|r| r[2] as u64).sum();
            return Err(Local::Lost(r[1] as u64, n));
        }
        let mut first: Option<i64> = None;
        for r in all.chunks(4) {
            match r[0] as i64 {
                1 => {
                    return Err(Local::Overflow(Overflow {
                        tag: r[1] as i64,
                        touching: r[2] != 0.0,
                    }))
                }
                2 => return Err(Local::Replay(r[1] as i64)),
                _ => {}
            }
            if r[3] >= 0.0 {
                let t = r[3] as i64;
                first = Some(first.map_or(t, |f| f.min(t)));
            }
        }
        Ok(first)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::universe::SelfComm;

    #[test]
    fn one_rank_is_the_identity() {
        let r = Ranks::new(Arc::new(SelfComm), 70, 32);
        assert!(r.alone());
        assert_eq!((r.blocks.clone(), r.fines.clone()), (0..3, 0..70));
        let v = r.all_fines(3, 2, &|f, out| out.extend([f as f64, -(f as f64)]));
        assert_eq!(v, vec![0.0, -0.0, 1.0, -1.0, 2.0, -2.0]);
        assert_eq!(r.agree(Ok(Some(5))).unwrap(), Some(5));
    }
}
