"""Pore-throat sizes of a sphere bed by Delaunay triangulation (scipy.spatial.Delaunay).

Definition: the bed's sphere centres (with their periodic images within `pad` of the box) are
triangulated; every triangular face of the tetrahedralisation joins three touching-or-near
spheres and is a window between two pores. The throat of a face is the largest sphere that can
pass through the triangle between the three spheres: its centre lies in the (closed) triangle of
the three centres and it touches at least one of them, so its radius is

    r_t = max over points P of the triangle of  min_i (|P - c_i| - r_i).

For equal radii and an acute (or right) triangle the optimum is the circumcentre
(r_t = circumradius - r); for an obtuse triangle it lies on the longest edge (where the bisector
of one of the other edges crosses it). Unequal radii are handled by a small numerical search.
Each face is counted once: faces of the periodic copy are kept only when their centroid lies in
the primary box [lo, hi)^3. Throat diameter d_t = 2 r_t (negative when the three spheres
overlap). The PDF is a histogram of d_t / D; its peak d_peak gives Rp = D / d_peak, the size ratio
above which a fine of diameter D/R fits the most common throat.

CLI: python tools/porethroat.py BED.data [--bins 60] [--png throat.png] [--json out.json]
"""
import argparse
import itertools
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lmpio  # noqa: E402


def periodic_images(x, radii, box, pad, periodic=(True, True, True)):
    """Centres plus their images within pad of the box. Returns (X, radii, index into x)."""
    box = np.asarray(box, float)
    Ls = box[:, 1] - box[:, 0]
    pts, rad, idx = [x], [radii], [np.arange(len(x))]
    shifts = [(-1, 0, 1) if periodic[k] else (0,) for k in range(3)]
    for s in itertools.product(*shifts):
        if s == (0, 0, 0):
            continue
        y = x + np.array(s) * Ls
        m = np.all((y >= box[:, 0] - pad) & (y <= box[:, 1] + pad), axis=1)
        pts.append(y[m])
        rad.append(radii[m])
        idx.append(np.nonzero(m)[0])
    return np.concatenate(pts), np.concatenate(rad), np.concatenate(idx)


