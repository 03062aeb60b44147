"""Regenerate a bed data file with inputs/in.bed through the real LAMMPS (or lmp-rs).

    python tools/make_bed.py                       # the shipped bed: inputs/data/bed_small.data
    python tools/make_bed.py --LD 10 --out scratch/bed_10D.data [--engine lmp-rs] [-var NAME VALUE ...]

The shipped bed is `in.bed` with its defaults (LD = 5: 143 spheres of 4 mm in a 20 mm periodic
box, phi = 0.599), made by LAMMPS 22 Jul 2025; the same command regenerates it bit for bit on
one core (create_atoms random is seeded and LAMMPS runs serially). Prints the bed's statistics
(N, phi, pore-throat peak) afterwards.
"""
import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lmp_harness as H  # noqa: E402

REPO = H.REPO


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--LD", type=float, default=None, help="box edge in bed diameters (in.bed default 5)")
    ap.add_argument("--out", default=str(REPO / "inputs" / "data" / "bed_small.data"))
    ap.add_argument("--engine", default="lammps", choices=["lammps", "lmp-rs"])
    ap.add_argument("-var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    ap.add_argument("--keep", default=None, help="keep the run folder here")
    a = ap.parse_args(argv)
    variables = {k: v for k, v in a.var}
    if a.LD is not None:
        variables["LD"] = f"{a.LD:g}"
    variables["out"] = "bed.data"
    work = Path(a.keep) if a.keep else Path(tempfile.mkdtemp(prefix="make_bed_"))
    work.mkdir(parents=True, exist_ok=True)
    r = H.run_program(a.engine, REPO / "inputs" / "in.bed", work, variables, timeout=24 * 3600)
    if not r.ok:
        print(r.error_tail(), file=sys.stderr)
        return 1
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(work / "bed.data", out)
    for line in (work / "log.lammps").read_text().splitlines():
        if line.startswith("BED:"):
            print(line)
    import porethroat
    t = porethroat.bed_throats(out)
    print(json.dumps({k: v for k, v in t.items() if k not in ("dt_over_D", "pdf_x", "pdf")}, indent=1))
    print(f"wrote {out} ({out.stat().st_size} bytes) in {r.wall:.1f} s with {a.engine}")
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
