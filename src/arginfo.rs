//! References to a compute, fix or variable as command arguments: `c_ID`, `c_ID[i]`, `f_ID`,
//! `f_ID[i]`, `v_name`, `v_name[i]` (LAMMPS `ArgInfo`).
//!
//! [`split`] is the one reader of their syntax. Thermo, dump local, compute reduce and
//! compute chunk/atom read them leniently ([`parse`]: a malformed word is just not a
//! reference); fix ave/time and fix ave/chunk reject a malformed one with their own errors
//! (`modify::fix::ave_common::parse_value`).

/// What a reference names.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Kind {
    /// `c_ID`
    Compute,
    /// `f_ID`
    Fix,
    /// `v_name`
    Variable,
}

/// What follows the ID.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Index<'a> {
    /// No bracket: the scalar (or per-atom vector) itself.
    None,
    /// `[text]`: the text between the first `[` and the final `]`.
    Bracket(&'a str),
    /// A `[` without a final `]`.
    Unclosed,
}

/// A reference split into its parts.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct ArgInfo<'a> {
    pub kind: Kind,
    /// The ID (or variable name): the text between the prefix and the first `[`.
    pub id: &'a str,
    pub index: Index<'a>,
}

/// The parts of `word`, or None when it does not start with `c_`, `f_` or `v_`.
pub fn split(word: &str) -> Option<ArgInfo<'_>> {
    let (kind, rest) = if let Some(r) = word.strip_prefix("c_") {
        (Kind::Compute, r)
    } else if let Some(r) = word.strip_prefix("f_") {
        (Kind::Fix, r)
    } else if let Some(r) = word.strip_prefix("v_") {
        (Kind::Variable, r)
    } else {
        return None;
    };
    Some(match rest.find('[') {
        None => ArgInfo {
            kind,
            id: rest,
            index: Index::None,
        },
        Some(p) => ArgInfo {
            kind,
            id: &rest[..p],
            index: match rest[p + 1..].strip_suffix(']') {
                Some(inner) => Index::Bracket(inner),
                None => Index::Unclosed,
            },
        },
    })
}

/// `c_ID` / `c_ID[i]` / ... -> (kind, ID, index); None for any other word, a malformed
/// bracket or an index that is not an unsigned integer.
pub fn parse(word: &str) -> Option<(Kind, String, Option<usize>)> {
    let r = split(word)?;
    let idx = match r.index {
        Index::None => None,
        Index::Bracket(inner) => Some(inner.parse().ok()?),
        Index::Unclosed => return None,
    };
    Some((r.kind, r.id.to_string(), idx))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_and_parses() {
        assert_eq!(split("temp"), None);
        assert_eq!(
            split("c_ke"),
            Some(ArgInfo {
                kind: Kind::Compute,
                id: "ke",
                index: Index::None
            })
        );
        assert_eq!(split("f_1[2]").unwrap().index, Index::Bracket("2"));
        assert_eq!(split("v_a[").unwrap().index, Index::Unclosed);
        assert_eq!(split("v_a[1]b]").unwrap().index, Index::Bracket("1]b"));
        assert_eq!(parse("f_x[3]"), Some((Kind::Fix, "x".into(), Some(3))));
        assert_eq!(parse("v_x"), Some((Kind::Variable, "x".into(), None)));
        assert_eq!(parse("c_x[*]"), None);
        assert_eq!(parse("c_x[-1]"), None);
        assert_eq!(parse("c_x[2"), None);
        assert_eq!(
            parse("c_[0]"),
            Some((Kind::Compute, String::new(), Some(0)))
        );
    }
}
