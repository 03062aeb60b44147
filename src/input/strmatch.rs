//! The small regular expressions of LAMMPS's `utils::strmatch` (used by `is_os()`): a pattern
//! matches when it matches anywhere in the text. Supported as LAMMPS documents them: `^` and
//! `$` anchors, `.`, the quantifiers `*`, `+`, `?` on the preceding item, classes `[abc]`,
//! `[a-z]`, `[^...]`, and the escapes `\s \S \d \D \w \W`, plus LAMMPS's `\i` (integer
//! characters) and `\f` (floating-point characters). Written from the documented behaviour.

#[derive(Debug, Clone)]
enum Item {
    Any,
    Char(char),
    /// (negated, members: single chars and ranges)
    Class(bool, Vec<(char, char)>),
    Digit(bool),
    Space(bool),
    Word(bool),
    Int,
    Float,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Rep {
    One,
    Star,
    Plus,
    Quest,
}

impl Item {
    fn matches(&self, c: char) -> bool {
        match self {
            Item::Any => true,
            Item::Char(x) => *x == c,
            Item::Class(neg, set) => set.iter().any(|&(a, b)| a <= c && c <= b) != *neg,
            Item::Digit(neg) => c.is_ascii_digit() != *neg,
            Item::Space(neg) => matches!(c, ' ' | '\t' | '\n' | '\r' | '\x0b' | '\x0c') != *neg,
            Item::Word(neg) => (c.is_ascii_alphanumeric() || c == '_') != *neg,
            Item::Int => c.is_ascii_digit() || c == '-' || c == '+',
            Item::Float => c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'),
        }
    }
}

fn escape(c: char) -> Item {
    match c {
        'd' => Item::Digit(false),
        'D' => Item::Digit(true),
        's' => Item::Space(false),
        'S' => Item::Space(true),
        'w' => Item::Word(false),
        'W' => Item::Word(true),
        'i' => Item::Int,
        'f' => Item::Float,
        c => Item::Char(c),
    }
}

/// Compile: (anchored at start, items, anchored at end).
fn compile(pat: &str) -> (bool, Vec<(Item, Rep)>, bool) {
    let p: Vec<char> = pat.chars().collect();
    let mut i = 0;
    let start = p.first() == Some(&'^');
    if start {
        i = 1;
    }
    let mut end = false;
    let mut items: Vec<(Item, Rep)> = vec![];
    while i < p.len() {
        let c = p[i];
        i += 1;
        let item = match c {
            '$' if i == p.len() => {
                end = true;
                break;
            }
            '.' => Item::Any,
            '\\' if i < p.len() => {
                i += 1;
                escape(p[i - 1])
            }
            '[' => {
                let neg = p.get(i) == Some(&'^');
                if neg {
                    i += 1;
                }
                let mut set = vec![];
                while i < p.len() && p[i] != ']' {
                    let mut a = p[i];
                    if a == '\\' && i + 1 < p.len() {
                        i += 1;
                        a = p[i];
                    }
                    if i + 2 < p.len() && p[i + 1] == '-' && p[i + 2] != ']' {
                        set.push((a, p[i + 2]));
                        i += 3;
                    } else {
                        set.push((a, a));
                        i += 1;
                    }
                }
                i += 1; // the `]`
                Item::Class(neg, set)
            }
            c => Item::Char(c),
        };
        let rep = match p.get(i) {
            Some('*') => Rep::Star,
            Some('+') => Rep::Plus,
            Some('?') => Rep::Quest,
            _ => Rep::One,
        };
        if rep != Rep::One {
            i += 1;
        }
        items.push((item, rep));
    }
    (start, items, end)
}

/// Match `items` at the start of `t`; backtracking over quantifiers (greedy first).
fn match_here(items: &[(Item, Rep)], t: &[char], end: bool) -> bool {
    let Some(((item, rep), rest)) = items.split_first() else {
        return !end || t.is_empty();
    };
    match rep {
        Rep::One => !t.is_empty() && item.matches(t[0]) && match_here(rest, &t[1..], end),
        Rep::Quest => {
            (!t.is_empty() && item.matches(t[0]) && match_here(rest, &t[1..], end))
                || match_here(rest, t, end)
        }
        Rep::Star | Rep::Plus => {
            let mut n = 0;
            while n < t.len() && item.matches(t[n]) {
                n += 1;
            }
            let min = usize::from(*rep == Rep::Plus);
            (min..=n).rev().any(|k| match_here(rest, &t[k..], end))
        }
    }
}

/// Whether `pat` matches somewhere in `text` (LAMMPS `utils::strmatch`).
pub fn strmatch(text: &str, pat: &str) -> bool {
    let (start, items, end) = compile(pat);
    let t: Vec<char> = text.chars().collect();
    if start {
        return match_here(&items, &t, end);
    }
    (0..=t.len()).any(|k| match_here(&items, &t[k..], end))
}

/// The operating-system text `is_os()` matches against, laid out as LAMMPS's
/// `platform::os_info()` on Linux: `Linux "PRETTY_NAME" RELEASE MACHINE`.
pub fn os_info() -> String {
    let read = |p: &str| {
        std::fs::read_to_string(p)
            .map(|s| s.trim().to_string())
            .unwrap_or_default()
    };
    let mut ostype = read("/proc/sys/kernel/ostype");
    if ostype.is_empty() {
        ostype = match std::env::consts::OS {
            "linux" => "Linux".into(),
            "macos" => "Darwin".into(),
            "windows" => "Windows".into(),
            o => o.into(),
        };
    }
    let mut s = ostype;
    if let Ok(rel) = std::fs::read_to_string("/etc/os-release") {
        if let Some(name) = rel.lines().find_map(|l| l.strip_prefix("PRETTY_NAME=")) {
            s.push_str(&format!(" \"{}\"", name.trim().trim_matches('"')));
        }
    }
    let release = read("/proc/sys/kernel/osrelease");
    if !release.is_empty() {
        s.push(' ');
        s.push_str(&release);
    }
    s.push(' ');
    s.push_str(std::env::consts::ARCH);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns() {
        let t = "Linux \"Debian GNU/Linux 12 (bookworm)\" 6.18.44 x86_64";
        for (p, want) in [
            ("Linux", true),
            ("^Lin", true),
            ("Windows", false),
            (".*", true),
            ("linux", false),
            ("x86_64", true),
            ("Linux.*x86", true),
            ("[Ll]inux", true),
            ("Linux$", false),
            ("_64$", true),
            ("\\d+\\.\\d+", true),
            ("^\\s", false),
            ("", true),
            ("colou?r", false),
            ("bookwor?m", true),
        ] {
            assert_eq!(strmatch(t, p), want, "{}", p);
        }
        assert!(os_info().contains(std::env::consts::ARCH));
    }
}
