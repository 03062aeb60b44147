//! Issue 16: mutation fuzzing of the restart, data and dump readers, run by `cargo test` on
//! the stable toolchain (the libFuzzer target in `fuzz/` needs nightly).
//!
//! Seeds are written here by lmp-rs itself (a restart file with contact history, groups and
//! a per-atom fix; a data file; a dump), so nothing outside the repository is needed. Each
//! case mutates a seed (bit flips; 4- and 8-byte fields overwritten with boundary values:
//! 0, -1, INT_MAX, INT_MIN, 1e300, NaN, inf, 5e-324; truncation; cut, repeated or inserted
//! spans; in text files also numbers replaced by huge/odd ones and lines dropped, repeated
//! or swapped), reads it in-process through the library session and, when it is accepted,
//! runs two steps and writes it back. The outcome must be a clean `ERROR` (or success):
//! no panic, no hang (a watchdog), no runaway allocation (the test process runs under an
//! address-space limit when `prlimit` exists). Deterministic: a fixed seed and case list,
//! all of it run whatever the machine's speed; `LMP_RS_FUZZ_CASES` (default 600 per reader)
//! lengthens it and `LMP_RS_FUZZ_SEED` changes the sequence for a longer search
//! (`LMP_RS_FUZZ_CASES=100000 cargo test --release --test fuzz_readers`). A failing case is saved under the scratch folder and named in the panic.
mod common;
use lmp_rs::input::Stop;
use lmp_rs::session::Session;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn env_num(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// One library instance on a script; Ok(true) when it ran through, Ok(false) on an ERROR.
fn run_script(script: &str) -> Result<bool, String> {
    let args: Vec<String> = ["-log", "none", "-screen", "none", "-nocite"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut s = Session::open(&args).map_err(|e| e.to_string())?;
    let r = s.commands_string(script);
    s.close();
    match r {
        Ok(()) | Err(Stop::Quit(_)) => Ok(true),
        Err(Stop::Error(e)) => {
            let m = e.to_string();
            if !m.starts_with("ERROR") {
                return Err(format!("error without ERROR: {m}"));
            }
            Ok(false)
        }
    }
}

/// Keep the whole process under an address-space limit: a runaway allocation aborts the
/// test instead of swapping the machine (rayon's and the watchdog's thread stacks fit).
fn limit_memory() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = std::process::Command::new("prlimit")
            .args([
                "--pid",
                &std::process::id().to_string(),
                "--as=12000000000:12000000000",
            ])
            .status();
    });
}

const SETUP: &str = "units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\n\
     boundary p f p\nregion box block 0 0.01 0 0.01 0 0.01 units box\ncreate_box 2 box\n\
     create_atoms 1 single 0.002 0.002 0.002 units box\n\
     create_atoms 2 single 0.0029 0.002 0.002 units box\n\
     create_atoms 1 single 0.006 0.007 0.004 units box\n\
     set type * diameter 0.001 density 2500\ngroup light type 1\n\
     pair_style granular\n\
     pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n\
     velocity all set 0.01 0 0\n\
     fix w all wall/gran granular hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5 yplane 0 NULL\n\
     fix 1 all nve/sphere\ntimestep 1e-6\n";

const PAIR: &str = "pair_style granular\n\
     pair_coeff * * hertz/material 1e6 0.3 0.3 tangential linear_history 1.0 0.0 0.5\n";

/// The seeds: (restart bytes, data text, dump text), written by lmp-rs.
fn seeds(dir: &Path) -> (Vec<u8>, Vec<u8>, Vec<u8>) {
    let p = |n: &str| dir.join(n).to_string_lossy().into_owned();
    let script = format!(
        "{SETUP}dump d all custom 2 {} id type x y z vx vy vz radius\nrun 6\n\
         write_restart {}\nwrite_data {}\n",
        p("seed.dump"),
        p("seed.restart"),
        p("seed.data")
    );
    assert_eq!(run_script(&script), Ok(true), "seed script");
    let rd = |n: &str| std::fs::read(dir.join(n)).unwrap();
    (rd("seed.restart"), rd("seed.data"), rd("seed.dump"))
}

const INTS: [i32; 6] = [0, -1, 1, i32::MAX, i32::MIN, 1 << 20];
const DOUBLES: [f64; 8] = [
    0.0,
    -1.0,
    1.0e300,
    -1.0e300,
    f64::NAN,
    f64::INFINITY,
    5e-324,
    1.0e10,
];
const NUMBERS: [&str; 12] = [
    "1e999",
    "-1e999",
    "nan",
    "inf",
    "2147483648",
    "9223372036854775808",
    "-1",
    "0",
    "1e300",
    "4.9e-324",
    "99999999999",
    "0x10",
];

