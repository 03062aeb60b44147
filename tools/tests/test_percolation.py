"""Tests of the percolation-study tools: analysis on synthetic trajectories with known answers,
pore throats of a lattice, sweep resume logic, and end-to-end smoke runs of the study inputs
through the real LAMMPS (tiny settings, seconds)."""
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

TOOLS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(TOOLS))

import lmp_harness as H  # noqa: E402
import lmpio  # noqa: E402
import percolation as PA  # noqa: E402
import porethroat as PT  # noqa: E402
import sweep as SW  # noqa: E402

INPUTS = TOOLS.parent / "inputs"
D = 0.004


# ----------------------------------------------------------------------------------- helpers

def write_dump(path, steps, pos, vel, L, periodic_from=0, zhi_open=None, ids=None):
    """LAMMPS-style custom dump (id type x y z xu yu zu vx vy vz) of the given arrays."""
    nf, n, _ = pos.shape
    ids = np.arange(1, n + 1) if ids is None else ids
    with open(path, "w") as fh:
        for k in range(nf):
            per = k >= periodic_from
            zhi = L if per or zhi_open is None else zhi_open
            fh.write(f"ITEM: TIMESTEP\n{steps[k]}\nITEM: NUMBER OF ATOMS\n{n}\n")
            fh.write(f"ITEM: BOX BOUNDS pp pp {'pp' if per else 'ff'}\n")
            fh.write(f"0 {L:.17g}\n0 {L:.17g}\n0 {zhi:.17g}\n")
            fh.write("ITEM: ATOMS id type x y z xu yu zu vx vy vz\n")
            w = np.mod(pos[k], L) if per else pos[k]
            order = np.random.default_rng(k).permutation(n)      # unsorted rows on purpose
            for i in order:
                vals = [w[i, 0], w[i, 1], w[i, 2], *pos[k, i], *vel[k, i]]
                fh.write(f"{ids[i]} 2 " + " ".join(f"{float(x):.17g}" for x in vals) + "\n")


def write_log(path, dt, steps, params="R 10 D 0.004 g 9.81 en 0.5 mu 0.3 dump dump.fines"):
    with open(path, "w") as fh:
        fh.write("LAMMPS (22 Jul 2025 - Update 4)\n   Step          Time    \n")
        for s in steps:
            fh.write(f"{int(s)} {float(s * dt):.17g}\n")
        fh.write("Loop time of 1 on 1 procs for 10 steps with 1 atoms\n")
        if params is not None:
            fh.write(f"PARAMS: {params}\n")


# ----------------------------------------------------------------------------------- models

def test_models_and_scalings():
    assert PA.staircase_vp(0.0) == pytest.approx(math.sqrt(1.7 / 2))
    assert PA.staircase_vp(0.5) == pytest.approx(math.sqrt(0.85) * math.sqrt(0.5 / 1.5))
    assert PA.staircase_vp(1.0) == pytest.approx(0.0)
    assert PA.drude_vrms(0.0) == pytest.approx(math.sqrt(0.39) * 2 ** 0.25)
    assert PA.drude_vrms(0.9) == pytest.approx(math.sqrt(0.39) * (2 / 0.19) ** 0.25)
    v = math.sqrt(9.81 * D)
    assert PA.scale_gD(v) == pytest.approx(1.0)
    assert PA.scale_gD_R(v * math.sqrt(0.6), 10.0) == pytest.approx(1.0)
    assert math.isnan(PA.scale_gD_R(1.0, 3.0))


def test_collapse_cv():
    rows = [{"en": 0.5, "mu": 0, "R": R, "q": x} for R, x in ((7, 1.0), (10, 1.0), (20, 1.0))]
    rows += [{"en": 0.7, "mu": 0, "R": R, "q": x} for R, x in ((7, 1.0), (10, 2.0), (20, 3.0))]
    per, mean = PA.collapse_cv(rows, key="q")
    assert per[(0.5, 0)] == pytest.approx(0.0)
    assert per[(0.7, 0)] == pytest.approx(1.0 / 2.0)
    assert mean == pytest.approx(0.25)


