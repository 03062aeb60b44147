"""Readers for LAMMPS text outputs: dump files (custom/atom/local, plain or .gz, one or many
snapshots), log files (thermo blocks, banner, loop lines), and the validation case header.

No numpy needed for the readers; values are kept as Python floats (exact for %.17g dumps)."""
import glob
import gzip
import os
import re
import shlex
from pathlib import Path

# ----------------------------------------------------------------------------------- dumps


class Frame:
    """One dump snapshot. rows: list of lists of str; cols: column names."""
    __slots__ = ("step", "natoms", "box_header", "box", "cols", "rows", "kind", "time", "units")

    def __init__(self):
        self.step = None
        self.natoms = None
        self.box_header = ""
        self.box = []
        self.cols = []
        self.rows = []
        self.kind = "ATOMS"
        self.time = None
        self.units = None

    def column(self, name):
        j = self.cols.index(name)
        return [float(r[j]) for r in self.rows]

    def sorted_by_id(self):
        """Rows sorted by integer id (when an id column exists), else as written."""
        if "id" in self.cols:
            j = self.cols.index("id")
            return sorted(self.rows, key=lambda r: int(r[j]))
        return list(self.rows)


def open_text(path):
    path = str(path)
    if path.endswith(".gz"):
        return gzip.open(path, "rt")
    return open(path, "r")


def read_dump(path):
    """Parse a LAMMPS text dump (atom/custom/local styles) into a list of Frame."""
    frames = []
    with open_text(path) as fh:
        lines = fh.read().splitlines()
    i, n = 0, len(lines)
    cur = None
    pending_units = None
    pending_time = None
    while i < n:
        line = lines[i]
        if line.startswith("ITEM: UNITS"):
            pending_units = lines[i + 1].strip()
            i += 2
        elif line.strip() == "ITEM: TIME":
            pending_time = float(lines[i + 1])
            i += 2
        elif line.startswith("ITEM: TIMESTEP"):
            cur = Frame()
            cur.units, cur.time = pending_units, pending_time
            pending_time = None
            cur.step = int(lines[i + 1].split()[0])
            frames.append(cur)
            i += 2
        elif line.startswith("ITEM: NUMBER OF"):
            cur.natoms = int(lines[i + 1])
            i += 2
        elif line.startswith("ITEM: BOX BOUNDS"):
            cur.box_header = line[len("ITEM: BOX BOUNDS"):].strip()
            cur.box = [[float(x) for x in lines[i + k].split()] for k in (1, 2, 3)]
            i += 4
        elif line.startswith("ITEM: "):
            head = line[6:].split()
            cur.kind = head[0]
            cur.cols = head[1:]
            cnt = cur.natoms or 0
            cur.rows = [lines[i + 1 + k].split() for k in range(cnt)]
            i += 1 + cnt
        else:
            i += 1  # blank / garbage
    return frames


def is_dump_file(path):
    """True when the file (plain or .gz) starts like a LAMMPS text dump."""
    try:
        with open_text(path) as fh:
            head = fh.read(64)
    except (OSError, UnicodeDecodeError, EOFError, gzip.BadGzipFile):
        return False
    return head.startswith("ITEM: ")


def dump_groups(folder, files, patterns=None):
    """Group dump files of a run into logical dumps.

    files: names relative to folder. A `*` multi-file dump (dump.0.custom, dump.10.custom ...)
    is grouped by replacing every digit run with `*` (the key); frames of a group are ordered by
    step. patterns: optional list of glob patterns restricting which files count.
    Returns {key: [Frame, ...]}."""
    groups = {}
    for f in files:
        if patterns and not any(Path(f).match(p) or glob.fnmatch.fnmatch(f, p) for p in patterns):
            continue
        p = Path(folder) / f
        if not is_dump_file(p):
            continue
        key = re.sub(r"\d+", "*", f) if re.search(r"\d", f) and multi_candidate(files, f) else f
        groups.setdefault(key, []).extend(read_dump(p))
    for k in groups:
        groups[k].sort(key=lambda fr: fr.step)
    return groups


def multi_candidate(files, f):
    """f looks like a member of a `*` series: another file differs only in digit runs."""
    pat = re.sub(r"\d+", "*", f)
    rx = re.compile("^" + re.escape(pat).replace(r"\*", r"\d+") + "$")
    return sum(1 for g in files if rx.match(g)) > 1 or bool(re.search(r"[._]\d+[._]", f))


# ----------------------------------------------------------------------------------- logs

