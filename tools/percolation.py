"""Analysis of fine-particle percolation runs (inputs/in.percolate, inputs/in.excited).

Definitions (also in tools/README.md, section "Percolation study"):

* time: t = step * dt (dt from the log's Step/Time thermo columns, or given); t = 0 at release.
* entry: the first dump frame whose box is periodic in z (the scripts reset the z boundary to
  the bed's own period once every fine is inside the bed); L = the z period of that frame.
* depth: dz(t) = L - zu(t) (zu = unwrapped z), i.e. the distance below the bed's periodic plane.
* trapped: a fine is trapped from frame k* on if all its positions from k* to the end of the
  run fit in a box of diagonal <= delta (default 0.5 fine diameters) and the run continues for at
  least t_min (default 0.05 s) after k*; before k* it is untrapped. Its trapping depth is dz(k*).
* steady window: frames with max(tss, t_entry + t_relax) <= t <= t_end - t_min (default tss =
  1 s, t_relax = 0.05 s; the last t_min is left out: there a fine that has just stopped cannot
  yet be told from a trapped one). For runs shorter than 2*tss, tss is replaced by t_entry + frac*(t_end - t_entry)
  (frac 0.3 by default), and a note says so.
* v_p: mean downward z-velocity of the untrapped fines, -<vz>, averaged over the untrapped fines
  of each frame (ensemble) and then over the frames of the steady window (time). Error: block
  average of the per-frame means (nblocks contiguous blocks, stderr = std(block means)/sqrt(nb)).
  In an excited bed, the bed's centre-of-mass z-velocity (thermo column v_vbz, when present) is
  subtracted (velocities relative to the bed).
* v_rms: RMS velocity fluctuation about the mean, sqrt(<|v - <v>|^2>), with <v> the mean velocity
  vector of the untrapped fines over the window; all three components (v_rms_z: z only). Error
  from block averages of the per-frame mean squares, propagated through the square root.
* v_p_disp: cross-check of v_p from displacements: mean over fines untrapped over the whole window
  of (zu(t_a) - zu(t_b)) / (t_b - t_a).
* scalings: v* = v / sqrt(g D);  v** = v / sqrt(g D (1 - Rp/R)), Rp = 4 by default.
* P_p(dz): probability that a fine is not yet trapped when it reaches depth dz (Kaplan-Meier
  estimate: fines untrapped at the end are censored at their deepest depth). alpha: trapping depth
  of P_p = exp(-dz/alpha): the maximum-likelihood value sum(depth reached) / n_trapped (censored
  exponential MLE, error alpha/sqrt(n_trapped)), and alpha_fit, the least-squares slope of ln P_p
  through the origin; inf when no fine is trapped.
* models: staircase v_p** = sqrt(h'/2) sqrt((1-e)/(1+e)), h' = 1.7; Drude
  v_rms** = sqrt(beta) (2/(1-e^2))^(1/4), beta = 0.39.
* collapse CV: for each (e_n, mu), the coefficient of variation std/mean over R of the scaled
  velocity; reported per e_n and averaged.

Run parameters: R, D, g, e_n, mu, dt and the bed file are read from the run itself: the
`PARAMS:` line that inputs/in.percolate and inputs/in.excited print into log.lammps (dt also from
the log's Step/Time columns). Nothing is guessed: a parameter that is neither in the log nor
given on the command line (--R, --D, --g, --dt) is an error, reported as one line, as are a
missing or unreadable dump/log and a run too short to analyse.

CLI: python tools/percolation.py RUNDIR [--dump FILE] [--log log.lammps] [--R R] [--D D] [--g G]
     [--dt DT] [--tss 1] [--summary] [--json out.json]
     --summary prints the observables in words and units (the default job's last lines);
     without it the result is printed as JSON.
"""
import argparse
import json
import math
import sys
from pathlib import Path

try:
    import numpy as np
except ImportError:                                            # pragma: no cover
    sys.exit("percolation.py: ERROR: numpy is not installed for this Python "
             f"({sys.executable}); use the project's .venv/bin/python (bash tools/setup_env.sh)")

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lmpio  # noqa: E402

