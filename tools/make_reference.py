#!/usr/bin/env python3
"""Regenerate reference/<case>/ from the real LAMMPS, or check that the committed references
are reproduced.

usage: make_reference.py [CASE ...] [--check] [--cases-dir DIR] [--ref-dir DIR] [--timeout S]

  CASE      a case name (stem of inputs/validation/CASE.in) or a path; default: every case
  --check   regenerate into a temp dir and verify: same file set, dumps and print files
            byte-identical (.gz compared decompressed), log.lammps identical after removing
            timing lines. Exit 1 on any difference. Writes nothing into reference/.

reference/<case>/ holds every file the run wrote (dumps, print files, log.lammps) and meta.json:
LAMMPS version (log banner), lammps package version, command line, -var overrides, sha256 of
the input and of every output file. Only this tool writes reference/.
"""
import argparse
import gzip
import hashlib
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import lmp_harness as H  # noqa: E402
import lmpio  # noqa: E402

CASES = H.REPO / "inputs" / "validation"
REF = H.REPO / "reference"


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def case_inputs(names, cases_dir):
    if not names:
        return sorted(Path(cases_dir).glob("*.in"))
    out = []
    for n in names:
        p = Path(n)
        if not p.suffix:
            p = Path(cases_dir) / (n + ".in")
        if not p.exists():
            raise SystemExit(f"make_reference: no case {n} ({p})")
        out.append(p)
    return out


def generate(inp, dest, timeout):
    """Run LAMMPS on inp, write outputs + meta.json into dest. Returns (ok, message)."""
    case = lmpio.parse_case(inp)
    work = Path(tempfile.mkdtemp(prefix="mkref-"))
    try:
        staged, before = H.stage(inp, work / "run")
        r = H.run_lammps(staged, work / "run", case["vars"], timeout=timeout)
        if not r.ok:
            return False, f"LAMMPS failed (rc={r.rc}):\n{r.error_tail()}"
        files = H.outputs(work / "run", before)
        if dest.exists():
            shutil.rmtree(dest)
        dest.mkdir(parents=True)
        for f in files:
            (dest / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(work / "run" / f, dest / f)
        log = lmpio.read_log(dest / H.LOG) if (dest / H.LOG).exists() else {}
        argv = [Path(r.argv[0]).name] + r.argv[1:] if r.argv else []
        meta = {
            "case": inp.stem,
            "input": str(Path(inp).resolve().relative_to(H.REPO)) if H.REPO in Path(inp).resolve().parents else str(inp),
            "input_sha256": sha256(inp),
            "lammps_version": log.get("version"),
            "lammps_banner": log.get("banner"),
            "lammps_package": H.lammps_package_version(),
            "runner": H.lammps_command()[1].split(" /")[0],
            "command_line": " ".join(argv),
            "vars": case["vars"],
            "mode": case["mode"],
            "wall_s": round(r.wall, 3),
            "outputs": {f: sha256(dest / f) for f in files},
        }
        (dest / "meta.json").write_text(json.dumps(meta, indent=1, sort_keys=True) + "\n")
        return True, f"{len(files)} files, {sum((dest / f).stat().st_size for f in files)} bytes, {r.wall:.2f} s"
    finally:
        shutil.rmtree(work, ignore_errors=True)


def content(path):
    p = Path(path)
    if p.name.endswith(".gz"):
        with gzip.open(p, "rb") as fh:
            return fh.read()
    return p.read_bytes()


def check_one(inp, ref_dir, timeout):
    ref = Path(ref_dir) / inp.stem
    if not ref.is_dir():
        return False, f"no reference folder {ref}"
    meta = json.loads((ref / "meta.json").read_text())
    probs = []
    if meta.get("input_sha256") != sha256(inp):
        probs.append("input changed since the reference was made (rerun make_reference.py " + inp.stem + ")")
    tmp = Path(tempfile.mkdtemp(prefix="refcheck-"))
    try:
        ok, msg = generate(inp, tmp / inp.stem, timeout)
        if not ok:
            return False, msg
        new = tmp / inp.stem
        a = sorted(p.name for p in ref.iterdir() if p.name != "meta.json")
        b = sorted(p.name for p in new.iterdir() if p.name != "meta.json")
        if a != b:
            probs.append(f"file sets differ: committed {a} regenerated {b}")
        for f in sorted(set(a) & set(b)):
            if f == H.LOG:
                ta = lmpio.normalize_log((ref / f).read_text(errors="replace"))
                tb = lmpio.normalize_log((new / f).read_text(errors="replace"))
                if ta != tb:
                    la, lb = ta.splitlines(), tb.splitlines()
                    first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
                    probs.append(f"{f} differs (timing lines ignored) at line {first + 1}: "
                                 f"{la[first] if first < len(la) else '<eof>'!r} vs {lb[first] if first < len(lb) else '<eof>'!r}")
            elif content(ref / f) != content(new / f):
                probs.append(f"{f} not byte-identical")
        return not probs, "; ".join(probs) or "reproduced"
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases", nargs="*")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--cases-dir", default=str(CASES))
    ap.add_argument("--ref-dir", default=str(REF))
    ap.add_argument("--timeout", type=float, default=300)
    a = ap.parse_args(argv)
    inputs = case_inputs(a.cases, a.cases_dir)
    bad = 0
    for inp in inputs:
        if a.check:
            ok, msg = check_one(inp, a.ref_dir, a.timeout)
        else:
            ok, msg = generate(inp, Path(a.ref_dir) / inp.stem, a.timeout)
        bad += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {inp.stem:28s} {msg}", flush=True)
    print(f"make_reference{' --check' if a.check else ''}: {len(inputs) - bad} ok, {bad} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
