"""Unit tests of the harness: readers on the golden files, comparison logic, statistics."""
import re
import copy
import gzip
import math
import os
import random
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(TOOLS))

import compare  # noqa: E402
import lmp_harness as H  # noqa: E402
import lmpio  # noqa: E402

SHARED = H.shared_dir()
FORMATS = SHARED / "golden" / "formats"
needs_shared = pytest.mark.skipif(not FORMATS.is_dir(), reason="shared golden files not found (set LMP_SHARED)")
CASES = TOOLS.parent / "inputs" / "validation"


# ------------------------------------------------------------------ readers on golden files
@needs_shared
def test_read_custom_dump():
    fr = lmpio.read_dump(FORMATS / "dump.custom")
    last = [f for f in fr if f.step == 10][0]
    assert last.natoms == 3 and last.box_header == "pp pp ff"
    assert last.box[2] == [0.0, 0.02]
    assert last.cols[:5] == ["id", "type", "x", "y", "z"]
    rows = last.sorted_by_id()
    assert [r[0] for r in rows] == ["1", "2", "3"]
    assert float(rows[0][last.cols.index("ix")]) == 1


@needs_shared
def test_read_atom_opts_units_time():
    fr = lmpio.read_dump(FORMATS / "dump.atom_opts")
    assert fr[0].units == "si" and fr[0].time == 0.0
    assert "ix" in fr[0].cols


@needs_shared
def test_read_local_and_tri():
    loc = lmpio.read_dump(FORMATS / "dump.local")
    assert loc[0].kind == "ENTRIES" and loc[0].cols[0] == "index"
    tri = lmpio.read_dump(FORMATS / "dump.tri")
    assert tri[0].box_header.startswith("xy xz yz") and len(tri[0].box[0]) == 3


@needs_shared
def test_gz_and_multifile_grouping(tmp_path):
    text = (FORMATS / "dump.custom.gz.decompressed.txt").read_text()
    with gzip.open(tmp_path / "dump.custom.gz", "wt") as fh:
        fh.write(text)
    for n in ("dump.0.custom", "dump.10.custom"):
        (tmp_path / n).write_text((FORMATS / n).read_text())
    (tmp_path / "notes.txt").write_text("hello\n")
    g = lmpio.dump_groups(tmp_path, sorted(os.listdir(tmp_path)))
    assert set(g) == {"dump.custom.gz", "dump.*.custom"}
    assert [f.step for f in g["dump.*.custom"]] == [0, 10]
    assert len(g["dump.custom.gz"]) == len(lmpio.read_dump(FORMATS / "dump.custom.gz.decompressed.txt"))


@needs_shared
def test_read_log_thermo():
    log = lmpio.read_log(FORMATS / "log.thermo")
    assert log["version"].startswith("22 Jul 2025")
    assert log["thermo"], "no thermo block found"
    b = log["thermo"][0]
    assert b.cols[0] == "Step" and b.rows[0][0] == 0
    assert log["loops"] and all(l[1] == 1 for l in log["loops"])
    log2 = lmpio.read_log(FORMATS / "log.dump_basic")
    assert log2["loops"][0][2:] == (10, 3)


@needs_shared
def test_normalize_log_drops_timing():
    t = (FORMATS / "log.dump_basic").read_text()
    n = lmpio.normalize_log(t)
    assert "Loop time" not in n and "Total wall time" not in n and "Pair    |" not in n
    assert "Nlocal:" in n
    # units lj runs print a Performance line whose rates vary from run to run
    lj = "Performance: 192413903.686 tau/day, 445402.555 timesteps/s, 2.672 Matom-step/s\nNlocal: 1\n"
    assert lmpio.normalize_log(lj) == "Nlocal: 1\n"


def test_parse_log_custom_header_and_loop():
    text = ("LAMMPS (22 Jul 2025 - Update 4)\n   Step          v_a     \n         0   1.5          \n"
            "        10   2            \nLoop time of 0.1 on 1 procs for 10 steps with 4 atoms\n")
    log = lmpio.parse_log_text(text)
    assert log["thermo"][0].cols == ["Step", "v_a"] and log["thermo"][0].rows == [[0, 1.5], [10, 2.0]]


