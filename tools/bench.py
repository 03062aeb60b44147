#!/usr/bin/env python3
"""Time LAMMPS and lmp-rs on the same input, alternating the two programs.

usage: bench.py INPUT [-var NAME VALUE ...] [--steps N] [--repeat N] [--group-type T]
                [--group NAME] [--threads N[,M...]] [--record] [--bench-file FILE]
       bench.py --preset paper [-var R 50 -var mu 0 ...] [--threads 1,2] [--record]

--preset paper: inputs/bench/in.paper (the 20D bed of 9,167 frozen spheres, 10^4 fines at rest
in its pores, the study's contact model, dt 0.2 us), 15,000 steps, particles = group fine.
Besides the whole-process wall time, the run loop of each program is compared: the sum of its
`Loop time` lines, and that time per particle-step of the subset (ns per fine-step); with
several --threads values lmp-rs runs once per value (the loop scaling against one thread).

Wall time is that of the whole process (start-up, setup and output included). LAMMPS runs
with OMP_NUM_THREADS=1 (the `lmp` executable of the PyPI package when present, else the Python
module in a subprocess: the runner is printed); lmp-rs with RAYON_NUM_THREADS=--threads (default 1).
Throughput: atom-steps/s = sum over runs of (steps x atoms) from the `Loop time ... for N steps
with M atoms` lines of the LAMMPS log, divided by the median wall time. Particle-steps/s of a
named subset: --group-type T counts atoms of type T in the first frame of the first dump;
--group NAME takes the last `K atoms in group NAME` line of the log; multiplied by the total steps.
--record appends a markdown row to BENCHMARKS.md (created with a header if missing).
"""
import argparse
import datetime
import os
import platform
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import lmp_harness as H  # noqa: E402
import lmpio  # noqa: E402


def machine():
    model = platform.processor() or "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return model, os.cpu_count()


def subset_count(folder, files, log_text, gtype, gname):
    if gname:
        import re
        hits = re.findall(rf"^(\d+) atoms in group {re.escape(gname)}\s*$", log_text, re.M)
        return int(hits[-1]) if hits else None
    if gtype is not None:
        for f in files:
            p = Path(folder) / f
            if lmpio.is_dump_file(p):
                fr = lmpio.read_dump(p)
                if fr and "type" in fr[0].cols:
                    j = fr[0].cols.index("type")
                    return sum(1 for r in fr[0].rows if int(r[j]) == gtype)
    return None


