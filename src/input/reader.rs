//! The script reader (spec §1.1 steps 1–3, §4.2–4.4): a stack of open sources producing
//! logical lines with their origin, `include` (push), `jump FILE` (replace the top),
//! `jump SELF` (rewind), label search and the skip-next-jump flag.
//!
//! Owns only reading; echo, substitution and dispatch belong to the caller.
use super::words;
use crate::error::Result;
use crate::{bail, err_one};

/// One logical line and where it came from (for error messages).
#[derive(Debug, Clone, PartialEq)]
pub struct LogicalLine {
    /// The assembled raw line: `&` continuations joined, triple-quoted blocks with their
    /// newlines, trailing white space removed (this is what LAMMPS echoes).
    pub text: String,
    /// Source name as opened (`in.script`, `stdin`, ...).
    pub source: String,
    /// 1-based number of the first physical line.
    pub line: usize,
}

enum Content {
    Text { lines: Vec<String> },
    Stdin,
}

struct Source {
    name: String,
    content: Content,
    /// Next physical line (0-based).
    pos: usize,
}

/// Human text of an I/O error as C's `strerror` would print it.
pub fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "No such file or directory".into(),
        std::io::ErrorKind::PermissionDenied => "Permission denied".into(),
        _ => {
            let s = e.to_string();
            s.split(" (os error").next().unwrap_or(&s).to_string()
        }
    }
}

/// Split text into physical lines, each keeping its `\n` (the last may lack one).
fn physical_lines(text: &str) -> Vec<String> {
    text.split_inclusive('\n').map(|s| s.to_string()).collect()
}

/// How many input scripts may be open at once, `-in` included (LAMMPS 22 Jul 2025: the 16th
/// nested `include` of a self-including script fails).
pub const MAX_NESTED: usize = 16;

/// Stack of input sources.
#[derive(Default)]
pub struct ScriptReader {
    stack: Vec<Source>,
    label: Option<String>,
    skip_next_jump: bool,
}

impl ScriptReader {
    pub fn new() -> ScriptReader {
        ScriptReader::default()
    }