TIMING_COLUMNS = {"CPU", "T/CPU", "S/CPU", "CPULeft", "TimeoutLeft"}


class ThermoBlock:
    def __init__(self, cols):
        self.cols = cols
        self.rows = []

    def column(self, name):
        j = self.cols.index(name)
        return [r[j] for r in self.rows]


def _num(tok):
    try:
        return float(tok)
    except ValueError:
        return None


def read_log(path):
    """Parse log.lammps. Returns dict with banner, version, thermo (list of ThermoBlock),
    loops (list of (seconds, procs, steps, atoms)), errors (list of str)."""
    text = Path(path).read_text(errors="replace")
    return parse_log_text(text)


def parse_log_text(text):
    lines = text.splitlines()
    out = {"banner": None, "version": None, "thermo": [], "loops": [], "errors": [], "warnings": []}
    if lines and lines[0].startswith("LAMMPS ("):
        out["banner"] = lines[0]
        m = re.match(r"LAMMPS \((.*)\)", lines[0])
        out["version"] = m.group(1) if m else lines[0]
    i, n = 0, len(lines)
    while i < n:
        line = lines[i]
        s = line.split()
        if line.startswith("ERROR"):
            out["errors"].append(line)
        elif line.startswith("WARNING"):
            out["warnings"].append(line)
        m = re.match(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
        if m:
            out["loops"].append((float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))))
        # thermo header: starts with Step (possibly custom columns); next lines numeric
        if s and s[0] == "Step" and i + 1 < n:
            nxt = lines[i + 1].split()
            if len(nxt) == len(s) and all(_num(t) is not None for t in nxt):
                blk = ThermoBlock(s)
                i += 1
                while i < n:
                    t = lines[i].split()
                    if len(t) != len(s) or not all(_num(x) is not None for x in t):
                        break
                    blk.rows.append([float(x) for x in t])
                    i += 1
                out["thermo"].append(blk)
                continue
        i += 1
    return out


TIMING_LINE_RES = [re.compile(r) for r in (
    r"^Loop time of ", r"% CPU use with", r"^(Pair|Bond|Kspace|Neigh|Comm|Output|Modify|Other)\s+\|",
    r"^Section \|", r"^Total wall time", r"CPU = .* seconds", r"^Per MPI rank memory",
    r"OMP_NUM_THREADS environment is not set", r"^\s*using \d+ OpenMP thread", r"^Performance: ")]


TIMING_THERMO_COLS = ("CPU", "T/CPU", "S/CPU", "CPULeft", "TimeoutLeft")


def normalize_log(text):
    """Log text with run-to-run varying timing lines removed and the values of timing thermo
    columns (CPU, T/CPU, S/CPU, CPULeft = cpuremain, TimeoutLeft) masked as `*` (for reference
    checks)."""
    keep = []
    mask = None                        # column indices to mask in the current thermo block
    for line in text.splitlines():
        if any(r.search(line) for r in TIMING_LINE_RES):
            continue
        s = line.split()
        if s and s[0] == "Step":
            idx = [k for k, c in enumerate(s) if c in TIMING_THERMO_COLS]
            mask = (len(s), idx) if idx else None
        elif mask is not None:
            if len(s) == mask[0] and all(_num(t) is not None for t in s):
                for k in mask[1]:
                    s[k] = "*"
                line = " ".join(s)
            else:
                mask = None
        keep.append(line)
    return "\n".join(keep) + "\n"


# ----------------------------------------------------------------------------------- case header

DEFAULTS = {
    "exact": {"atol": 0.0, "rtol": 0.0},
    "tol": {"atol": 1e-12, "rtol": 1e-9},
    "stat": {"atol": 0.0, "rtol": 0.0},
}


