#!/usr/bin/env python3
"""Compare the reader matrix printed by tools/ecosystem_check.sh (lmp-rs's files) with the
expected results of the same readers on LAMMPS's own samples
(shared/golden/ecosystem/expected.json). Exit 1 when a reader that passes on LAMMPS's file
fails on lmp-rs's (a regression); readers not installed are listed as not checked.

usage: ecosystem_compare.py MATRIX_LOG
"""
import json
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lmp_harness as H  # noqa: E402


def main():
    log = Path(sys.argv[1]).read_text()
    expected = json.loads((Path(H.shared_dir()) / "golden" / "ecosystem" / "expected.json").read_text())
    ours = {}
    for line in log.splitlines():
        m = re.match(r"^(\S+)\s+(\S+)\s+(pass|fail|skip)\b", line)
        if m:
            ours[(m.group(1), m.group(2))] = m.group(3)
    regress, same, skipped = [], 0, []
    for (f, r), st in sorted(ours.items()):
        want = expected.get(f, {}).get(r, {})
        want = want.get("status") if isinstance(want, dict) else want
        if st == "skip":
            skipped.append(f"{f} {r}")
        elif want == "pass" and st != "pass":
            regress.append(f"{f} {r}: LAMMPS's file passes, lmp-rs's {st}s")
        else:
            same += 1
    print(f"ecosystem: {same} reader results as on LAMMPS's own files, {len(regress)} regressions, "
          f"{len(skipped)} not checked (reader not installed)")
    for x in regress:
        print("  REGRESSION " + x)
    return 1 if regress else 0


if __name__ == "__main__":
    sys.exit(main())
