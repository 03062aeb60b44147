"""Run the real LAMMPS (PyPI wheel `lammps[mpi]`) and lmp-rs on one input script.

Every run happens in its own subprocess (a LAMMPS error may abort the whole Python process),
in a given working directory, as

    <program> -in INPUT -log log.lammps -nocite [-var NAME VALUE ...]

with the screen (stdout + stderr) captured into `screen.out` of that directory.

How LAMMPS is found, in order:
  1. env LMP_LAMMPS = a LAMMPS executable (e.g. a self-built `lmp`);
  2. the `lmp` executable of the PyPI package next to the running Python (`<venv>/bin/lmp`);
  3. `python tools/run_lammps.py` = the `lammps` Python module in a subprocess.
How lmp-rs is found: env LMP_RS, else `<repo>/target/release/lmp-rs`, else `lmp-rs` on PATH
(`cargo install --path .`; the installed package `lmp_rs.tools` has no repository).

The PyPI wheel's liblammps.so needs libmpi.so.12, which the `mpich` wheel puts into <venv>/lib;
it must be preloaded with ctypes before `import lammps` (see `preload_mpi`).
"""
import ctypes
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
TOOLS = REPO / "tools"
SCREEN = "screen.out"
LOG = "log.lammps"
HARNESS_FILES = {SCREEN, LOG}


def shared_dir():
    """The project's shared folder: env LMP_SHARED, else <repo>/../shared."""
    env = os.environ.get("LMP_SHARED")
    return Path(env) if env else REPO.parent / "shared"


def preload_mpi():
    """Load libmpi.so.12 from the `mpich` wheel if it is not already loadable."""
    try:
        ctypes.CDLL("libmpi.so.12", mode=ctypes.RTLD_GLOBAL)
        return "system"
    except OSError:
        pass
    candidates = []
    try:
        from importlib import metadata
        candidates += [p.locate() for p in (metadata.files("mpich") or []) if p.name == "libmpi.so.12"]
    except Exception:
        pass
    candidates.append(os.path.join(sys.prefix, "lib", "libmpi.so.12"))
    for c in candidates:
        if os.path.exists(str(c)):
            ctypes.CDLL(str(c), mode=ctypes.RTLD_GLOBAL)
            return str(c)
    raise OSError("libmpi.so.12 not found: pip install 'lammps[mpi]' (the mpich wheel)")


def import_lammps():
    """Preload MPI and return the `lammps` module."""
    preload_mpi()
    import lammps
    return lammps


def lammps_package_version():
    try:
        from importlib import metadata
        return metadata.version("lammps")
    except Exception:
        return None


def lammps_command():
    """(argv prefix, description) for running LAMMPS as a program."""
    env = os.environ.get("LMP_LAMMPS")
    if env:
        return [env], f"LMP_LAMMPS={env}"
    lmp = Path(sys.executable).parent / "lmp"
    if lmp.exists() and os.access(lmp, os.X_OK):
        return [str(lmp)], f"lmp executable {lmp}"
    return [sys.executable, str(TOOLS / "run_lammps.py")], "python module lammps (tools/run_lammps.py)"


def find_lmp_rs(required=False):
    """Path of the lmp-rs binary (env LMP_RS, else target/release/lmp-rs, else lmp-rs on
    PATH), or None."""
    env = os.environ.get("LMP_RS")
    p = Path(env) if env else REPO / "target" / "release" / "lmp-rs"
    if p.exists() and os.access(p, os.X_OK):
        return p
    if not env and shutil.which("lmp-rs"):
        return Path(shutil.which("lmp-rs"))
    if required:
        raise FileNotFoundError(f"lmp-rs binary not found at {p} (build with cargo build --release or set LMP_RS)")
    return None


def program_command(which):
    """argv prefix for 'lammps' or 'lmp-rs'."""
    if which == "lammps":
        return lammps_command()[0]
    p = find_lmp_rs()
    if p is None:
        return None
    return [str(p)]


def var_args(variables):
    """[(name, value...), ...] or {name: value} -> ['-var', name, value, ...]."""
    out = []
    items = variables.items() if isinstance(variables, dict) else variables
    for item in items:
        name, vals = item[0], item[1:]
        if len(vals) == 1 and isinstance(vals[0], (list, tuple)):
            vals = vals[0]
        out += ["-var", str(name)] + [str(v) for v in vals]
    return out