G = 9.81
D_BED = 0.004
RP = 4.0
H_PRIME = 1.7
BETA = 0.39


# ----------------------------------------------------------------------------------- models

def staircase_vp(e, h=H_PRIME):
    """Staircase model of the mean fall velocity, scaled: v_p** = sqrt(h/2) sqrt((1-e)/(1+e))."""
    e = np.asarray(e, float)
    return np.sqrt(h / 2.0) * np.sqrt((1.0 - e) / (1.0 + e))


def drude_vrms(e, beta=BETA):
    """Drude model of the velocity fluctuations, scaled: v_rms** = sqrt(beta) (2/(1-e^2))^(1/4)."""
    e = np.asarray(e, float)
    return np.sqrt(beta) * (2.0 / (1.0 - e * e)) ** 0.25


def scale_gD(v, D=D_BED, g=G):
    return np.asarray(v, float) / math.sqrt(g * D)


def scale_gD_R(v, R, D=D_BED, g=G, Rp=RP):
    """v / sqrt(g D (1 - Rp/R)); nan where R <= Rp."""
    R = np.asarray(R, float)
    f = 1.0 - Rp / R
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(f > 0, np.asarray(v, float) / np.sqrt(g * D * np.where(f > 0, f, 1.0)), np.nan)


def collapse_cv(rows, key="vp_s2", group=("en", "mu"), over="R"):
    """Coefficient of variation over `over` (R) of rows[key] for each group (e_n, mu).
    rows: list of dicts. Returns ({group value: cv}, mean cv over groups with >= 2 members)."""
    buckets = {}
    for r in rows:
        v = r.get(key)
        if v is None or not np.isfinite(v):
            continue
        buckets.setdefault(tuple(r[g] for g in group), {})[r[over]] = v
    out = {}
    for k, vals in buckets.items():
        if len(vals) >= 2:
            a = np.array(list(vals.values()))
            out[k] = float(np.std(a, ddof=1) / abs(np.mean(a)))
    mean = float(np.mean(list(out.values()))) if out else math.nan
    return out, mean


# ----------------------------------------------------------------------------------- statistics

def block_stats(series, nblocks=10):
    """(mean, stderr, nblocks) from contiguous block means; stderr inf with < 2 blocks."""
    x = np.asarray(series, float)
    x = x[np.isfinite(x)]
    n = len(x)
    nb = min(nblocks, n)
    if n == 0:
        return math.nan, math.inf, 0
    if nb < 2:
        return float(x.mean()), math.inf, nb
    size = n // nb
    means = x[: size * nb].reshape(nb, size).mean(axis=1)
    return float(x[: size * nb].mean()), float(means.std(ddof=1) / math.sqrt(nb)), nb


# ----------------------------------------------------------------------------------- trapping

def trap_frames(pos, times, delta, t_min):
    """First frame index from which each fine stays in a box of diagonal <= delta until the end
    (and the run lasts >= t_min after it); len(times) (= never) for fines not trapped.
    pos: (nframes, n, 3) unwrapped positions."""
    nf = pos.shape[0]
    rev = pos[::-1]
    hi = np.maximum.accumulate(rev, axis=0)[::-1]
    lo = np.minimum.accumulate(rev, axis=0)[::-1]
    diag = np.sqrt(((hi - lo) ** 2).sum(axis=2))           # (nframes, n), non-increasing in k
    ok = (diag <= delta) & ((times[-1] - times)[:, None] >= t_min)
    first = np.where(ok.any(axis=0), ok.argmax(axis=0), nf)
    return first


def kaplan_meier(depth, trapped):
    """Survival curve P(depth reached >= dz without trapping).

    depth: (n,) trapping depth (trapped) or deepest depth reached (censored); trapped: bool.
    Returns (dz, P): the event depths and the survival just after each (a step function starting
    at P = 1 for dz <= the first event)."""
    depth = np.asarray(depth, float)
    trapped = np.asarray(trapped, bool)
    ev = np.unique(depth[trapped])
    P, s = [], 1.0
    for z in ev:
        at_risk = np.sum(depth >= z)
        d = np.sum(trapped & (depth == z))
        s *= 1.0 - d / at_risk
        P.append(s)
    return ev, np.array(P)


