"""tools/study_figures.py: every figure as PDF + SVG + 300-dpi PNG, distinct colour+marker per
series, LAMMPS open / lmp-rs filled, legends outside the axes, plain log tick labels, the bed
snapshot from a run folder."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

TOOLS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(TOOLS))
sys.path.insert(0, str(TOOLS / "tests"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import study_figures as F  # noqa: E402


def _rows():
    rows = []
    for eng in ("lammps", "lmp-rs"):
        for R in (7, 10, 15, 20, 30, 40, 50, 60, 70, 80, 90, 100):
            for en in (0.3, 0.5, 0.7, 0.9):
                vp = 0.4 * math.sqrt((1 - en) / (1 + en)) * math.sqrt(1 - 4 / R) * math.sqrt(9.81 * 0.004)
                rows.append({"preset": "t", "engine": eng, "tag": f"R{R}_en{en}", "input": "in.percolate",
                             "R": float(R), "en": en, "mu": 0.3, "vp": vp, "vp_s1": vp / 0.198, "vp_err_s1": 0.01,
                             "vrms": 2 * vp, "vrms_s1": 2 * vp / 0.198, "vrms_err_s1": 0.01,
                             "alpha": 0.1 * (1 + en), "alpha_err": 0.01, "alpha_D": 25 * (1 + en)})
    return rows


def test_style_pairs_are_distinct():
    pairs = [F.style(i) for i in range(40)]
    assert len(set(pairs)) == 40                    # colour + marker never repeat for 40 series
    assert len({c for c, _ in pairs[:8]}) == 8 and len({m for _, m in pairs[:10]}) == 10


def test_sweep_figures_formats_and_style(tmp_path):
    made = F.sweep_figures(_rows(), tmp_path)
    names = sorted(p.name for p in made)
    assert names == ["alpha_vs_en.png", "collapse.png", "vp_vrms_vs_en.png", "vp_vs_vrms.png"]
    for p in made:
        for ext in (".pdf", ".svg"):
            assert p.with_suffix(ext).stat().st_size > 1000
        img = mpimg.imread(p)
        assert img.shape[1] >= 4.5 * 300 * 0.9      # 300 dpi on a >= 4.5-inch-wide figure
    # 12 R values x 2 engines: 12 distinct (colour, marker) pairs, LAMMPS open, lmp-rs filled
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ser = F._phys_series(F.static(_rows()), ("preset", "R", "mu"))
    seen = set()
    for i, (k, by) in enumerate(ser.items()):
        for eng, rs in by.items():
            c = F._errorbar_series(ax, [r["en"] for r in rs], [r["vp_s1"] for r in rs], None, i, eng, None)
            line = c.lines[0]
            seen.add((line.get_color(), line.get_marker()))
            assert (line.get_markerfacecolor() == "none") == (eng == "lammps")
    assert len(seen) == 12
    plt.close(fig)


def test_only_selected_figures(tmp_path):
    made = F.sweep_figures(_rows(), tmp_path, only=["collapse", "vp_vs_vrms"])
    assert sorted(p.name for p in made) == ["collapse.png", "vp_vs_vrms.png"]
    import pytest
    with pytest.raises(ValueError, match="unknown figure"):
        F.sweep_figures(_rows(), tmp_path, only=["nope"])


def test_legend_outside_and_plain_log_ticks(tmp_path):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0.9975, 0.9990, 1.0], [1, 2, 3], label="a")
    ax.set_xscale("log")
    ax.set_xlim(0.997, 1.0)
    F.plain_log_ticks(ax, "x")
    leg = F.legend_outside(ax)
    fig.canvas.draw()
    labels = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
    assert labels and all("10^" not in t and "times" not in t for t in labels), labels
    [float(t.replace("\u2212", "-")) for t in labels]          # plain numbers only
    lb = leg.get_window_extent()
    axb = ax.get_window_extent()
    assert lb.x0 >= axb.x1                           # the legend is right of the axes
    plt.close(fig)


def test_bed_snapshot_and_trajectories(tmp_path):
    import test_percolation as TP
    TP._fall(tmp_path, n=12, nf=60)
    bed = TOOLS.parent / "inputs" / "data" / "bed_small.data"
    p = F.fig_bed_snapshot(tmp_path, tmp_path / "bed_snapshot.png", bed=bed, nsample=3)
    assert p.exists() and p.with_suffix(".pdf").exists() and p.with_suffix(".svg").exists()
    q = F.fig_trajectories(tmp_path, tmp_path / "trajectories.png")
    assert q.exists()
    assert F.main(["--snapshot", str(tmp_path / "nothing"), "--out", str(tmp_path / "o")]) == 2


def test_Pp_needs_enough_trapped_fines(tmp_path):
    import json
    res = {"n_trapped": 2, "D": 0.004, "Pp_dz": [0.001, 0.002], "Pp": [0.9, 0.8], "alpha": 0.01}
    (tmp_path / "analysis.json").write_text(json.dumps(res))
    row = {"preset": "t", "engine": "lmp-rs", "input": "in.percolate", "R": 10.0, "en": 0.5, "mu": 0.3,
           "rundir": str(tmp_path)}
    assert F.fig_Pp([row], tmp_path / "Pp.png") is None        # 2 trapped: no degenerate figure
    res.update(n_trapped=6, Pp_dz=list(np.linspace(0.001, 0.01, 6)), Pp=list(np.linspace(0.95, 0.7, 6)))
    (tmp_path / "analysis.json").write_text(json.dumps(res))
    assert F.fig_Pp([row], tmp_path / "Pp.png").exists()
