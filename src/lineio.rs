//! Careful file I/O. Reading: bounded lines for every text file lmp-rs reads (input scripts,
//! data files, dump files, plain or gzipped): a line longer than [`MAX_LINE`] bytes is an
//! error, so `read_data /dev/zero` or a small `.gz` holding one 3 GB line stop at once
//! instead of growing a buffer until memory runs out. Writing: [`write_whole`] puts restart
//! and data files on disk whole or not at all.
use std::io::{BufRead, Error, ErrorKind, Result, Write};

/// Longest line accepted: 64 MiB (a 200,000-term formula is 400 kB).
pub const MAX_LINE: usize = 64 << 20;

/// `read_until(b'\n')` that fails with `InvalidData` once the line passes `max` bytes.
/// Returns the bytes read (0 at end of file); the newline, if any, stays in `buf`.
pub fn read_line_bounded<R: BufRead + ?Sized>(
    r: &mut R,
    buf: &mut Vec<u8>,
    max: usize,
) -> Result<usize> {
    let start = buf.len();
    loop {
        let (done, used) = {
            let avail = match r.fill_buf() {
                Ok(b) => b,
                Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            };
            if avail.is_empty() {
                return Ok(buf.len() - start);
            }
            match avail.iter().position(|&c| c == b'\n') {
                Some(k) => {
                    buf.extend_from_slice(&avail[..=k]);
                    (true, k + 1)
                }
                None => {
                    buf.extend_from_slice(avail);
                    (false, avail.len())
                }
            }
        };
        r.consume(used);
        if buf.len() - start > max {
            return Err(Error::new(ErrorKind::InvalidData, too_long(max)));
        }
        if done {
            return Ok(buf.len() - start);
        }
    }
}

/// The message of an over-long line.
pub fn too_long(max: usize) -> String {
    format!("line longer than {} bytes", max)
}

static WRITES_FILES: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

/// Whether this process writes output files (log, dumps, restart and data files, fix and
/// `print` files, `shell` file commands): false only on the ranks other than 0 of a
/// simulation spread over several MPI ranks, whose rank 0 writes every file once, as
/// LAMMPS's does. Every rank holds the whole state, so what rank 0 writes is the whole.
pub fn writes_files() -> bool {
    WRITES_FILES.load(std::sync::atomic::Ordering::Relaxed)
}

/// Set once at the start of this process's world (see [`writes_files`]).
pub fn set_writes_files(on: bool) {
    WRITES_FILES.store(on, std::sync::atomic::Ordering::Relaxed)
}

/// A file handle that discards what is written: the output files of a rank that
/// [does not write files](writes_files).
pub fn discard_file() -> Result<std::fs::File> {
    std::fs::OpenOptions::new().write(true).open("/dev/null")
}

/// Why [`write_whole`] failed: creating the file, or writing it.
#[derive(Debug)]
pub enum WriteError {
    Open(Error),
    Write(Error),
}

/// Write `bytes` to `path` so that a kill at any moment leaves either the old file or the
/// whole new one: written to a temporary file beside it, then renamed over it. A path
/// that exists but is not a regular file (`/dev/null`, a FIFO, a symbolic link) is written in
/// place, as is any path whose folder refuses the temporary file.
pub fn write_whole(path: &str, bytes: &[u8]) -> std::result::Result<(), WriteError> {
    if !writes_files() {
        return Ok(());
    }
    let p = std::path::Path::new(path);
    let in_place = match std::fs::symlink_metadata(p) {
        Ok(m) => !m.file_type().is_file(),
        Err(_) => false,
    };
    let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
    if !in_place {
        if let Some(name) = name {
            let tmp = p.with_file_name(format!(".{}.tmp{}", name, std::process::id()));
            if let Ok(mut f) = std::fs::File::create(&tmp) {
                // no fsync: the rename alone keeps a killed process from leaving half a file
                // (LAMMPS syncs nothing either; a power cut is out of scope)
                let r = f.write_all(bytes);
                drop(f);
                if let Err(e) = r {
                    let _ = std::fs::remove_file(&tmp);
                    return Err(WriteError::Write(e));
                }
                return match std::fs::rename(&tmp, p) {
                    Ok(()) => Ok(()),
                    Err(e) => {
                        let _ = std::fs::remove_file(&tmp);
                        Err(WriteError::Open(e))
                    }
                };
            }
        }
    }
    let mut f = std::fs::File::create(p).map_err(WriteError::Open)?;
    f.write_all(bytes).map_err(WriteError::Write)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_limit() {
        let mut r = std::io::Cursor::new(b"ab\ncd".to_vec());
        let mut b = Vec::new();
        assert_eq!(read_line_bounded(&mut r, &mut b, 10).unwrap(), 3);
        assert_eq!(b, b"ab\n");
        b.clear();
        assert_eq!(read_line_bounded(&mut r, &mut b, 10).unwrap(), 2);
        assert_eq!(b, b"cd");
        b.clear();
        assert_eq!(read_line_bounded(&mut r, &mut b, 10).unwrap(), 0);
        // an endless line (like /dev/zero) stops just past the limit
        let mut z = std::io::BufReader::with_capacity(4, std::io::repeat(0));
        let e = read_line_bounded(&mut z, &mut b, 100).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::InvalidData);
        assert!(b.len() <= 104);
    }

    #[test]
    fn whole_files() {
        let dir = std::env::temp_dir().join(format!("lmp-rs-whole-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("a.restart");
        let path = f.to_str().unwrap();
        write_whole(path, b"old").unwrap();
        write_whole(path, b"new contents").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"new contents");
        // no temporary file left beside it
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        // a device is written in place, never replaced
        write_whole("/dev/null", b"x").unwrap();
        assert!(std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device_like());
        assert!(matches!(
            write_whole(dir.join("no/such/dir/f").to_str().unwrap(), b"x"),
            Err(WriteError::Open(_))
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }

    trait CharDev {
        fn is_char_device_like(&self) -> bool;
    }
    impl CharDev for std::fs::FileType {
        fn is_char_device_like(&self) -> bool {
            use std::os::unix::fs::FileTypeExt;
            self.is_char_device()
        }
    }
}
