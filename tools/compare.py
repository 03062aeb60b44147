"""Comparison logic of tools/validate.py (pure functions, unit-tested in tools/tests)."""
import math
import re
from pathlib import Path

NON_FLOAT_COLS = {"id", "type", "ix", "iy", "iz", "mol", "proc", "procp1", "element", "index"}


class Report:
    """Collects failures and per-column error statistics."""

    def __init__(self, max_lines=40):
        self.failures = []     # human-readable strings (first problem of each kind first)
        self.stats = {}        # (what, column) -> [max_abs, sum_abs, n, max_rel]
        self.max_lines = max_lines
        self.notes = []

    @property
    def ok(self):
        return not self.failures

    def fail(self, msg):
        self.failures.append(msg)

    def err(self, what, col, a, b):
        d = abs(a - b)
        if math.isnan(d):
            d = 0.0 if (math.isnan(a) and math.isnan(b)) else math.inf
        s = self.stats.setdefault((what, col), [0.0, 0.0, 0, 0.0])
        s[0] = max(s[0], d)
        s[1] += d
        s[2] += 1
        den = max(abs(a), abs(b))
        if den > 0 and d > 0:
            s[3] = max(s[3], d / den)

    def max_error(self):
        """(max abs error, max rel error) over everything compared."""
        if not self.stats:
            return 0.0, 0.0
        return max(s[0] for s in self.stats.values()), max(s[3] for s in self.stats.values())

    def table(self):
        lines = []
        for (what, col), (mx, sm, n, mr) in sorted(self.stats.items()):
            if n:
                lines.append(f"  {what:<28s} {col:<14s} max_abs={mx:.3e} mean_abs={sm / n:.3e} max_rel={mr:.3e} n={n}")
        return "\n".join(lines)


def close(a, b, atol, rtol):
    """Symmetric closeness: |a-b| <= atol + rtol*max(|a|,|b|); NaN equals NaN; exact when both 0."""
    if a == b:
        return True
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= atol + rtol * max(abs(a), abs(b))


def tol_for(case, col):
    return case["col_atol"].get(col, case["atol"]), case["col_rtol"].get(col, case["rtol"])


def compare_frames_list(name, fa, fb, case, rep):
    """Compare two lists of Frame (side a = LAMMPS, side b = lmp-rs) of one logical dump."""
    sa = [f.step for f in fa]
    sb = [f.step for f in fb]
    if sa != sb:
        only_a = sorted(set(sa) - set(sb))[:5]
        only_b = sorted(set(sb) - set(sa))[:5]
        rep.fail(f"{name}: timesteps differ: LAMMPS {len(sa)} frames {sa[:6]}..., lmp-rs {len(sb)} frames {sb[:6]}...; "
                 f"only in LAMMPS {only_a}, only in lmp-rs {only_b}")
    bsteps = {f.step: f for f in fb}
    first_reported = False
    for a in fa:
        b = bsteps.get(a.step)
        if b is None:
            continue
        where = f"{name} step {a.step}"
        if a.box_header != b.box_header:
            rep.fail(f"{where}: box boundary codes differ: {a.box_header!r} vs {b.box_header!r}")
        for k in range(min(len(a.box), len(b.box))):
            for m in range(min(len(a.box[k]), len(b.box[k]))):
                va, vb = a.box[k][m], b.box[k][m]
                atol, rtol = tol_for(case, "box")
                rep.err(name, "box", va, vb)
                if not close(va, vb, atol, rtol):
                    rep.fail(f"{where}: box bound [{k}][{m}] LAMMPS {va!r} lmp-rs {vb!r}")
        if a.cols != b.cols:
            rep.fail(f"{where}: columns differ: {a.cols} vs {b.cols}")
            continue
        ra, rb = a.sorted_by_id(), b.sorted_by_id()
        if "id" in a.cols:
            j = a.cols.index("id")
            ida = [r[j] for r in ra]
            idb = [r[j] for r in rb]
            if ida != idb:
                missing = sorted(set(ida) - set(idb), key=int)[:8]
                extra = sorted(set(idb) - set(ida), key=int)[:8]
                rep.fail(f"{where}: atom ids differ: {len(ida)} vs {len(idb)} atoms; missing in lmp-rs {missing}, "
                         f"extra in lmp-rs {extra}")
                continue
        elif len(ra) != len(rb):
            rep.fail(f"{where}: {len(ra)} vs {len(rb)} rows")
            continue
        for ci, col in enumerate(a.cols):
            if col in case["skip"]:
                continue
            atol, rtol = tol_for(case, col)
            for r1, r2 in zip(ra, rb):
                t1, t2 = r1[ci], r2[ci]
                if col in NON_FLOAT_COLS:
                    if t1 != t2:
                        rep.fail(f"{where} atom {r1[a.cols.index('id')] if 'id' in a.cols else '?'} column {col}: "
                                 f"LAMMPS {t1} lmp-rs {t2}")
                    continue
                try:
                    v1, v2 = float(t1), float(t2)
                except ValueError:
                    if t1 != t2:
                        rep.fail(f"{where} column {col}: {t1!r} vs {t2!r}")
                    continue
                rep.err(name, col, v1, v2)
                if not close(v1, v2, atol, rtol):
                    aid = r1[a.cols.index("id")] if "id" in a.cols else "?"
                    if not first_reported:
                        rep.fail(f"FIRST DISAGREEMENT {where} atom {aid} column {col}: LAMMPS {t1} lmp-rs {t2} "
                                 f"(|diff|={abs(v1 - v2):.3e}, atol={atol:g}, rtol={rtol:g})")
                        first_reported = True
                    else:
                        rep.fail(f"{where} atom {aid} column {col}: LAMMPS {t1} lmp-rs {t2}")


