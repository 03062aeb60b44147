//! Bounded line reading for every text file lmp-rs reads (input scripts, data files, dump
//! files, plain or gzipped): a line longer than [`MAX_LINE`] bytes is an error, so
//! `read_data /dev/zero` or a small `.gz` holding one 3 GB line stop at once instead of
//! growing a buffer until memory runs out.
use std::io::{BufRead, Error, ErrorKind, Result};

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
}
