"""Figures of the percolation study (matplotlib, Agg backend), fit for a paper.

    python tools/study_figures.py RESULTS.csv [RESULTS.csv ...] --out DIR [--bed BED.data] [--Rp 4]
                                  [--only Pp,trajectories,throat_pdf] [--more-beds BED2.data]
    python tools/study_figures.py --snapshot RUNDIR --out DIR [--bed BED.data]   # the bed + fines

Every figure is written three times: NAME.pdf and NAME.svg (vector) and NAME.png (300 dpi).
Style: the Okabe-Ito colour-blind-safe palette, and each data series (R, mu, preset, ...) gets
its own colour AND marker; LAMMPS is drawn with open markers and dashed lines, lmp-rs with
filled markers and solid lines, the two nudged apart along x so that neither hides the other;
legends sit outside the axes; log axes are labelled with plain numbers; error bars are the
block-average standard errors of tools/percolation.py.

RESULTS.csv = tables written by tools/sweep.py (several presets/engines may be combined; the
`rundir` column, when present and the folder exists, is used for trajectories and P_p curves).
Figures (those whose data exist):
  vp_vrms_vs_en.png   v_p/sqrt(gD) and v_rms/sqrt(gD) vs e_n, one curve per (R, mu)
  collapse.png        v_p and v_rms scaled by sqrt(gD(1-Rp/R)) vs e_n with the staircase and
                      Drude model curves; CV of the collapse over R in the legend
  alpha_vs_en.png     trapping depth alpha/D vs e_n per mu (per R)
  vp_vs_vrms.png      v_p vs v_rms (log-log), static and excited beds
  trajectories.png    depth of sample fines vs time, and x-z paths, for one run
  Pp.png              non-trapped probability P_p(dz) with the exponential fits (runs with >= 5
                      trapped fines only: fewer give a one-step curve that says nothing)
  throat_pdf.png      pore-throat size PDF of the bed (tools/porethroat.py)
  bed_snapshot.png    3-d picture of the bed spheres with a few fines' paths through it
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import percolation as PA  # noqa: E402

# Okabe & Ito (2008) colour-blind-safe palette (black last), and markers distinct in print
PALETTE = ["#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#000000"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<", ">", "h"]
ENGINE_LABEL = {"lammps": "LAMMPS", "lmp-rs": "lmp-rs"}
DPI = 300

matplotlib.rcParams.update({
    "font.size": 9, "axes.labelsize": 10, "axes.titlesize": 9, "legend.fontsize": 7,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "lines.markersize": 5, "errorbar.capsize": 2,
    "axes.grid": True, "grid.alpha": 0.3, "savefig.bbox": "tight", "pdf.fonttype": 42,
    "svg.fonttype": "none", "axes.prop_cycle": matplotlib.cycler(color=PALETTE),
})


def style(i):
    """(colour, marker) of series number i: distinct pairs for the first 40 series."""
    return PALETTE[i % len(PALETTE)], MARKERS[i % len(MARKERS)]


def engine_kw(engine, colour):
    """LAMMPS: large open markers, dashed; lmp-rs: smaller filled markers, solid (drawn after
    LAMMPS, so a point on top of a LAMMPS point shows as a dot inside a ring)."""
    if engine == "lammps":
        return {"mfc": "none", "mec": colour, "ls": "--", "mew": 1.1, "ms": 7}
    return {"mfc": colour, "mec": colour, "ls": "-", "mew": 1.1, "ms": 4}


def dodge(engine, width):
    """x offset of an engine's points (LAMMPS left, lmp-rs right)."""
    return {"lammps": -width, "lmp-rs": width}.get(engine, 0.0)