def trapping_depth(depth, trapped):
    """alpha of P_p = exp(-dz/alpha), censored exponential MLE over dz >= 0 (depths below 0, i.e.
    above the bed's plane, count as 0). Returns (alpha, stderr, n_trapped); inf if none trapped."""
    depth = np.clip(np.asarray(depth, float), 0.0, None)
    k = int(np.sum(trapped))
    if k == 0:
        return math.inf, math.inf, 0
    a = float(depth.sum() / k)
    return a, a / math.sqrt(k), k


def fit_alpha(dz, P, pmin=0.05):
    """Least-squares slope of ln P = -dz/alpha through the origin, points with P >= pmin, dz > 0."""
    dz = np.asarray(dz, float)
    P = np.asarray(P, float)
    m = (P >= pmin) & (P > 0) & (dz > 0)
    if m.sum() < 2:
        return math.inf
    y = np.log(P[m])
    slope = float(np.sum(dz[m] * y) / np.sum(dz[m] ** 2))
    return -1.0 / slope if slope < 0 else math.inf


# ----------------------------------------------------------------------------------- a run

def dt_from_log(log):
    """dt from the Step and Time columns of the thermo blocks, else None."""
    for blk in log["thermo"]:
        if "Step" in blk.cols and "Time" in blk.cols and len(blk.rows) >= 2:
            s = np.array(blk.column("Step"))
            t = np.array(blk.column("Time"))
            if s[-1] != s[0]:
                return float((t[-1] - t[0]) / (s[-1] - s[0]))
    return None


def thermo_series(log, col):
    """(steps, values) of a thermo column over all blocks (repeated steps once), or None."""
    st, va = [], []
    seen = set()
    for blk in log["thermo"]:
        if col in blk.cols and "Step" in blk.cols:
            for s, v in zip(blk.column("Step"), blk.column(col)):
                if s not in seen:
                    seen.add(s)
                    st.append(s)
                    va.append(v)
    if not st:
        return None
    return np.array(st), np.array(va)


