//! "Did you mean" hints for mistyped command names and keywords (issue 2). The first line of
//! the error stays LAMMPS's text; the hint is its own line after the report
//! (`crate::error::LmpError::report`). Styles get their hint where they are looked up (the
//! fix, compute, pair, dump and region registries); command names and the keywords of the
//! main commands get it here, in the input dispatcher, after the command failed.

/// Keywords (and sub-styles) of the main commands as LAMMPS 22 Jul 2025 spells them, keyed by
/// command name, or by `fix STYLE` for a fix's own keywords.
pub const KEYWORDS: &[(&str, &[&str])] = &[
    ("atom_modify", &["id", "map", "first", "sort"]),
    (
        "neigh_modify",
        &[
            "delay", "every", "check", "once", "cluster", "include", "exclude", "page", "one",
            "binsize",
        ],
    ),
    ("neighbor", &["bin", "nsq", "multi", "multi/old"]),
    (
        "comm_modify",
        &[
            "mode",
            "cutoff",
            "cutoff/multi",
            "reduce/multi",
            "group",
            "vel",
        ],
    ),
    (
        "thermo_modify",
        &[
            "lost",
            "lost/bond",
            "warn",
            "norm",
            "flush",
            "line",
            "colname",
            "format",
            "temp",
            "press",
        ],
    ),
    (
        "thermo_style",
        &[
            "one",
            "multi",
            "yaml",
            "custom",
            "step",
            "elapsed",
            "elaplong",
            "dt",
            "time",
            "cpu",
            "tpcpu",
            "spcpu",
            "cpuremain",
            "part",
            "timeremain",
            "atoms",
            "temp",
            "press",
            "pe",
            "ke",
            "etotal",
            "enthalpy",
            "evdwl",
            "ecoul",
            "epair",
            "vol",
            "density",
            "lx",
            "ly",
            "lz",
            "xlo",
            "xhi",
            "ylo",
            "yhi",
            "zlo",
            "zhi",
            "xy",
            "xz",
            "yz",
            "xlat",
            "ylat",
            "zlat",
            "pxx",
            "pyy",
            "pzz",
            "pxy",
            "pxz",
            "pyz",
            "fmax",
            "fnorm",
            "nbuild",
            "ndanger",
            "cella",
            "cellb",
            "cellc",
            "cellalpha",
            "cellbeta",
            "cellgamma",
        ],
    ),
    ("run", &["upto", "start", "stop", "pre", "post", "every"]),
    ("print", &["file", "append", "screen", "universe"]),
    ("echo", &["none", "screen", "log", "both"]),
    ("log", &["append"]),
    (
        "velocity",
        &[
            "create", "set", "scale", "ramp", "zero", "dist", "sum", "mom", "rot", "temp", "bias",
            "loop", "rigid", "units",
        ],
    ),
    (
        "group",
        &[
            "region",
            "type",
            "id",
            "molecule",
            "variable",
            "include",
            "subtract",
            "union",
            "intersect",
            "dynamic",
            "static",
            "clear",
            "delete",
            "empty",
        ],
    ),
    (
        "displace_atoms",
        &["move", "ramp", "random", "rotate", "units"],
    ),
    (
        "change_box",
        &[
            "x",
            "y",
            "z",
            "xy",
            "xz",
            "yz",
            "boundary",
            "ortho",
            "triclinic",
            "set",
            "remap",
            "units",
            "final",
            "delta",
            "scale",
            "volume",
        ],
    ),
    (
        "set",
        &[
            "type",
            "type/fraction",
            "type/ratio",
            "type/subset",
            "mol",
            "x",
            "y",
            "z",
            "vx",
            "vy",
            "vz",
            "charge",
            "mass",
            "diameter",
            "density",
            "density/area",
            "omega",
            "angmom",
            "image",
            "volume",
        ],
    ),
    ("region", &["side", "units", "move", "rotate", "open"]),
    (
        "create_atoms",
        &[
            "mol", "basis", "ratio", "subset", "remap", "var", "set", "rotate", "overlap",
            "maxtry", "units", "single", "box", "region", "random",
        ],
    ),
    (
        "read_data",
        &[
            "add",
            "offset",
            "shift",
            "extra/atom/types",
            "group",
            "nocoeff",
            "fix",
        ],
    ),
    (
        "write_data",
        &["nocoeff", "nofix", "nolabelmap", "pair", "types"],
    ),
    (
        "read_dump",
        &[
            "nfile", "box", "timestep", "replace", "purge", "trim", "add", "label", "scaled",
            "wrapped", "format",
        ],
    ),
    (
        "rerun",
        &[
            "first", "last", "every", "skip", "start", "stop", "post", "dump",
        ],
    ),
    (
        "lattice",
        &["origin", "orient", "spacing", "a1", "a2", "a3", "basis"],
    ),
    (
        "dump_modify",
        &[
            "append",
            "at",
            "buffer",
            "colname",
            "delay",
            "element",
            "every",
            "every/time",
            "fileper",
            "first",
            "flush",
            "format",
            "header",
            "image",
            "label",
            "maxfiles",
            "nfile",
            "pad",
            "pbc",
            "precision",
            "region",
            "refresh",
            "scale",
            "sfactor",
            "skip",
            "sort",
            "tfactor",
            "thresh",
            "time",
            "types",
            "units",
            "unwrap",
        ],
    ),
    (
        "variable",
        &[
            "delete", "index", "loop", "world", "universe", "uloop", "string", "getenv", "file",
            "atomfile", "python", "timer", "internal", "format", "equal", "vector", "atom",
        ],
    ),
    (
        "units",
        &[
            "lj", "real", "metal", "si", "cgs", "electron", "micro", "nano",
        ],
    ),
    (
        "fix ave/time",
        &[
            "mode",
            "ave",
            "start",
            "off",
            "overwrite",
            "title1",
            "title2",
            "title3",
            "format",
            "file",
            "append",
        ],
    ),
    ("fix print", &["file", "append", "screen", "title"]),
    ("fix halt", &["error", "message", "path"]),
    ("fix adapt", &["scale", "reset", "mass"]),
    (
        "fix wall/gran",
        &["wiggle", "shear", "contacts", "temperature", "region"],
    ),
];

