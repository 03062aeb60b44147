"""Fill the results sections of STUDY.md from the sweep outputs, and keep a copy of the tables and
figures in tools/study_results/.

    python tools/study_report.py [--sweeps scratch/sweeps] [--no-copy]

For each preset (reduced, rscan, excited) with a results_lammps.csv (and results_lmp-rs.csv
when lmp-rs has run it: `python tools/sweep.py PRESET --engine lmp-rs --jobs 2`), the text
between `<!-- BEGIN PRESET -->` and `<!-- END PRESET -->` in STUDY.md is replaced by a table:
LAMMPS and lmp-rs side by side, v_p and v_rms scaled by sqrt(gD(1-Rp/R)) with their block-average
errors, the model values, the difference in combined sigma, trapped fraction and the wall time of
each program. Missing lmp-rs runs stay marked *(pending)*. The combined figures of all presets are
written to tools/study_results/figures/ (tools/study_figures.py).
"""
import argparse
import csv
import math
import re
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_figures  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
PRESETS = ("reduced", "rscan", "excited", "dtcheck")


def read(path):
    if not Path(path).exists():
        return []
    return study_figures.load_rows([path])


def pm(v, e, nd=3):
    if v is None or not math.isfinite(v):
        return "—"
    return f"{v:.{nd}f} ± {e:.{nd}f}" if math.isfinite(e) else f"{v:.{nd}f}"


def nsig(a, b, q):
    if not a or not b:
        return "—"
    s = math.hypot(a[q + "_err_s2"], b[q + "_err_s2"])
    return f"{(b[q + '_s2'] - a[q + '_s2']) / s:+.1f}" if s > 0 else "—"


def table(preset, L, R):
    by = {}
    for r in L:
        by.setdefault(r["tag"], {})["lammps"] = r
    for r in R:
        by.setdefault(r["tag"], {})["lmp-rs"] = r
    excited = any(r["input"] == "in.excited" for r in L + R)
    head = ["run", "R", "e_n", "μ"] + (["v_exc m/s", "bed v_rms m/s"] if excited else []) + [
        "v_p** LAMMPS", "v_p** lmp-rs", "Δ/σ", "staircase",
        "v_rms** LAMMPS", "v_rms** lmp-rs", "Δ/σ", "Drude",
        "trapped (L)", "α/D (L)", "wall LAMMPS s", "wall lmp-rs s"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    tl = tr = 0.0
    for tag, d in by.items():
        a, b = d.get("lammps"), d.get("lmp-rs")
        r0 = a or b
        cells = [tag, f"{r0['R']:g}", f"{r0['en']:g}", f"{r0['mu']:g}"]
        if excited:
            cells += [f"{r0['vexc']:g}", f"{a['vrms_bed']:.3f}" if a and math.isfinite(a["vrms_bed"]) else "—"]
        cells += [pm(a["vp_s2"], a["vp_err_s2"]) if a else "—", pm(b["vp_s2"], b["vp_err_s2"]) if b else "*(pending)*",
                  nsig(a, b, "vp"), f"{r0['staircase_vp_s2']:.3f}",
                  pm(a["vrms_s2"], a["vrms_err_s2"]) if a else "—",
                  pm(b["vrms_s2"], b["vrms_err_s2"]) if b else "*(pending)*", nsig(a, b, "vrms"),
                  f"{r0['drude_vrms_s2']:.3f}",
                  f"{int(a['n_trapped'])}/{int(a['nfine'])}" if a else "—",
                  (f"{a['alpha_D']:.0f} ± {a['alpha_err'] / 0.004:.0f}" if a and math.isfinite(a["alpha_D"]) else "∞") if a else "—",
                  f"{a['wall_s']:.1f}" if a else "—", f"{b['wall_s']:.1f}" if b else "*(pending)*"]
        tl += a["wall_s"] if a else 0
        tr += b["wall_s"] if b else 0
        out.append("| " + " | ".join(cells) + " |")
    tot = f"\nTotal wall time (sum over runs, one core each): LAMMPS {tl:.0f} s, lmp-rs " + \
        (f"{tr:.0f} s (speed-up {tl / tr:.2f})." if tr else "*(pending)*.")
    return "\n".join(out) + "\n" + tot + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sweeps", default=str(REPO / "scratch" / "sweeps"))
    ap.add_argument("--study", default=str(REPO / "STUDY.md"))
    ap.add_argument("--no-copy", action="store_true")
    a = ap.parse_args(argv)
    sw = Path(a.sweeps)
    text = Path(a.study).read_text()
    dest = REPO / "tools" / "study_results"
    csvs = []
    for p in PRESETS:
        L = read(sw / p / "results_lammps.csv")
        R = read(sw / p / "results_lmp-rs.csv")
        if not L and not R:
            continue
        for eng in ("lammps", "lmp-rs"):
            f = sw / p / f"results_{eng}.csv"
            if f.exists():
                if p != "dtcheck":                 # the time-step check stays out of the figures
                    csvs.append(f)
                if not a.no_copy:
                    dest.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(f, dest / f"{p}_{eng}.csv")
        block = table(p, L, R)
        pat = re.compile(rf"(<!-- BEGIN {p} -->\n).*?(<!-- END {p} -->)", re.S)
        if pat.search(text):
            text = pat.sub(lambda m: m.group(1) + block + m.group(2), text)
            print(f"STUDY.md: {p} table updated ({len(L)} LAMMPS, {len(R)} lmp-rs runs)")
    Path(a.study).write_text(text)
    if csvs and not a.no_copy:
        rows = study_figures.load_rows(csvs)
        bed = REPO / "inputs" / "data" / "bed_small.data"
        # the throat PDF of the shipped 5D bed and of the shipped paper-scale 20D bed
        big = REPO / "inputs" / "data" / "bed_20D.data"
        figs = study_figures.sweep_figures(rows, dest / "figures", bed=bed,
                                           more_beds=[big] if big.exists() else [])
        print("figures:", ", ".join(str(f.relative_to(REPO)) for f in figs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
