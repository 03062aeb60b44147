"""Figures of the percolation study (matplotlib, Agg backend, PNG).

    python tools/study_figures.py RESULTS.csv [RESULTS.csv ...] --out DIR [--bed BED.data] [--Rp 4]

RESULTS.csv = tables written by tools/sweep.py (several presets/engines may be combined; the
`rundir` column, when present and the folder exists, is used for trajectories and P_p curves).
Figures (those whose data exist):
  vp_vrms_vs_en.png   v_p/sqrt(gD) and v_rms/sqrt(gD) vs e_n, one curve per (R, mu)
  collapse.png        v_p and v_rms scaled by sqrt(gD(1-Rp/R)) vs e_n with the staircase and
                      Drude model curves; CV of the collapse over R in the legend
  alpha_vs_en.png     trapping depth alpha/D vs e_n per mu (per R)
  vp_vs_vrms.png      v_p vs v_rms (log-log), static and excited beds
  trajectories.png    depth of sample fines vs time, and x-z paths, for one run
  Pp.png              non-trapped probability P_p(dz) with the exponential fits
  throat_pdf.png      pore-throat size PDF of the bed (tools/porethroat.py)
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

MARK = {"lammps": "o", "lmp-rs": "s"}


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


def fig_vs_en(rows, png):
    rows = static(rows)
    if not rows:
        return None
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    grp = ("engine", "preset", "R", "mu")
    for k, rs in sorted(_series(rows, None, grp).items()):
        en = [r["en"] for r in rs]
        for a, q in zip(ax, ("vp", "vrms")):
            a.errorbar(en, [r[q + "_s1"] for r in rs], yerr=[r[q + "_err_s1"] for r in rs],
                       marker=MARK.get(k[0], "o"), capsize=2, label=_label(k, grp))
    ax[0].set_ylabel(r"$v_p/\sqrt{gD}$")
    ax[1].set_ylabel(r"$v_{rms}/\sqrt{gD}$")
    for a in ax:
        a.set_xlabel(r"$e_n$")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    fig.suptitle("Fines in a frozen bed: mean fall velocity and fluctuations")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def fig_collapse(rows, png, Rp=PA.RP):
    rows = [r for r in static(rows) if r["R"] > Rp]
    if not rows:
        return None
    e = np.linspace(0.05, 0.99, 200)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    grp = ("engine", "preset", "R", "mu")
    for k, rs in sorted(_series(rows, None, grp).items()):
        en = np.array([r["en"] for r in rs])
        R = np.array([r["R"] for r in rs])
        f = np.sqrt(1 - Rp / R)
        for a, q in zip(ax, ("vp", "vrms")):
            a.errorbar(en, np.array([r[q + "_s1"] for r in rs]) / f, yerr=np.array([r[q + "_err_s1"] for r in rs]) / f,
                       marker=MARK.get(k[0], "o"), capsize=2, ls="none", label=_label(k, grp))
    ax[0].plot(e, PA.staircase_vp(e), "k-", label=r"staircase $\sqrt{h'/2}\sqrt{(1-e)/(1+e)}$, h'=1.7")
    ax[1].plot(e, PA.drude_vrms(e), "k-", label=r"Drude $\sqrt{\beta}(2/(1-e^2))^{1/4}$, β=0.39")
    for a, q, name in zip(ax, ("vp", "vrms"), ("v_p", "v_{rms}")):
        rr = [dict(r, s2=r[q + "_s1"] / math.sqrt(1 - Rp / r["R"])) for r in rows]
        cvs, cv = PA.collapse_cv(rr, key="s2", group=("engine", "en", "mu"))
        cvs1, cv1 = PA.collapse_cv(rr, key=q + "_s1", group=("engine", "en", "mu"))
        t = f"${name}/\\sqrt{{gD(1-R_p/R)}}$, $R_p$={Rp:g}"
        if math.isfinite(cv):
            t += f"\nCV over R: {cv:.3f} (unscaled by R: {cv1:.3f})"
        a.set_title(t, fontsize=9)
        a.set_xlabel(r"$e_n$")
        a.grid(alpha=0.3)
        a.legend(fontsize=6)
    ax[1].set_ylim(bottom=0)
    ax[0].set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def fig_alpha(rows, png):
    rows = static(rows)
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    grp = ("engine", "preset", "mu", "R")
    anyfinite = False
    none = []
    for k, rs in sorted(_series(rows, None, grp).items()):
        pts = [(r["en"], r["alpha_D"], r["alpha_err"] * r["alpha_D"] / r["alpha"])
               for r in rs if math.isfinite(r["alpha_D"])]
        if pts:
            anyfinite = True
            x, y, ye = map(np.array, zip(*pts))
            ax.errorbar(x, y, yerr=np.minimum(ye, 0.9 * y), marker=MARK.get(k[0], "o"), capsize=2,
                        label=_label(k, grp))
        inf = [r["en"] for r in rs if not math.isfinite(r["alpha_D"])]
        if inf:
            none.append((k, inf, ax.lines[-1].get_color() if pts else None))
    if not anyfinite:
        ax.text(0.5, 0.5, "no fine trapped in these runs\n(alpha = inf)", ha="center", transform=ax.transAxes)
    ax.set_yscale("log")
    top = ax.get_ylim()[1]
    for k, inf, col in none:
        ax.plot(inf, [top] * len(inf), "v", color=col, alpha=0.6, clip_on=False,
                label=None if col else _label(k, grp) + " (none trapped)")
    ax.set_xlabel(r"$e_n$")
    ax.set_ylabel(r"trapping depth $\alpha/D$")
    ax.set_title(r"$P_p(\Delta z) = e^{-\Delta z/\alpha}$ (▼ at the top: no fine trapped, $\alpha=\infty$)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def fig_vp_vrms(rows, png):
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for inp, col, name in (("in.percolate", "tab:blue", "static bed"), ("in.excited", "tab:red", "excited bed")):
        rs = [r for r in rows if r.get("input") == inp and r["vp"] > 0]
        if not rs:
            continue
        for eng in sorted({r["engine"] for r in rs}):
            q = [r for r in rs if r["engine"] == eng]
            ax.errorbar([r["vrms_s1"] for r in q], [r["vp_s1"] for r in q],
                        xerr=[r["vrms_err_s1"] for r in q], yerr=[r["vp_err_s1"] for r in q],
                        ls="none", marker=MARK.get(eng, "o"), color=col, mfc="none" if eng == "lmp-rs" else col,
                        capsize=2, label=f"{name} ({eng})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$v_{rms}/\sqrt{gD}$")
    ax.set_ylabel(r"$v_p/\sqrt{gD}$")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax.set_title("mean fall velocity vs fluctuations", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def fig_trajectories(rundir, png, nsample=8, title=None):
    import lmpio
    rundir = Path(rundir)
    d = lmpio.read_dump_arrays(rundir / "dump.fines")
    lg = lmpio.read_log(rundir / "log.lammps")
    dt = PA.dt_from_log(lg)
    t = d.steps * dt
    per = [b.split()[2].startswith("p") for b in d.boundary]
    k_in = per.index(True) if any(per) else 0
    L = d.box[k_in, 2, 1]
    zu, xu = d.col("zu"), d.col("xu")
    rng = np.random.default_rng(0)
    pick = rng.choice(zu.shape[1], size=min(nsample, zu.shape[1]), replace=False)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    for i in pick:
        ax[0].plot(t, (L - zu[:, i]) / 0.004, lw=1)
        ax[1].plot(xu[:, i] / 0.004, zu[:, i] / 0.004, lw=0.8)
    ax[0].axvline(t[k_in], color="k", ls=":", lw=1)
    ax[0].text(t[k_in], 0, " entry (z periodic)", fontsize=7, va="bottom")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel(r"depth $(L - z_u)/D$")
    ax[1].set_xlabel(r"$x_u/D$")
    ax[1].set_ylabel(r"$z_u/D$")
    ax[1].set_aspect("equal", adjustable="datalim")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title or f"sample trajectories ({rundir.name})", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def fig_Pp(rows, png):
    have = []
    for r in static(rows):
        rd = r.get("rundir")
        a = Path(rd) / "analysis.json" if rd else None
        if a and a.exists():
            res = json.loads(a.read_text())
            if res.get("n_trapped", 0) > 0:
                have.append((r, res))
    if not have:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for r, res in have:
        D = res.get("D", PA.D_BED)
        dz = np.array(res["Pp_dz"]) / D
        P = np.array(res["Pp"])
        ln, = ax.step(np.concatenate([[0], dz]), np.concatenate([[1], P]), where="post", lw=1,
                      label=f"{r['engine']} R={r['R']:g} e={r['en']:g} μ={r['mu']:g}")
        if math.isfinite(res["alpha"]):
            x = np.linspace(0, dz.max() if len(dz) else 1, 50)
            ax.plot(x, np.exp(-x * D / res["alpha"]), "--", color=ln.get_color(), lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Delta z/D$ (below the bed's periodic plane)")
    ax.set_ylabel(r"$P_p(\Delta z)$ (Kaplan–Meier)")
    ax.set_title("non-trapped probability; dashed: exp(−Δz/α), α = MLE", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=5, ncol=2)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def fig_throat_pdf(results, png, Rp_paper=PA.RP):
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for i, r in enumerate(results):
        ax.plot(r["pdf_x"], r["pdf"], drawstyle="steps-mid",
                label=f"{Path(r['file']).name}: N={r['natoms']}, φ={r['phi']:.3f}, {r['nfaces']} faces")
        ax.axvline(r["peak_dt_over_D"], ls="--", lw=1, color=ax.lines[-1].get_color())
        ax.text(r["peak_dt_over_D"], max(r["pdf"]) * (0.95 - 0.13 * i),
                f" peak {r['peak_dt_over_D']:.3f}, Rp = {r['Rp']:.2f}", fontsize=7, va="top",
                color=ax.lines[-1].get_color())
    ax.axvline(1 / Rp_paper, color="k", ls=":", lw=1)
    ax.text(1 / Rp_paper, 0, f" paper Rp={Rp_paper:g}", fontsize=7, va="bottom")
    ax.axvline(2 / math.sqrt(3) - 1, color="gray", ls=":", lw=1)
    ax.text(2 / math.sqrt(3) - 1, ax.get_ylim()[1] * 0.5, "touching\ntriangle ", fontsize=6, ha="right")
    ax.set_xlabel(r"throat diameter $d_t/D$")
    ax.set_ylabel("PDF")
    ax.set_title("pore-throat sizes (Delaunay faces, periodic bed)", fontsize=9)
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def sweep_figures(rows, outdir, bed=None, Rp=PA.RP):
    """All figures that the rows support; returns the list of files written."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    made = [fig_vs_en(rows, outdir / "vp_vrms_vs_en.png"), fig_collapse(rows, outdir / "collapse.png", Rp),
            fig_alpha(rows, outdir / "alpha_vs_en.png"), fig_vp_vrms(rows, outdir / "vp_vs_vrms.png"),
            fig_Pp(rows, outdir / "Pp.png")]
    runs = [r for r in rows if r.get("rundir") and (Path(r["rundir"]) / "dump.fines").exists()]
    if runs:
        r0 = sorted(runs, key=lambda r: (r["input"] != "in.percolate", abs(r["en"] - 0.5), -r["mu"]))[0]
        made.append(fig_trajectories(r0["rundir"], outdir / "trajectories.png",
                                     title=f"sample trajectories: {r0['engine']} {r0['input']} {r0['tag']}"))
    if bed:
        import porethroat
        made.append(fig_throat_pdf([porethroat.bed_throats(bed)], outdir / "throat_pdf.png", Rp))
    return [m for m in made if m]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--bed", default=None)
    ap.add_argument("--Rp", type=float, default=PA.RP)
    a = ap.parse_args(argv)
    rows = load_rows(a.csv)
    for f in sweep_figures(rows, a.out, a.bed, a.Rp):
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
