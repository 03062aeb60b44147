"""The same Python script (same_script.py) run with `from lammps import lammps` and with
`from lmp_rs import lammps` prints the same lines: a granular bed set up, run, extracted
through ctypes pointers, numpy views, computes, fixes, variables, thermo and gather/scatter,
changed from Python, errors raised and survived, and run again."""
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SCRIPT = HERE / "same_script.py"


def run(which, tmp_path):
    d = tmp_path / which
    d.mkdir()
    r = subprocess.run([sys.executable, str(SCRIPT), which], cwd=d, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, f"{which} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r.stdout.splitlines()


def test_lmp_rs_is_importable_with_lammps_names():
    import lmp_rs
    import lammps as _  # noqa: F401  (the reference module is installed too)

    assert lmp_rs.lammps.__name__ == "lammps"
    assert (lmp_rs.LMP_STYLE_GLOBAL, lmp_rs.LMP_STYLE_ATOM, lmp_rs.LMP_TYPE_VECTOR,
            lmp_rs.LMP_SIZE_COLS, lmp_rs.LMP_VAR_ATOM, lmp_rs.LAMMPS_DOUBLE_2D) == (0, 1, 1, 5, 1, 3)


def test_versions_follow_cargo_toml():
    import re
    from importlib import metadata

    import lmp_rs

    root = (HERE.parent.parent / "Cargo.toml").read_text()
    version = re.search(r'^version = "([^"]+)"', root, re.M).group(1)
    assert lmp_rs.__version__ == version, "lmp_rs was built from another lmp-rs version"
    assert metadata.version("lmp-rs") == version, "python/Cargo.toml's version must be lmp-rs's"
    assert lmp_rs.BANNER == f"LAMMPS (22 Jul 2025 - Update 4) [lmp-rs {version}]"
    r = subprocess.run([str(HERE.parent.parent / "target" / "release" / "lmp-rs"), "--version"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.startswith(f"lmp-rs {version} ")


def test_same_script_prints_the_same(tmp_path):
    a = run("lammps", tmp_path)
    b = run("lmp_rs", tmp_path)
    assert a[-1] == "done" and b[-1] == "done"
    for k, (la, lb) in enumerate(zip(a, b)):
        assert la == lb, f"line {k + 1} differs:\n  lammps: {la}\n  lmp_rs: {lb}"
    assert len(a) == len(b)
    # the script is not trivial: it ran steps and saw the atoms move and an error raised
    assert any(l.startswith("step end 1400") for l in b)
    assert any("raised ERROR: Unknown command: fixx" in l for l in b)


def test_errors_and_quit_leave_the_process_and_instance(tmp_path, monkeypatch):
    import lmp_rs

    monkeypatch.chdir(tmp_path)
    lmp = lmp_rs.lammps(cmdargs=["-log", "none", "-screen", "none"])
    with pytest.raises(lmp_rs.LammpsError) as e:
        lmp.command("fixx 1 all nve")
    assert str(e.value).startswith("ERROR: Unknown command: fixx 1 all nve (src/input/mod.rs:")
    assert "\nLast input line: fixx 1 all nve" in str(e.value)
    with pytest.raises(Exception, match=r"\(<string>:2\)"):
        lmp.commands_string("variable a equal 1\nbogus")
    # quit ends the input of the call (LAMMPS's library would end the process)
    with pytest.raises(lmp_rs.LammpsQuit) as q:
        lmp.commands_string("variable b equal 2\nquit 3\nvariable c equal 3")
    assert q.value.args[1] == 3
    assert lmp.extract_variable("b") == 2.0 and lmp.extract_variable("c") is None
    lmp.command("variable d equal v_a+v_b")
    assert lmp.extract_variable("d") == 3.0
    assert lmp.eval("v_d*2") == 6.0
    lmp.close()
    with pytest.raises(lmp_rs.LammpsError):
        lmp.command("variable e equal 1")
    with pytest.raises(lmp_rs.LammpsError, match="Invalid command-line argument: -bogus"):
        lmp_rs.lammps(cmdargs=["-bogus"])


def test_tools_are_installed_with_the_package():
    import lmp_rs.tools
    from lmp_rs.tools import lmpio, percolation  # noqa: F401

    installed = {p.name for p in Path(lmp_rs.tools.__file__).parent.glob("*.py")}
    repo_tools = {p.name for p in (HERE.parent.parent / "tools").glob("*.py")}
    assert repo_tools <= installed, f"tools missing from lmp_rs.tools: {sorted(repo_tools - installed)}"
    # the links in the source tree cover every tool (python/lmp_rs/tools/NAME.py)
    links = {p.name for p in (HERE.parent / "lmp_rs" / "tools").glob("*.py")}
    assert repo_tools <= links, f"add links in python/lmp_rs/tools for {sorted(repo_tools - links)}"
    r = subprocess.run([sys.executable, "-m", "lmp_rs.tools.validate", "--help"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "usage: validate.py" in r.stdout


def test_installed_harness_finds_lmp_rs_on_path(tmp_path, monkeypatch):
    """Installed, the harness has no repository: it takes lmp-rs from PATH (cargo install)."""
    from lmp_rs.tools import lmp_harness

    assert not (lmp_harness.REPO / "target" / "release" / "lmp-rs").exists()
    monkeypatch.delenv("LMP_RS", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path))
    assert lmp_harness.find_lmp_rs() is None
    (tmp_path / "lmp-rs").symlink_to(HERE.parent.parent / "target" / "release" / "lmp-rs")
    assert lmp_harness.find_lmp_rs() == tmp_path / "lmp-rs"