def test_block_stats_iid():
    rng = np.random.default_rng(3)
    x = rng.normal(2.0, 1.0, 10000)
    m, e, nb = PA.block_stats(x, 10)
    assert nb == 10 and abs(m - 2.0) < 4 * e
    assert e == pytest.approx(0.01, rel=0.5)


# ----------------------------------------------------------------------------------- v_p, v_rms

def _fall(tmp_path, n=50, nf=200, dt=1e-6, every=1000, v=0.08, sigma=0.0, seed=1, entry=20):
    rng = np.random.default_rng(seed)
    L = 0.02
    steps = np.arange(nf) * every
    t = steps * dt
    x0 = rng.uniform(0, L, (n, 3))
    x0[:, 2] = L + 0.002
    pos = np.repeat(x0[None], nf, axis=0)
    pos[:, :, 2] -= v * t[:, None]
    vel = np.zeros((nf, n, 3))
    vel[:, :, 2] = -v
    if sigma:
        vel += rng.normal(0, sigma, vel.shape)
    write_dump(tmp_path / "dump.fines", steps, pos, vel, L, periodic_from=entry, zhi_open=L + 0.005)
    write_log(tmp_path / "log.lammps", dt, steps[::10])
    return t


def test_constant_velocity_fall(tmp_path):
    t = _fall(tmp_path)
    r = PA.analyze_run(tmp_path, R=10, tss=0.08)
    assert r["dt"] == pytest.approx(1e-6)
    assert r["t_entry"] == pytest.approx(t[20])
    assert r["tss"] == pytest.approx(0.08)
    assert r["nwin"] == np.sum((t >= 0.08 - 1e-12) & (t <= t[-1] - 0.05 + 1e-12))
    assert r["vp"] == pytest.approx(0.08, rel=1e-12)
    assert r["vp_disp"] == pytest.approx(0.08, rel=1e-9)
    assert r["vp_err"] == pytest.approx(0.0, abs=1e-15)
    assert r["vrms"] == pytest.approx(0.0, abs=1e-12)
    assert r["n_trapped"] == 0 and math.isinf(r["alpha"])
    assert r["vp_s1"] == pytest.approx(0.08 / math.sqrt(9.81 * D))
    assert r["vp_s2"] == pytest.approx(0.08 / math.sqrt(9.81 * D * 0.6))


def test_parameters_come_from_the_log(tmp_path):
    _fall(tmp_path)
    r = PA.analyze_run(tmp_path, tss=0.08)
    assert (r["R"], r["D"], r["g"], r["en"], r["mu"]) == (10, 0.004, 9.81, 0.5, 0.3)
    t = np.array(lmpio.read_dump_arrays(tmp_path / "dump.fines").steps) * 1e-6
    write_log(tmp_path / "log.lammps", 1e-6, (t[::10] / 1e-6).round(), params="R 15 D 0.004 g 9.81")
    r15 = PA.analyze_run(tmp_path, tss=0.08)
    assert r15["R"] == 15
    assert r15["vp_s2"] == pytest.approx(0.08 / math.sqrt(9.81 * D * (1 - 4 / 15)))
    text = PA.summary_text(r15)
    assert "R = D/d = 15" in text and "m/s" in text and "trapped fraction" in text and "alpha" in text


