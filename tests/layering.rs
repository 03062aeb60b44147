//! The layering rules of ARCHITECTURE.md, kept by a test: reads every `src/` file's
//! `crate::`, `super::` and `self::` paths (in `use` items, groups included, and inline),
//! resolves each to the longest module file it names, and
//! - fails on a forbidden edge: the physics kernels (`physics/`, `force/granular/`) reach
//!   (transitively) nothing that knows `Lammps`; the state layer (atom, domain, group, region,
//!   lattice) imports only itself and the utilities; the utilities import no layer above them;
//! - computes the largest import cycle (strongly connected component of the file graph) and
//!   asserts it is no larger than [`LARGEST_CYCLE`]: a ratchet, lowered as the tangle shrinks
//!   (issue 11's target is 6 files).
//!
//! Bare child paths (`mod bin;` then `bin::Bins` in the parent) are not read: a parent's use
//! of its own children is containment, not an import.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The largest strongly connected component of the file import graph may not grow.
const LARGEST_CYCLE: usize = 23;

/// Utilities: modules that may be imported from anywhere and import no layer above them.
const UTIL: &[&str] = &[
    "error",
    "args",
    "arginfo",
    "fmt",
    "random",
    "units",
    "math_eigen",
    "console",
    "lineio",
    "progress",
];

/// The state layer: atoms, box, groups, regions, lattice.
const STATE: &[&str] = &["atom", "domain", "group", "region", "lattice"];

type Module = Vec<String>;

struct Graph {
    /// module path → file (relative to src/)
    files: BTreeMap<Module, PathBuf>,
    edges: BTreeMap<Module, BTreeSet<Module>>,
}

