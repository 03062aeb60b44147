#!/usr/bin/env python3
"""Run one input script through LAMMPS and lmp-rs and compare dumps, thermo and print files.

usage: validate.py INPUT [-var NAME VALUE ...] [--steps N] [--mode exact|tol|stat] [--keep DIR]
                   [--reference DIR] [--timeout S] [--json FILE] [-q]

  -var NAME VALUE   passed to both programs (after the case's own vars=...)
  --steps N         shorthand for `-var steps N` (scripts use `variable steps index DEFAULT` +
                    `run ${steps}`)
  --mode M          override the case's mode
  --keep DIR        keep the scratch folders DIR/lammps and DIR/lmp-rs (default: temp, removed)
  --reference DIR   take the LAMMPS side from a committed reference folder instead of running LAMMPS
  --json FILE       write a machine-readable summary

exit status: 0 everything agrees, 1 disagreement, 2 a side failed to run (its error is shown).
The case description is read from `# validate:` comment lines of INPUT (see tools/README.md).
"""
import argparse
import json
import re
import os
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import compare  # noqa: E402
import lmp_harness as H  # noqa: E402
import lmpio  # noqa: E402


def parse_args(argv):
    # pull out LAMMPS-style `-var NAME VALUE` pairs before argparse sees them
    variables, rest, i = [], [], 0
    while i < len(argv):
        if argv[i] in ("-var", "-v", "--var"):
            if i + 2 >= len(argv):
                raise SystemExit("validate.py: -var needs NAME VALUE")
            variables.append((argv[i + 1], argv[i + 2]))
            i += 3
        else:
            rest.append(argv[i])
            i += 1
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("--steps", type=int)
    ap.add_argument("--mode", choices=["exact", "tol", "stat"])
    ap.add_argument("--keep")
    ap.add_argument("--reference")
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--json")
    ap.add_argument("-q", "--quiet", action="store_true")
    a = ap.parse_args(rest)
    a.vars = variables
    return a


def collect(folder, files, case):
    """(dump groups, log dict, print files {name: text}, files) of one finished run."""
    folder = Path(folder)
    logp = folder / H.LOG
    log = lmpio.read_log(logp) if logp.exists() else {"thermo": [], "loops": [], "errors": []}
    cand = [f for f in files if f != H.LOG and not f.endswith(".json")]
    groups = lmpio.dump_groups(folder, cand, case["dumps"])
    prints = {}
    for f in cand:
        if any(Path(f).match(p) for p in case["prints"]) and not lmpio.is_dump_file(folder / f):
            prints[f] = (folder / f).read_text(errors="replace")
    return groups, log, prints, cand


def script_index_vars(input_file):
    """Names of the `variable NAME index` lines of a script and of the files it includes
    (relative to its folder)."""
    names, seen, todo = set(), set(), [Path(input_file)]
    while todo:
        f = todo.pop()
        if f in seen or not f.is_file():
            continue
        seen.add(f)
        text = f.read_text(errors="replace")
        names.update(re.findall(r"^\s*variable\s+(\S+)\s+index\b", text, re.M))
        todo += [Path(input_file).parent / m for m in re.findall(r"^\s*include\s+(\S+)", text, re.M)]
    return names


def located_vars(input_file, given):
    """The study inputs find their data and tools under `-var home DIR` (default: the current
    folder); both programs run in scratch folders, so home = this repository unless given, and
    the end-of-run analysis (`analyze`) is off unless asked for."""
    names = script_index_vars(input_file)
    have = {k for k, _ in given}
    extra = []
    if "home" in names and "home" not in have:
        extra.append(("home", str(H.REPO)))
    if "analyze" in names and "analyze" not in have:
        extra.append(("analyze", "no"))
    return extra


