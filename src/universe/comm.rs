//! The processes an engine runs on, behind one trait: [`Comm`] is a communicator (LAMMPS's
//! `world` of one partition, or `universe->uworld`), with rank, size, barrier, reductions,
//! broadcast and gathers. [`SelfComm`] is the one-process communicator of the build without
//! MPI (and of each threaded partition); `universe::mpi::MpiComm` (feature `mpi`) wraps an MPI
//! communicator.
//!
//! An engine finds its world's communicator at `lmp.vars.place().world` (and the universe's
//! at `.universe`); it survives `clear`. How an engine that spreads one run over the ranks of a
//! world uses it (the frozen-bed engine, `engine::frozen_bed::ranks`; the exact engine refuses
//! a world of several ranks, `run::exact_on_one_rank`):
//! - the share of the fines: rank `r` of `n` owns the contiguous block
//!   [`block(nfines, r, n)`](block) of the fines in their serial order, the frozen bed is
//!   replicated on every rank;
//! - reductions whose result must not depend on the number of ranks (thermo sums, computes,
//!   anything summed in floating point): [`Comm::allgatherv_f64`] the per-atom (or per-block)
//!   values and sum the concatenation in order on every rank — the concatenation in rank order
//!   of contiguous blocks *is* the serial order, so 1, 2 and 3 ranks give the same bits.
//!   [`Comm::sum_f64`] (MPI_Allreduce) is only for sums whose rounding does not matter, or
//!   integers ([`Comm::sum_i64`]); [`Comm::max_f64`] / [`Comm::min_f64`] are exact anyway;
//! - dumps, restart and data files: the frozen-bed engine replicates the whole state on every
//!   rank at each synchronisation, so world rank 0 writes each file from its own copy and the
//!   others write nothing (`lineio::writes_files`); an engine that keeps only a share of the
//!   atoms would [`Comm::gather_bytes`] the rows to rank 0 instead. Screen and log are world
//!   rank 0's;
//! - input-side decisions taken on one rank (a `next` of a universe variable, a random seed read
//!   from a file): world rank 0 decides, [`Comm::bcast_bytes`] tells the others.
use std::ops::Range;

/// A communicator: the processes of one world, or of the universe.
///
/// Every collective (all methods but `rank`, `size`, `is_mpi`, `abort`) must be called by all
/// ranks of the communicator in the same order, as in MPI.
pub trait Comm: Send + Sync {
    /// This process's rank, 0-based.
    fn rank(&self) -> usize;
    /// Number of processes.
    fn size(&self) -> usize;
    /// Backed by MPI (and so `abort` is `MPI_Abort`).
    fn is_mpi(&self) -> bool {
        false
    }
    fn barrier(&self);
    /// Element-wise sum over ranks, in place; every rank gets the result. The order of the
    /// floating-point additions is MPI's: use [`Comm::allgatherv_f64`] for bitwise
    /// rank-independent sums.
    fn sum_f64(&self, v: &mut [f64]);
    /// Element-wise integer sum over ranks, in place, on every rank.
    fn sum_i64(&self, v: &mut [i64]);
    /// Element-wise maximum over ranks, in place, on every rank.
    fn max_f64(&self, v: &mut [f64]);
    /// Element-wise minimum over ranks, in place, on every rank.
    fn min_f64(&self, v: &mut [f64]);
    /// `root`'s bytes to every rank (`buf` is resized on the others).
    fn bcast_bytes(&self, root: usize, buf: &mut Vec<u8>);
    /// Every rank's `mine`, in rank order, on `root`; `None` on the other ranks.
    fn gather_bytes(&self, root: usize, mine: &[u8]) -> Option<Vec<Vec<u8>>>;
    /// Every rank's `mine` concatenated in rank order, on every rank.
    fn allgatherv_f64(&self, mine: &[f64]) -> Vec<f64>;
    /// End every process of this communicator with status `code` (MPI_Abort under MPI; the
    /// process's own exit otherwise). Stdout is flushed first.
    fn abort(&self, code: i32) -> !;
}

/// The communicator of one process alone (rank 0 of 1): the build without MPI, each world of
/// the threaded partitions, and the `-np 1` start of the MPI build.
#[derive(Debug, Default, Clone, Copy)]
pub struct SelfComm;

