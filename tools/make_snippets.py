#!/usr/bin/env python3
"""Regenerate reference/snippets/NAME.out from inputs/snippets/NAME.txt with the real LAMMPS.

A snippet file holds many tiny scripts, each introduced by a line `### case-name`. Every case
runs in its own scratch folder (`lmp -in case.in -log none -nocite -echo none`); what is kept
is what tests/snippets.rs compares with lmp-rs: the lines starting `XX ` (results a case
prints), `Last input line:` and `ERROR` (with the source location removed).

    python tools/make_snippets.py [NAME ...]     # default: every inputs/snippets/*.txt
"""
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lmp_harness  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
LOC = re.compile(r" \([^ ()]+:\d+\)$")


def cases(text):
    out, name, body = [], None, []
    for line in text.splitlines():
        if line.startswith("### "):
            if name is not None:
                out.append((name, "\n".join(body) + "\n"))
            name, body = line[4:].strip(), []
        elif name is not None:
            body.append(line)
    if name is not None:
        out.append((name, "\n".join(body) + "\n"))
    return out


def kept(screen):
    lines = []
    for l in screen.splitlines():
        if l.startswith("XX ") or l.startswith("Last input line:"):
            lines.append(l.rstrip())
        elif l.startswith("ERROR"):
            lines.append(LOC.sub("", l.rstrip()))
    return lines


def main(argv):
    names = argv or sorted(p.stem for p in (ROOT / "inputs/snippets").glob("*.txt"))
    for name in names:
        src = (ROOT / "inputs/snippets" / f"{name}.txt").read_text()
        out = []
        for case, body in cases(src):
            with tempfile.TemporaryDirectory() as d:
                Path(d, "case.in").write_text(body)
                r = lmp_harness.run_program("lammps", Path(d, "case.in"), d, extra_args=["-echo", "none"])
                out.append(f"### {case}")
                out.extend(kept(r.screen))
        dest = ROOT / "reference/snippets" / f"{name}.out"
        dest.write_text("\n".join(out) + "\n")
        print(f"wrote {dest.relative_to(ROOT)} ({len(cases(src))} cases)")


if __name__ == "__main__":
    main(sys.argv[1:])
