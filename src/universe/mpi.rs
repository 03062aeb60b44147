//! MPI through rsmpi (cargo feature `mpi`): the universe (`MPI_COMM_WORLD`), the world of
//! each partition (split by partition number, as LAMMPS's `Universe` does), and [`MpiComm`],
//! the [`Comm`] over an MPI communicator.
//!
//! MPI is initialised once, in `main`, at [`Threading::Funneled`]: only the main thread
//! calls MPI. [`MpiComm`] checks this on every call (it is `Send + Sync` so that it can sit in
//! a [`Place`](super::Place), which threaded partitions move into their threads; under MPI
//! there are no partition threads, and rayon's workers never see it).
use super::comm::Comm;
use mpi::collective::SystemOperation;
use mpi::datatype::PartitionMut;
use mpi::environment::{Threading, Universe};
use mpi::topology::{Color, SimpleCommunicator};
use mpi::traits::*;
use mpi::Count;
use std::sync::Mutex;
use std::thread::ThreadId;

/// The MPI environment; dropping it finalises MPI.
static UNIVERSE: Mutex<Option<Universe>> = Mutex::new(None);
/// The thread that initialised MPI (the only one allowed to call it).
static MAIN: Mutex<Option<ThreadId>> = Mutex::new(None);

/// An MPI communicator as a [`Comm`].
pub struct MpiComm {
    comm: SimpleCommunicator,
    rank: usize,
    size: usize,
}

// SAFETY: MPI is initialised at `Threading::Funneled` and every method first checks (`own`)
// that it runs on the thread that initialised MPI, so the handle is never used from two
// threads; moving or sharing the handle itself between threads is harmless.
unsafe impl Send for MpiComm {}
unsafe impl Sync for MpiComm {}

/// Initialise MPI (once, from `main`'s thread). Returns the universe communicator; `None` if
/// MPI could not be initialised.
pub fn init() -> Option<MpiComm> {
    let (universe, _level) = mpi::initialize_with_threading(Threading::Funneled)?;
    let world = universe.world();
    *MAIN.lock().unwrap_or_else(|p| p.into_inner()) = Some(std::thread::current().id());
    *UNIVERSE.lock().unwrap_or_else(|p| p.into_inner()) = Some(universe);
    Some(MpiComm::new(world))
}

/// Finalise MPI if it was initialised (every rank, after its last MPI call).
pub fn finalize() {
    let u = UNIVERSE.lock().unwrap_or_else(|p| p.into_inner()).take();
    drop(u);
}

fn own() {
    let main = *MAIN.lock().unwrap_or_else(|p| p.into_inner());
    assert_eq!(
        main,
        Some(std::thread::current().id()),
        "MPI called from a thread other than the one that initialised it"
    );
}

fn counts(sizes: &[usize]) -> (Vec<Count>, Vec<Count>) {
    let c: Vec<Count> = sizes.iter().map(|&n| n as Count).collect();
    let d: Vec<Count> = c
        .iter()
        .scan(0, |acc, &n| {
            let here = *acc;
            *acc += n;
            Some(here)
        })
        .collect();
    (c, d)
}

impl MpiComm {
    fn new(comm: SimpleCommunicator) -> Self {
        let rank = comm.rank() as usize;
        let size = comm.size() as usize;
        MpiComm { comm, rank, size }
    }

    /// The communicator of the processes with the same `color` (a partition's world), ranked
    /// in their order here (`MPI_Comm_split(comm, color, 0)`). Collective.
    pub fn split(&self, color: usize) -> MpiComm {
        own();
        let c = self
            .comm
            .split_by_color(Color::with_value(color as i32))
            .expect("a color was given, so MPI_Comm_split returns a communicator");
        MpiComm::new(c)
    }

    /// Returns once every rank has come here, giving the processor away while it waits: a
    /// blocking MPI collective polls at full speed, and on a machine with more busy processes
    /// than cores that polling takes the time of the very rank being waited for. Called before
    /// the gathers an engine makes between its compute phases (rank-independent results do
    /// not depend on it; only the waiting does).
    fn arrive(&self) {
        let mut req = self.comm.immediate_barrier();
        let mut polls = 0u32;
        loop {
            match req.test() {
                Ok(_) => return,
                Err(r) => req = r,
            }
            polls += 1;
            if polls < 20 {
                std::hint::spin_loop();
            } else {
                std::thread::sleep(std::time::Duration::from_micros(20));
            }
        }
    }

    fn all_sizes(&self, n: usize) -> Vec<usize> {
        let mut all = vec![0u64; self.size];
        self.comm.all_gather_into(&(n as u64), &mut all[..]);
        all.into_iter().map(|x| x as usize).collect()
    }
}

impl Comm for MpiComm {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.size
    }
    fn is_mpi(&self) -> bool {
        true
    }
    fn barrier(&self) {
        own();
        self.comm.barrier();
    }
    fn sum_f64(&self, v: &mut [f64]) {
        own();
        let send = v.to_vec();
        self.comm
            .all_reduce_into(&send[..], v, SystemOperation::sum());
    }
    fn sum_i64(&self, v: &mut [i64]) {
        own();
        let send = v.to_vec();
        self.comm
            .all_reduce_into(&send[..], v, SystemOperation::sum());
    }
    fn max_f64(&self, v: &mut [f64]) {
        own();
        let send = v.to_vec();
        self.comm
            .all_reduce_into(&send[..], v, SystemOperation::max());
    }
    fn min_f64(&self, v: &mut [f64]) {
        own();
        let send = v.to_vec();
        self.comm
            .all_reduce_into(&send[..], v, SystemOperation::min());
    }
    fn bcast_bytes(&self, root: usize, buf: &mut Vec<u8>) {
        own();
        let r = self.comm.process_at_rank(root as i32);
        let mut n = buf.len() as u64;
        r.broadcast_into(&mut n);
        buf.resize(n as usize, 0);
        r.broadcast_into(&mut buf[..]);
    }
    fn gather_bytes(&self, root: usize, mine: &[u8]) -> Option<Vec<Vec<u8>>> {
        own();
        let sizes = self.all_sizes(mine.len());
        let r = self.comm.process_at_rank(root as i32);
        if self.rank == root {
            let (c, d) = counts(&sizes);
            let mut all = vec![0u8; sizes.iter().sum()];
            {
                let mut part = PartitionMut::new(&mut all[..], c, &d[..]);
                r.gather_varcount_into_root(mine, &mut part);
            }
            let mut out = Vec::with_capacity(self.size);
            let mut at = 0;
            for n in sizes {
                out.push(all[at..at + n].to_vec());
                at += n;
            }
            Some(out)
        } else {
            r.gather_varcount_into(mine);
            None
        }
    }
    fn allgatherv_f64(&self, mine: &[f64]) -> Vec<f64> {
        own();
        self.arrive();
        let sizes = self.all_sizes(mine.len());
        let (c, d) = counts(&sizes);
        let mut all = vec![0f64; sizes.iter().sum()];
        {
            let mut part = PartitionMut::new(&mut all[..], c, &d[..]);
            self.comm.all_gather_varcount_into(mine, &mut part);
        }
        all
    }
    fn abort(&self, code: i32) -> ! {
        use std::io::Write;
        let _ = std::io::stdout().flush();
        let _ = std::io::stderr().flush();
        self.comm.abort(code)
    }
}
