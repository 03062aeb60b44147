//! When the pair loop tallies the global virial (LAMMPS `Integrate::ev_set`'s `vflag_global`).
//!
//! LAMMPS tallies the virial only on steps where a pressure compute is due. lmp-rs uses a
//! simpler rule that tallies at least as often: at setup, on thermo output steps, and on every
//! step of a run once any command that can be evaluated during a run (a fix, compute, dump,
//! region or variable definition, or a `*_modify` of one) may read a pressure: its words name
//! a pressure thermo keyword (`press`, `pxx`..`pyz`, `enthalpy`; any word containing one, so
//! `c_thermo_press` too) or `c_ID` of a compute that is a pressure compute when the run
//! starts. The record is kept for the whole session (an `unfix` does not forget it).
//!
//! Fix gravity's energy (its scalar, `f_ID`) follows the same rule: computed at setup, on
//! thermo steps and outside runs, and on every step once such a command names `f_ID`.
use crate::lammps::Lammps;
use std::collections::BTreeSet;

/// What the commands seen so far could read (see the module doc).
#[derive(Debug, Clone, Default)]
pub struct VirialReaders {
    /// A word containing a pressure thermo keyword.
    pub keyword: bool,
    /// The IDs named as `c_ID` (or `C_ID`).
    pub compute_refs: BTreeSet<String>,
    /// The IDs named as `f_ID` (or `F_ID`).
    pub fix_refs: BTreeSet<String>,
}

/// Commands whose words may be evaluated during a run.
const SCANNED: &[&str] = &[
    "fix",
    "fix_modify",
    "compute",
    "compute_modify",
    "dump",
    "dump_modify",
    "region",
    "variable",
];

/// Thermo keywords that evaluate the pressure compute.
const KEYWORDS: &[&str] = &[
    "press", "pxx", "pyy", "pzz", "pxy", "pxz", "pyz", "enthalpy",
];

/// Records what the command `cmd args` could read during a run.
pub fn note_command(lmp: &mut Lammps, cmd: &str, args: &[String]) {
    if !SCANNED.contains(&cmd) {
        return;
    }
    // the definition of a pressure compute reads nothing itself
    if cmd == "compute" && args.get(2).is_some_and(|s| s == "pressure") {
        return;
    }
    let r = &mut lmp.update.virial_readers;
    for w in args {
        if KEYWORDS.iter().any(|k| w.contains(k)) {
            r.keyword = true;
        }
        let b = w.as_bytes();
        let mut k = 0;
        while k + 1 < b.len() {
            let c = b[k].to_ascii_lowercase();
            if (c == b'c' || c == b'f') && b[k + 1] == b'_' {
                let s = k + 2;
                let mut e = s;
                while e < b.len() && (b[e].is_ascii_alphanumeric() || b[e] == b'_') {
                    e += 1;
                }
                if e > s {
                    let refs = if c == b'c' {
                        &mut r.compute_refs
                    } else {
                        &mut r.fix_refs
                    };
                    refs.insert(w[s..e].to_string());
                }
                k = e;
            } else {
                k += 1;
            }
        }
    }
}

/// Whether the virial must be tallied on every step of the run about to start (else only at
/// setup and on thermo steps).
pub fn every_step(lmp: &Lammps) -> bool {
    let r = &lmp.update.virial_readers;
    r.keyword
        || lmp
            .modify
            .computes
            .iter()
            .any(|c| c.style() == "pressure" && r.compute_refs.contains(c.id()))
}

/// Whether fix `id`'s energy must be computed on the current step (see the module doc).
pub fn fix_energy_due(lmp: &Lammps, id: &str) -> bool {
    lmp.update.eflag_fix || lmp.update.virial_readers.fix_refs.contains(id)
}