def compare_dumps(ga, gb, case, rep):
    """ga, gb: {name: [Frame]} from lmpio.dump_groups."""
    for k in sorted(set(ga) | set(gb)):
        if k not in gb:
            rep.fail(f"dump {k}: written by LAMMPS, missing from lmp-rs")
            continue
        if k not in ga:
            rep.fail(f"dump {k}: written by lmp-rs, not by LAMMPS")
            continue
        compare_frames_list(k, ga[k], gb[k], case, rep)


def compare_thermo(la, lb, case, rep, timing=("CPU", "T/CPU", "S/CPU", "CPULeft", "TimeoutLeft")):
    """la, lb: lists of lmpio.ThermoBlock."""
    if len(la) != len(lb):
        rep.fail(f"thermo: {len(la)} thermo blocks (runs) in LAMMPS log, {len(lb)} in lmp-rs log")
    first = True
    for bi, (a, b) in enumerate(zip(la, lb)):
        if a.cols != b.cols:
            rep.fail(f"thermo block {bi}: columns {a.cols} vs {b.cols}")
            continue
        if len(a.rows) != len(b.rows):
            rep.fail(f"thermo block {bi}: {len(a.rows)} rows vs {len(b.rows)}")
        for ra, rb in zip(a.rows, b.rows):
            for ci, col in enumerate(a.cols):
                if col in timing or col in case["skip"]:
                    continue
                va, vb = ra[ci], rb[ci]
                rep.err("thermo", col, va, vb)
                atol = case["col_atol"].get(col, case["thermo_atol"])
                rtol = case["col_rtol"].get(col, case["thermo_rtol"])
                if col == "Step":
                    atol = rtol = 0.0
                if not close(va, vb, atol, rtol):
                    msg = (f"thermo block {bi} step {ra[0]:g} column {col}: LAMMPS {va!r} lmp-rs {vb!r}")
                    rep.fail(("FIRST THERMO DISAGREEMENT " if first else "") + msg)
                    first = False


NUM_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^[-+]?(nan|inf)$", re.I)


def compare_text(name, ta, tb, mode, atol, rtol, rep):
    """Compare two text files: byte for byte in exact mode, token-wise numerically otherwise."""
    if mode == "exact":
        if ta != tb:
            la, lb = ta.splitlines(), tb.splitlines()
            for i, (x, y) in enumerate(zip(la, lb)):
                if x != y:
                    rep.fail(f"{name} line {i + 1}: LAMMPS {x!r} lmp-rs {y!r}")
                    return
            rep.fail(f"{name}: {len(la)} lines vs {len(lb)} lines")
        return
    la, lb = ta.splitlines(), tb.splitlines()
    if len(la) != len(lb):
        rep.fail(f"{name}: {len(la)} lines vs {len(lb)} lines")
    for i, (x, y) in enumerate(zip(la, lb)):
        xa, ya = x.split(), y.split()
        if len(xa) != len(ya):
            rep.fail(f"{name} line {i + 1}: LAMMPS {x!r} lmp-rs {y!r}")
            return
        for s1, s2 in zip(xa, ya):
            if NUM_RE.match(s1) and NUM_RE.match(s2):
                v1, v2 = float(s1), float(s2)
                rep.err(name, "text", v1, v2)
                if not close(v1, v2, atol, rtol):
                    rep.fail(f"{name} line {i + 1}: {s1} vs {s2}")
                    return
            elif s1 != s2:
                rep.fail(f"{name} line {i + 1}: LAMMPS {x!r} lmp-rs {y!r}")
                return


# ----------------------------------------------------------------------------------- statistics