def _throat_equal(A, B, C, r):
    """Vectorised throat radius for equal radii r; A, B, C: (n, 3)."""
    a = np.linalg.norm(B - C, axis=1)
    b = np.linalg.norm(C - A, axis=1)
    c = np.linalg.norm(A - B, axis=1)
    # circumradius
    s = 0.5 * (a + b + c)
    area = np.sqrt(np.clip(s * (s - a) * (s - b) * (s - c), 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        Rc = a * b * c / (4.0 * area)
    out = Rc - r
    # obtuse triangles: centre on the longest edge
    L = np.stack([a, b, c], axis=1)
    j = np.argmax(L, axis=1)
    lmax = L[np.arange(len(L)), j]
    others2 = (L ** 2).sum(axis=1) - lmax ** 2
    obtuse = lmax ** 2 > others2 * (1 + 1e-12)
    if obtuse.any():
        for k in np.nonzero(obtuse)[0]:
            P = [A[k], B[k], C[k]]
            # longest edge opposite vertex j: endpoints u, v; opposite vertex w
            w = P[j[k]]
            u, v = [P[i] for i in range(3) if i != j[k]]
            best = -np.inf
            e = v - u
            ee = e @ e
            for q in (u, v):
                # point on edge u-v equidistant from q and w: |P-q| = |P-w|, P = u + t e
                dq, dw = u - q, u - w
                den = 2.0 * (e @ (dq - dw))
                if abs(den) < 1e-300:
                    continue
                t = ((dw @ dw) - (dq @ dq)) / den
                t = min(max(t, 0.0), 1.0)
                Pt = u + t * e
                m = min(np.linalg.norm(Pt - u), np.linalg.norm(Pt - v), np.linalg.norm(Pt - w))
                best = max(best, m)
            if ee > 0:
                out[k] = best - r
    return out


def _throat_general(A, B, C, ra, rb, rc, n=40):
    """Throat radius for unequal radii by a grid search over barycentric coordinates + refine."""
    best = -np.inf
    lam = np.linspace(0, 1, n + 1)
    for l1 in lam:
        for l2 in lam[: int(round((1 - l1) * n)) + 1]:
            P = l1 * A + l2 * B + (1 - l1 - l2) * C
            m = min(np.linalg.norm(P - A) - ra, np.linalg.norm(P - B) - rb, np.linalg.norm(P - C) - rc)
            best = max(best, m)
    return best


def throat_sizes(x, diameter, box, periodic=(True, True, True), pad=None):
    """Throat diameters (one per Delaunay face of the periodic bed). Returns (d_t, faces)."""
    from scipy.spatial import Delaunay
    x = np.asarray(x, float)
    radii = 0.5 * np.asarray(diameter, float)
    box = np.asarray(box, float)
    if pad is None:
        pad = 3.0 * float(np.max(diameter))
    # wrap into the box
    Ls = box[:, 1] - box[:, 0]
    for k in range(3):
        if periodic[k]:
            x[:, k] = box[k, 0] + np.mod(x[:, k] - box[k, 0], Ls[k])
    X, Rr, _ = periodic_images(x, radii, box, pad, periodic)
    tri = Delaunay(X)
    S = np.sort(tri.simplices, axis=1)
    faces = np.concatenate([S[:, [0, 1, 2]], S[:, [0, 1, 3]], S[:, [0, 2, 3]], S[:, [1, 2, 3]]])
    faces = np.unique(faces, axis=0)
    cen = X[faces].mean(axis=1)
    keep = np.all((cen >= box[:, 0]) & (cen < box[:, 1]), axis=1)
    faces = faces[keep]
    A, B, C = X[faces[:, 0]], X[faces[:, 1]], X[faces[:, 2]]
    ra, rb, rc = Rr[faces[:, 0]], Rr[faces[:, 1]], Rr[faces[:, 2]]
    if np.allclose(Rr, Rr[0]):
        rt = _throat_equal(A, B, C, Rr[0])
    else:
        rt = np.array([_throat_general(A[k], B[k], C[k], ra[k], rb[k], rc[k]) for k in range(len(A))])
    return 2.0 * rt, faces


def throat_pdf(dt_over_D, bins=60, range_=(0.0, 1.0)):
    """Histogram density of d_t/D. Returns (centres, density, peak)."""
    h, e = np.histogram(dt_over_D, bins=bins, range=range_, density=True)
    c = 0.5 * (e[1:] + e[:-1])
    # smoothed peak: 3-bin running mean
    hs = np.convolve(h, np.ones(3) / 3.0, mode="same")
    return c, h, float(c[int(np.argmax(hs))])


def bed_throats(path, bins=60):
    """Throat statistics of a data file: dict with d_t/D values, PDF, peak, Rp."""
    b = lmpio.read_data_atoms(path)
    D = float(np.mean(b["diameter"]))
    dt, faces = throat_sizes(b["x"], b["diameter"], b["box"])
    u = dt / D
    c, h, peak = throat_pdf(u, bins)
    L = np.array(b["box"])
    phi = float(np.sum(np.pi / 6 * b["diameter"] ** 3) / np.prod(L[:, 1] - L[:, 0]))
    return {"file": str(path), "natoms": int(len(b["x"])), "D": D, "phi": phi, "nfaces": int(len(u)),
            "dt_over_D": u.tolist(), "pdf_x": c.tolist(), "pdf": h.tolist(), "peak_dt_over_D": peak,
            "Rp": 1.0 / peak if peak > 0 else math.inf, "mean_dt_over_D": float(np.mean(u)),
            "min_dt_over_D": float(np.min(u)), "median_dt_over_D": float(np.median(u))}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data")
    ap.add_argument("--bins", type=int, default=60)
    ap.add_argument("--png", default=None)
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    r = bed_throats(a.data, a.bins)
    brief = {k: v for k, v in r.items() if k not in ("dt_over_D", "pdf_x", "pdf")}
    print(json.dumps(brief, indent=1))
    if a.json:
        Path(a.json).write_text(json.dumps(r))
    if a.png:
        import study_figures
        study_figures.fig_throat_pdf([r], a.png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