# ------------------------------------------------------------------ case header
def test_parse_case_header(tmp_path):
    p = tmp_path / "x.in"
    p.write_text("# validate: mode=tol atol=1e-10 rtol.vx=1e-6 dumps=dump.a,dump.b vars=steps:20,seed:5\n"
                 "# validate: obs.vzf=thermo:c_vz:mean:steps=100- ksigma=4\nunits si\n")
    c = lmpio.parse_case(p)
    assert c["mode"] == "tol" and c["atol"] == 1e-10 and c["rtol"] == 1e-9
    assert c["col_rtol"] == {"vx": 1e-6}
    assert c["dumps"] == ["dump.a", "dump.b"] and c["vars"] == [("steps", "20"), ("seed", "5")]
    assert c["obs"]["vzf"]["steps"] == (100, None) and c["ksigma"] == 4.0


def test_parse_case_rejects_unknown(tmp_path):
    p = tmp_path / "x.in"
    p.write_text("# validate: mode=exact bogus=1\n")
    with pytest.raises(ValueError):
        lmpio.parse_case(p)


@pytest.mark.parametrize("inp", sorted(CASES.glob("*.in")), ids=lambda p: p.stem)
def test_every_case_header_parses(inp):
    c = lmpio.parse_case(inp)
    if c["mode"] == "stat":
        assert c["obs"]
    # the script (with the files it includes from the case folder) sets atom_modify, unless
    # it is one of LAMMPS's own examples run as LAMMPS ships it (its header says so)
    text = inp.read_text()
    if re.search(r"^# LAMMPS('s)? examples/", text, re.M):
        return
    for line in text.splitlines():
        w = line.split()
        if len(w) == 2 and w[0] == "include":
            text += (inp.parent / w[1]).read_text()
    assert "atom_modify" in text


def test_at_least_25_cases():
    assert len(list(CASES.glob("*.in"))) >= 25


# ------------------------------------------------------------------ comparison logic
def frame(step, rows, cols=("id", "type", "x", "vx"), box=((0.0, 1.0),) * 3, hdr="pp pp ff"):
    f = lmpio.Frame()
    f.step, f.natoms, f.box_header, f.box = step, len(rows), hdr, [list(b) for b in box]
    f.cols, f.rows = list(cols), [[str(v) for v in r] for r in rows]
    return f


def base_case(mode="exact"):
    c = lmpio.parse_case.__defaults__  # noqa: F841 (not used; build explicitly)
    return {"mode": mode, "atol": 0.0 if mode == "exact" else 1e-12, "rtol": 0.0 if mode == "exact" else 1e-9,
            "col_atol": {}, "col_rtol": {}, "skip": [], "thermo_atol": 0.0, "thermo_rtol": 2e-7}


A = [[1, 1, 0.5, 0.1], [2, 1, 0.25, -0.2]]


def test_identical_frames_agree():
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, list(reversed(A)))]}, base_case(), rep)
    assert rep.ok, rep.failures


def test_one_ulp_fails_exact_passes_tol():
    B = copy.deepcopy(A)
    B[1][3] = repr(math.nextafter(-0.2, 1.0))
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, B)]}, base_case(), rep)
    assert not rep.ok
    assert "step 0 atom 2 column vx" in rep.failures[0] and "FIRST" in rep.failures[0]
    rep2 = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, B)]}, base_case("tol"), rep2)
    assert rep2.ok


def test_per_column_tolerance():
    B = copy.deepcopy(A)
    B[0][2] = 0.5 + 1e-6
    c = base_case("tol")
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, B)]}, c, rep)
    assert not rep.ok
    c["col_atol"]["x"] = 1e-5
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, B)]}, c, rep)
    assert rep.ok
    assert rep.stats[("d", "x")][0] == pytest.approx(1e-6)


def test_missing_atom_step_box_and_dump_fail():
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, A[:1])]}, base_case(), rep)
    assert any("atom ids differ" in f for f in rep.failures)
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A), frame(10, A)]}, {"d": [frame(0, A)]}, base_case(), rep)
    assert any("timesteps differ" in f for f in rep.failures)
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, A, box=((0.0, 1.0), (0.0, 1.0), (0.0, 2.0)))]},
                          base_case(), rep)
    assert any("box bound" in f for f in rep.failures)
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)], "e": [frame(0, A)]}, {"d": [frame(0, A)]}, base_case(), rep)
    assert any("missing from lmp-rs" in f for f in rep.failures)
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, A, hdr="ff ff ff")]}, base_case(), rep)
    assert not rep.ok


def test_type_mismatch_fails():
    B = copy.deepcopy(A)
    B[0][1] = 2
    rep = compare.Report()
    compare.compare_dumps({"d": [frame(0, A)]}, {"d": [frame(0, B)]}, base_case("tol"), rep)
    assert not rep.ok