def analyze_arrays(d, dt, R=10.0, D=D_BED, g=G, Rp=RP, tss=1.0, frac=0.3, delta_d=0.5, t_min=0.05,
                   nblocks=10, vbed=0.0, min_frames=10, t_relax=0.05):
    """Analyse a DumpArrays of the fines. vbed: bed centre-of-mass z-velocity to subtract."""
    res = {"R": R, "D": D, "g": g, "Rp": Rp, "notes": []}
    times = d.steps * dt
    nfr, n = d.data.shape[0], d.data.shape[1]
    res["nfines"], res["nframes"] = int(n), int(nfr)
    res["t_end"] = float(times[-1]) if nfr else math.nan
    per = [b.split()[2].startswith("p") if len(b.split()) == 3 else False for b in d.boundary]
    if any(per):
        k_in = per.index(True)
        L = float(d.box[k_in, 2, 1] - d.box[k_in, 2, 0])
        zlo = float(d.box[k_in, 2, 0])
    else:
        k_in = 0
        L = float(d.box[-1, 2, 1] - d.box[-1, 2, 0])
        zlo = float(d.box[-1, 2, 0])
        res["notes"].append("z never periodic: entry not detected, entry = first frame")
    res["t_entry"] = float(times[k_in])
    res["L"] = L
    t_ss = tss
    if res["t_end"] < 2 * tss:
        t_ss = res["t_entry"] + frac * (res["t_end"] - res["t_entry"])
        res["notes"].append(f"short run (t_end {res['t_end']:.3g} s < 2 tss): steady window from "
                            f"t = {t_ss:.3g} s (entry + {frac} of the rest)")
    t_ss = max(t_ss, res["t_entry"] + t_relax)
    res["tss"] = float(t_ss)
    pos = np.stack([d.col("xu"), d.col("yu"), d.col("zu")], axis=2)
    vel = np.stack([d.col("vx"), d.col("vy"), d.col("vz")], axis=2)
    vel[:, :, 2] -= vbed
    dfine = D / R
    kstar = trap_frames(pos, times, delta_d * dfine, t_min)
    trapped = kstar < nfr
    depth_all = (zlo + L) - pos[:, :, 2]                                  # (nframes, n)
    after = np.arange(nfr) >= k_in
    dmax = np.where(after[:, None], depth_all, -np.inf).max(axis=0)
    tdepth = np.where(trapped, depth_all[np.minimum(kstar, nfr - 1), np.arange(n)], dmax)
    res["n_trapped"] = int(trapped.sum())
    res["frac_trapped"] = float(trapped.mean()) if n else math.nan
    alpha, alpha_err, k = trapping_depth(tdepth, trapped)
    ez, P = kaplan_meier(tdepth, trapped)
    res["alpha"], res["alpha_err"] = alpha, alpha_err
    res["alpha_fit"] = fit_alpha(ez, P) if k else math.inf
    res["alpha_D"] = alpha / D
    res["Pp_dz"] = ez.tolist()
    res["Pp"] = P.tolist()
    win = np.where((times >= t_ss - 1e-12) & (times <= times[-1] - t_min + 1e-12))[0]
    win = win[win >= k_in]
    if len(win) == 0:
        win = np.where(times >= t_ss - 1e-12)[0]
        win = win[win >= k_in]
    res["nwin"] = int(len(win))
    if len(win) < min_frames:
        res["notes"].append(f"only {len(win)} frames in the steady window")
    if len(win) == 0:
        for key in ("vp", "vp_err", "vrms", "vrms_err", "vrms_z", "vp_disp"):
            res[key] = math.nan
        return res
    fr_idx = np.arange(nfr)[:, None]
    untr = fr_idx < kstar[None, :]                                        # (nframes, n)
    mvz, ms, msz, cnt = [], [], [], []
    W = untr[win]
    V = vel[win]
    nW = W.sum(axis=1)
    good = nW > 0
    vmean = (V * W[:, :, None]).sum(axis=(0, 1)) / max(W.sum(), 1)
    for j in np.where(good)[0]:
        w = W[j]
        vv = V[j][w]
        mvz.append(vv[:, 2].mean())
        dv = vv - vmean
        ms.append((dv ** 2).sum(axis=1).mean())
        msz.append((dv[:, 2] ** 2).mean())
        cnt.append(w.sum())
    m, e, nb = block_stats(mvz, nblocks)
    res["vp"], res["vp_err"], res["nblocks"] = -m, e, nb
    m2, e2, _ = block_stats(ms, nblocks)
    res["vrms"] = math.sqrt(m2)
    res["vrms_err"] = e2 / (2 * math.sqrt(m2)) if m2 > 0 else math.inf
    m2z, e2z, _ = block_stats(msz, nblocks)
    res["vrms_z"] = math.sqrt(m2z)
    res["vrms_z_err"] = e2z / (2 * math.sqrt(m2z)) if m2z > 0 else math.inf
    res["mean_untrapped"] = float(np.mean(cnt)) if cnt else 0.0
    ka, kb = win[0], win[-1]
    whole = kstar > kb
    if whole.any() and times[kb] > times[ka]:
        res["vp_disp"] = float(np.mean(pos[ka, whole, 2] - pos[kb, whole, 2]) / (times[kb] - times[ka]))
    else:
        res["vp_disp"] = math.nan
    for key in ("vp", "vp_err", "vrms", "vrms_err", "vp_disp"):
        res[key + "_s1"] = float(scale_gD(res[key], D, g))
        res[key + "_s2"] = float(scale_gD_R(res[key], R, D, g, Rp))
    res["sample_ids"] = d.ids[: min(n, 8)].tolist()
    return res


class RunInputError(Exception):
    """A run folder that cannot be analysed (missing file, missing parameter, too short)."""


