//! lmp-rs's threads: rayon's global pool (`RAYON_NUM_THREADS` threads, else one per core),
//! created once, up front, by the program and by each library session. Rayon would create it
//! lazily on first use and panic if the operating system refuses a thread (a process or
//! memory limit, an absurd `RAYON_NUM_THREADS`); created here, a refusal is an `ERROR`.
use crate::error::Result;
use std::sync::OnceLock;

/// Create the global pool if nobody has; the error LAMMPS-style when the system refuses.
pub fn init_pool() -> Result<()> {
    static POOL: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    let r = POOL.get_or_init(|| match rayon::ThreadPoolBuilder::new().build_global() {
        Ok(()) => Ok(()),
        // only an I/O error (a thread not spawned) has a source; "already initialized"
        // means the pool exists, which is all that is asked
        Err(e) => match std::error::Error::source(&e) {
            Some(io) => Err(io.to_string()),
            None => Ok(()),
        },
    });
    match r {
        Ok(()) => Ok(()),
        Err(why) => Err(crate::err!(
            "Could not create the thread pool ({} threads{}): {}",
            requested(),
            match std::env::var("RAYON_NUM_THREADS") {
                Ok(v) => format!(", RAYON_NUM_THREADS={}", v),
                Err(_) => String::new(),
            },
            why
        )),
    }
}

/// The pool size rayon is asked for (its rule: `RAYON_NUM_THREADS` if a positive number,
/// else the available cores).
fn requested() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