def validate(input_file, variables=(), steps=None, mode=None, keep=None, reference=None, timeout=600,
             quiet=False, out=print):
    """Returns (exit code, Report, info dict)."""
    input_file = Path(input_file).resolve()
    case = lmpio.parse_case(input_file)
    if mode and mode != case["mode"]:
        case["mode"] = mode
        for k in ("atol", "rtol"):
            if k not in case["explicit"]:
                case[k] = lmpio.DEFAULTS[mode][k]
        if "thermo" not in case["explicit"]:
            case["thermo"] = mode != "stat"
    vs = list(case["vars"]) + list(variables)
    if steps is not None:
        vs.append(("steps", str(steps)))
    vs += located_vars(input_file, vs)
    tmp = None
    if keep:
        root = Path(keep)
        root.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.mkdtemp(prefix="validate-")
        root = Path(tmp)
    info = {"input": str(input_file), "mode": case["mode"], "vars": vs}
    rep = compare.Report()
    try:
        sides = {}
        for which in ("lammps", "lmp-rs"):
            d = root / which
            if which == "lammps" and reference:
                sides[which] = (Path(reference), [p.name for p in Path(reference).iterdir()
                                                   if p.is_file() and p.name != "meta.json"])
                continue
            staged, before = H.stage(input_file, d)
            extra = case.get("lmprs_args", []) if which == "lmp-rs" else []
            r = H.run_program(which, staged, d, vs, timeout=timeout, extra_args=extra)
            info[which + "_wall_s"] = round(r.wall, 3)
            if not r.ok:
                out(f"[validate] {which} FAILED (rc={r.rc}) on {input_file.name}: {' '.join(r.argv)}")
                out("---- error tail ----\n" + r.error_tail() + "\n--------------------")
                info["failed_side"] = which
                return 2, rep, info
            sides[which] = (d, H.outputs(d, before))
        ga, la, pa, fa = collect(*sides["lammps"], case)
        gb, lb, pb, fb = collect(*sides["lmp-rs"], case)
        m = case["mode"]
        if m in ("exact", "tol"):
            if not ga and not la["thermo"] and not pa:
                rep.fail("nothing to compare: LAMMPS wrote no dump, no thermo, no print file")
            compare.compare_dumps(ga, gb, case, rep)
        if case["thermo"]:
            compare.compare_thermo(la["thermo"], lb["thermo"], case, rep)
        for name in sorted(set(pa) | set(pb)):
            if name not in pb or name not in pa:
                rep.fail(f"print file {name}: written by {'LAMMPS' if name in pa else 'lmp-rs'} only")
                continue
            if m == "stat":
                continue
            compare.compare_text(name, pa[name], pb[name], m, case["atol"], case["rtol"] or 1e-12, rep)
        if m == "stat":
            if not case["obs"]:
                rep.fail("stat mode but no obs.NAME=... observables in the case header")
            compare.compare_observables(case, (sides["lammps"][0], la, fa), (sides["lmp-rs"][0], lb, fb), rep)
        info["dumps"] = sorted(ga)
        info["max_abs"], info["max_rel"] = rep.max_error()
        code = 0 if rep.ok else 1
        if not quiet or code:
            out(f"[validate] {input_file.name}: mode={m} dumps={sorted(ga)} thermo_blocks={len(la['thermo'])} "
                f"prints={sorted(pa)}")
            for n in rep.notes:
                out("  " + n)
            t = rep.table()
            if t:
                out("  per-column errors (LAMMPS vs lmp-rs):\n" + t)
            for f in rep.failures[:rep.max_lines]:
                out("  " + f)
            if len(rep.failures) > rep.max_lines:
                out(f"  ... {len(rep.failures) - rep.max_lines} more disagreements")
        out(f"[validate] {input_file.name}: {'AGREE' if code == 0 else 'DISAGREE'} "
            f"(max abs err {info['max_abs']:.3e}, max rel err {info['max_rel']:.3e})")
        return code, rep, info
    finally:
        if tmp and not keep:
            shutil.rmtree(tmp, ignore_errors=True)


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    code, rep, info = validate(a.input, a.vars, a.steps, a.mode, a.keep, a.reference, a.timeout, a.quiet)
    info["exit"] = code
    info["failures"] = rep.failures[:50]
    if a.json:
        Path(a.json).write_text(json.dumps(info, indent=1, default=str))
    return code


if __name__ == "__main__":
    sys.exit(main())