def parse_case(input_file):
    """Read the `# validate:` header lines of an input script (and INPUT.case.json is NOT used:
    this project keeps the case description inside the script).

    Every comment line starting with `# validate:` contributes whitespace-separated key=value
    tokens (shell-like quoting allowed). Keys:
      mode=exact|tol|stat          atol=F rtol=F            (defaults per mode)
      atol.COL=F rtol.COL=F        per dump/thermo column overrides
      dumps=GLOB[,GLOB]            which output files count as dumps (default: every dump found)
      thermo=yes|no                compare thermo blocks (default yes for exact/tol, no for stat)
      thermo_atol=F thermo_rtol=F  thermo tolerance (default 0 / 2e-7: 8 printed digits)
      prints=GLOB[,GLOB]           text files compared byte for byte (exact) or numerically
                                   (tol); default print*.txt
      vars=NAME:VALUE[,NAME:VALUE] -var overrides always applied
      lmprs_args=ARG[,ARG]         extra command-line arguments for lmp-rs only (e.g. -twist-flip)
      ksigma=F nblocks=N           stat mode: agreement within ksigma*combined sigma (3), blocks (10)
      obs.NAME=SOURCE:COLUMN:REDUCE[:type=T][:steps=A-B]   stat observables, see README
      skip=COL[,COL]               columns never compared
    Returns a dict with parsed values."""
    case = {"mode": "exact", "dumps": None, "thermo": None, "prints": ["print*.txt"], "vars": [], "lmprs_args": [],
            "col_atol": {}, "col_rtol": {}, "obs": {}, "ksigma": 3.0, "nblocks": 10, "skip": [],
            "thermo_atol": 0.0, "thermo_rtol": 2e-7}
    tokens = []
    with open(input_file) as fh:
        for line in fh:
            st = line.strip()
            m = re.match(r"#\s*validate:(.*)$", st)
            if m:
                tokens += shlex.split(m.group(1))
    kv = {}
    for t in tokens:
        if "=" not in t:
            raise ValueError(f"{input_file}: bad validate token {t!r} (want key=value)")
        k, v = t.split("=", 1)
        kv[k] = v
    case["explicit"] = set(kv)
    mode = kv.pop("mode", "exact")
    if mode not in DEFAULTS:
        raise ValueError(f"{input_file}: unknown mode {mode}")
    case["mode"] = mode
    case["atol"] = DEFAULTS[mode]["atol"]
    case["rtol"] = DEFAULTS[mode]["rtol"]
    for k, v in kv.items():
        if k in ("atol", "rtol", "thermo_atol", "thermo_rtol", "ksigma"):
            case[k] = float(v)
        elif k == "nblocks":
            case[k] = int(v)
        elif k.startswith("atol."):
            case["col_atol"][k[5:]] = float(v)
        elif k.startswith("rtol."):
            case["col_rtol"][k[5:]] = float(v)
        elif k == "dumps":
            case["dumps"] = [x for x in v.split(",") if x]
        elif k == "prints":
            case["prints"] = [x for x in v.split(",") if x]
        elif k == "skip":
            case["skip"] = [x for x in v.split(",") if x]
        elif k == "thermo":
            case["thermo"] = v.lower() in ("yes", "1", "true", "on")
        elif k == "vars":
            for item in v.split(","):
                if item:
                    name, val = item.split(":", 1)
                    case["vars"].append((name, val))
        elif k == "lmprs_args":
            case["lmprs_args"] = [x for x in v.split(",") if x]
        elif k.startswith("obs."):
            case["obs"][k[4:]] = parse_obs(v)
        else:
            raise ValueError(f"{input_file}: unknown validate key {k}")
    if case["thermo"] is None:
        case["thermo"] = mode != "stat"
    return case


def parse_obs(spec):
    """SOURCE:COLUMN:REDUCE[:type=T][:steps=A-B] -> dict."""
    parts = spec.split(":")
    if len(parts) < 3:
        raise ValueError(f"bad observable {spec!r}: want SOURCE:COLUMN:REDUCE[:type=T][:steps=A-B]")
    o = {"source": parts[0], "column": parts[1], "reduce": parts[2], "type": None, "steps": (None, None)}
    if o["reduce"] not in ("mean", "rms", "std", "meanabs"):
        raise ValueError(f"bad reduce {o['reduce']!r} in {spec!r}")
    for p in parts[3:]:
        k, v = p.split("=", 1)
        if k == "type":
            o["type"] = [int(x) for x in v.split(",")]
        elif k == "steps":
            a, b = v.split("-", 1)
            o["steps"] = (int(a) if a else None, int(b) if b else None)
        else:
            raise ValueError(f"bad observable option {k!r} in {spec!r}")
    return o


# ----------------------------------------------------------------------------------- numpy views
# (numpy is imported lazily: the readers above work without it)

class DumpArrays:
    """A dump whose frames all hold the same atoms, as arrays (see read_dump_arrays).

    steps: (nframes,) int; box: (nframes, 3, 2) float (lo, hi per dimension); boundary: list of
    the `ITEM: BOX BOUNDS` codes per frame (e.g. "pp pp ff"); cols: column names; ids: (natoms,)
    int; data: (nframes, natoms, ncols) float, rows sorted by id in every frame."""

    def __init__(self, steps, box, boundary, cols, ids, data):
        self.steps, self.box, self.boundary, self.cols, self.ids, self.data = steps, box, boundary, cols, ids, data

    def col(self, name):
        """(nframes, natoms) array of one column."""
        return self.data[:, :, self.cols.index(name)]

    def __len__(self):
        return len(self.steps)


