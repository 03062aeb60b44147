"""Restart files between LAMMPS and lmp-rs (inputs/restart): a granular bed with contact
history (hertz/material + mindlin, periodic x/y, wall/gran floor with history) runs 300 steps
and writes a binary restart; both programs read that file and continue 200 steps, and their
dumps (%.17g) must be identical. (a) LAMMPS writes the file, (b) lmp-rs writes it. Each
continuation is run as is (pair cutoffs 0 after read_restart, LAMMPS's behaviour) and with
`pair_style granular` re-issued. Needs the real LAMMPS and target/release/lmp-rs."""
import shutil
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(TOOLS))
import lmp_harness as H  # noqa: E402

CASE = TOOLS.parent / "inputs" / "restart"


def _have_lammps():
    try:
        H.import_lammps()
        return True
    except Exception:
        return False


needs_both = pytest.mark.skipif(not (_have_lammps() and H.find_lmp_rs()),
                                reason="needs the lammps module and target/release/lmp-rs")


def _run(which, script, cwd, **v):
    r = H.run_program(which, cwd / script, cwd, variables=v)
    assert r.ok, f"{which} {script} {v} failed:\n{r.error_tail()}"


def _stage(tmp_path):
    for f in CASE.iterdir():
        shutil.copy(f, tmp_path / f.name)
    return tmp_path


@needs_both
@pytest.mark.parametrize("writer", ["lammps", "lmp-rs"])
@pytest.mark.parametrize("repair", [0, 1])
def test_continue_from_restart_bitwise(tmp_path, writer, repair):
    d = _stage(tmp_path)
    _run(writer, "in.restart_gen", d, tag="w", nrun=300, ncont=0)
    assert (d / "restart.w").stat().st_size > 1000
    _run("lammps", "in.restart_cont", d, src="w", repair=repair, ncont=200, tag="L")
    _run("lmp-rs", "in.restart_cont", d, src="w", repair=repair, ncont=200, tag="R")
    a, b = (d / "dump.L").read_text(), (d / "dump.R").read_text()
    assert a.count("ITEM: TIMESTEP") == 5
    assert a == b, f"dumps differ after reading the {writer} restart file (repair={repair})"


@needs_both
def test_lammps_reads_lmp_rs_file_like_lmp_rs_continuing(tmp_path):
    # (b) lmp-rs writes and keeps running in the same process; LAMMPS reads the file and
    # continues (pair style re-issued: the in-process run keeps its cutoffs)
    d = _stage(tmp_path)
    _run("lmp-rs", "in.restart_gen", d, tag="w", nrun=300, ncont=200)
    _run("lammps", "in.restart_cont", d, src="w", repair=1, ncont=200, tag="L")
    assert (d / "dump.w").read_text() == (d / "dump.L").read_text()


@needs_both
def test_read_restart_log_lines_match(tmp_path):
    d = _stage(tmp_path)
    _run("lammps", "in.restart_gen", d, tag="w", nrun=10, ncont=0)
    _run("lammps", "in.restart_cont", d, src="w", ncont=0, tag="L")
    (d / "log.L").write_text((d / H.LOG).read_text())
    _run("lmp-rs", "in.restart_cont", d, src="w", ncont=0, tag="R")

    def block(text):
        lines = text.splitlines()
        i = lines.index("Reading restart file ...")
        out = [l for l in lines[i:i + 12] if "CPU =" not in l]
        j = next(k for k, l in enumerate(lines) if l.startswith("run "))
        return out + [l for l in lines[j:j + 12] if "fix" in l or "restart" in l]
    assert block((d / "log.L").read_text()) == block((d / H.LOG).read_text())