def insert_row(text, row):
    """Append `row` to the first markdown table of `text` (the benchmark table), not to the
    end of the file where later sections (notes, other tables) live."""
    lines = text.splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith("|")), None)
    if start is None:
        return text.rstrip("\n") + "\n\n" + row + "\n"
    end = start
    while end < len(lines) and lines[end].startswith("|"):
        end += 1
    lines.insert(end, row)
    return "\n".join(lines) + "\n"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    variables, rest, i = [], [], 0
    while i < len(argv):
        if argv[i] in ("-var", "-v"):
            variables.append((argv[i + 1], argv[i + 2]))
            i += 3
        else:
            rest.append(argv[i])
            i += 1
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input", nargs="?")
    ap.add_argument("--preset", choices=["paper"], help="a named benchmark (see above)")
    ap.add_argument("--steps", type=int)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--group-type", type=int)
    ap.add_argument("--group")
    ap.add_argument("--threads", default="1", help="RAYON_NUM_THREADS for lmp-rs (a comma list runs each)")
    ap.add_argument("--record", action="store_true")
    ap.add_argument("--bench-file", default=str(H.REPO / "BENCHMARKS.md"))
    ap.add_argument("--timeout", type=float, default=3600)
    a = ap.parse_args(rest)
    if a.preset == "paper":
        a.input = a.input or str(H.REPO / "inputs" / "bench" / "in.paper")
        if a.steps is None and not any(n == "steps" for n, _ in variables):
            a.steps = 15000
        if a.group_type is None and a.group is None:
            a.group = "fine"
        if not any(n == "bed" for n, _ in variables):
            variables.append(("bed", str(H.REPO / "inputs" / "data" / "bed_20D.data")))
        if a.repeat == 3 and "--repeat" not in rest:
            a.repeat = 1
    if not a.input:
        ap.error("an INPUT or --preset is needed")
    thread_list = [int(t) for t in str(a.threads).split(",") if t.strip()]
    a.threads = thread_list[0]
    if a.steps is not None:
        variables.append(("steps", str(a.steps)))
    inp = Path(a.input).resolve()
    # the study inputs: data under -var home (this repository), no end-of-run analysis in the timing
    import validate
    variables += validate.located_vars(inp, variables)
    have_rs = H.find_lmp_rs() is not None
    progs = ["lammps"] + ([f"lmp-rs@{t}" for t in thread_list] if have_rs else [])
    loops = {p: [] for p in progs}
    if not have_rs:
        print("bench: lmp-rs binary not found (LMP_RS or target/release/lmp-rs): timing LAMMPS only")
    times = {p: [] for p in progs}
    info = {}
    tmp = Path(tempfile.mkdtemp(prefix="bench-"))
    try:
        for k in range(a.repeat):
            for p in progs:
                d = tmp / f"{p}-{k}".replace("@", "-t")
                staged, before = H.stage(inp, d)
                prog, _, nt = p.partition("@")
                env = {"OMP_NUM_THREADS": "1"} if p == "lammps" else {"RAYON_NUM_THREADS": nt}
                r = H.run_program(prog, staged, d, variables, timeout=a.timeout, extra_env=env)
                if not r.ok:
                    print(f"bench: {p} failed (rc={r.rc})\n{r.error_tail()}")
                    return 2
                times[p].append(r.wall)
                ltext = (d / H.LOG).read_text(errors="replace") if (d / H.LOG).exists() else ""
                loops[p].append(sum(sec for sec, _, _, _ in lmpio.parse_log_text(ltext)["loops"]))
                print(f"  run {k + 1}/{a.repeat} {p:10s} {r.wall:9.3f} s (loop {loops[p][-1]:.3f} s)", flush=True)
                if p == "lammps" and k == 0:
                    text = (d / H.LOG).read_text(errors="replace")
                    log = lmpio.parse_log_text(text)
                    info["atom_steps"] = sum(st * n for _, _, st, n in log["loops"])
                    info["steps"] = sum(st for _, _, st, _ in log["loops"])
                    info["subset"] = subset_count(d, H.outputs(d, before), text, a.group_type, a.group)
                shutil.rmtree(d, ignore_errors=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    model, ncpu = machine()
    med = {p: statistics.median(t) for p, t in times.items()}
    runner = H.lammps_command()[1]
    print(f"input: {inp.name}  vars: {variables}  repeat: {a.repeat}")
    print(f"machine: {model}, {ncpu} cores; LAMMPS via {runner}, OMP_NUM_THREADS=1; "
          f"lmp-rs RAYON_NUM_THREADS={a.threads}")
    label = f"type {a.group_type}" if a.group_type is not None else (f"group {a.group}" if a.group else None)
    rows = {}
    rs1 = progs[1] if have_rs else None
    for p in progs:
        aps = info["atom_steps"] / med[p] if med[p] > 0 else float("nan")
        sub = info["subset"] * info["steps"] / med[p] if info.get("subset") is not None else None
        rows[p] = (med[p], aps, sub)
        print(f"{p:7s} median wall {med[p]:9.3f} s   {aps:12.4g} atom-steps/s"
              + (f"   {sub:12.4g} particle-steps/s ({label}, {info['subset']} particles)" if sub is not None else ""))
    ratio = med["lammps"] / med[rs1] if have_rs else None
    if ratio:
        print(f"speed-up lmp-rs vs LAMMPS (LAMMPS time / lmp-rs time, whole process): {ratio:.3f}x")
    lmed = {p: statistics.median(v) for p, v in loops.items() if v}
    nsub = info.get("subset")
    for p in progs:
        if p in lmed and nsub:
            ns = lmed[p] / (nsub * info["steps"]) * 1e9
            print(f"{p:10s} loop {lmed[p]:9.3f} s   {ns:8.2f} ns per particle-step ({label})")
    if have_rs and lmed.get(rs1):
        print(f"loop speed-up lmp-rs vs LAMMPS: {lmed['lammps'] / lmed[rs1]:.2f}x (threads {thread_list[0]})")
        for p in progs[2:]:
            print(f"loop scaling {p} vs {rs1}: {lmed[rs1] / lmed[p]:.2f}x")
    if a.record:
        bf = Path(a.bench_file)
        if not bf.exists():
            bf.write_text("# Benchmarks\n\nGenerated by `tools/bench.py --record`. Wall time = median of whole-process "
                          "runs; throughput from the LAMMPS log's Loop lines.\n\n"
                          "| date | input | vars | repeat | machine | LAMMPS runner | lmp-rs threads | LAMMPS s | lmp-rs s "
                          "| speed-up | LAMMPS atom-steps/s | lmp-rs atom-steps/s | subset | lmp-rs particle-steps/s |\n"
                          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        rs = rows.get(rs1) if have_rs else None
        shown = " ".join(f"{n}={str(v).replace(str(H.REPO) + '/', '')}" for n, v in variables) or "-"
        row = (f"| {datetime.date.today()} | {inp.name} | {shown} | "
               f"{a.repeat} | {model} ({ncpu} cores) | {runner.split(' /')[0]} | {a.threads} | {rows['lammps'][0]:.3f} | "
               f"{rs[0]:.3f} | {ratio:.3f} | " if rs else
               f"| {datetime.date.today()} | {inp.name} | {shown} | "
               f"{a.repeat} | {model} ({ncpu} cores) | {runner.split(' /')[0]} | - | {rows['lammps'][0]:.3f} | - | - | ")
        row += f"{rows['lammps'][1]:.4g} | {rs[1]:.4g} | " if rs else f"{rows['lammps'][1]:.4g} | - | "
        row += f"{label or '-'} ({info.get('subset')}) | {rs[2]:.4g} |" if rs and rs[2] is not None else f"{label or '-'} | - |"
        bf.write_text(insert_row(bf.read_text(), row))
        if have_rs and nsub and lmed.get(rs1):
            ns = {p: lmed[p] / (nsub * info["steps"]) * 1e9 for p in progs}
            scal = " ".join(f"{p.split('@')[1]}t:{lmed[rs1] / lmed[p]:.2f}x" for p in progs[1:])
            row2 = (f"| {datetime.date.today()} | {inp.name} | {shown} | "
                    f"{model} ({ncpu} cores) | {nsub} | {info['steps']} | {lmed['lammps']:.3f} | {ns['lammps']:.1f} | "
                    f"{lmed[rs1]:.3f} | {ns[rs1]:.2f} | {lmed['lammps'] / lmed[rs1]:.1f} | {scal} | "
                    f"{med['lammps']:.2f} / {med[rs1]:.2f} = {ratio:.2f}x |")
            text = bf.read_text()
            head = "## Loop time per particle-step"
            if head not in text:
                text = (text.rstrip("\n") + f"\n\n{head}\n\nGenerated by `tools/bench.py --record` (loop = sum of each program's "
                        "`Loop time` lines; ns per particle-step of the subset; lmp-rs at 1 thread unless the scaling "
                        "column says otherwise; LAMMPS one core).\n\n"
                        "| date | input | vars | machine | particles | steps | LAMMPS loop s | LAMMPS ns | lmp-rs loop s | "
                        "lmp-rs ns | loop speed-up | lmp-rs thread scaling | whole process s (LAMMPS / lmp-rs) |\n"
                        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
            lines = text.splitlines()
            k = lines.index(head)
            j = next(i for i in range(k, len(lines)) if lines[i].startswith("|---"))
            while j + 1 < len(lines) and lines[j + 1].startswith("|"):
                j += 1
            lines.insert(j + 1, row2)
            bf.write_text("\n".join(lines) + "\n")
        print(f"recorded in {bf}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