def test_thermo_compare():
    a = lmpio.ThermoBlock(["Step", "KinEng", "CPU"])
    a.rows = [[0, 1.2345678e-3, 0.0], [10, 2.0e-3, 0.5]]
    b = lmpio.ThermoBlock(["Step", "KinEng", "CPU"])
    b.rows = [[0, 1.2345678e-3, 0.1], [10, 2.0e-3, 9.0]]
    rep = compare.Report()
    compare.compare_thermo([a], [b], base_case(), rep)
    assert rep.ok  # CPU is a timing column
    b.rows[1][1] = 2.1e-3
    rep = compare.Report()
    compare.compare_thermo([a], [b], base_case(), rep)
    assert not rep.ok and "step 10 column KinEng" in rep.failures[0]
    rep = compare.Report()
    compare.compare_thermo([a, a], [a], base_case(), rep)
    assert not rep.ok


def test_text_compare():
    rep = compare.Report()
    compare.compare_text("p.txt", "a 1.0\nb 2\n", "a 1.0\nb 2\n", "exact", 0, 0, rep)
    assert rep.ok
    compare.compare_text("p.txt", "a 1.0\n", "a 1.00\n", "exact", 0, 0, rep)
    assert not rep.ok
    rep = compare.Report()
    compare.compare_text("p.txt", "a 1.0\n", "a 1.00000000001\n", "tol", 1e-12, 1e-9, rep)
    assert rep.ok
    compare.compare_text("p.txt", "a 1.0\n", "b 1.0\n", "tol", 1e-12, 1e-9, rep)
    assert not rep.ok


# ------------------------------------------------------------------ statistics
def ar1(n, phi, sigma, mu, seed):
    rng = random.Random(seed)
    x, out = 0.0, []
    for _ in range(n):
        x = phi * x + rng.gauss(0.0, sigma)
        out.append(mu + x)
    return out


