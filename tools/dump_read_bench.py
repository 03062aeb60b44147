#!/usr/bin/env python3
"""Throughput of reading a large text dump: `lmp-rs dump summary` (the streaming reader of
src/dump) against MDAnalysis and ase reading the same file (issue 6).

usage: dump_read_bench.py [--mb 1024] [--atoms 100000] [--keep FILE] [--record]

Writes a custom dump of about --mb megabytes (id type x y z vx vy vz, %g numbers, as LAMMPS
writes them), then times each reader over every frame and reports wall time, MB/s and the
peak resident memory (/usr/bin/time -f %M). --record appends the rows to BENCHMARKS.md.
"""
import argparse
import datetime
import os
import random
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def write_dump(path, mb, natoms):
    rnd = random.Random(1)
    rows = []
    for i in range(natoms):
        rows.append("%d %d %g %g %g %g %g %g" % (i + 1, 1 + i % 2, rnd.random() * 0.02, rnd.random() * 0.02,
                                                rnd.random() * 0.02, rnd.gauss(0, 0.1), rnd.gauss(0, 0.1),
                                                rnd.gauss(0, 0.1)))
    body = "\n".join(rows) + "\n"
    head = ("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX BOUNDS pp pp pp\n"
            "0.0000000000000000e+00 2.0000000000000000e-02\n0.0000000000000000e+00 2.0000000000000000e-02\n"
            "0.0000000000000000e+00 2.0000000000000000e-02\nITEM: ATOMS id type x y z vx vy vz\n") % natoms
    frame_bytes = len(head) + len(body)
    nframes = max(1, int(mb * 2**20 / frame_bytes))
    with open(path, "w") as fh:
        for k in range(nframes):
            fh.write(head.format(k * 1000))
            fh.write(body)
    return nframes


READERS = {
    "lmp-rs dump summary": lambda f: [str(REPO / "target" / "release" / "lmp-rs"), "dump", "summary", f],
    "MDAnalysis": lambda f: [sys.executable, "-c",
                             "import MDAnalysis as mda, sys\n"
                             "u = mda.Universe(sys.argv[1], format='LAMMPSDUMP', topology_format='LAMMPSDUMP')\n"
                             "n = 0\n"
                             "for ts in u.trajectory: n += 1\n"
                             "print(n, 'frames')", f],
    "ase iread": lambda f: [sys.executable, "-c",
                            "import ase.io, sys\n"
                            "n = 0\n"
                            "for a in ase.io.iread(sys.argv[1], format='lammps-dump-text'): n += 1\n"
                            "print(n, 'frames')", f],
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mb", type=float, default=1024)
    ap.add_argument("--atoms", type=int, default=100000)
    ap.add_argument("--keep")
    ap.add_argument("--record", action="store_true")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as td:
        f = a.keep or os.path.join(td, "big.dump")
        nframes = write_dump(f, a.mb, a.atoms)
        size = os.path.getsize(f) / 2**20
        print(f"dump: {f}, {size:.0f} MB, {nframes} frames of {a.atoms} atoms")
        rows = []
        for name, cmd in READERS.items():
            p = subprocess.run(["/usr/bin/time", "-f", "%e %M"] + cmd(f), stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
            if p.returncode != 0:
                print(f"{name}: failed: {p.stderr.strip().splitlines()[-3:]}")
                continue
            wall, rss = p.stderr.strip().splitlines()[-1].split()
            wall, rss_mb = float(wall), int(rss) / 1024
            rows.append((name, wall, size / wall, rss_mb))
            print(f"{name:22s} {wall:8.2f} s  {size / wall:8.1f} MB/s  peak RSS {rss_mb:8.0f} MB")
    if a.record:
        bf = REPO / "BENCHMARKS.md"
        text = bf.read_text() if bf.exists() else "# Benchmarks\n"
        text += (f"\n## Reading a {size:.0f} MB text dump ({nframes} frames x {a.atoms} atoms), "
                 f"{datetime.date.today()}, `tools/dump_read_bench.py`\n\n"
                 "| reader | wall s | MB/s | peak RSS MB |\n|---|---|---|---|\n")
        for name, wall, rate, rss in rows:
            text += f"| {name} | {wall:.2f} | {rate:.1f} | {rss:.0f} |\n"
        bf.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