fn name(m: &Module) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Source text without comments and string or char contents (so that `crate::` in a doc
/// comment or a message is not read as a path).
fn strip(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && i + 1 < b.len() && b[i + 1] == b'/' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && i + 1 < b.len() && b[i + 1] == b'*' {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if c == b'r' && i + 1 < b.len() && (b[i + 1] == b'"' || b[i + 1] == b'#') && {
            // a raw string r"..." or r#"..."#, not an identifier ending in r
            i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')
        } {
            let mut j = i + 1;
            let mut hashes = 0;
            while j < b.len() && b[j] == b'#' {
                hashes += 1;
                j += 1;
            }
            if j < b.len() && b[j] == b'"' {
                j += 1;
                loop {
                    if j >= b.len() {
                        break;
                    }
                    if b[j] == b'"'
                        && b[j + 1..]
                            .iter()
                            .take(hashes)
                            .filter(|&&h| h == b'#')
                            .count()
                            == hashes
                    {
                        j += 1 + hashes;
                        break;
                    }
                    j += 1;
                }
                out.push_str("\"\"");
                i = j;
            } else {
                out.push('r');
                i += 1;
            }
        } else if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == b'\'' {
            // a char literal ('x', '\n', '\u{..}') or a lifetime ('a)
            let rest = &s[i + 1..];
            let close = if rest.starts_with('\\') {
                rest[1..].find('\'').map(|k| k + 1)
            } else {
                rest.char_indices()
                    .nth(1)
                    .filter(|&(_, ch)| ch == '\'')
                    .map(|(k, _)| k)
            };
            match close {
                Some(k) => {
                    out.push_str("' '");
                    i += k + 2;
                }
                None => {
                    out.push('\'');
                    i += 1;
                }
            }
        } else {
            let ch = s[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// The stripped source without its `#[cfg(test)] mod NAME { ... }` blocks: test code's
/// imports are not the structure (and inside an inline module `super::` is one level off).
fn without_tests(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(k) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..k]);
        let after = &rest[k + "#[cfg(test)]".len()..];
        let t = after.trim_start();
        let is_mod = t.starts_with("mod ") && {
            let head: String = t.chars().take_while(|&c| c != '{' && c != ';').collect();
            t[head.len()..].starts_with('{')
        };
        if !is_mod {
            out.push_str("#[cfg(test)]");
            rest = after;
            continue;
        }
        let open = after.find('{').unwrap();
        let mut depth = 0;
        let mut end = after.len();
        for (i, c) in after[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + i + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Splits a `use` tree `a::{b, c::{d, e}}` into its full paths.
fn expand(prefix: &[String], tree: &str, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if tree.is_empty() {
        return;
    }
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = tree[..open]
            .split("::")
            .map(|x| x.trim().to_string())
            .filter(|x| !x.is_empty())
            .collect();
        let close = tree.rfind('}').expect("balanced use group");
        let mut p = prefix.to_vec();
        p.extend(head);
        let inner = &tree[open + 1..close];
        let mut depth = 0;
        let mut start = 0;
        for (k, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&p, &inner[start..k], out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        expand(&p, &inner[start..], out);
    } else {
        let t = tree.split(" as ").next().unwrap();
        let mut p = prefix.to_vec();
        p.extend(
            t.split("::")
                .map(|x| x.trim().to_string())
                .filter(|x| !x.is_empty() && x != "*"),
        );
        out.push(p);
    }
}

/// Every path that starts with `crate`, `super` or `self` in the stripped source.
fn paths(s: &str) -> Vec<Vec<String>> {
    let mut out = vec![];
    let chars: Vec<(usize, char)> = s.char_indices().collect();
    let mut k = 0;
    while k < chars.len() {
        let (i, _) = chars[k];
        let prev_ok = i == 0 || {
            let p = s[..i].chars().next_back().unwrap();
            !is_ident(p) && p != ':'
        };
        let start = ["crate::", "super::", "self::"]
            .iter()
            .find(|w| prev_ok && s[i..].starts_with(*w));
        if let Some(w) = start {
            // the path runs over identifiers, `::` and one `{...}` group
            let mut j = i;
            let b = s.as_bytes();
            while j < b.len() && (is_ident(b[j] as char) || b[j] == b':') {
                j += 1;
            }
            if j < b.len() && b[j] == b'{' && s[i..j].ends_with("::") {
                let mut depth = 0;
                while j < b.len() {
                    if b[j] == b'{' {
                        depth += 1;
                    } else if b[j] == b'}' {
                        depth -= 1;
                        if depth == 0 {
                            j += 1;
                            break;
                        }
                    }
                    j += 1;
                }
            }
            let text = &s[i..j];
            let root = w.trim_end_matches("::").to_string();
            expand(&[root], &text[w.len()..], &mut out);
            while k < chars.len() && chars[k].0 < j {
                k += 1;
            }
            continue;
        }
        k += 1;
    }
    out
}

fn graph() -> Graph {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = vec![];
    walk(&src, &mut all);
    let mut files = BTreeMap::new();
    for p in &all {
        let rel = p.strip_prefix(&src).unwrap().to_path_buf();
        if rel == Path::new("main.rs") {
            continue;
        }
        let mut m: Module = rel
            .with_extension("")
            .iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        if m.last().is_some_and(|l| l == "mod") || m == ["lib"] {
            m.pop();
        }
        files.insert(m, rel);
    }
    let mut edges = BTreeMap::new();
    for (m, rel) in &files {
        let text = without_tests(&strip(&std::fs::read_to_string(src.join(rel)).unwrap()));
        let mut out = BTreeSet::new();
        for p in paths(&text) {
            let mut full: Module = match p[0].as_str() {
                "crate" => vec![],
                "self" => m.clone(),
                _ => m[..m.len().saturating_sub(1)].to_vec(),
            };
            let mut rest = &p[1..];
            while rest.first().is_some_and(|r| r == "super") {
                full.pop();
                rest = &rest[1..];
            }
            full.extend(rest.iter().cloned());
            let target = (1..=full.len())
                .rev()
                .map(|k| full[..k].to_vec())
                .find(|c| files.contains_key(c));
            if let Some(t) = target {
                if &t != m {
                    out.insert(t);
                }
            }
        }
        edges.insert(m.clone(), out);
    }
    Graph { files, edges }
}

/// Tarjan's strongly connected components, largest first.
fn sccs(g: &Graph) -> Vec<Vec<Module>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a Module, usize>,
        low: BTreeMap<&'a Module, usize>,
        stack: Vec<&'a Module>,
        on: BTreeSet<&'a Module>,
        next: usize,
        out: Vec<Vec<Module>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a Module) {
        t.index.insert(v, t.next);
        t.low.insert(v, t.next);
        t.next += 1;
        t.stack.push(v);
        t.on.insert(v);
        for w in &t.g.edges[v] {
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = vec![];
            loop {
                let w = t.stack.pop().unwrap();
                t.on.remove(w);
                comp.push(w.clone());
                if w == v {
                    break;
                }
            }
            comp.sort();
            t.out.push(comp);
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: vec![],
        on: BTreeSet::new(),
        next: 0,
        out: vec![],
    };
    for m in g.files.keys() {
        if !t.index.contains_key(m) {
            visit(&mut t, m);
        }
    }
    t.out.sort_by_key(|c| std::cmp::Reverse(c.len()));
    t.out
}

fn under(m: &Module, prefix: &[&str]) -> bool {
    m.len() >= prefix.len() && m.iter().zip(prefix).all(|(a, b)| a == b)
}

fn reach(g: &Graph, from: &Module) -> BTreeMap<Module, Module> {
    // module → the module it was reached from (for the error message)
    let mut seen = BTreeMap::new();
    let mut todo = vec![from.clone()];
    while let Some(v) = todo.pop() {
        for w in &g.edges[&v] {
            if !seen.contains_key(w) && w != from {
                seen.insert(w.clone(), v.clone());
                todo.push(w.clone());
            }
        }
    }
    seen
}

fn chain(seen: &BTreeMap<Module, Module>, from: &Module, to: &Module) -> String {
    let mut c = vec![name(to)];
    let mut v = to.clone();
    while &v != from {
        v = seen[&v].clone();
        c.push(name(&v));
    }
    c.reverse();
    c.join(" -> ")
}

#[test]
fn graph_reads_the_tree() {
    let g = graph();
    // the reader sees the files and their edges (a broken reader would pass every rule)
    assert!(g.files.len() > 50, "{} files", g.files.len());
    let lammps = vec!["lammps".to_string()];
    let run = vec!["run".to_string()];
    assert!(
        g.edges[&run].contains(&lammps),
        "run.rs imports crate::lammps"
    );
    let contact: Module = ["force", "granular", "contact"].map(String::from).to_vec();
    let model: Module = ["force", "granular", "model"].map(String::from).to_vec();
    assert!(
        g.edges[&contact].contains(&model),
        "contact.rs imports super::model"
    );
}

#[test]
fn physics_kernels_reach_nothing_that_knows_lammps() {
    let g = graph();
    let lammps = vec!["lammps".to_string()];
    let mut bad = vec![];
    for m in g.files.keys() {
        if under(m, &["physics"]) || under(m, &["force", "granular"]) {
            let seen = reach(&g, m);
            if seen.contains_key(&lammps) {
                bad.push(chain(&seen, m, &lammps));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "kernels reaching Lammps:\n{}",
        bad.join("\n")
    );
}

#[test]
fn state_and_utilities_import_nothing_above_them() {
    let g = graph();
    let mut bad = vec![];
    for (m, out) in &g.edges {
        let top = m.first().map(|s| s.as_str()).unwrap_or("");
        let allowed: Vec<&str> = if STATE.contains(&top) {
            STATE.iter().chain(UTIL).copied().collect()
        } else if UTIL.contains(&top) {
            UTIL.to_vec()
        } else {
            continue;
        };
        for t in out {
            let tt = t.first().map(|s| s.as_str()).unwrap_or("");
            if !allowed.contains(&tt) {
                bad.push(format!("{} -> {}", name(m), name(t)));
            }
        }
    }
    assert!(bad.is_empty(), "upward imports:\n{}", bad.join("\n"));
}

#[test]
fn largest_import_cycle_does_not_grow() {
    let g = graph();
    let s = sccs(&g);
    let big = &s[0];
    let names: Vec<String> = big.iter().map(name).collect();
    eprintln!(
        "largest import cycle: {} files: {}",
        big.len(),
        names.join(", ")
    );
    assert!(
        big.len() <= LARGEST_CYCLE,
        "the largest import cycle grew to {} files (ratchet {}): {}",
        big.len(),
        LARGEST_CYCLE,
        names.join(", ")
    );
}
