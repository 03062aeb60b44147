"""The granular sweep example inputs/in.sweep_en (4 cases over e_n shared by 2 partitions via
uloop/universe variables) through the real LAMMPS (`mpiexec -np 2 lmp -partition 2x1`, the
mpiexec of the venv's `lammps[mpi]` wheel) and lmp-rs (`-partition 2x1`, and one world): every
case's dump must agree bitwise whichever partition ran it; the universe log must hand out the
same set of values. Which partition took which case depends on timing in both programs and is
not compared."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(TOOLS))

import lmp_harness as H  # noqa: E402

INPUT = TOOLS.parent / "inputs" / "in.sweep_en"
CASES = 4


def _mpiexec():
    p = Path(sys.executable).parent / "mpiexec"
    return p if p.exists() and os.access(p, os.X_OK) else None


def _run(argv, cwd):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(argv, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=300)
    out = p.stdout.decode(errors="replace")
    assert p.returncode == 0, f"{argv} failed:\n{out[-3000:]}"
    return out


def _check_universe(d, out, nworlds):
    """Universe screen/log of a partitioned sweep: header, each value handed out once."""
    ulog = (d / "log.lammps").read_text()
    for text in (out, ulog):
        lines = text.splitlines()
        assert lines[0].startswith("LAMMPS (22 Jul 2025 - Update 4)")
        assert lines[1] == f"Running on {nworlds} partitions of processors"
    vals = [int(v) for v in re.findall(r"^Increment via next: value (\d+) on partition \d+$", out, re.M)]
    assert sorted(vals) == list(range(nworlds + 1, CASES + nworlds + 1)), vals
    assert (d / "tmp.lammps.variable").read_text() == f"{CASES + nworlds}\n"
    for p in range(nworlds):
        for f in (f"log.lammps.{p}", f"screen.{p}"):
            head = (d / f).read_text().splitlines()[:2]
            assert head[1] == f"Processor partition = {p}", (f, head)
    # each case says where it ran, in its own log
    for k in range(1, CASES + 1):
        assert re.search(rf"^case {k} en \S+ on partition [01]$", (d / f"log.en_{k}").read_text(), re.M)


def _stage(tmp_path, name):
    d = tmp_path / name
    d.mkdir()
    shutil.copy(INPUT, d / INPUT.name)
    return d


def test_sweep_en_partitions_lmp_rs_vs_lammps(tmp_path):
    mpiexec = _mpiexec()
    if mpiexec is None:
        pytest.skip("no mpiexec next to the venv's python (lammps[mpi] wheel): LAMMPS partitions need MPI")
    lmp_rs = H.find_lmp_rs()
    if lmp_rs is None:
        pytest.skip("lmp-rs not built")
    lmp = H.lammps_command()[0]
    if len(lmp) != 1:
        pytest.skip("no lmp executable for mpiexec")
    a, b, c = (_stage(tmp_path, n) for n in ("lammps", "lmp_rs", "lmp_rs_one"))
    out_a = _run([str(mpiexec), "-np", "2"] + lmp + ["-partition", "2x1", "-in", INPUT.name, "-nocite"], a)
    out_b = _run([str(lmp_rs), "-partition", "2x1", "-in", INPUT.name, "-nocite"], b)
    _run([str(lmp_rs), "-in", INPUT.name, "-nocite"], c)
    _check_universe(a, out_a, 2)
    _check_universe(b, out_b, 2)
    for k in range(1, CASES + 1):
        want = (a / f"dump.en_{k}").read_bytes()
        assert len(want.splitlines()) > 9 * 5, "dump too short"
        assert (b / f"dump.en_{k}").read_bytes() == want, f"case {k}: partitioned lmp-rs differs from LAMMPS"
        assert (c / f"dump.en_{k}").read_bytes() == want, f"case {k}: one-world lmp-rs differs from LAMMPS"
    # the cases differ (e_n matters): not the same dump four times
    assert len({(a / f"dump.en_{k}").read_bytes() for k in range(1, CASES + 1)}) == CASES


def test_sweep_en_mpi_partitions_lmp_rs_vs_lammps(tmp_path):
    """The MPI build of lmp-rs (target/mpi/release/lmp-rs, feature mpi) under the system
    MPICH's mpiexec: `mpiexec -np 2 lmp-rs -partition 2x1`, every case's dump as LAMMPS's."""
    mpiexec = _mpiexec()
    sys_mpiexec = shutil.which("mpiexec.mpich")
    lmp_rs_mpi = Path(os.environ.get("LMP_RS_MPI", TOOLS.parent / "target" / "mpi" / "release" / "lmp-rs"))
    if mpiexec is None or sys_mpiexec is None or not lmp_rs_mpi.exists():
        pytest.skip("needs the venv's mpiexec (LAMMPS), mpiexec.mpich and the MPI build of lmp-rs")
    lmp = H.lammps_command()[0]
    if len(lmp) != 1:
        pytest.skip("no lmp executable for mpiexec")
    a, b = (_stage(tmp_path, n) for n in ("lammps", "lmp_rs_mpi"))
    out_a = _run([str(mpiexec), "-np", "2"] + lmp + ["-partition", "2x1", "-in", INPUT.name, "-nocite"], a)
    out_b = _run([sys_mpiexec, "-np", "2", str(lmp_rs_mpi), "-partition", "2x1", "-in", INPUT.name, "-nocite"], b)
    _check_universe(a, out_a, 2)
    _check_universe(b, out_b, 2)
    for k in range(1, CASES + 1):
        want = (a / f"dump.en_{k}").read_bytes()
        assert (b / f"dump.en_{k}").read_bytes() == want, f"case {k}: lmp-rs over MPI differs from LAMMPS"