def test_refuses_to_guess(tmp_path, capsys):
    _fall(tmp_path)
    t = np.array(lmpio.read_dump_arrays(tmp_path / "dump.fines").steps)
    write_log(tmp_path / "log.lammps", 1e-6, t[::10], params=None)
    with pytest.raises(PA.RunInputError, match="no PARAMS line.*--R"):
        PA.analyze_run(tmp_path)
    assert PA.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("percolation.py: ERROR:") and "--R" in err[0]
    r = PA.analyze_run(tmp_path, R=10, D=0.004, g=9.81, tss=0.08)       # explicit values are used
    assert r["vp"] == pytest.approx(0.08, rel=1e-12)
    (tmp_path / "dump.fines").unlink()
    assert PA.main([str(tmp_path), "--R", "10", "--D", "0.004", "--g", "9.81"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such dump" in err[0]


def test_short_dump_is_one_clear_error(tmp_path, capsys):
    _fall(tmp_path)
    lines = (tmp_path / "dump.fines").read_text().splitlines(keepends=True)
    second = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")][1]
    (tmp_path / "dump.fines").write_text("".join(lines[:second]))
    assert PA.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "1 frame(s)" in err[0]


def test_short_run_window_is_scaled(tmp_path):
    t = _fall(tmp_path)
    r = PA.analyze_run(tmp_path, R=10)           # tss = 1 s default, run only 0.2 s long
    assert r["tss"] == pytest.approx(t[20] + 0.3 * (t[-1] - t[20]))
    assert any("short run" in n for n in r["notes"])


def test_gaussian_fluctuations(tmp_path):
    sigma = 0.05
    _fall(tmp_path, n=200, nf=300, sigma=sigma, seed=7)
    r = PA.analyze_run(tmp_path, R=10, tss=0.05)
    assert abs(r["vp"] - 0.08) < 4 * r["vp_err"]
    assert r["vrms"] == pytest.approx(math.sqrt(3) * sigma, rel=0.02)
    assert r["vrms_z"] == pytest.approx(sigma, rel=0.02)
    assert abs(r["vrms"] - math.sqrt(3) * sigma) < 5 * r["vrms_err"]


def test_exponential_trapping():
    """Fines fall at v until a depth drawn from Exp(alpha), then stop: alpha is recovered."""
    rng = np.random.default_rng(11)
    n, nf, dt, every, v, L = 2000, 400, 1e-6, 1000, 0.1, 0.02
    alpha = 0.004 * 2.5
    steps = np.arange(nf) * every
    t = steps * dt
    trap = rng.exponential(alpha, n)
    x0 = np.column_stack([rng.uniform(0, L, n), rng.uniform(0, L, n), np.full(n, L)])
    depth = np.minimum(v * t[:, None], trap[None, :])
    pos = np.repeat(x0[None], nf, axis=0)
    pos[:, :, 2] = L - depth
    vel = np.zeros((nf, n, 3))
    vel[:, :, 2] = np.where(v * t[:, None] < trap[None, :], -v, 0.0)
    data = np.concatenate([np.mod(pos, L), pos, vel], axis=2)      # x y z xu yu zu vx vy vz
    d = lmpio.DumpArrays(steps, np.tile([[0, L], [0, L], [0, L]], (nf, 1, 1)).astype(float), ["pp pp pp"] * nf,
                         ["x", "y", "z", "xu", "yu", "zu", "vx", "vy", "vz"], np.arange(1, n + 1), data)
    r = PA.analyze_arrays(d, dt, R=10, tss=0.0, t_min=0.02)
    # fines with trap depth > v (t_end - t_min) are censored (not seen as trapped)
    expect_trapped = np.sum(trap <= v * (t[-1] - 0.02))
    assert abs(r["n_trapped"] - expect_trapped) <= 0.01 * n + 5
    assert abs(r["alpha"] - alpha) < 3.5 * r["alpha_err"]
    assert r["alpha_fit"] == pytest.approx(alpha, rel=0.15)
    # v_p counts only untrapped fines: all of them fall at exactly v
    assert r["vp"] == pytest.approx(v, rel=1e-9)
    # the Kaplan-Meier curve follows exp(-dz/alpha)
    dz, P = np.array(r["Pp_dz"]), np.array(r["Pp"])
    m = P > 0.1
    assert np.max(np.abs(P[m] - np.exp(-dz[m] / alpha))) < 0.05


def test_kaplan_meier_censoring():
    depth = np.array([1.0, 2.0, 2.0, 3.0, 4.0])
    trapped = np.array([True, False, True, True, False])
    dz, P = PA.kaplan_meier(depth, trapped)
    assert dz.tolist() == [1.0, 2.0, 3.0]
    assert P.tolist() == pytest.approx([4 / 5, 4 / 5 * (1 - 1 / 4), 4 / 5 * 3 / 4 * (1 - 1 / 2)])
    a, e, k = PA.trapping_depth(depth, trapped)
    assert k == 3 and a == pytest.approx(12.0 / 3)


def test_trap_frames():
    times = np.arange(10) * 0.01
    pos = np.zeros((10, 2, 3))
    pos[:, 0, 2] = -np.minimum(times, 0.05)           # stops at frame 5
    pos[:, 1, 2] = -times                             # never stops
    k = PA.trap_frames(pos, times, delta=1e-6, t_min=0.02)
    assert k.tolist() == [5, 10]
    k = PA.trap_frames(pos, times, delta=1e-6, t_min=0.045)   # too close to the end: censored
    assert k.tolist() == [10, 10]


def test_read_dump_arrays_truncated(tmp_path):
    _fall(tmp_path, n=5, nf=4, entry=0)
    p = tmp_path / "dump.fines"
    txt = p.read_text()
    p.write_text(txt[: len(txt) - 40])                # the last frame is cut
    d = lmpio.read_dump_arrays(p)
    assert len(d) == 3 and d.ids.tolist() == [1, 2, 3, 4, 5]


# ----------------------------------------------------------------------------------- pore throats

def fcc(n, Dd=1.0, jitter=1e-7):
    a = Dd * math.sqrt(2)
    basis = np.array([[0, 0, 0], [.5, .5, 0], [.5, 0, .5], [0, .5, .5]])
    pts = np.array([(np.array([i, j, k]) + b) * a for i in range(n) for j in range(n) for k in range(n) for b in basis])
    pts += np.random.default_rng(1).normal(0, jitter, pts.shape)
    return pts, [[0, n * a]] * 3


def test_throats_fcc_lattice():
    """Close-packed FCC of touching spheres: 8 triangular windows per sphere between three
    touching spheres (throat (2/sqrt3 - 1) D, the classic R = 6.46) and 4 square windows of the
    octahedral holes ((sqrt2 - 1) D)."""
    pts, box = fcc(3)
    dt, faces = PT.throat_sizes(pts, np.full(len(pts), 1.0), box)
    assert len(dt) == 12 * len(pts)
    tri = np.isclose(dt, 2 / math.sqrt(3) - 1, atol=1e-5)
    sq = np.isclose(dt, math.sqrt(2) - 1, atol=1e-5)
    assert tri.sum() == 8 * len(pts) and sq.sum() == 4 * len(pts)
    c, h, peak = PT.throat_pdf(dt, bins=100)
    assert abs(peak - (2 / math.sqrt(3) - 1)) <= 0.01
    assert 1 / peak == pytest.approx(6.46, rel=0.07)


def test_throat_obtuse_triangle():
    # three unit spheres (r = 0.5) at the vertices of an obtuse triangle: the largest passing sphere
    # sits on the longest edge where it is equidistant from an end and the obtuse vertex
    A = np.array([[0.0, 0, 0]])
    B = np.array([[3.0, 0, 0]])
    C = np.array([[1.5, 0.5, 0]])
    rt = PT._throat_equal(A, B, C, 0.5)
    # point (x, 0) with x^2 = (x - 1.5)^2 + 0.25 -> x = 2.5/3
    x = 2.5 / 3
    assert rt[0] == pytest.approx(x - 0.5)
    g = PT._throat_general(A[0], B[0], C[0], 0.5, 0.5, 0.5, n=300)
    assert g == pytest.approx(x - 0.5, abs=5e-3)


def test_shipped_bed_throats():
    r = PT.bed_throats(INPUTS / "data" / "bed_small.data")
    assert r["natoms"] > 100 and r["phi"] == pytest.approx(0.60, abs=0.01)
    assert r["min_dt_over_D"] > 0.14                  # no strongly overlapping spheres
    assert 2.0 < r["Rp"] < 8.0


# ----------------------------------------------------------------------------------- sweep resume

def test_sweep_resume(tmp_path, monkeypatch):
    calls = []

    class Fake:
        def __init__(self, ok, cwd):
            self.ok, self.rc, self.wall, self.argv, self.cwd = ok, 0 if ok else 1, 0.01, ["fake"], cwd

        def error_tail(self):
            return "ERROR: fake"

    fail = set()

    def fake_run(engine, inp, cwd, variables, timeout=0):
        calls.append((engine, Path(cwd).name, dict(variables)))
        return Fake(Path(cwd).name not in fail, cwd)

    monkeypatch.setattr(SW.H, "run_program", fake_run)
    monkeypatch.setitem(SW.PRESETS, "t", {"doc": "", "bed": "shipped",
                                          "jobs": SW.grid("in.percolate", {"nfine": 5}, [("en", [0.3, 0.5, 0.7])], tss=0.1)})
    out = tmp_path / "sw"
    st = SW.run_sweep("t", "lammps", out, jobs=2, log=lambda m: None)
    assert len(calls) == 3 and all(st.values())
    calls.clear()
    SW.run_sweep("t", "lammps", out, jobs=2, log=lambda m: None)
    assert calls == []                                            # everything done: nothing reruns
    (out / "lammps" / "en0.5" / "done.json").unlink()
    SW.run_sweep("t", "lammps", out, jobs=1, log=lambda m: None)
    assert [c[1] for c in calls] == ["en0.5"]                     # resumes the missing one only
    calls.clear()
    fail.add("en0.7")
    SW.PRESETS["t"]["jobs"][2]["vars"]["nfine"] = 6               # changed variables -> rerun
    st = SW.run_sweep("t", "lammps", out, jobs=1, log=lambda m: None)
    assert [c[1] for c in calls] == ["en0.7"] and st[("lammps", "en0.7")] is None
    assert (out / "lammps" / "en0.7" / "failed.json").exists()
    calls.clear()
    fail.clear()
    SW.run_sweep("t", "lammps", out, jobs=1, log=lambda m: None)
    assert [c[1] for c in calls] == ["en0.7"]                     # failed jobs are retried
    rec = json.loads((out / "lammps" / "en0.7" / "done.json").read_text())
    assert rec["vars"]["nfine"] == "6"
    # provenance: the exact command, its folder and the commit of this checkout
    assert rec["command"] == "fake" and rec["cwd"] == str(out / "lammps" / "en0.7")
    assert len(rec["commit"].split("-")[0]) == 40 or rec["commit"].startswith("unknown")


def test_presets_from_file_and_command_line(tmp_path):
    # the shipped file holds the presets the study uses, with the same job tags as before
    assert [j["tag"] for j in SW.PRESETS["smoke"]["jobs"]] == ["R10_en0.5_mu0", "R10_en0.5_mu0.3"]
    assert SW.PRESETS["paper"]["bed"] == {"LD": 20, "dt": 2e-7, "tanneal": 2.0, "tgrow": 0.5}
    assert len(SW.PRESETS["paper"]["jobs"]) == 9 * 8 * 3
    f = tmp_path / "mine.toml"
    f.write_text('[grid2]\ninput = "in.percolate"\ntss = 0.1\nvars = { nfine = 5, tend = 0.2 }\n'
                 'grid = { en = [0.3, 0.7], mu = [0] }\nseeds = [1, 2]\n')
    P = SW.load_presets(f)
    jobs = P["grid2"]["jobs"]
    assert [j["tag"] for j in jobs] == ["en0.3_mu0_seed1", "en0.3_mu0_seed2", "en0.7_mu0_seed1", "en0.7_mu0_seed2"]
    assert jobs[3]["vars"] == {"nfine": 5, "tend": 0.2, "en": 0.7, "mu": 0, "seed": 2} and jobs[0]["tss"] == 0.1
    c = SW.preset_from_cli(["en=0.3,0.7", "mu=0"], ["nfine=5", "tend=0.2"], "in.percolate", 0.1, 0.05, "1,2")
    assert [(j["tag"], j["vars"]) for j in c["jobs"]] == [(j["tag"], j["vars"]) for j in jobs]
    f.write_text('[bad]\ninput = "in.percolate"\ntss = 0.1\ngird = { en = [0.3] }\n')
    with pytest.raises(SystemExit, match="unknown key.*gird"):
        SW.load_presets(f)


# ----------------------------------------------------------------------------------- end to end

ENGINES = ["lammps", "lmp-rs"]


def _run(engine, inp, cwd, variables, timeout=300):
    if engine == "lmp-rs" and H.find_lmp_rs() is None:
        pytest.skip("lmp-rs is not built (cargo build --release)")
    r = H.run_program(engine, inp, cwd, variables, timeout=timeout)
    assert r.ok, r.error_tail()
    return r


@pytest.mark.parametrize("engine", ENGINES)
def test_smoke_in_bed(tmp_path, engine):
    _run(engine, INPUTS / "in.bed", tmp_path, {"LD": 3, "tgrow": 0.01, "nchunk": 10, "tanneal": 0.005, "out": "bed.data"})
    b = lmpio.read_data_atoms(tmp_path / "bed.data")
    assert len(b["x"]) == round(0.6 * 27 * 6 / math.pi)
    assert np.allclose(b["diameter"], 0.004)
    lg = lmpio.read_log(tmp_path / "log.lammps")
    assert not lg["errors"]


def _check_percolation_run(tmp_path, nfine):
    import re
    lg = lmpio.read_log(tmp_path / "log.lammps")
    assert not lg["errors"]
    text = (tmp_path / "log.lammps").read_text()
    m = re.search(r"^ENTRY: (\d+) fines inside the bed, (\d+) parked", text, re.M)
    assert m, "no ENTRY line"
    ninside, npark = int(m.group(1)), int(m.group(2))
    assert ninside + npark == nfine and npark <= nfine // 10
    nbed = len(lmpio.read_data_atoms(INPUTS / "data" / "bed_small.data")["x"])
    nhalo = int(re.search(r"^(\d+) atoms in group halo$", text, re.M).group(1))
    assert nbed <= nhalo < 2 * nbed                              # full lower halo + a few on top
    atoms = [a for blk in lg["thermo"] for a in blk.column("Atoms")]
    assert set(atoms) == {nbed + nhalo + nfine}                   # no lost atoms
    d = lmpio.read_dump_arrays(tmp_path / "dump.fines")
    per = [b.split()[2] == "pp" for b in d.boundary]
    assert any(per) and not per[0]
    k = per.index(True)
    L = d.box[k, 2, 1]
    z = d.col("z")[k + 1:]
    moving = d.col("type")[k + 1:] == 2
    assert z[moving].min() > -1e-3 and z[moving].max() < L + 1e-3   # all fines inside the bed after entry
    return PA.analyze_run(tmp_path, R=10)


@pytest.mark.parametrize("engine", ENGINES)
def test_smoke_in_percolate(tmp_path, engine):
    _run(engine, INPUTS / "in.percolate", tmp_path,
            {"bed": INPUTS / "data" / "bed_small.data", "nfine": 20, "tend": 0.25, "tdump": 0.004})
    r = _check_percolation_run(tmp_path, 20)
    assert r["vp"] > 0 and r["vp_disp"] > 0
    assert 0.05 < r["vp_s1"] < 2.0 and r["vrms"] > 0


@pytest.mark.parametrize("engine", ENGINES)
def test_smoke_in_excited(tmp_path, engine):
    _run(engine, INPUTS / "in.excited", tmp_path,
            {"bed": INPUTS / "data" / "bed_small.data", "nfine": 20, "tend": 0.25, "tdump": 0.004})
    r = _check_percolation_run(tmp_path, 20)
    assert "vbed" in r and abs(r["vbed"]) < 0.05 and r["vrms_bed"] > 0
    assert math.isfinite(r["vp"])


def test_excited_input_is_generated():
    import make_excited_input
    assert make_excited_input.main(["--check"]) == 0


def test_inputs_document_every_variable():
    """Every `variable NAME index` of the study inputs is listed in the script's header."""
    import re
    for name in ("in.bed", "in.percolate", "in.excited"):
        text = (INPUTS / name).read_text()
        header = "\n".join(l for l in text.splitlines() if l.startswith("#"))
        for v in re.findall(r"^variable\s+(\S+)\s+index", text, re.M):
            assert re.search(rf"#\s+{re.escape(v)}\b|\b{re.escape(v)}\b", header), (name, v)