def block_average(series, nblocks=10):
    """Mean of the series and its standard error from nblocks contiguous block means.

    Returns (mean, stderr, nblocks_used). The tail that does not fill a block is dropped from
    the error estimate (the mean uses the same samples). With fewer than 2 blocks stderr=inf."""
    n = len(series)
    nb = min(nblocks, n)
    if nb < 2:
        m = sum(series) / n if n else math.nan
        return m, math.inf, nb
    size = n // nb
    used = series[: size * nb]
    means = [sum(used[k * size:(k + 1) * size]) / size for k in range(nb)]
    m = sum(means) / nb
    var = sum((x - m) ** 2 for x in means) / (nb - 1)
    return m, math.sqrt(var / nb), nb


def stat_agree(ma, ea, mb, eb, ksigma=3.0, atol=0.0):
    """Two estimates agree when |ma-mb| <= ksigma*sqrt(ea^2+eb^2) + atol."""
    comb = math.sqrt(ea * ea + eb * eb)
    return abs(ma - mb) <= ksigma * comb + atol, comb


def reduce_values(vals, how):
    if not vals:
        return math.nan
    if how == "mean":
        return sum(vals) / len(vals)
    if how == "meanabs":
        return sum(abs(v) for v in vals) / len(vals)
    if how == "rms":
        return math.sqrt(sum(v * v for v in vals) / len(vals))
    if how == "std":
        m = sum(vals) / len(vals)
        return math.sqrt(sum((v - m) ** 2 for v in vals) / len(vals))
    raise ValueError(how)


def observable_series(obs, folder, log, dump_files):
    """Time series (list of (step, value)) of one observable on one side.

    source 'thermo': the column of the concatenated thermo blocks (duplicate steps at run
    boundaries kept once); reduce is applied over the time series only through block averaging
    (mean) or as rms/meanabs of each sample.
    otherwise source is a glob of dump files: per frame the REDUCE over the selected atoms."""
    from lmpio import read_dump
    lo, hi = obs["steps"]
    out = []
    if obs["source"] == "thermo":
        seen = set()
        for blk in log["thermo"]:
            if obs["column"] not in blk.cols:
                continue
            j = blk.cols.index(obs["column"])
            for r in blk.rows:
                st = int(r[0])
                if st in seen:
                    continue
                seen.add(st)
                v = r[j]
                if obs["reduce"] == "rms":
                    v = v * v
                elif obs["reduce"] == "meanabs":
                    v = abs(v)
                out.append((st, v))
    else:
        frames = []
        for f in dump_files:
            if Path(f).match(obs["source"]):
                frames += read_dump(Path(folder) / f)
        frames.sort(key=lambda fr: fr.step)
        for fr in frames:
            j = fr.cols.index(obs["column"])
            jt = fr.cols.index("type") if obs["type"] else None
            vals = [float(r[j]) for r in fr.rows if jt is None or int(r[jt]) in obs["type"]]
            out.append((fr.step, reduce_values(vals, obs["reduce"])))
    out = [(s, v) for s, v in out if (lo is None or s >= lo) and (hi is None or s <= hi)]
    return out


def compare_observables(case, side_a, side_b, rep):
    """side_x = (folder, log dict, output files). Returns list of result dicts."""
    results = []
    for name, obs in sorted(case["obs"].items()):
        sa = [v for _, v in observable_series(obs, *side_a)]
        sb = [v for _, v in observable_series(obs, *side_b)]
        if not sa or not sb:
            rep.fail(f"observable {name}: no samples (LAMMPS {len(sa)}, lmp-rs {len(sb)})")
            continue
        ma, ea, _ = block_average(sa, case["nblocks"])
        mb, eb, _ = block_average(sb, case["nblocks"])
        if obs["source"] == "thermo" and obs["reduce"] == "rms":
            ma, mb = math.sqrt(ma), math.sqrt(mb)
            ea, eb = ea / (2 * ma) if ma else ea, eb / (2 * mb) if mb else eb
        atol = case["col_atol"].get(name, 0.0)
        ok, comb = stat_agree(ma, ea, mb, eb, case["ksigma"], atol)
        r = {"name": name, "lammps": (ma, ea, len(sa)), "lmp_rs": (mb, eb, len(sb)), "combined": comb, "ok": ok}
        results.append(r)
        line = (f"observable {name}: LAMMPS {ma:.6g} +- {ea:.2g} (n={len(sa)})  lmp-rs {mb:.6g} +- {eb:.2g} (n={len(sb)})"
                f"  |diff|={abs(ma - mb):.3g}  {case['ksigma']:g}-sigma bound {case['ksigma'] * comb + atol:.3g}")
        rep.notes.append(("OK   " if ok else "FAIL ") + line)
        if not ok:
            rep.fail(line)
    return results