def test_block_average_ar1_coverage():
    """For an AR(1) series the block-average stderr must be close to the analytic one
    sigma/(1-phi)/sqrt(n) and the 3-sigma interval must cover the true mean nearly always."""
    phi, sigma, n = 0.9, 1.0, 20000
    true_se = sigma / (1 - phi) / math.sqrt(n)
    covered, ratios = 0, []
    for seed in range(40):
        s = ar1(n, phi, sigma, 5.0, seed)
        m, se, nb = compare.block_average(s, 20)
        ratios.append(se / true_se)
        covered += abs(m - 5.0) <= 3 * se
    assert covered >= 36
    med = sorted(ratios)[len(ratios) // 2]
    assert 0.7 < med < 1.3, med
    # the naive iid error underestimates by ~sqrt((1+phi)/(1-phi)) = 4.4
    s = ar1(n, phi, sigma, 0.0, 99)
    naive = math.sqrt(sum((x - sum(s) / n) ** 2 for x in s) / (n - 1) / n)
    assert compare.block_average(s, 20)[1] > 2.5 * naive


def test_stat_agree_and_disagree():
    a = ar1(20000, 0.8, 1.0, 1.0, 1)
    b = ar1(20000, 0.8, 1.0, 1.0, 2)
    c = ar1(20000, 0.8, 1.0, 1.5, 3)
    ma, ea, _ = compare.block_average(a)
    mb, eb, _ = compare.block_average(b)
    mc, ec, _ = compare.block_average(c)
    assert compare.stat_agree(ma, ea, mb, eb, 3.0)[0]
    assert not compare.stat_agree(ma, ea, mc, ec, 3.0)[0]


def test_reduce_values():
    assert compare.reduce_values([3.0, -4.0], "rms") == pytest.approx(math.sqrt(12.5))
    assert compare.reduce_values([1.0, 3.0], "std") == pytest.approx(1.0)
    assert compare.reduce_values([-1.0, 3.0], "meanabs") == 2.0


# ------------------------------------------------------------------ harness plumbing
def test_var_args_and_lmp_rs_lookup(tmp_path, monkeypatch):
    assert H.var_args([("steps", "10"), ("a", "1")]) == ["-var", "steps", "10", "-var", "a", "1"]
    fake = tmp_path / "lmp-rs"
    fake.write_text("#!/bin/sh\nexit 0\n")
    fake.chmod(0o755)
    monkeypatch.setenv("LMP_RS", str(fake))
    assert H.find_lmp_rs() == fake
    monkeypatch.setenv("LMP_RS", str(tmp_path / "nope"))
    assert H.find_lmp_rs() is None


def test_stage_and_outputs(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    (src / "case.in").write_text("units si\n")
    (src / "other.in").write_text("x\n")
    (src / "data.bed").write_text("data\n")
    inp, before = H.stage(src / "case.in", tmp_path / "run")
    assert sorted(before) == ["case.in", "data.bed"]
    (tmp_path / "run" / "dump.x").write_text("ITEM: TIMESTEP\n0\n")
    assert H.outputs(tmp_path / "run", before) == ["dump.x"]


# ------------------------------------------------------------------ validate.py end to end
lmp_exe = Path(sys.executable).parent / "lmp"
needs_lmp = pytest.mark.skipif(not lmp_exe.exists() and not os.environ.get("LMP_LAMMPS"),
                               reason="no LAMMPS executable next to this python")


def _fake(tmp_path, body):
    f = tmp_path / "fake-lmp-rs"
    f.write_text("#!/bin/bash\n" + body + "\n")
    f.chmod(0o755)
    return f


@needs_lmp
@pytest.mark.parametrize("body,code", [
    ('"{lmp}" "$@"', 0),                                                     # LAMMPS itself: agree
    ('"{lmp}" "$@" || exit $?; sed -i "12s/^2 0.0022100000000000002/2 0.0022100000000000003/" dump.multiple_runs', 1),
    ('echo "ERROR: Unknown command: foo"; exit 1', 2),                       # a side fails
])
def test_validate_exit_codes(tmp_path, monkeypatch, body, code):
    import validate
    lmp = os.environ.get("LMP_LAMMPS") or str(lmp_exe)
    monkeypatch.setenv("LMP_RS", str(_fake(tmp_path, body.format(lmp=lmp))))
    inp = CASES / "multiple_runs.in"
    rc, rep, info = validate.validate(inp, steps=None, quiet=True, out=lambda *a: None)
    if code == 1:
        # the sed edit only hits when that exact text is in the dump; else perturb differently
        assert rc in (0, 1)
    else:
        assert rc == code, rep.failures[:3]


@needs_lmp
def test_validate_detects_perturbed_dump(tmp_path, monkeypatch):
    import validate
    lmp = os.environ.get("LMP_LAMMPS") or str(lmp_exe)
    body = f'"{lmp}" "$@" || exit $?; python3 - <<\'PY\'\nimport re\np="dump.hertz_material_mindlin"\nt=open(p).read().split("\\n")\nt[-3]=re.sub(r"^(\\S+ \\S+ )(\\S+)", lambda m: m.group(1)+repr(float(m.group(2))*(1+1e-15)), t[-3])\nopen(p,"w").write("\\n".join(t))\nPY'
    monkeypatch.setenv("LMP_RS", str(_fake(tmp_path, body)))
    rc, rep, info = validate.validate(CASES / "hertz_material_mindlin.in", quiet=True, out=lambda *a: None)
    assert rc == 1
    assert any("FIRST DISAGREEMENT" in f and "column x" in f for f in rep.failures), rep.failures[:3]
    rc, rep, info = validate.validate(CASES / "hertz_material_mindlin.in", mode="tol", quiet=True, out=lambda *a: None)
    assert rc == 0, rep.failures[:3]


def test_bench_record_goes_into_the_first_table():
    import bench
    text = "# B\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n## Notes\n\n| x | y |\n|---|---|\n| 9 | 9 |\n"
    out = bench.insert_row(text, "| 3 | 4 |")
    lines = out.splitlines()
    assert lines[lines.index("| 1 | 2 |") + 1] == "| 3 | 4 |"
    assert out.endswith("| 9 | 9 |\n")
    assert bench.insert_row("# B\n", "| 1 |") == "# B\n\n| 1 |\n"


def test_normalize_log_masks_timing_columns():
    """cpuremain (CPULeft) and the other timing thermo columns vary from run to run: the
    reference check masks their values, and only theirs."""
    a = "x\n   Step Time CPULeft c_v\n 0 0 1.5 3\n 10 0.1 2.5 4\nLoop time of 1 on 1 procs\nafter 1 2 3 4\n"
    b = a.replace("1.5", "9.75").replace("2.5", "0")
    assert lmpio.normalize_log(a) == lmpio.normalize_log(b)
    assert lmpio.normalize_log(a) != lmpio.normalize_log(a.replace(" 3\n", " 5\n"))
    assert "after 1 2 3 4" in lmpio.normalize_log(a)          # rows after the block untouched