def read_dump_arrays(path):
    """Fast reader for a (plain or .gz) custom dump with a constant atom set, e.g. the fines of a
    percolation run. Frames are ordered as written; within a frame rows are sorted by id (if an id
    column exists). Raises ValueError if the atom set or the columns change between frames.
    A truncated last frame (a run still writing) is dropped."""
    import numpy as np
    with open_text(path) as fh:
        lines = fh.read().split("\n")
    n = len(lines)
    steps, boxes, bounds, blocks = [], [], [], []
    cols = None
    i = 0
    while i < n:
        line = lines[i]
        if line.startswith("ITEM: TIMESTEP"):
            if i + 9 > n:
                break
            step = int(lines[i + 1].split()[0])
            j = i + 2
            while j < n and not lines[j].startswith("ITEM: NUMBER OF"):
                j += 1   # ITEM: TIME / UNITS may sit in between
            if j + 5 >= n:
                break
            nat = int(lines[j + 1])
            hdr = lines[j + 2]
            bnd = hdr[len("ITEM: BOX BOUNDS"):].strip()
            box = [[float(x) for x in lines[j + 3 + k].split()[:2]] for k in range(3)]
            head = lines[j + 6].split()[2:]
            if cols is None:
                cols = head
            elif head != cols:
                raise ValueError(f"{path}: columns change at step {step}")
            start = j + 7
            if start + nat > n or (start + nat == n and nat > 0 and not lines[start + nat - 1].strip()):
                break
            rows = lines[start:start + nat]
            try:
                arr = np.array(" ".join(rows).split(), dtype=float).reshape(nat, len(cols))
            except ValueError:
                break    # truncated frame
            steps.append(step)
            boxes.append(box)
            bounds.append(bnd)
            blocks.append(arr)
            i = start + nat
        else:
            i += 1
    if not blocks:
        return DumpArrays(np.zeros(0, int), np.zeros((0, 3, 2)), [], cols or [], np.zeros(0, int),
                          np.zeros((0, 0, len(cols or [])), float))
    nat0 = blocks[0].shape[0]
    ids = None
    if "id" in cols:
        jid = cols.index("id")
        for k, b in enumerate(blocks):
            if b.shape[0] != nat0:
                raise ValueError(f"{path}: atom count changes at step {steps[k]}")
            order = np.argsort(b[:, jid], kind="stable")
            blocks[k] = b[order]
        ids = blocks[0][:, jid].astype(int)
        for k, b in enumerate(blocks):
            if not np.array_equal(b[:, jid].astype(int), ids):
                raise ValueError(f"{path}: atom ids change at step {steps[k]}")
    return DumpArrays(np.array(steps, dtype=np.int64), np.array(boxes, float), bounds, cols,
                      ids if ids is not None else np.arange(nat0), np.stack(blocks))


def read_data_atoms(path):
    """Atoms of a LAMMPS data file written by write_data for atom_style sphere
    (`id type diameter density x y z [ix iy iz]`). Returns dict with box (3x2 list), ids, types,
    diameter, density, x (N x 3), image (N x 3) as numpy arrays."""
    import numpy as np
    lines = Path(path).read_text().splitlines()
    box = [[0.0, 0.0] for _ in range(3)]
    natoms = None
    i = 0
    rows = []
    while i < len(lines):
        s = lines[i].split("#")[0].split()
        if len(s) == 2 and s[1] == "atoms":
            natoms = int(s[0])
        for k, name in enumerate(("xlo", "ylo", "zlo")):
            if len(s) == 4 and s[2] == name:
                box[k] = [float(s[0]), float(s[1])]
        if lines[i].startswith("Atoms"):
            i += 1
            while i < len(lines) and not lines[i].strip():
                i += 1
            while i < len(lines) and lines[i].strip() and len(rows) < (natoms or 10**12):
                rows.append([float(x) for x in lines[i].split("#")[0].split()])
                i += 1
            break
        i += 1
    a = np.array(rows, float)
    img = a[:, 7:10].astype(int) if a.shape[1] >= 10 else np.zeros((len(a), 3), int)
    return {"box": box, "ids": a[:, 0].astype(int), "types": a[:, 1].astype(int),
            "diameter": a[:, 2], "density": a[:, 3], "x": a[:, 4:7], "image": img}
