#!/usr/bin/env python3
"""Run one LAMMPS input through the `lammps` Python module, like the `lmp` executable would.

    python tools/run_lammps.py -in INPUT [-log FILE] [-screen FILE|none] [-var NAME VALUE ...] [-nocite] [-echo X]
    python tools/run_lammps.py INPUT DIR [-var NAME VALUE ...]     (chdir to DIR first; log DIR/log.lammps)

Exit status: 0 on success, 1 on a LAMMPS error (the error text is printed as LAMMPS prints it).
Used by tools/lmp_harness.py when no `lmp` executable is available. One script per process.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main(argv):
    if argv and not argv[0].startswith("-"):
        # positional form: INPUT DIR [args]
        if len(argv) < 2:
            print(__doc__)
            return 2
        inp, d = os.path.abspath(argv[0]), argv[1]
        os.makedirs(d, exist_ok=True)
        os.chdir(d)
        argv = ["-in", inp, "-log", "log.lammps"] + argv[2:]
    inp = None
    args = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("-in", "-i"):
            inp = argv[i + 1]
            i += 2
            continue
        args.append(a)
        i += 1
    if inp is None:
        print("run_lammps.py: -in INPUT required", file=sys.stderr)
        return 2
    from lmp_harness import import_lammps
    lammps = import_lammps()
    lmp = lammps.lammps(cmdargs=args)
    rc = 0
    try:
        lmp.file(inp)
    except Exception as e:  # LAMMPS exceptions are enabled in the wheel
        msg = str(e)
        if not msg.startswith("ERROR"):
            msg = "ERROR: " + msg
        print(msg, flush=True)
        rc = 1
    try:
        lmp.close()
    except Exception:
        pass
    sys.stdout.flush()
    os._exit(rc)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