fn mutate_binary(b: &mut Vec<u8>, rng: &mut Rng) {
    for _ in 0..1 + rng.below(3) {
        let len = b.len();
        if len == 0 {
            return;
        }
        match rng.below(8) {
            0 => {
                let i = rng.below(len);
                b[i] ^= 1 << rng.below(8);
            }
            1 | 2 => {
                let at = rng.below(len / 4) * 4;
                let v = INTS[rng.below(INTS.len())].to_le_bytes();
                if at + 4 <= len {
                    b[at..at + 4].copy_from_slice(&v);
                }
            }
            3 | 4 => {
                // the record fields are doubles at 8-byte steps from an odd 4-byte start:
                // try both alignments
                let at = rng.below(len / 4) * 4;
                let v = DOUBLES[rng.below(DOUBLES.len())].to_le_bytes();
                if at + 8 <= len {
                    b[at..at + 8].copy_from_slice(&v);
                }
            }
            5 => b.truncate(rng.below(len)),
            6 => {
                let i = rng.below(len);
                let n = 1 + rng.below(16.min(len - i));
                b.drain(i..i + n);
            }
            _ => {
                let i = rng.below(len);
                let n = 1 + rng.below(16.min(len - i));
                let span: Vec<u8> = b[i..i + n].to_vec();
                let at = rng.below(len);
                b.splice(at..at, span);
            }
        }
    }
}

fn mutate_text(b: &mut Vec<u8>, rng: &mut Rng) {
    for _ in 0..1 + rng.below(3) {
        let len = b.len();
        if len == 0 {
            return;
        }
        let line_at = |b: &[u8], i: usize| {
            let s = b[..i]
                .iter()
                .rposition(|&c| c == b'\n')
                .map_or(0, |p| p + 1);
            let e = b[i..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(b.len(), |p| i + p + 1);
            (s, e)
        };
        match rng.below(7) {
            0 => {
                let i = rng.below(len);
                b[i] ^= 1 << rng.below(8);
            }
            1 | 2 => {
                // a number (a run of digit-ish bytes) replaced by an odd one
                let i = rng.below(len);
                let is_num = |c: u8| c.is_ascii_digit() || b"+-.eE".contains(&c);
                if is_num(b[i]) {
                    let s = b[..i]
                        .iter()
                        .rposition(|&c| !is_num(c))
                        .map_or(0, |p| p + 1);
                    let e = b[i..]
                        .iter()
                        .position(|&c| !is_num(c))
                        .map_or(len, |p| i + p);
                    let w = NUMBERS[rng.below(NUMBERS.len())].as_bytes().to_vec();
                    b.splice(s..e, w);
                }
            }
            3 => b.truncate(rng.below(len)),
            4 => {
                let (s, e) = line_at(b, rng.below(len));
                b.drain(s..e);
            }
            5 => {
                let (s, e) = line_at(b, rng.below(len));
                let l: Vec<u8> = b[s..e].to_vec();
                for _ in 0..1 + rng.below(3) {
                    b.splice(s..s, l.iter().copied());
                }
            }
            _ => {
                let (s1, e1) = line_at(b, rng.below(len));
                let l: Vec<u8> = b[s1..e1].to_vec();
                b.drain(s1..e1);
                let at = if b.is_empty() {
                    0
                } else {
                    line_at(b, rng.below(b.len())).0
                };
                b.splice(at..at, l);
            }
        }
    }
}

struct Reader {
    name: &'static str,
    seed: Vec<u8>,
    binary: bool,
    file: &'static str,
    /// The script reading `file` (its absolute path substituted for FILE, the scratch
    /// folder for DIR).
    script: String,
}

/// Run every case of `reader` on a worker thread under a watchdog; returns (cases, errors).
fn fuzz(dir: &Path, reader: Reader, salt: u64) -> (usize, usize) {
    let cases = env_num("LMP_RS_FUZZ_CASES", 600.0) as usize;
    let file = dir.join(reader.file);
    let script = reader
        .script
        .replace("FILE", &file.to_string_lossy())
        .replace("DIR", &dir.to_string_lossy());
    // the unmutated seed must go through: otherwise every case would stop at the same place
    std::fs::write(&file, &reader.seed).unwrap();
    assert_eq!(
        run_script(&script),
        Ok(true),
        "{} seed: {script}",
        reader.name
    );
    let extra_seed = env_num("LMP_RS_FUZZ_SEED", 0.0) as u64;
    let (tx, rx) = mpsc::channel::<(usize, Result<bool, String>)>();
    let file2 = file.clone();
    let seed = reader.seed.clone();
    let binary = reader.binary;
    let worker = std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ salt ^ extra_seed);
            for k in 0..cases {
                let mut b = seed.clone();
                if binary {
                    mutate_binary(&mut b, &mut rng);
                } else {
                    mutate_text(&mut b, &mut rng);
                }
                std::fs::write(&file2, &b).unwrap();
                let r = std::panic::catch_unwind(|| run_script(&script)).unwrap_or_else(|p| {
                    let m = p
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    Err(format!("panic: {m}"))
                });
                let bad = r.is_err();
                if tx.send((k, r)).is_err() || bad {
                    return;
                }
            }
        })
        .unwrap();
    let (mut n, mut errors) = (0, 0);
    loop {
        match rx.recv_timeout(Duration::from_secs(60)) {
            Ok((k, Ok(ran))) => {
                n = k + 1;
                errors += usize::from(!ran);
            }
            Ok((k, Err(why))) => {
                let keep = dir.join(format!("failing-{}-{k}", reader.name));
                let _ = std::fs::copy(&file, &keep);
                panic!(
                    "{} reader, case {k}: {why}\n(input kept as {})",
                    reader.name,
                    keep.display()
                );
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let keep = dir.join(format!("hanging-{}", reader.name));
                let _ = std::fs::copy(&file, &keep);
                panic!(
                    "{} reader: a case ran for over 60 s (input kept as {})",
                    reader.name,
                    keep.display()
                );
            }
        }
    }
    worker.join().unwrap();
    eprintln!("{}: {n} mutated files, {errors} gave an ERROR", reader.name);
    (n, errors)
}

