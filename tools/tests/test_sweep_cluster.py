"""tools/sweep.py on a cluster (issue 12): a preset handed to MPI partitions (`--mpi N`: a uloop
script run as `mpiexec -np N lmp-rs -partition Nx1`, the MPI build of lmp-rs) and written as a
Slurm job array (`--slurm`, run here task by task with bash as Slurm would). Every job's dump
must be byte-identical to the ordinary one-job-per-process sweep's, whichever partition or task
ran it and whatever ran before it in that process, and `--analyze-only` must collect the runs."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(TOOLS))

import lmp_harness as H  # noqa: E402
import sweep as S  # noqa: E402

TAGS = ["R10_en0.5_mu0.3", "R10_en0.7_mu0.3", "R10_en0.9_mu0.3"]


@pytest.fixture(autouse=True)
def tiny_preset(monkeypatch):
    presets = dict(S.PRESETS)
    presets["tiny"] = {"doc": "3 very short runs (20 fines, 0.03 s)", "bed": "shipped",
                       "jobs": S.grid("in.percolate", {"nfine": 20, "tend": 0.03, "tdump": 0.004, "tthermo": 0.004},
                                      [("R", [10]), ("en", [0.5, 0.7, 0.9]), ("mu", [0.3])], tss=0.01)}
    monkeypatch.setattr(S, "PRESETS", presets)


def _need_lmp_rs():
    if H.find_lmp_rs() is None:
        pytest.skip("lmp-rs not built")


def _reference(tmp_path):
    out = tmp_path / "ref"
    assert S.main(["tiny", "--engine", "lmp-rs", "--out", str(out), "--no-figures"]) == 0
    return {t: (out / "lmp-rs" / t / "dump.fines").read_bytes() for t in TAGS}


def test_mpi_partitions_take_the_preset(tmp_path):
    _need_lmp_rs()
    mpi_build = Path(S.mpi_binary("lmp-rs")[0])
    if not mpi_build.exists():
        pytest.skip("no MPI build of lmp-rs (tools/setup_env.sh builds target/mpi/release/lmp-rs)")
    if shutil.which("mpiexec.mpich") is None and "MPIEXEC" not in os.environ:
        pytest.skip("no mpiexec.mpich for the MPI build")
    ref = _reference(tmp_path)
    out = tmp_path / "mpi"
    # 3 jobs on 2 partitions: one partition runs two jobs one after the other
    assert S.main(["tiny", "--engine", "lmp-rs", "--mpi", "2", "--out", str(out), "--no-figures"]) == 0
    script = (out / "mpi" / "run_mpi.sh").read_text()
    assert "-np 2 " in script and "-partition 2x1 -in in.sweep" in script
    assert (out / "mpi" / "tmp.lammps.variable").read_text() == "5\n"
    for t in TAGS:
        d = out / "lmp-rs" / t
        assert (d / "done.json").exists(), t
        assert (d / "dump.fines").read_bytes() == ref[t], f"{t}: the MPI partitions' dump differs"
    # every job was included once, by one partition or after another job in the same one
    logs = [out / "mpi" / f"log.lammps.{p}" for p in range(2)] + [out / "lmp-rs" / t / "log.lammps" for t in TAGS]
    text = "".join(f.read_text() for f in logs)
    for k in (1, 2, 3):
        assert text.count(f"jobs/job{k}.in\n") == 1, k
    assert (out / "results_lmp-rs.csv").read_text().count("\n") == 1 + len(TAGS)
    # a second call finds everything done
    sh = S.write_mpi_script("tiny", "lmp-rs", out, 2, S.SHIPPED_BED)
    assert sh is None


def test_slurm_array_script(tmp_path):
    _need_lmp_rs()
    ref = _reference(tmp_path)
    out = tmp_path / "slurm"
    assert S.main(["tiny", "--engine", "lmp-rs", "--slurm", "--per-task", "2", "--max-parallel", "8",
                   "--out", str(out)]) == 0
    sb = out / "slurm" / "sweep.sbatch"
    text = sb.read_text()
    assert "#SBATCH --array=0-1%8" in text
    assert len((out / "slurm" / "jobs.txt").read_text().splitlines()) == 3
    # run the array's two tasks as Slurm would
    for task in ("0", "1"):
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=task, SLURM_CPUS_PER_TASK="1")
        p = subprocess.run(["bash", str(sb)], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)
        assert p.returncode == 0, p.stdout.decode(errors="replace")
    for t in TAGS:
        d = out / "lmp-rs" / t
        assert (d / "external_done").read_text().startswith("rc 0 wall "), t
        assert (d / "dump.fines").read_bytes() == ref[t], f"{t}: the array task's dump differs"
    assert S.main(["tiny", "--engine", "lmp-rs", "--analyze-only", "--out", str(out), "--no-figures"]) == 0
    for t in TAGS:
        assert (out / "lmp-rs" / t / "done.json").exists()
    assert S.main(["tiny", "--engine", "both", "--slurm", "--out", str(out)]) == 2