def plain_log_ticks(ax, axis="y"):
    """Log axis labelled with plain numbers (0.5, 1, 2, 5, ...) instead of 9.975x10^-1."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    a = ax.yaxis if axis == "y" else ax.xaxis
    lo, hi = (ax.get_ylim() if axis == "y" else ax.get_xlim())
    from matplotlib.ticker import FixedLocator, MaxNLocator
    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    if lo > 0 and hi / lo < 3:               # a narrow range: evenly spaced round numbers
        t = [v for v in MaxNLocator(nbins=5).tick_values(lo, hi) if lo <= v <= hi and v > 0]
        a.set_major_locator(FixedLocator(t))
        a.set_minor_locator(FixedLocator([]))
    elif lo > 0 and hi / lo < 30:            # less than ~1.5 decades: label 1-2-5 ticks
        a.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        a.set_minor_locator(LogLocator(base=10, subs=tuple(range(1, 10))))
    else:
        a.set_major_locator(LogLocator(base=10))
    a.set_major_formatter(fmt)
    a.set_minor_formatter(NullFormatter())


def legend_outside(ax_or_fig, handles=None, labels=None, ncol=1, where="right"):
    """Legend beside (right) or below the axes, never over the data."""
    if handles is None:
        handles, labels = ax_or_fig.get_legend_handles_labels()
    elif labels is None:
        labels = [h.get_label() for h in handles]
    if not handles:
        return None
    if where == "below":
        return ax_or_fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.02),
                                ncol=ncol, frameon=False)
    return ax_or_fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=ncol,
                            frameon=False, borderaxespad=0.0)


def save(fig, png):
    """Write png (300 dpi) and the .pdf and .svg beside it; returns the png path."""
    png = Path(png)
    for ext in (".pdf", ".svg"):
        fig.savefig(png.with_suffix(ext))
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    return png


def engine_legend_handles():
    from matplotlib.lines import Line2D
    return [Line2D([], [], color="0.3", marker="o", mfc="none", ms=7, ls="--", label="LAMMPS (open, dashed)"),
            Line2D([], [], color="0.3", marker="o", mfc="0.3", ms=4, ls="-", label="lmp-rs (filled, solid)")]


def _f(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def load_rows(paths):
    rows = []
    for p in paths:
        with open(p) as fh:
            for r in csv.DictReader(fh):
                for k, v in list(r.items()):
                    if k not in ("preset", "engine", "tag", "input", "rundir"):
                        r[k] = _f(v)
                rows.append(r)
    return rows


def _series(rows, key, group):
    out = {}
    for r in rows:
        out.setdefault(tuple(r[g] for g in group), []).append(r)
    for k in out:
        out[k].sort(key=lambda r: r["en"])
    return out


def _label(k, group):
    parts = []
    for g, v in zip(group, k):
        if g == "R":
            parts.append(f"R={v:g}")
        elif g == "mu":
            parts.append(f"μ={v:g}")
        elif g == "engine":
            parts.append(str(v))
        elif g == "vexc":
            parts.append(f"v_exc={v:g}")
        elif g == "preset":
            parts.append(str(v))
    return ", ".join(parts)


def static(rows):
    return [r for r in rows if r.get("input") == "in.percolate"]


def _phys_series(rows, grp):
    """{physical key (grp without engine): {engine: rows sorted by e_n}}, keys sorted."""
    out = {}
    for r in rows:
        k = tuple(r[g] for g in grp)
        out.setdefault(k, {}).setdefault(r["engine"], []).append(r)
    for k in out:
        for e in out[k]:
            out[k][e].sort(key=lambda r: r["en"])
    return dict(sorted(out.items(), key=lambda kv: tuple(str(x) if isinstance(x, str) else x for x in kv[0])))


def _errorbar_series(ax, x, y, yerr, i, engine, label, xerr=None, lines=True):
    c, m = style(i)
    kw = engine_kw(engine, c)
    if not lines:
        kw["ls"] = "none"
    return ax.errorbar(x, y, yerr=yerr, xerr=xerr, color=c, marker=m, lw=1, elinewidth=0.8,
                       label=label, **kw)


def _series_legend(fig_or_ax, keys, grp, engines):
    """One entry per physical series (colour+marker) plus the engine key (open/filled)."""
    from matplotlib.lines import Line2D
    h = [Line2D([], [], color=style(i)[0], marker=style(i)[1], ls="-", label=_label(k, grp))
         for i, k in enumerate(keys)]
    if len(engines) > 1 or "lammps" in engines:
        h += engine_legend_handles()
    return h


def fig_vs_en(rows, png):
    rows = static(rows)
    if not rows:
        return None
    fig, ax = plt.subplots(1, 2, figsize=(7.2, 3.0))
    grp = ("preset", "R", "mu")
    ser = _phys_series(rows, grp)
    engines = sorted({r["engine"] for r in rows})
    for i, (k, by_eng) in enumerate(ser.items()):
        for eng, rs in by_eng.items():
            en = np.array([r["en"] for r in rs]) + dodge(eng, 0.006)
            for a, q in zip(ax, ("vp", "vrms")):
                _errorbar_series(a, en, [r[q + "_s1"] for r in rs], [r[q + "_err_s1"] for r in rs], i, eng, None)
    ax[0].set_ylabel(r"$v_p/\sqrt{gD}$")
    ax[1].set_ylabel(r"$v_{rms}/\sqrt{gD}$")
    for a, t in zip(ax, ("(a) mean fall velocity", "(b) velocity fluctuations")):
        a.set_xlabel(r"restitution coefficient $e_n$")
        a.set_title(t)
    fig.tight_layout()
    legend_outside(fig, _series_legend(fig, list(ser), grp, engines), None, ncol=4, where="below")
    return save(fig, png)


def fig_collapse(rows, png, Rp=PA.RP):
    rows = [r for r in static(rows) if r["R"] > Rp]
    if not rows:
        return None
    e = np.linspace(0.05, 0.99, 200)
    fig, ax = plt.subplots(1, 2, figsize=(7.2, 3.0))
    grp = ("preset", "R", "mu")
    ser = _phys_series(rows, grp)
    engines = sorted({r["engine"] for r in rows})
    for i, (k, by_eng) in enumerate(ser.items()):
        for eng, rs in by_eng.items():
            en = np.array([r["en"] for r in rs]) + dodge(eng, 0.006)
            f = np.sqrt(1 - Rp / np.array([r["R"] for r in rs]))
            for a, q in zip(ax, ("vp", "vrms")):
                _errorbar_series(a, en, np.array([r[q + "_s1"] for r in rs]) / f,
                                 np.array([r[q + "_err_s1"] for r in rs]) / f, i, eng, None, lines=False)
    from matplotlib.lines import Line2D
    ax[0].plot(e, PA.staircase_vp(e), color="0.2", lw=1.2)
    ax[1].plot(e, PA.drude_vrms(e), color="0.2", lw=1.2)
    model = [Line2D([], [], color="0.2", lw=1.2, label=r"staircase model $\sqrt{h'/2}\sqrt{(1-e)/(1+e)}$, $h'=1.7$ (a)"),
             Line2D([], [], color="0.2", lw=1.2, ls="-", label=r"Drude model $\sqrt{\beta}\,(2/(1-e^2))^{1/4}$, $\beta=0.39$ (b)")]
    for a, q, name, tag in zip(ax, ("vp", "vrms"), ("v_p", "v_{rms}"), ("(a)", "(b)")):
        rr = [dict(r, s2=r[q + "_s1"] / math.sqrt(1 - Rp / r["R"])) for r in rows]
        cvs, cv = PA.collapse_cv(rr, key="s2", group=("engine", "en", "mu"))
        cvs1, cv1 = PA.collapse_cv(rr, key=q + "_s1", group=("engine", "en", "mu"))
        t = f"{tag} ${name}/\\sqrt{{gD(1-R_p/R)}}$, $R_p$ = {Rp:g}"
        if math.isfinite(cv):
            t += f"\nCV over R: {cv:.3f} (unscaled: {cv1:.3f})"
        a.set_title(t)
        a.set_xlabel(r"restitution coefficient $e_n$")
        a.set_ylim(bottom=0)
    ax[0].set_ylabel("scaled velocity")
    fig.tight_layout()
    legend_outside(fig, _series_legend(fig, list(ser), grp, engines) + model, None, ncol=3, where="below")
    return save(fig, png)


def fig_alpha(rows, png):
    rows = static(rows)
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    grp = ("preset", "mu", "R")
    ser = _phys_series(rows, grp)
    engines = sorted({r["engine"] for r in rows})
    anyfinite = False
    none = []
    for i, (k, by_eng) in enumerate(ser.items()):
        for eng, rs in by_eng.items():
            pts = [(r["en"] + dodge(eng, 0.006), r["alpha_D"], r["alpha_err"] * r["alpha_D"] / r["alpha"])
                   for r in rs if math.isfinite(r["alpha_D"])]
            if pts:
                anyfinite = True
                x, y, ye = map(np.array, zip(*pts))
                _errorbar_series(ax, x, y, np.minimum(ye, 0.9 * y), i, eng, None)
            inf = [r["en"] + dodge(eng, 0.006) for r in rs if not math.isfinite(r["alpha_D"])]
            if inf:
                none.append((i, eng, inf))
    if not anyfinite:
        ax.text(0.5, 0.5, "no fine trapped in these runs\n(alpha = inf)", ha="center", transform=ax.transAxes)
    ax.set_yscale("log")
    top = ax.get_ylim()[1]
    for i, eng, inf in none:
        c, _ = style(i)
        ax.plot(inf, [top] * len(inf), "v", color=c, clip_on=False,
                **{k: v for k, v in engine_kw(eng, c).items() if k != "ls"})
    ax.set_ylim(top=top)
    plain_log_ticks(ax, "y")
    ax.set_xlabel(r"restitution coefficient $e_n$")
    ax.set_ylabel(r"trapping depth $\alpha/D$")
    ax.set_title(r"$P_p(\Delta z) = e^{-\Delta z/\alpha}$; ▼ on the top edge: no fine trapped ($\alpha=\infty$)")
    from matplotlib.lines import Line2D
    h = _series_legend(ax, list(ser), grp, engines)
    h.append(Line2D([], [], color="0.3", marker="v", ls="none", label=r"$\alpha = \infty$"))
    legend_outside(ax, h, [x.get_label() for x in h])
    return save(fig, png)


def fig_vp_vrms(rows, png):
    rows = [r for r in rows if r["vp"] > 0]
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(4.6, 3.4))
    kinds = [("in.percolate", "static bed"), ("in.excited", "excited bed")]
    for i, (inp, name) in enumerate(kinds):
        rs = [r for r in rows if r.get("input") == inp]
        for eng in sorted({r["engine"] for r in rs}):
            q = [r for r in rs if r["engine"] == eng]
            c, m = style(i)
            ax.errorbar([r["vrms_s1"] for r in q], [r["vp_s1"] for r in q],
                        xerr=[r["vrms_err_s1"] for r in q], yerr=[r["vp_err_s1"] for r in q],
                        color=c, marker=m, lw=0.8, **dict(engine_kw(eng, c), ls="none"),
                        label=f"{name}, {ENGINE_LABEL.get(eng, eng)}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    plain_log_ticks(ax, "x")
    plain_log_ticks(ax, "y")
    ax.set_xlabel(r"$v_{rms}/\sqrt{gD}$")
    ax.set_ylabel(r"$v_p/\sqrt{gD}$")
    ax.set_title("mean fall velocity vs fluctuations (open: LAMMPS, filled: lmp-rs)")
    legend_outside(ax)
    return save(fig, png)


def _run_arrays(rundir):
    import lmpio
    rundir = Path(rundir)
    logp = rundir / "log.lammps"
    text = logp.read_text(errors="replace") if logp.exists() else ""
    params = PA.params_from_log_text(text)
    dump = rundir / params.get("dump", "dump.fines")
    d = lmpio.read_dump_arrays(dump)
    dt = PA.dt_from_log(lmpio.parse_log_text(text)) if text else None
    if dt is None:
        dt = float(params["dt"]) if "dt" in params else None
    if dt is None:
        raise PA.RunInputError(f"{logp}: no Time column and no dt in PARAMS")
    D = float(params.get("D", "nan"))
    if not math.isfinite(D):
        raise PA.RunInputError(f"{logp}: no D in a PARAMS line (run inputs/in.percolate)")
    return d, dt, D, params


def fig_trajectories(rundir, png, nsample=8, title=None):
    d, dt, D, _ = _run_arrays(rundir)
    rundir = Path(rundir)
    t = d.steps * dt
    per = [b.split()[2].startswith("p") for b in d.boundary]
    k_in = per.index(True) if any(per) else 0
    L = d.box[k_in, 2, 1]
    zu, xu = d.col("zu"), d.col("xu")
    rng = np.random.default_rng(0)
    pick = rng.choice(zu.shape[1], size=min(nsample, zu.shape[1]), replace=False)
    fig, ax = plt.subplots(1, 2, figsize=(7.2, 3.0))
    for j, i in enumerate(pick):
        c, m = style(j)
        ax[0].plot(t, (L - zu[:, i]) / D, lw=1, color=c, marker=m, markevery=max(1, len(t) // 6), ms=3.5)
        ax[1].plot(xu[:, i] / D, zu[:, i] / D, lw=0.8, color=c, marker=m, markevery=max(1, len(t) // 6), ms=3.5)
    ax[0].axvline(t[k_in], color="0.3", ls=":", lw=1)
    ax[0].text(t[k_in], 0, " all inside; z periodic", fontsize=7, va="bottom")
    ax[0].set_xlabel("time t (s)")
    ax[0].set_ylabel(r"depth $(L - z_u)/D$")
    ax[1].set_xlabel(r"$x_u/D$ (unwrapped)")
    ax[1].set_ylabel(r"$z_u/D$ (unwrapped)")
    ax[1].set_aspect("equal", adjustable="datalim")
    ax[0].set_title("(a) depth of %d sample fines" % len(pick))
    ax[1].set_title("(b) their x-z paths")
    fig.suptitle(title or f"sample trajectories ({rundir.resolve().name})", fontsize=9)
    fig.tight_layout()
    return save(fig, png)


def fig_bed_snapshot(rundir, png, bed=None, nsample=5, title=None):
    """3-d view of the frozen bed (spheres of its data file) with the paths of a few fines,
    wrapped into the periodic box (a path is broken where it crosses a boundary)."""
    import lmpio
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401
    d, dt, D, params = _run_arrays(rundir)
    bedf = Path(bed) if bed else Path(params.get("bed", ""))
    if not bedf.is_file():
        raise PA.RunInputError(f"bed data file {bedf} not found: give --bed FILE")
    b = lmpio.read_data_atoms(bedf)
    X = np.asarray(b["x"], float)
    rad = 0.5 * np.asarray(b["diameter"], float) if "diameter" in b else np.full(len(X), 0.5 * D)
    per = [bb.split()[2].startswith("p") for bb in d.boundary]
    k_in = per.index(True) if any(per) else 0
    lo, hi = d.box[k_in, :, 0], d.box[k_in, :, 1]
    Lb = hi - lo
    fig = plt.figure(figsize=(5.2, 5.0))
    ax = fig.add_subplot(projection="3d")
    u, v = np.mgrid[0:2 * np.pi:14j, 0:np.pi:8j]
    sx, sy, sz = np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)
    shade = 0.55 + 0.4 * (X[:, 2] - X[:, 2].min()) / max(np.ptp(X[:, 2]), 1e-12)
    for (x, y, z), r, sh in zip(X / D, rad / D, shade):
        ax.plot_surface(x + r * sx, y + r * sy, z + r * sz, color=(sh, sh, sh), alpha=0.18, linewidth=0,
                        shade=False, rstride=1, cstride=1)
    pos = np.stack([d.col("x"), d.col("y"), d.col("z")], axis=2)
    frames = np.arange(k_in, pos.shape[0])
    rng = np.random.default_rng(1)
    disp = np.abs(d.col("zu")[-1] - d.col("zu")[k_in])
    movers = np.argsort(disp)[::-1][: max(nsample * 4, nsample)]
    # among the fines that went deepest, those that cross the lateral boundaries least (fewer
    # broken path pieces)
    wraps = np.array([np.sum(np.abs(np.diff(pos[frames, i, :2], axis=0)) > 0.5 * Lb[:2]) for i in movers])
    movers = movers[np.argsort(wraps, kind="stable")][: max(2 * nsample, nsample)]
    pick = rng.choice(movers, size=min(nsample, len(movers)), replace=False)
    from matplotlib.lines import Line2D
    handles = []
    for j, i in enumerate(pick):
        c, m = style(j)
        p = pos[frames, i, :] / D
        jump = np.any(np.abs(np.diff(p, axis=0)) > 0.5 * Lb / D, axis=1)
        seg = np.split(np.arange(len(p)), np.where(jump)[0] + 1)
        for sgi in seg:
            ax.plot(p[sgi, 0], p[sgi, 1], p[sgi, 2], color=c, lw=1.3)
        ax.scatter(*p[-1], color=c, marker=m, s=22, depthshade=False)
        handles.append(Line2D([], [], color=c, marker=m, label=f"fine {int(d.ids[i])}"))
    ax.set_xlim(lo[0] / D, hi[0] / D)
    ax.set_ylim(lo[1] / D, hi[1] / D)
    ax.set_zlim(lo[2] / D, hi[2] / D)
    ax.set_box_aspect(tuple(Lb / Lb.max()))
    ax.set_xlabel("x/D")
    ax.set_ylabel("y/D")
    ax.set_zlabel("z/D")
    ax.view_init(elev=18, azim=-58)
    tt = d.steps[[k_in, -1]] * dt
    ax.set_title(title or (f"frozen bed ({len(X)} spheres, periodic box) and {len(pick)} fines,\n"
                           f"R = {params.get('R', '?')}, t = {tt[0]:.2g} to {tt[1]:.2g} s "
                           "(paths wrapped into the box; marker: last position)"))
    legend_outside(ax, handles, [h.get_label() for h in handles])
    return save(fig, png)


def fig_Pp(rows, png, min_trapped=5):
    have = []
    for r in static(rows):
        rd = r.get("rundir")
        a = Path(rd) / "analysis.json" if rd else None
        if a and a.exists():
            res = json.loads(a.read_text())
            if res.get("n_trapped", 0) >= min_trapped:
                have.append((r, res))
    if not have:
        return None
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    keys = sorted({(r["preset"], r["R"], r["en"], r["mu"]) for r, _ in have})
    idx = {k: i for i, k in enumerate(keys)}
    from matplotlib.lines import Line2D
    handles = []
    for r, res in have:
        i = idx[(r["preset"], r["R"], r["en"], r["mu"])]
        c, m = style(i)
        D = res["D"]
        dz = np.array(res["Pp_dz"]) / D
        P = np.array(res["Pp"])
        ls = "--" if r["engine"] == "lammps" else "-"
        ax.step(np.concatenate([[0], dz]), np.concatenate([[1], P]), where="post", lw=1, color=c, ls=ls)
        ax.plot(dz[:: max(1, len(dz) // 5)], P[:: max(1, len(dz) // 5)], ls="none", marker=m, color=c,
                **{k: v for k, v in engine_kw(r["engine"], c).items() if k != "ls"})
        if math.isfinite(res["alpha"]):
            x = np.linspace(0, dz.max() if len(dz) else 1, 50)
            ax.plot(x, np.exp(-x * D / res["alpha"]), ":", color=c, lw=0.8)
    for k in keys:
        c, m = style(idx[k])
        handles.append(Line2D([], [], color=c, marker=m, label=f"R={k[1]:g}, $e_n$={k[2]:g}, μ={k[3]:g}"))
    handles += engine_legend_handles()
    handles.append(Line2D([], [], color="0.3", ls=":", label=r"$e^{-\Delta z/\alpha}$, $\alpha$ = MLE"))
    ax.set_yscale("log")
    plain_log_ticks(ax, "y")
    ax.set_xlabel(r"depth $\Delta z/D$ below the bed's periodic plane")
    ax.set_ylabel(r"$P_p(\Delta z)$ (Kaplan–Meier)")
    ax.set_title(f"probability of not being trapped (runs with ≥ {min_trapped} trapped fines)")
    legend_outside(ax, handles, [h.get_label() for h in handles])
    return save(fig, png)


def fig_throat_pdf(results, png, Rp_paper=PA.RP):
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    for i, r in enumerate(results):
        c, m = style(i)
        ax.plot(r["pdf_x"], r["pdf"], drawstyle="steps-mid", color=c,
                label=f"{Path(r['file']).name}: N = {r['natoms']}, φ = {r['phi']:.3f}, {r['nfaces']} faces")
        # dash patterns differ per bed: peaks that coincide stay distinguishable
        ax.axvline(r["peak_dt_over_D"], ls=["--", (0, (1, 1.5)), (0, (5, 1, 1, 1))][i % 3], lw=1.2, color=c,
                   label=f"peak {r['peak_dt_over_D']:.3f} → $R_p$ = {r['Rp']:.2f}")
    ax.axvline(1 / Rp_paper, color="0.2", ls=":", lw=1, label=f"paper $R_p$ = {Rp_paper:g}")
    ax.axvline(2 / math.sqrt(3) - 1, color="0.5", ls="-.", lw=1, label="touching-triangle throat")
    ax.set_xlabel(r"throat diameter $d_t/D$")
    ax.set_ylabel("PDF")
    ax.set_title("pore-throat sizes (Delaunay faces, periodic bed)")
    legend_outside(ax)
    return save(fig, png)


FIGURES = ("vp_vrms_vs_en", "collapse", "alpha_vs_en", "vp_vs_vrms", "Pp", "trajectories",
           "bed_snapshot", "throat_pdf")


def sweep_figures(rows, outdir, bed=None, Rp=PA.RP, only=None, more_beds=()):
    """All figures that the rows support (or those named in `only`); returns the files
    written. The throat PDF shows `bed` and `more_beds`."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    want = set(only or FIGURES)
    unknown = want - set(FIGURES)
    if unknown:
        raise ValueError(f"unknown figure(s) {sorted(unknown)}; known: {', '.join(FIGURES)}")
    made = []
    for name, fn in (("vp_vrms_vs_en", lambda p: fig_vs_en(rows, p)), ("collapse", lambda p: fig_collapse(rows, p, Rp)),
                     ("alpha_vs_en", lambda p: fig_alpha(rows, p)), ("vp_vs_vrms", lambda p: fig_vp_vrms(rows, p)),
                     ("Pp", lambda p: fig_Pp(rows, p))):
        if name in want:
            made.append(fn(outdir / f"{name}.png"))
    runs = [r for r in rows if r.get("rundir") and (Path(r["rundir"]) / "dump.fines").exists()]
    if runs:
        r0 = sorted(runs, key=lambda r: (r["input"] != "in.percolate", abs(r["en"] - 0.5), -r["mu"]))[0]
        if "trajectories" in want:
            made.append(fig_trajectories(r0["rundir"], outdir / "trajectories.png",
                                         title=f"sample trajectories: {r0['engine']} {r0['input']} {r0['tag']}"))
        if "bed_snapshot" in want:
            made.append(fig_bed_snapshot(r0["rundir"], outdir / "bed_snapshot.png", bed=bed))
    if bed and "throat_pdf" in want:
        import porethroat
        made.append(fig_throat_pdf([porethroat.bed_throats(b) for b in (bed, *more_beds)],
                                   outdir / "throat_pdf.png", Rp))
    return [m for m in made if m]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", nargs="*")
    ap.add_argument("--out", required=True)
    ap.add_argument("--bed", default=None)
    ap.add_argument("--Rp", type=float, default=PA.RP)
    ap.add_argument("--only", default=None, metavar="NAME,NAME",
                    help="only these figures (" + ", ".join(FIGURES) + ")")
    ap.add_argument("--more-beds", action="append", default=[], metavar="BED.data",
                    help="another bed for the throat PDF (repeatable)")
    ap.add_argument("--snapshot", default=None, metavar="RUNDIR",
                    help="only the bed snapshot and trajectories of one run folder")
    a = ap.parse_args(argv)
    if a.snapshot:
        Path(a.out).mkdir(parents=True, exist_ok=True)
        try:
            print(fig_bed_snapshot(a.snapshot, Path(a.out) / "bed_snapshot.png", bed=a.bed))
            print(fig_trajectories(a.snapshot, Path(a.out) / "trajectories.png"))
        except (PA.RunInputError, FileNotFoundError) as e:
            print(f"study_figures.py: ERROR: {e}", file=sys.stderr)
            return 2
        return 0
    if not a.csv:
        ap.error("give RESULTS.csv files or --snapshot RUNDIR")
    rows = load_rows(a.csv)
    only = [x for x in a.only.split(",") if x] if a.only else None
    try:
        for f in sweep_figures(rows, a.out, a.bed, a.Rp, only=only, more_beds=a.more_beds):
            print(f)
    except ValueError as e:
        ap.error(str(e))
    return 0


if __name__ == "__main__":
    sys.exit(main())
