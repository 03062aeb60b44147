#!/usr/bin/env python3
"""Write VALIDATION.md: every case of inputs/validation/, its mode and its measured maximum
error against LAMMPS.

usage: validation_table.py [--live] [-o VALIDATION.md]
       validation_table.py --readme                  # the case table of tools/README.md
       validation_table.py --check [VALIDATION.md]   # the files list every case, counts true

The header states how many cases agree and how many of them inputs/validation/PASSING requires
(the cases tools/test_all.sh fails on); the table marks those. `--check` (run by the tests)
verifies, without running anything, that the file's case list and counts match the files.

By default lmp-rs is compared with the committed LAMMPS outputs in reference/<case>/ (what
`cargo test` replays); --live runs the real LAMMPS as well (tools/validate.py without
--reference). The numbers are the largest absolute and relative differences over every dumped
column and thermo value; exact cases agree only when both are 0.
"""
import argparse
import datetime
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tools"))
import lmpio  # noqa: E402


def passing(repo=REPO):
    """The case names listed in inputs/validation/PASSING."""
    f = repo / "inputs" / "validation" / "PASSING"
    return [w for w in (l.split("#")[0].strip() for l in f.read_text().splitlines()) if w]


def case_description(inp):
    """The comment paragraph of a case header (after its `# validate:` lines), as one line."""
    words = []
    for line in Path(inp).read_text().splitlines():
        if line.startswith("# validate:"):
            continue
        if not line.startswith("#"):
            break
        words.append(line[1:].strip())
    return " ".join(w for w in words if w).replace("|", "\\|")


def cases_table(repo=REPO):
    """The markdown table of every case for tools/README.md (from the case headers and the
    LAMMPS wall time in reference/<case>/meta.json)."""
    rows = ["| case | exercises | mode | LAMMPS s |", "|---|---|---|---|"]
    for inp in sorted((repo / "inputs" / "validation").glob("*.in")):
        meta = repo / "reference" / inp.stem / "meta.json"
        wall = json.loads(meta.read_text()).get("wall_s") if meta.exists() else None
        mode = lmpio.parse_case(inp)["mode"]
        rows.append(f"| `{inp.stem}` | {case_description(inp)} | {mode} | "
                    + ("—" if wall is None else f"{wall:.2f}") + " |")
    return "\n".join(rows) + "\n"


README_BEGIN = "<!-- BEGIN validation cases (tools/validation_table.py --readme) -->\n"
README_END = "<!-- END validation cases -->"


def readme_with_table(text, repo=REPO):
    a, b = text.index(README_BEGIN) + len(README_BEGIN), text.index(README_END)
    return text[:a] + cases_table(repo) + text[b:]


def check(path, repo=REPO):
    """Problems of VALIDATION.md against the case files (empty list: it is true)."""
    cases = sorted(p.stem for p in (repo / "inputs" / "validation").glob("*.in"))
    text = Path(path).read_text()
    listed = re.findall(r"^\| ([A-Za-z0-9_]+) \| (?:exact|tol|stat) \|", text, re.M)
    out = []
    if sorted(listed) != cases:
        miss = sorted(set(cases) - set(listed))
        extra = sorted(set(listed) - set(cases))
        out.append(f"{path}: table differs from inputs/validation/*.in (missing {miss}, extra {extra})")
    m = re.search(r"(\d+) of (\d+) cases agree", text)
    if not m or int(m.group(2)) != len(cases):
        out.append(f"{path}: header must say 'N of {len(cases)} cases agree'")
    req = passing(repo)
    m2 = re.search(r"PASSING`? requires (\d+)", text)
    if not m2 or int(m2.group(1)) != len(req):
        out.append(f"{path}: header must say 'PASSING requires {len(req)}'")
    bad = sorted(set(req) - set(cases))
    if bad:
        out.append(f"PASSING names cases that do not exist: {bad}")
    rd = repo / "tools" / "README.md"
    text = rd.read_text()
    if README_BEGIN not in text or readme_with_table(text, repo) != text:
        out.append(f"{rd}: the validation-case table is stale: run python tools/validation_table.py --readme")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--live", action="store_true")
    ap.add_argument("-o", "--output", default=str(REPO / "VALIDATION.md"))
    ap.add_argument("--check", nargs="?", const=str(REPO / "VALIDATION.md"), default=None)
    ap.add_argument("--readme", action="store_true", help="only rewrite the case table of tools/README.md")
    a = ap.parse_args()
    if a.readme:
        rd = REPO / "tools" / "README.md"
        rd.write_text(readme_with_table(rd.read_text()))
        print(f"wrote the case table of {rd}")
        return 0
    if a.check:
        probs = check(a.check)
        for p in probs:
            print(p)
        print("VALIDATION.md is up to date" if not probs else "run python tools/validation_table.py")
        return 1 if probs else 0
    rows = []
    req = set(passing())
    cases = sorted((REPO / "inputs" / "validation").glob("*.in"))
    for inp in cases:
        case = lmpio.parse_case(inp)
        with tempfile.TemporaryDirectory() as td:
            js = Path(td) / "v.json"
            cmd = [sys.executable, str(REPO / "tools" / "validate.py"), str(inp), "-q", "--json", str(js)]
            if not a.live:
                cmd += ["--reference", str(REPO / "reference" / inp.stem)]
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            info = json.loads(js.read_text()) if js.exists() else {}
        verdict = {0: "agree", 1: "DISAGREE", 2: "a side failed"}.get(p.returncode, f"rc={p.returncode}")
        rows.append((inp.stem, case["mode"], info.get("max_abs"), info.get("max_rel"), verdict))
        print(f"{inp.stem:32s} {case['mode']:6s} {verdict}", flush=True)
    n_ok = sum(1 for r in rows if r[4] == "agree")
    fmt = lambda x: "—" if x is None else f"{x:.3g}"  # noqa: E731
    lines = [
        "# Validation against LAMMPS 22 Jul 2025",
        "",
        f"Generated by `python tools/validation_table.py{' --live' if a.live else ''}` on {datetime.date.today()}: "
        f"{n_ok} of {len(rows)} cases agree; `inputs/validation/PASSING` requires {len(req)} of them "
        "(the cases `tools/test_all.sh` fails on; marked ● below). Exact cases compare every dumped value (the dumps are "
        "written with `%.17g`, except two cases whose outputs are print/ave files compared byte for "
        "byte) and every thermo value bit for bit; stat cases are judged on block-averaged "
        "observables within their combined error, and the error columns show the raw largest "
        "differences of their dumps and thermo values. Against " + ("the live LAMMPS." if a.live else "the committed `reference/` outputs of the real LAMMPS."),
        "",
        "| case | mode | max abs error | max rel error | verdict | required |",
        "|---|---|---|---|---|---|",
    ]
    for name, mode, ma, mr, v in rows:
        lines.append(f"| {name} | {mode} | {fmt(ma)} | {fmt(mr)} | {v} | {'●' if name in req else ''} |")
    # hand-written sections after the table (## headings) are kept
    tail = ""
    out = Path(a.output)
    if out.exists():
        old = out.read_text()
        k = old.find("\n## ")
        if k >= 0:
            tail = old[k:]
    out.write_text("\n".join(lines) + "\n" + tail)
    print(f"wrote {a.output}")
    return 0 if n_ok == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