def params_from_log_text(text):
    """The last `PARAMS: key value key value ...` line of a log as a dict of strings ({} if none)."""
    out = {}
    for line in text.splitlines():
        if line.startswith("PARAMS:"):
            t = line.split()[1:]
            out = dict(zip(t[0::2], t[1::2]))
    return out


def _param(name, given, params, src, conv=float):
    if given is not None:
        return conv(given)
    if name in params:
        try:
            return conv(params[name])
        except ValueError:
            raise RunInputError(f"{src}: PARAMS value of {name} is not a number: {params[name]!r}")
    where = "has no PARAMS line" if not params else f"has no {name} in its PARAMS line"
    raise RunInputError(f"{src} {where} (inputs/in.percolate and in.excited print one): "
                        f"give --{name} explicitly")


def analyze_run(rundir, dump=None, log="log.lammps", R=None, D=None, g=None, Rp=RP, tss=1.0,
                dt=None, **kw):
    """Analyse one run folder (its fines dump and log). Returns the result dict.
    R, D, g, dt: None = from the run's log (PARAMS line, Time column); RunInputError when a
    needed value is nowhere, a file is missing or the run is too short."""
    rundir = Path(rundir)
    logp = rundir / log
    text = logp.read_text(errors="replace") if logp.exists() else ""
    params = params_from_log_text(text)
    src = str(logp) if logp.exists() else f"{logp} (missing)"
    R = _param("R", R, params, src)
    D = _param("D", D, params, src)
    g = _param("g", g, params, src)
    if dump is None:
        dump = params.get("dump", "dump.fines")
    dpath = rundir / dump
    if not dpath.exists():
        raise RunInputError(f"{dpath}: no such dump (the fines' dump of the run; give --dump FILE)")
    try:
        d = lmpio.read_dump_arrays(dpath)
    except Exception as e:
        raise RunInputError(f"{dpath}: cannot be read as a dump of the fines: {e}")
    if d.data.shape[0] < 2:
        raise RunInputError(f"{dpath}: {d.data.shape[0]} frame(s); a run needs at least 2 (and a "
                            "steady window after the entry) to be analysed")
    for c in ("xu", "yu", "zu", "vx", "vy", "vz"):
        if c not in d.cols:
            raise RunInputError(f"{dpath}: no column {c} (the dump needs id type xu yu zu vx vy vz)")
    lg = lmpio.parse_log_text(text) if text else {"thermo": []}
    if dt is None:
        dt = dt_from_log(lg)
    if dt is None and "dt" in params:
        dt = float(params["dt"])
    if dt is None:
        raise RunInputError(f"{src}: no Step/Time thermo columns and no dt in PARAMS: give --dt")
    ser = thermo_series(lg, "v_vbz")          # excited bed: bed centre-of-mass z-velocity
    res = analyze_arrays(d, dt, R=R, D=D, g=g, Rp=Rp, tss=tss, **kw)
    if ser is not None:
        s, v = ser
        m = s * dt >= res["tss"]
        if m.any():
            vbed = float(v[m].mean())
            res = analyze_arrays(d, dt, R=R, D=D, g=g, Rp=Rp, tss=tss, vbed=vbed, **kw)
            res["vbed"] = vbed
            vr = thermo_series(lg, "v_vrmsb")
            if vr is not None:
                mm = vr[0] * dt >= res["tss"]
                res["vrms_bed"] = float(vr[1][mm].mean()) if mm.any() else math.nan
    res["dt"] = dt
    for k in ("en", "mu", "bed", "nfine", "tend", "seed", "E", "nu", "rho", "vexc"):
        if k in params:
            try:
                res.setdefault(k, float(params[k]) if k != "bed" else params[k])
            except ValueError:
                res.setdefault(k, params[k])
    res["dump"] = str(dump)
    return res


def _pm(v, e, fmt="{:.4g}"):
    if not math.isfinite(v):
        return "n/a"
    return fmt.format(v) + (" ± " + "{:.2g}".format(e) if math.isfinite(e) else " (no error: < 2 blocks)")