fn scratch_dir(tag: &str) -> PathBuf {
    limit_memory();
    common::scratch(&format!("fuzz-{tag}"))
}

#[test]
fn mutated_restart_files() {
    let dir = scratch_dir("restart");
    let (restart, _, _) = seeds(&dir);
    let (n, errors) = fuzz(
        &dir,
        Reader {
            name: "restart",
            seed: restart,
            binary: true,
            file: "m.restart",
            script: "read_restart FILE\ncomm_modify vel yes\nfix 1 all nve/sphere\n\
                     run 2\nwrite_restart DIR/again.restart\n"
                .into(),
        },
        1,
    );
    assert!(n >= 20, "only {n} cases ran");
    // most mutations of a binary file must be caught, not read as something else
    assert!(
        errors * 3 > n,
        "only {errors} of {n} mutated restart files rejected"
    );
}

#[test]
fn mutated_data_files() {
    let dir = scratch_dir("data");
    let (_, data, _) = seeds(&dir);
    let (n, _) = fuzz(
        &dir,
        Reader {
            name: "data",
            seed: data,
            binary: false,
            file: "m.data",
            script: format!(
                "units si\natom_style sphere\ncomm_modify vel yes\nboundary p f p\nread_data FILE\n{PAIR}\
                 fix 1 all nve/sphere\ntimestep 1e-6\nrun 2\nwrite_data DIR/again.data\n"
            ),
        },
        2,
    );
    assert!(n >= 20, "only {n} cases ran");
}

#[test]
fn mutated_dump_files() {
    let dir = scratch_dir("dump");
    let (_, _, dump) = seeds(&dir);
    let (n, _) = fuzz(
        &dir,
        Reader {
            name: "dump",
            seed: dump,
            binary: false,
            file: "m.dump",
            script: format!(
                "units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\nboundary p f p\n\
                 region box block 0 0.01 0 0.01 0 0.01 units box\ncreate_box 2 box\n\
                 create_atoms 1 single 0.002 0.002 0.002 units box\n{PAIR}\
                 read_dump FILE 4 x y z vx vy vz box yes add yes\n\
                 set type * diameter 0.001 density 2500\n\
                 fix 1 all nve/sphere\ntimestep 1e-6\nrun 2\n\
                 rerun FILE dump x y z\n"
            ),
        },
        3,
    );
    assert!(n >= 20, "only {n} cases ran");
}

include!("../fuzz/script_reader_body.rs");

/// The libFuzzer target's body (`fuzz/`, nightly only) on stable: mutations of its corpus
/// (`fuzz/corpus/script_reader/`) and of the bad-input scripts (`inputs/bad/`), in-process.
#[test]
fn script_reader_target_on_mutated_corpus() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut seeds: Vec<Vec<u8>> = vec![];
    for d in ["fuzz/corpus/script_reader", "inputs/bad"] {
        let mut names: Vec<PathBuf> = std::fs::read_dir(root.join(d))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        names.sort();
        seeds.extend(names.iter().map(|p| std::fs::read(p).unwrap()));
    }
    assert!(seeds.len() > 100, "corpus missing: {}", seeds.len());
    let cases = 20 * env_num("LMP_RS_FUZZ_CASES", 600.0) as usize;
    let mut rng = Rng(0xC0FF_EE00 ^ env_num("LMP_RS_FUZZ_SEED", 0.0) as u64);
    let mut n = 0;
    for k in 0..cases {
        let mut b = seeds[k % seeds.len()].clone();
        if k >= seeds.len() {
            if rng.below(2) == 0 {
                mutate_text(&mut b, &mut rng);
            } else {
                mutate_binary(&mut b, &mut rng);
            }
            // the reader's own syntax: continuation, triple quotes, comments, labels
            for _ in 0..rng.below(3) {
                let tok: &[u8] = [
                    &b"&\n"[..],
                    b"\"\"\"",
                    b"#",
                    b"'",
                    b"\"",
                    b"label nowhere\n",
                ][rng.below(6)];
                let at = rng.below(b.len() + 1);
                b.splice(at..at, tok.iter().copied());
            }
        }
        if std::panic::catch_unwind(|| script_reader_case(&b)).is_err() {
            let keep = common::scratch("fuzz-script").join("failing-script");
            std::fs::write(&keep, &b).unwrap();
            panic!(
                "script reader panicked on case {k} (input kept as {})",
                keep.display()
            );
        }
        n += 1;
    }
    eprintln!("script reader: {n} inputs");
    assert!(n >= seeds.len());
}