    fn open(path: &str) -> Result<Source> {
        let f = std::fs::File::open(path)
            .map_err(|e| err_one!("Cannot open input script {}: {}", path, io_reason(&e)))?;
        // line by line with a bound on the line length (`include /dev/zero` stops at once)
        let mut r = std::io::BufReader::with_capacity(1 << 16, f);
        let mut bytes = Vec::new();
        loop {
            match crate::lineio::read_line_bounded(&mut r, &mut bytes, crate::lineio::MAX_LINE) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) => {
                    let reason = if e.kind() == std::io::ErrorKind::InvalidData {
                        e.to_string()
                    } else {
                        io_reason(&e)
                    };
                    return Err(err_one!("Cannot read input script {}: {}", path, reason));
                }
            }
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        Ok(Source {
            name: path.to_string(),
            content: Content::Text {
                lines: physical_lines(&text),
            },
            pos: 0,
        })
    }

    /// `-in FILE` or `include FILE`: read FILE next, then resume the current source. At most
    /// [`MAX_NESTED`] sources are open at once (LAMMPS's limit; a script including itself
    /// ends there instead of growing without bound).
    pub fn push_file(&mut self, path: &str) -> Result<()> {
        if self.stack.len() >= MAX_NESTED {
            return Err(err_one!("Too many nested levels of input scripts"));
        }
        let s = Self::open(path)?;
        self.stack.push(s);
        Ok(())
    }

    /// A source from memory (tests, `-var`-free drivers, `run every` command strings).
    pub fn push_text(&mut self, name: &str, text: &str) {
        self.stack.push(Source {
            name: name.to_string(),
            content: Content::Text {
                lines: physical_lines(text),
            },
            pos: 0,
        });
    }

    /// The script on standard input (read lazily; cannot be rewound).
    pub fn push_stdin(&mut self) {
        self.stack.push(Source {
            name: "stdin".into(),
            content: Content::Stdin,
            pos: 0,
        });
    }

    /// Number of open sources (0: input finished).
    pub fn depth(&self) -> usize {
        self.stack.len()
    }

    /// Name of the source being read.
    pub fn current_source(&self) -> Option<&str> {
        self.stack.last().map(|s| s.name.as_str())
    }

    /// `jump FILE`: close the current source and read FILE from its beginning in its place.
    pub fn jump_file(&mut self, path: &str) -> Result<()> {
        let s = Self::open(path)?;
        match self.stack.last_mut() {
            Some(top) => *top = s,
            None => self.stack.push(s),
        }
        Ok(())
    }

    /// `jump SELF`: restart the current source. Stdin cannot rewind: reading just goes on
    /// (so a label search there ends with "Label wasn't found", as LAMMPS with a pipe).
    pub fn rewind(&mut self) {
        if let Some(top) = self.stack.last_mut() {
            if let Content::Text { .. } = top.content {
                top.pos = 0;
            }
        }
    }

    /// After `jump ... LABEL`: skip lines (unechoed, unsubstituted) until `label LABEL`.
    pub fn start_label_search(&mut self, label: &str) {
        self.label = Some(label.to_string());
    }

    pub fn label_search_active(&self) -> bool {
        self.label.is_some()
    }

    /// Set by `next` when a variable ran out: the next `jump` is skipped.
    pub fn set_skip_next_jump(&mut self) {
        self.skip_next_jump = true;
    }

    /// `jump` asks: should I be skipped? (clears the flag)
    pub fn take_skip_next_jump(&mut self) -> bool {
        std::mem::take(&mut self.skip_next_jump)
    }

    fn physical(&mut self) -> Option<(String, usize)> {
        let top = self.stack.last_mut()?;
        let no = top.pos + 1;
        let l = match &top.content {
            Content::Text { lines } => lines.get(top.pos).cloned(),
            Content::Stdin => {
                // bytes, not a String: a Latin-1 comment must not end the script silently
                let mut b = Vec::new();
                let mut stdin = std::io::stdin().lock();
                match crate::lineio::read_line_bounded(&mut stdin, &mut b, crate::lineio::MAX_LINE)
                {
                    Ok(n) if n > 0 => Some(String::from_utf8_lossy(&b).into_owned()),
                    _ => None,
                }
            }
        };
        if l.is_some() {
            top.pos += 1;
        }
        l.map(|l| (l, no))
    }

    /// Assemble one logical line from the top source; `None` at its end.
    fn assemble(&mut self) -> Option<LogicalLine> {
        let mut buf = String::new();
        let mut first = None;
        let mut triples = 0usize;
        loop {
            let Some((phys, no)) = self.physical() else {
                // End of source in the middle of a continuation: use what we have.
                return first.map(|line| LogicalLine {
                    text: buf,
                    source: self.name(),
                    line,
                });
            };
            first.get_or_insert(no);
            let from = buf.len();
            buf.push_str(&phys);
            if !phys.ends_with('\n') {
                // Last line without a newline: taken as is, like fgets at EOF.
                return Some(LogicalLine {
                    text: buf,
                    source: self.name(),
                    line: first.unwrap(),
                });
            }
            triples += words::count_triple(&buf[from..]);
            let m = buf.trim_end_matches(words::is_space).len();
            if m > 0 && buf.as_bytes()[m - 1] == b'&' {
                // Continuation: drop the `&` and what follows; the next line is glued on directly.
                buf.truncate(m - 1);
                continue;
            }
            buf.truncate(m);
            if triples % 2 == 1 {
                // Inside a """ block: keep one newline per line and read on.
                buf.push('\n');
                continue;
            }
            return Some(LogicalLine {
                text: buf,
                source: self.name(),
                line: first.unwrap(),
            });
        }
    }

    fn name(&self) -> String {
        self.current_source().unwrap_or("").to_string()
    }

    /// The next logical line from the innermost source, popping finished includes.
    /// During a label search lines are consumed here until `label LABEL` (the matching line
    /// is consumed too); end of input during a search is "Label wasn't found in input script".
    pub fn next_line(&mut self) -> Result<Option<LogicalLine>> {
        loop {
            if self.stack.is_empty() {
                return Ok(None);
            }
            let Some(line) = self.assemble() else {
                if self.label.is_some() {
                    self.label = None;
                    bail!("Label wasn't found in input script");
                }
                self.stack.pop();
                continue;
            };
            if let Some(label) = &self.label {
                // LAMMPS parses skipped lines (no substitution), so quote errors still fire.
                let w = words::split_words(words::strip_comment(&line.text))
                    .map_err(|e| e.in_script(&line.source, line.line))?;
                if w.len() >= 2 && w[0] == "label" && w[1] == *label {
                    self.label = None;
                }
                continue;
            }
            return Ok(Some(line));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(r: &mut ScriptReader) -> Vec<String> {
        let mut v = Vec::new();
        while let Some(l) = r.next_line().unwrap() {
            v.push(l.text);
        }
        v
    }

    #[test]
    fn continuation_and_triples() {
        let mut r = ScriptReader::new();
        r.push_text("t", "print \"b&\nc\"\nprint \"b &   \n   c\"\nvariable j string ab&\ncd\nprint \"\"\"x  \n\n y\"\"\"\nlast");
        assert_eq!(
            all(&mut r),
            [
                "print \"bc\"",
                "print \"b    c\"",
                "variable j string abcd",
                "print \"\"\"x\n y\"\"\"",
                "last"
            ]
        );
    }

    #[test]
    fn labels_and_lines() {
        let mut r = ScriptReader::new();
        r.push_text("s", "a\nlabel x\nb\n");
        let l = r.next_line().unwrap().unwrap();
        assert_eq!((l.text.as_str(), l.line, l.source.as_str()), ("a", 1, "s"));
        r.rewind();
        r.start_label_search("x");
        assert_eq!(r.next_line().unwrap().unwrap().line, 3);
        r.start_label_search("nope");
        assert_eq!(
            r.next_line().unwrap_err().msg,
            "Label wasn't found in input script"
        );
        let mut r = ScriptReader::new();
        r.push_text("outer", "1\n2\n");
        r.next_line().unwrap();
        r.push_text("inner", "i\n");
        assert_eq!(all(&mut r), ["i", "2"]);
        assert!(r
            .push_file("/nonexistent/x")
            .unwrap_err()
            .to_string()
            .contains("No such file or directory"));
    }
}