def summary_text(res):
    """The observables of one run in words and units."""
    mm = 1e3
    L = []
    head = f"R = D/d = {res['R']:g}"
    for k, name in (("en", "e_n"), ("mu", "mu")):
        if k in res:
            head += f", {name} = {res[k]:g}"
    L.append("Percolation observables (tools/percolation.py on " + res.get("dump", "the dump") + "): " + head +
             f", D = {res['D']*mm:g} mm, d = {res['D']/res['R']*mm:.4g} mm, dt = {res['dt']:.4g} s")
    L.append(f"  run: {res['nfines']} fines, {res['nframes']} frames to t = {res['t_end']:.4g} s; all inside "
             f"the bed at t = {res['t_entry']:.4g} s; steady window from t = {res['tss']:.4g} s "
             f"({res['nwin']} frames, {res.get('nblocks', 0)} blocks for the errors)")
    if math.isfinite(res.get("vp", math.nan)):
        L.append(f"  mean fall velocity of the untrapped fines   v_p   = {_pm(res['vp'], res['vp_err'])} m/s"
                 f"   v_p/sqrt(gD) = {_pm(res['vp_s1'], res['vp_err_s1'], '{:.4g}')}"
                 f"   v_p/sqrt(gD(1-Rp/R)) = {_pm(res['vp_s2'], res['vp_err_s2'], '{:.4g}')}")
        L.append(f"  RMS velocity fluctuation (3 components)     v_rms = {_pm(res['vrms'], res['vrms_err'])} m/s"
                 f"   v_rms/sqrt(gD) = {_pm(res['vrms_s1'], res['vrms_err_s1'], '{:.4g}')}"
                 f"   v_rms/sqrt(gD(1-Rp/R)) = {_pm(res['vrms_s2'], res['vrms_err_s2'], '{:.4g}')}")
    else:
        L.append("  v_p, v_rms: no frames in the steady window (run longer: -var tend)")
    L.append(f"  trapped fraction: {res['frac_trapped']:.4g} ({res['n_trapped']} of {res['nfines']} fines "
             "stay within half a diameter until the end)")
    if math.isfinite(res["alpha"]):
        L.append(f"  trapping depth alpha (P_p = exp(-dz/alpha)): {_pm(res['alpha']*mm, res['alpha_err']*mm)} mm"
                 f" = {_pm(res['alpha']/res['D'], res['alpha_err']/res['D'], '{:.4g}')} D"
                 + (f"  (least-squares fit of ln P_p: {res['alpha_fit']*mm:.4g} mm)"
                    if math.isfinite(res["alpha_fit"]) else "  (too few trapped fines for the least-squares fit)"))
    else:
        L.append("  trapping depth alpha: infinite (no fine trapped in this run)")
    for n in res.get("notes", []):
        L.append("  note: " + n)
    return "\n".join(L)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rundir")
    ap.add_argument("--dump", default=None, help="the fines' dump (default: from the log's PARAMS, else dump.fines)")
    ap.add_argument("--log", default="log.lammps")
    ap.add_argument("--R", type=float, default=None, help="size ratio D/d (default: from the log)")
    ap.add_argument("--D", type=float, default=None, help="bed sphere diameter [m] (default: from the log)")
    ap.add_argument("--g", type=float, default=None, help="gravity [m/s^2] (default: from the log)")
    ap.add_argument("--Rp", type=float, default=RP)
    ap.add_argument("--tss", type=float, default=1.0, help="steady state from this time [s] (default 1)")
    ap.add_argument("--dt", type=float, default=None, help="time step [s] (default: from the log)")
    ap.add_argument("--summary", action="store_true", help="print the observables in words and units")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    try:
        res = analyze_run(a.rundir, a.dump, a.log, R=a.R, D=a.D, g=a.g, Rp=a.Rp, tss=a.tss, dt=a.dt)
    except RunInputError as e:
        print(f"percolation.py: ERROR: {e}", file=sys.stderr)
        return 2
    if a.summary:
        print(summary_text(res))
    else:
        brief = {k: v for k, v in res.items() if k not in ("Pp", "Pp_dz")}
        print(json.dumps(brief, indent=1, default=float))
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
