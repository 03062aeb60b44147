//! Comment stripping (spec §1.1 step 5) and word splitting (§1.3) of one logical line.
//!
//! Owns only text → text/words transforms; knows nothing of variables or commands.
//! Quote tracking for comments and `$` runs over the whole line, including quotes that
//! start mid-word (§1.2); quote *removal* only happens for quotes that start a word.
use crate::error::Result;
use nom::bytes::complete::{tag, take_until, take_while, take_while1};
use nom::IResult;

/// C `isspace` for the separators LAMMPS uses.
pub fn is_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// Quote region tracker shared by comment stripping and `$` substitution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Quote {
    #[default]
    None,
    Single,
    Double,
    Triple,
}

impl Quote {
    /// Advance over `rest` (which starts at the current char); returns how many bytes the
    /// quote token took (0 when the char is not a quote transition).
    pub fn step(&mut self, rest: &str) -> usize {
        let triple = rest.starts_with("\"\"\"");
        match *self {
            Quote::None if triple => {
                *self = Quote::Triple;
                3
            }
            Quote::Triple if triple => {
                *self = Quote::None;
                3
            }
            Quote::None if rest.starts_with('"') => {
                *self = Quote::Double;
                1
            }
            Quote::Double if rest.starts_with('"') => {
                *self = Quote::None;
                1
            }
            Quote::None if rest.starts_with('\'') => {
                *self = Quote::Single;
                1
            }
            Quote::Single if rest.starts_with('\'') => {
                *self = Quote::None;
                1
            }
            _ => 0,
        }
    }
}

/// Everything before the first `#` that is outside single/double/triple quotes.
/// LAMMPS `utils::utf8_subst`: the non-ASCII look-alikes LAMMPS knows become their ASCII
/// equivalents (no-break and other spaces, the byte-order mark, curly quotes, modifier
/// plus/minus, the minus sign). `None` when the line is plain ASCII. Characters LAMMPS does
/// not know it garbles (drops their first byte); lmp-rs keeps them unchanged.
pub fn utf8_subst(line: &str) -> Option<String> {
    if line.is_ascii() {
        return None;
    }
    Some(
        line.chars()
            .map(|c| match c {
                '\u{00A0}' | '\u{2000}'..='\u{200B}' | '\u{202F}' | '\u{2060}' | '\u{FEFF}' => ' ',
                '\u{02D6}' => '+',
                '\u{02D7}' | '\u{2212}' => '-',
                '\u{2018}' | '\u{2019}' => '\'',
                '\u{201C}' | '\u{201D}' => '"',
                c => c,
            })
            .collect(),
    )
}

pub fn strip_comment(line: &str) -> &str {
    let mut q = Quote::None;
    let mut i = 0;
    while i < line.len() {
        let rest = &line[i..];
        let n = q.step(rest);
        if n > 0 {
            i += n;
            continue;
        }
        let c = rest.chars().next().expect("invariant: i < len");
        if c == '#' && q == Quote::None {
            return &line[..i];
        }
        i += c.len_utf8();
    }
    line
}

/// Number of `"""` tokens, counted left to right without overlap.
pub fn count_triple(s: &str) -> usize {
    s.matches("\"\"\"").count()
}

/// One word and the byte offset of its first character in the split text.
#[derive(Debug, Clone, PartialEq)]
pub struct Word {
    pub text: String,
    pub offset: usize,
}

fn spaces(i: &str) -> IResult<&str, &str> {
    take_while(is_space)(i)
}

fn bare(i: &str) -> IResult<&str, &str> {
    take_while1(|c| !is_space(c))(i)
}

fn quoted<'a>(q: &'static str) -> impl FnMut(&'a str) -> IResult<&'a str, &'a str> {
    move |i| {
        let (i, _) = tag(q)(i)?;
        let (i, body) = take_until(q)(i)?;
        let (i, _) = tag(q)(i)?;
        Ok((i, body))
    }
}

/// Split substituted text into words (§1.3), removing quotes that start a word.
pub fn split_words_spans(text: &str) -> Result<Vec<Word>> {
    let mut out = Vec::new();
    let mut rest = text;
    loop {
        let (r, _) = spaces(rest).expect("take_while never fails");
        rest = r;
        if rest.is_empty() {
            return Ok(out);
        }
        let offset = text.len() - rest.len();
        let (kind, msg) = if rest.starts_with("\"\"\"") {
            ("\"\"\"", "Unmatched triple quote in command")
        } else if rest.starts_with('"') {
            ("\"", "Unmatched double quote in command")
        } else if rest.starts_with('\'') {
            ("'", "Unmatched single quote in command")
        } else {
            let (r, w) = bare(rest).expect("non-empty, non-space input");
            out.push(Word {
                text: w.to_string(),
                offset,
            });
            rest = r;
            continue;
        };
        match quoted(kind)(rest) {
            Ok((r, body)) => {
                if r.chars().next().is_some_and(|c| !is_space(c)) {
                    crate::bail!("Input line quote not followed by white-space");
                }
                out.push(Word {
                    text: body.to_string(),
                    offset: offset + kind.len(),
                });
                rest = r;
            }
            Err(_) => crate::bail!("{}", msg),
        }
    }
}

/// Split substituted text into plain words.
pub fn split_words(text: &str) -> Result<Vec<String>> {
    Ok(split_words_spans(text)?
        .into_iter()
        .map(|w| w.text)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments() {
        assert_eq!(strip_comment("print word#comment_glued"), "print word");
        assert_eq!(
            strip_comment("print \"hash # kept\" # gone"),
            "print \"hash # kept\" "
        );
        assert_eq!(strip_comment("print a\"b#c\""), "print a\"b#c\"");
        assert_eq!(
            strip_comment("print \"\"\"x \" # y\"\"\" #z"),
            "print \"\"\"x \" # y\"\"\" "
        );
        assert_eq!(strip_comment("print 'a\"b' # c"), "print 'a\"b' ");
        assert_eq!(strip_comment("# only"), "");
    }

    #[test]
    fn words() {
        assert_eq!(
            split_words("  print  \"a b\"  'c d' e\t").unwrap(),
            ["print", "a b", "c d", "e"]
        );
        assert_eq!(
            split_words("print \"\"\"x \"y\" 'z'\"\"\"").unwrap(),
            ["print", "x \"y\" 'z'"]
        );
        assert_eq!(
            split_words("print a\"b#c\"").unwrap(),
            ["print", "a\"b#c\""]
        );
        assert_eq!(split_words("print \"\"").unwrap(), ["print", ""]);
        assert!(split_words("   ").unwrap().is_empty());
        let e = split_words("print \"quote\"not_space").unwrap_err();
        assert_eq!(e.msg, "Input line quote not followed by white-space");
        assert_eq!(
            split_words("print \"unbalanced").unwrap_err().msg,
            "Unmatched double quote in command"
        );
        assert_eq!(
            split_words("print 'x").unwrap_err().msg,
            "Unmatched single quote in command"
        );
        let w = split_words_spans("ab  \"cd\"").unwrap();
        assert_eq!(w[1].offset, 5);
    }
}