/// The keyword list of a command (`fix` looks at its style, `args[2]`).
pub fn keywords(cmd: &str, args: &[String]) -> Option<&'static [&'static str]> {
    let key = if cmd == "fix" {
        format!("fix {}", args.get(2)?)
    } else {
        cmd.to_string()
    };
    KEYWORDS.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
}

/// The word of `args` that an error message names: a token of the message (quotes and a
/// trailing colon removed) equal to one of the arguments, the last such one.
pub fn named_word<'a>(msg: &str, args: &'a [String]) -> Option<&'a str> {
    let tokens: Vec<&str> = msg
        .split_whitespace()
        .map(|t| t.trim_matches(|c| c == '\'' || c == '"' || c == ':' || c == ','))
        .collect();
    args.iter()
        .rev()
        .find(|a| !a.is_empty() && tokens.contains(&a.as_str()))
        .map(|a| a.as_str())
}

/// Whether a message reports an unknown keyword or style (so a hint may help).
pub fn is_unknown_word(msg: &str) -> bool {
    let m = msg.to_ascii_lowercase();
    let unknown = (m.contains("unknown") || m.contains("unrecognized") || m.contains("invalid"))
        && (m.contains("keyword") || m.contains("style"));
    // LAMMPS's `Illegal atom_modify command argument: sotr`
    unknown || (m.starts_with("illegal ") && m.contains(" command argument: "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_words() {
        let a: Vec<String> = ["every", "2", "chek", "yes"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(
            named_word("Unknown neigh_modify keyword: chek", &a),
            Some("chek")
        );
        assert!(is_unknown_word("Unknown neigh_modify keyword: chek"));
        assert!(is_unknown_word(
            "Unknown keyword 'x' in thermo_style custom command"
        ));
        assert!(!is_unknown_word("Illegal neigh_modify command"));
        let k = keywords("neigh_modify", &a).unwrap();
        assert_eq!(
            crate::error::closest("chek", k.iter().copied()),
            Some("check")
        );
    }
}