class RunResult:
    def __init__(self, which, argv, cwd, rc, screen, wall):
        self.which, self.argv, self.cwd, self.rc, self.screen, self.wall = which, argv, Path(cwd), rc, screen, wall

    @property
    def ok(self):
        return self.rc == 0

    def error_tail(self, n=25):
        lines = self.screen.splitlines()
        log = self.cwd / LOG
        if log.exists():
            try:
                lines = log.read_text(errors="replace").splitlines() or lines
            except OSError:
                pass
        err = [i for i, l in enumerate(lines) if l.startswith("ERROR")]
        if err:
            return "\n".join(lines[max(0, err[0] - 3):err[0] + 5])
        return "\n".join(self.screen.splitlines()[-n:])


def run_program(which, input_file, cwd, variables=(), timeout=600, extra_env=None, extra_args=()):
    """Run `which` ('lammps' | 'lmp-rs') on input_file with cwd as working dir.

    The input path is passed relative to cwd if it lies inside it, else absolute.
    Returns RunResult (rc=127 when the program does not exist, rc=124 on timeout)."""
    cwd = Path(cwd)
    prefix = program_command(which)
    inp = Path(input_file)
    try:
        inp_arg = str(inp.resolve().relative_to(cwd.resolve()))
    except ValueError:
        inp_arg = str(inp.resolve())
    if prefix is None:
        return RunResult(which, [which], cwd, 127, f"{which}: program not found (set LMP_RS or build target/release/lmp-rs)\n", 0.0)
    argv = prefix + ["-in", inp_arg, "-log", LOG, "-nocite"] + var_args(variables) + list(extra_args)
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    if which == "lammps":
        env["OMP_NUM_THREADS"] = "1"
    if extra_env:
        env.update(extra_env)
    t0 = time.perf_counter()
    try:
        p = subprocess.run(argv, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=timeout)
        rc, out = p.returncode, p.stdout.decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        rc, out = 124, (e.stdout or b"").decode(errors="replace") + f"\nTIMEOUT after {timeout} s\n"
    except OSError as e:
        rc, out = 127, f"cannot start {argv[0]}: {e}\n"
    wall = time.perf_counter() - t0
    (cwd / SCREEN).write_text(out)
    return RunResult(which, argv, cwd, rc, out, wall)


def run_lammps(input_file, cwd, variables=(), timeout=600):
    return run_program("lammps", input_file, cwd, variables, timeout)


def run_lmp_rs(input_file, cwd, variables=(), timeout=600):
    return run_program("lmp-rs", input_file, cwd, variables, timeout)


def stage(input_file, dest, extra_files=()):
    """Copy INPUT and the data files beside it into dest (a fresh folder).

    Copied: the input itself, every regular file of its folder that is not another
    input script (`*.in`, `in.*`) and not a case sidecar, plus extra_files (relative to
    the input's folder). Returns (staged input path, {name: mtime_ns} of staged files)."""
    src = Path(input_file).resolve()
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    folder = src.parent
    names = {src.name}
    for f in folder.iterdir():
        n = f.name
        if not f.is_file() or n.endswith(".in") or n.startswith("in.") or n.endswith(".case.json") \
                or n in ("PASSING", "README.md") or f.stat().st_size > 20 * 2**20:
            continue
        names.add(n)
    names |= set(extra_files)
    for n in sorted(names):
        shutil.copy2(folder / n, dest / n)
    before = {p.name: p.stat().st_mtime_ns for p in dest.iterdir() if p.is_file()}
    return dest / src.name, before


def outputs(cwd, before):
    """Files created or modified in cwd by the run (excluding screen.out), sorted."""
    cwd = Path(cwd)
    out = []
    for p in sorted(cwd.rglob("*")):
        if not p.is_file():
            continue
        rel = str(p.relative_to(cwd))
        if rel == SCREEN:
            continue
        if rel in before and before[rel] == p.stat().st_mtime_ns:
            continue
        out.append(rel)
    return out