impl Comm for SelfComm {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn barrier(&self) {}
    fn sum_f64(&self, _v: &mut [f64]) {}
    fn sum_i64(&self, _v: &mut [i64]) {}
    fn max_f64(&self, _v: &mut [f64]) {}
    fn min_f64(&self, _v: &mut [f64]) {}
    fn bcast_bytes(&self, _root: usize, _buf: &mut Vec<u8>) {}
    fn gather_bytes(&self, _root: usize, mine: &[u8]) -> Option<Vec<Vec<u8>>> {
        Some(vec![mine.to_vec()])
    }
    fn allgatherv_f64(&self, mine: &[f64]) -> Vec<f64> {
        mine.to_vec()
    }
    fn abort(&self, code: i32) -> ! {
        use std::io::Write;
        let _ = std::io::stdout().flush();
        std::process::exit(code)
    }
}

/// Rank `rank`'s share of `n` items split over `size` ranks: contiguous blocks in item order,
/// the first `n % size` ranks one item longer. Blocks of ranks 0..size concatenate to 0..n.
pub fn block(n: usize, rank: usize, size: usize) -> Range<usize> {
    let size = size.max(1);
    let (q, r) = (n / size, n % size);
    let start = rank * q + rank.min(r);
    let len = q + usize::from(rank < r);
    start..(start + len).min(n)
}

/// Sum of `v` in order (left to right), as the serial engine sums.
pub fn ordered_sum(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, &x| a + x)
}

/// MPI ranks this process was started among, as the common launchers tell it through the
/// environment (MPICH/Intel MPI's hydra `PMI_SIZE` / `PMI_RANK` / `MPI_LOCALNRANKS`, Open MPI's
/// `OMPI_COMM_WORLD_SIZE` / `OMPI_COMM_WORLD_RANK`, MVAPICH's `MV2_COMM_WORLD_SIZE`, PMIx's
/// `PMIX_RANK`): `(size, rank)`, with size at least 2 when a rank above 0 is seen. `None`:
/// not started by a launcher, or as its only rank.
pub fn launcher_ranks(env: &dyn Fn(&str) -> Option<String>) -> Option<(usize, usize)> {
    let num = |k: &str| env(k).and_then(|v| v.trim().parse::<usize>().ok());
    let size = [
        "PMI_SIZE",
        "OMPI_COMM_WORLD_SIZE",
        "MV2_COMM_WORLD_SIZE",
        "MPI_LOCALNRANKS",
    ]
    .iter()
    .filter_map(|k| num(k))
    .max()
    .unwrap_or(0);
    let rank = [
        "PMI_RANK",
        "OMPI_COMM_WORLD_RANK",
        "MV2_COMM_WORLD_RANK",
        "PMIX_RANK",
    ]
    .iter()
    .filter_map(|k| num(k))
    .max()
    .unwrap_or(0);
    let size = size.max(if rank > 0 { rank + 1 } else { 0 });
    (size > 1).then_some((size, rank))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_in_order() {
        for n in [0, 1, 2, 7, 10, 101] {
            for size in 1..5 {
                let mut next = 0;
                for r in 0..size {
                    let b = block(n, r, size);
                    assert_eq!(b.start, next);
                    assert!(b.len() <= n / size + 1 && b.len() >= n / size);
                    next = b.end;
                }
                assert_eq!(next, n);
            }
        }
    }

    #[test]
    fn self_comm_is_identity() {
        let c = SelfComm;
        let mut v = vec![1.5, -2.0];
        c.sum_f64(&mut v);
        c.max_f64(&mut v);
        assert_eq!(v, vec![1.5, -2.0]);
        assert_eq!(c.gather_bytes(0, b"ab"), Some(vec![b"ab".to_vec()]));
        assert_eq!(c.allgatherv_f64(&[3.0]), vec![3.0]);
        assert_eq!((c.rank(), c.size(), c.is_mpi()), (0, 1, false));
    }

    #[test]
    fn launcher_environment() {
        let with = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                pairs
                    .iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(launcher_ranks(&with(&[])), None);
        assert_eq!(
            launcher_ranks(&with(&[("PMI_SIZE", "1"), ("PMI_RANK", "0")])),
            None
        );
        assert_eq!(
            launcher_ranks(&with(&[("PMI_SIZE", "2"), ("PMI_RANK", "1")])),
            Some((2, 1))
        );
        assert_eq!(
            launcher_ranks(&with(&[("OMPI_COMM_WORLD_SIZE", "3")])),
            Some((3, 0))
        );
        assert_eq!(launcher_ranks(&with(&[("PMIX_RANK", "2")])), Some((3, 2)));
        assert_eq!(
            launcher_ranks(&with(&[("MPI_LOCALNRANKS", "4"), ("PMI_RANK", "x")])),
            Some((4, 0))
        );
    }
}
