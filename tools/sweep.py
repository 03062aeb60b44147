"""Sweep runner of the percolation study.

    python tools/sweep.py PRESET [--engine lammps|lmp-rs|both] [--jobs N] [--out DIR]
                                 [--list] [--analyze-only] [--timeout S] [--no-figures] [--file F]
    python tools/sweep.py --grid en=0.3,0.5,0.7 --grid mu=0,0.3 [--set nfine=200 --set tend=0.5]
                          [--seeds 1,2,3] [--input in.percolate] [--tss 0.25] [--name NAME] ...

Presets live in tools/sweeps.toml (or `--file F`, TOML or YAML): per preset the input, the bed,
the common -var values, the grid axes (every combination is one job) and optional seeds; the
same can be given on the command line (--grid/--set/--seeds).

Runs every job of a preset (inputs/in.percolate or inputs/in.excited with -var overrides) in
its own folder OUT/ENGINE/TAG (default OUT = scratch/sweeps/PRESET), `--jobs` at a time, with a
progress line per finished job (done/total, wall time, elapsed, ETA). A job that finished writes
OUT/ENGINE/TAG/done.json (return code 0, wall time, the variables, and what produced it: the
program's log banner with the lmp-rs version, the git commit of this checkout (-dirty when it
has uncommitted changes), the lmp-rs binary and the exact command line with its folder; the
results CSV repeats program, commit and command per run); a later call skips jobs whose
done.json matches (same input and variables), so an interrupted sweep resumes where it stopped;
failed jobs write failed.json and are retried. Afterwards each run is analysed
(tools/percolation.py; cached in analysis.json), and the sweep writes OUT/results_ENGINE.csv,
with `--engine both` OUT/side_by_side.csv and .md (LAMMPS vs lmp-rs values with errors and the
wall time of each program), and the figures in OUT/figures/.

Beds: a preset names the shipped bed (inputs/data/bed_small.data), another data file under
inputs/ ("data/bed_20D.data"), or in.bed variables; a
generated bed is made once in OUT/bed/ by LAMMPS (lmp-rs when LAMMPS is missing), and both engines
read the same file.

Presets: `python tools/sweep.py --list`.

On a cluster (the run folders, results and figures are the same; `--analyze-only` afterwards
collects what the cluster ran):

    python tools/sweep.py PRESET --mpi-script N [--engine lmp-rs|lammps]
        writes OUT/mpi/in.sweep (a uloop script: N partitions take the jobs one after another,
        as LAMMPS's `variable job uloop`), OUT/mpi/jobs/jobK.in (one job's variables, log and
        dump paths, then `include` of its input) and OUT/mpi/run_mpi.sh, which runs
        `mpiexec -np N lmp-rs -partition Nx1 -in in.sweep` (the MPI build of lmp-rs,
        target/mpi/release/lmp-rs or $LMP_RS_MPI; `--engine lammps`: the venv's lmp).
    python tools/sweep.py PRESET --mpi N       the same, then runs run_mpi.sh here and analyses.
    python tools/sweep.py PRESET --slurm [--per-task K] [--max-parallel M] [--time HH:MM:SS]
        writes OUT/slurm/sweep.sbatch, a Slurm job array (`sbatch OUT/slurm/sweep.sbatch`)
        whose task T runs jobs T*K .. T*K+K-1 of OUT/slurm/jobs.txt one after another, each
        with the ordinary (no MPI) binary in its own run folder; K defaults so that the array
        stays within 1000 tasks (the usual MaxArraySize).

Each job run this way leaves OUT/ENGINE/TAG/external_done ("rc R wall W"); `--analyze-only`
(or the end of `--mpi`) turns those into done.json, so later calls resume and analyse as usual.
"""
import argparse
import concurrent.futures as cf
import re
import shlex
import subprocess
import csv
import json
import math
import os
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lmp_harness as H  # noqa: E402
import percolation as PA  # noqa: E402

REPO = H.REPO
INPUTS = REPO / "inputs"
SHIPPED_BED = INPUTS / "data" / "bed_small.data"


def grid(input_name, common, axes, tss, relax=0.05):
    """Cartesian product of axes (list of (name, values)) -> list of job dicts."""
    jobs = [dict()]
    for name, values in axes:
        jobs = [dict(j, **{name: v}) for j in jobs for v in values]
    out = []
    for j in jobs:
        v = dict(common)
        v.update(j)
        tag = "_".join(f"{k}{j[k]}" for k, _ in axes)
        out.append({"tag": tag, "input": input_name, "vars": v, "tss": tss, "relax": relax})
    return out


PRESET_FILE = Path(__file__).resolve().parent / "sweeps.toml"


def _num(v):
    """A command-line value as int, float or string (tags then read as in the TOML file)."""
    for t in (int, float):
        try:
            return t(v)
        except ValueError:
            pass
    return v


def preset_from_table(name, t, src):
    """A preset dict (doc, bed, jobs) from one TOML/YAML table (see tools/sweeps.toml)."""
    unknown = set(t) - {"doc", "input", "bed", "tss", "relax", "vars", "grid", "seeds"}
    if unknown:
        raise SystemExit(f"sweep: {src} [{name}]: unknown key(s) {', '.join(sorted(unknown))}")
    for k in ("input", "tss", "grid"):
        if k not in t:
            raise SystemExit(f"sweep: {src} [{name}]: missing key {k}")
    axes = [(k, list(v) if isinstance(v, list) else [v]) for k, v in t["grid"].items()]
    if "seeds" in t:
        axes.append(("seed", list(t["seeds"])))
    if not (INPUTS / t["input"]).is_file():
        raise SystemExit(f"sweep: {src} [{name}]: no input inputs/{t['input']}")
    return {"doc": t.get("doc", ""), "bed": t.get("bed", "shipped"),
            "jobs": grid(t["input"], dict(t.get("vars", {})), axes, tss=float(t["tss"]),
                         relax=float(t.get("relax", 0.05)))}


def load_presets(path=PRESET_FILE):
    """The presets of a TOML (or, with PyYAML installed, YAML) file."""
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"sweep: no preset file {path}")
    if path.suffix in (".yaml", ".yml"):
        try:
            import yaml
        except ImportError:
            raise SystemExit(f"sweep: {path} is YAML but PyYAML is not installed (pip install pyyaml, or use TOML)")
        data = yaml.safe_load(path.read_text())
    else:
        import tomllib
        try:
            data = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as e:
            raise SystemExit(f"sweep: {path}: {e}")
    return {name: preset_from_table(name, t, path) for name, t in data.items()}


def preset_from_cli(grid_args, set_args, input_name, tss, relax, seeds, name="cli"):
    """A preset from --grid NAME=v1,v2 ... --set NAME=V ... (the same fields as a table)."""
    t = {"doc": "from the command line", "input": input_name, "tss": tss, "relax": relax,
         "vars": {}, "grid": {}}
    for g in grid_args:
        k, _, vals = g.partition("=")
        if not k or not vals:
            raise SystemExit(f"sweep: --grid {g}: expected NAME=v1,v2,...")
        t["grid"][k] = [_num(v) for v in vals.split(",")]
    for g in set_args:
        k, _, v = g.partition("=")
        if not k or not v:
            raise SystemExit(f"sweep: --set {g}: expected NAME=VALUE")
        t["vars"][k] = _num(v)
    if seeds:
        t["seeds"] = [_num(v) for v in seeds.split(",")]
    return preset_from_table(name, t, "command line")


PRESETS = load_presets()


def provenance(engine, argv, cwd):
    """What produced a run: the program (its log banner is added by the caller), the binary,
    the git commit of this repository (with -dirty for uncommitted changes) and the exact
    command line with its folder."""
    import shlex
    import subprocess
    rec = {"command": " ".join(shlex.quote(str(a)) for a in argv), "cwd": str(cwd)}
    try:
        c = subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True, text=True,
                           timeout=10)
        d = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True, timeout=10)
        if c.returncode == 0:
            rec["commit"] = c.stdout.strip() + ("-dirty" if d.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        pass
    rec.setdefault("commit", "unknown (not a git checkout)")
    if engine == "lmp-rs":
        rec["binary"] = str(H.find_lmp_rs())
    return rec


# ----------------------------------------------------------------------------------- running

def engines_for(arg):
    return ["lammps", "lmp-rs"] if arg == "both" else [arg]


def engine_available(engine):
    if engine == "lmp-rs":
        return H.find_lmp_rs() is not None
    return True


def make_bed(preset, out, log=print):
    """Path of the bed data file for a preset (made once in OUT/bed when generated)."""
    spec = PRESETS[preset]["bed"]
    if spec == "shipped":
        return SHIPPED_BED
    if isinstance(spec, str):
        # a shipped data file named relative to inputs/ (e.g. "data/bed_20D.data")
        path = INPUTS / spec
        if not path.is_file():
            raise RuntimeError(f"preset {preset}: bed {spec} is not a file under inputs/")
        return path
    bdir = Path(out) / "bed"
    data = bdir / "bed.data"
    done = bdir / "done.json"
    want = {"vars": {k: str(v) for k, v in spec.items()}}
    if data.exists() and done.exists() and json.loads(done.read_text()).get("vars") == want["vars"]:
        return data
    bdir.mkdir(parents=True, exist_ok=True)
    engine = "lammps"
    variables = dict(spec, out="bed.data")
    log(f"making the bed with {engine}: in.bed {variables}")
    r = H.run_program(engine, INPUTS / "in.bed", bdir, variables, timeout=24 * 3600)
    if not r.ok or not data.exists():
        raise RuntimeError(f"in.bed failed ({r.rc}):\n{r.error_tail()}")
    done.write_text(json.dumps(dict(want, wall=r.wall, engine=engine)))
    return data


def job_vars(job, bed):
    v = {k: str(x) for k, x in job["vars"].items()}
    v["bed"] = str(Path(bed).resolve())
    v.setdefault("analyze", "no")          # the sweep analyses every run itself
    return v


def is_done(rundir, job, variables):
    f = Path(rundir) / "done.json"
    if not f.exists():
        return False
    try:
        d = json.loads(f.read_text())
    except ValueError:
        return False
    return d.get("rc") == 0 and d.get("vars") == variables and d.get("input") == job["input"]


def run_job(engine, job, rundir, variables, timeout):
    rundir = Path(rundir)
    rundir.mkdir(parents=True, exist_ok=True)
    for f in ("done.json", "failed.json", "analysis.json"):
        (rundir / f).unlink(missing_ok=True)
    r = H.run_program(engine, INPUTS / job["input"], rundir, variables, timeout=timeout)
    rec = {"engine": engine, "input": job["input"], "vars": variables, "rc": r.rc, "wall": r.wall,
           "argv": r.argv, "finished": time.strftime("%Y-%m-%d %H:%M:%S")}
    rec.update(provenance(engine, r.argv, rundir))
    logf = rundir / "log.lammps"
    if logf.exists():
        first = logf.read_text(errors="replace").split("\n", 1)[0]
        rec["program"] = first if first.startswith("LAMMPS (") else "unknown (no banner in log.lammps)"
    if r.ok:
        (rundir / "done.json").write_text(json.dumps(rec, indent=1))
    else:
        rec["error"] = r.error_tail()
        (rundir / "failed.json").write_text(json.dumps(rec, indent=1))
    return rec


def fmt_t(s):
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def run_sweep(preset, engine_arg, out, jobs=1, timeout=6 * 3600, log=print):
    """Run (or resume) every job; returns {(engine, tag): record or None}."""
    P = PRESETS[preset]
    bed = make_bed(preset, out, log)
    todo, status = [], {}
    for engine in engines_for(engine_arg):
        if not engine_available(engine):
            log(f"{engine}: not available (build target/release/lmp-rs or set LMP_RS): its column stays a placeholder")
            continue
        for job in P["jobs"]:
            rundir = Path(out) / engine / job["tag"]
            variables = job_vars(job, bed)
            if is_done(rundir, job, variables):
                status[(engine, job["tag"])] = json.loads((rundir / "done.json").read_text())
            else:
                todo.append((engine, job, rundir, variables))
    total = len(todo) + len(status)
    ndone = len(status)
    if status:
        log(f"resuming: {ndone} of {total} jobs already done")
    if not todo:
        return status
    t0 = time.time()
    lock = threading.Lock()
    walls = []
    with cf.ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        futs = {ex.submit(run_job, e, j, d, v, timeout): (e, j) for e, j, d, v in todo}
        log(f"running {len(todo)} jobs, {jobs} at a time ...")
        for fu in cf.as_completed(futs):
            e, j = futs[fu]
            rec = fu.result()
            with lock:
                ndone += 1
                walls.append(rec["wall"])
                status[(e, j["tag"])] = rec if rec["rc"] == 0 else None
                el = time.time() - t0
                left = total - ndone
                eta = el / (ndone - (total - len(todo))) * left if ndone > total - len(todo) else 0
                verdict = "done" if rec["rc"] == 0 else f"FAILED rc={rec['rc']}"
                log(f"[{ndone:3d}/{total} {100 * ndone // total:3d}%] {e:7s} {j['tag']:28s} {verdict} "
                    f"in {rec['wall']:7.1f} s   elapsed {fmt_t(el)}  ETA {fmt_t(eta)}")
                if rec["rc"] != 0:
                    log("      " + rec.get("error", "").replace("\n", "\n      "))
    return status


# ----------------------------------------------------------------------------- on a cluster

EXTERNAL = "external_done"


def mpi_binary(engine):
    """argv prefix of the program mpiexec starts: lmp-rs's MPI build, or LAMMPS's lmp."""
    if engine == "lammps":
        return H.lammps_command()[0]
    env = os.environ.get("LMP_RS_MPI")
    return [env if env else str(REPO / "target" / "mpi" / "release" / "lmp-rs")]


def mpiexec_for(engine):
    """The launcher that belongs to the program's MPI: $MPIEXEC, else the venv's mpiexec for
    LAMMPS (its wheel's MPICH) and the system MPICH's mpiexec.mpich for lmp-rs."""
    if os.environ.get("MPIEXEC"):
        return os.environ["MPIEXEC"]
    if engine == "lammps":
        p = Path(sys.executable).parent / "mpiexec"
        if p.exists():
            return str(p)
    for name in ("mpiexec.mpich", "mpiexec"):
        for d in os.environ.get("PATH", "").split(os.pathsep):
            if d and (Path(d) / name).is_file():
                return str(Path(d) / name)
    return "mpiexec"


def lmp_str(v):
    """A value as one LAMMPS word (quoted when it has blanks)."""
    v = str(v)
    return f'"{v}"' if re.search(r"\s", v) else v


def write_mpi_script(preset, engine, out, nparts, bed):
    """Write OUT/mpi/in.sweep, OUT/mpi/jobs/jobK.in and OUT/mpi/run_mpi.sh; returns run_mpi.sh.
    Jobs already done (done.json) are left out."""
    P = PRESETS[preset]
    mdir = (Path(out) / "mpi").resolve()
    jdir = mdir / "jobs"
    jdir.mkdir(parents=True, exist_ok=True)
    for f in jdir.glob("job*.in"):
        f.unlink()
    todo = []
    for job in P["jobs"]:
        rundir = (Path(out) / engine / job["tag"]).resolve()
        variables = job_vars(job, bed)
        if not is_done(rundir, job, variables):
            todo.append((job, rundir, variables))
    if not todo:
        return None
    nparts = max(1, min(nparts, len(todo)))
    for k, (job, rundir, variables) in enumerate(todo, 1):
        rundir.mkdir(parents=True, exist_ok=True)
        for f in ("done.json", "failed.json", "analysis.json", EXTERNAL):
            (rundir / f).unlink(missing_ok=True)
        v = dict(variables)
        v["dump"] = str(rundir / v.get("dump", "dump.fines"))
        lines = [f"# job {k}: {job['tag']} ({job['input']}), written by tools/sweep.py {preset}",
                 f"log {lmp_str(rundir / H.LOG)}"]
        for name, val in v.items():
            # a job's values replace the previous job's (variables outlive `clear`)
            lines += [f"variable {name} delete", f"variable {name} index {lmp_str(val)}"]
        lines += [f"include {lmp_str((INPUTS / job['input']).resolve())}",
                  f'print "rc 0" file {lmp_str(rundir / EXTERNAL)}',
                  "clear"]
        for name in v:
            lines.append(f"variable {name} delete")
        (jdir / f"job{k}.in").write_text("\n".join(lines) + "\n")
    (mdir / "in.sweep").write_text(
        f"# {preset}: {len(todo)} jobs handed out to the partitions as they free up (uloop), written by\n"
        f"# tools/sweep.py; run as: mpiexec -np {nparts} lmp-rs -partition {nparts}x1 -in in.sweep\n"
        f"variable        sweepjob uloop {len(todo)}\n"
        "label           sweep_next\n"
        "include         jobs/job${sweepjob}.in\n"
        "next            sweepjob\n"
        "jump            SELF sweep_next\n")
    argv = [mpiexec_for(engine), "-np", str(nparts)] + mpi_binary(engine) + [
        "-partition", f"{nparts}x1", "-in", "in.sweep", "-nocite"]
    sh = mdir / "run_mpi.sh"
    sh.write_text("#!/bin/sh\n"
                  f"# {preset}: {len(todo)} jobs on {nparts} MPI partitions ({engine}); MPIEXEC=... to choose the launcher\n"
                  'cd "$(dirname "$0")" || exit 1\n'
                  f"exec ${{MPIEXEC:-{shlex.quote(argv[0])}}} " + " ".join(shlex.quote(a) for a in argv[1:]) + "\n")
    sh.chmod(0o755)
    return sh


def write_slurm(preset, engine, out, bed, per_task=None, max_parallel=None, walltime="24:00:00"):
    """Write OUT/slurm/jobs.txt and OUT/slurm/sweep.sbatch (a job array); returns the sbatch path."""
    P = PRESETS[preset]
    sdir = (Path(out) / "slurm").resolve()
    sdir.mkdir(parents=True, exist_ok=True)
    rows = []
    for job in P["jobs"]:
        rundir = (Path(out) / engine / job["tag"]).resolve()
        variables = job_vars(job, bed)
        if is_done(rundir, job, variables):
            continue
        rundir.mkdir(parents=True, exist_ok=True)
        argv = ["-in", str((INPUTS / job["input"]).resolve()), "-log", H.LOG, "-nocite"] + H.var_args(variables)
        rows.append(f"{rundir}\t" + " ".join(shlex.quote(a) for a in argv))
    (sdir / "jobs.txt").write_text("".join(r + "\n" for r in rows))
    n = len(rows)
    if n == 0:
        return None
    k = per_task or max(1, math.ceil(n / 1000))
    ntasks = math.ceil(n / k)
    prog = H.lammps_command()[0] if engine == "lammps" else [str(H.find_lmp_rs() or REPO / "target" / "release" / "lmp-rs")]
    throttle = f"%{max_parallel}" if max_parallel else ""
    sb = sdir / "sweep.sbatch"
    body = r"""#!/bin/bash
# @PRESET@: @N@ runs of @ENGINE@, @K@ per array task, written by tools/sweep.py
#SBATCH --job-name=sweep-@PRESET@
#SBATCH --array=0-@LAST@@THROTTLE@
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=@TIME@
#SBATCH --output=@SDIR@/slurm-%A_%a.out
# jobs.txt: one run a line, its folder, a tab, then its command-line arguments (shell-quoted)
JOBS=@JOBS@
PROG=(@PROG@)
export OMP_NUM_THREADS=1 RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
first=$(( SLURM_ARRAY_TASK_ID * @K@ + 1 ))
last=$(( first + @K@ - 1 ))
status=0
for i in $(seq "$first" "$last"); do
  line=$(sed -n "${i}p" "$JOBS")
  [ -n "$line" ] || break
  dir=${line%%$'\t'*}
  args=${line#*$'\t'}
  cd "$dir" || { status=1; continue; }
  rm -f done.json failed.json analysis.json @MARK@
  eval "set -- $args"
  t0=$SECONDS
  "${PROG[@]}" "$@" > screen.out 2>&1
  rc=$?
  echo "rc $rc wall $(( SECONDS - t0 ))" > @MARK@
  [ $rc = 0 ] || status=1
done
exit $status
"""
    for key, val in {"@PRESET@": preset, "@N@": str(n), "@ENGINE@": engine, "@K@": str(k),
                     "@LAST@": str(ntasks - 1), "@THROTTLE@": throttle, "@TIME@": walltime,
                     "@SDIR@": str(sdir), "@JOBS@": shlex.quote(str(sdir / "jobs.txt")),
                     "@PROG@": " ".join(shlex.quote(a) for a in prog), "@MARK@": EXTERNAL}.items():
        body = body.replace(key, val)
    sb.write_text(body)
    sb.chmod(0o755)
    return sb


def loop_time(log):
    """Sum of the `Loop time of T` values of a log (the wall time of a job run by MPI)."""
    try:
        text = Path(log).read_text(errors="replace")
    except OSError:
        return 0.0
    return sum(float(m) for m in re.findall(r"^Loop time of (\S+) on", text, re.M))


def collect_external(preset, engine, out, bed):
    """done.json (or failed.json) for the jobs a cluster ran (their external_done marker)."""
    n = 0
    for job in PRESETS[preset]["jobs"]:
        rundir = Path(out) / engine / job["tag"]
        mark = rundir / EXTERNAL
        if not mark.exists() or (rundir / "done.json").exists():
            continue
        words = mark.read_text().split()
        rc = int(words[1]) if len(words) > 1 and words[0] == "rc" else 1
        wall = float(words[3]) if len(words) > 3 and words[2] == "wall" else loop_time(rundir / H.LOG)
        rec = {"engine": engine, "input": job["input"], "vars": job_vars(job, bed), "rc": rc, "wall": wall,
               "argv": ["(cluster)"], "finished": time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(mark.stat().st_mtime))}
        (rundir / ("done.json" if rc == 0 else "failed.json")).write_text(json.dumps(rec, indent=1))
        n += 1
    return n


# ----------------------------------------------------------------------------------- analysis

FIELDS = ["preset", "engine", "tag", "input", "R", "en", "mu", "vexc", "nfine", "tend", "dt", "wall_s",
          "t_entry", "tss", "nwin", "vp", "vp_err", "vp_s1", "vp_err_s1", "vp_s2", "vp_err_s2",
          "vrms", "vrms_err", "vrms_s1", "vrms_err_s1", "vrms_s2", "vrms_err_s2", "vrms_z", "vp_disp",
          "vrms_bed", "n_trapped", "frac_trapped", "alpha", "alpha_err", "alpha_D", "alpha_fit",
          "staircase_vp_s2", "drude_vrms_s2", "rundir", "program", "commit", "command"]


def analyze_job(rundir, job, refresh=False):
    rundir = Path(rundir)
    cache = rundir / "analysis.json"
    dump = rundir / job["vars"].get("dump", "dump.fines")
    if cache.exists() and not refresh and dump.exists() and cache.stat().st_mtime >= dump.stat().st_mtime:
        return json.loads(cache.read_text())
    v = job["vars"]
    # R, D, g, dt from the run's own log (its PARAMS line); a -var given to the job wins
    opt = {k: float(v[k]) for k in ("R", "D", "g") if k in v}
    res = PA.analyze_run(rundir, tss=job["tss"], t_relax=job.get("relax", 0.05), **opt)
    cache.write_text(json.dumps(res, default=float))
    return res


def result_rows(preset, out, engines, status, log=print):
    rows = []
    for engine in engines:
        for job in PRESETS[preset]["jobs"]:
            rec = status.get((engine, job["tag"]))
            rundir = Path(out) / engine / job["tag"]
            if not rec:
                continue
            try:
                a = analyze_job(rundir, job)
            except Exception as ex:  # a broken run must not stop the table
                log(f"analysis of {rundir} failed: {ex}")
                continue
            v = job["vars"]
            # parameters as the run reports them (PARAMS line of its log)
            en = float(a.get("en", v.get("en", math.nan)))
            row = {"preset": preset, "engine": engine, "tag": job["tag"], "input": job["input"],
                   "R": float(a["R"]), "en": en, "mu": float(a.get("mu", v.get("mu", math.nan))),
                   "vexc": float(a.get("vexc", v.get("vexc", 0.0))), "nfine": int(a.get("nfine", v.get("nfine", 0))),
                   "tend": float(a.get("tend", v.get("tend", 0))), "dt": a.get("dt"), "wall_s": rec["wall"],
                   "program": rec.get("program", ""), "commit": rec.get("commit", ""),
                   "command": rec.get("command", ""),
                   "staircase_vp_s2": float(PA.staircase_vp(en)), "drude_vrms_s2": float(PA.drude_vrms(en))}
            for k in FIELDS:
                if k not in row:
                    row[k] = a.get(k, math.nan)
            row["rundir"] = str(rundir)
            rows.append(row)
    return rows


def write_csv(rows, path, fields=FIELDS):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r.get(k), float) else r.get(k)) for k in fields})


def pm(v, e, nd=4):
    if v is None or not isinstance(v, (int, float)) or not math.isfinite(v):
        return "—"
    return f"{v:.{nd}f} ± {e:.{nd}f}" if e is not None and math.isfinite(e) else f"{v:.{nd}f}"


def side_by_side(preset, rows, out):
    """CSV + markdown table: LAMMPS vs lmp-rs per tag (placeholders where a side is missing)."""
    by = {}
    for r in rows:
        by.setdefault(r["tag"], {})[r["engine"]] = r
    fields = ["tag", "R", "en", "mu", "vexc",
              "vp_s1_lammps", "vp_err_s1_lammps", "vp_s1_lmprs", "vp_err_s1_lmprs", "vp_nsigma",
              "vrms_s1_lammps", "vrms_err_s1_lammps", "vrms_s1_lmprs", "vrms_err_s1_lmprs", "vrms_nsigma",
              "wall_lammps", "wall_lmprs", "speedup"]
    tab = []
    md = ["| run | v_p/√(gD) LAMMPS | v_p/√(gD) lmp-rs | Δ/σ | v_rms/√(gD) LAMMPS | v_rms/√(gD) lmp-rs | Δ/σ | wall LAMMPS s | wall lmp-rs s | speed-up |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for job in PRESETS[preset]["jobs"]:
        t = job["tag"]
        L = by.get(t, {}).get("lammps")
        Rr = by.get(t, {}).get("lmp-rs")
        base = L or Rr
        if base is None:
            continue
        row = {"tag": t, "R": base["R"], "en": base["en"], "mu": base["mu"], "vexc": base["vexc"]}
        cells = []
        for q in ("vp", "vrms"):
            for side, r in (("lammps", L), ("lmprs", Rr)):
                row[f"{q}_s1_{side}"] = r[f"{q}_s1"] if r else math.nan
                row[f"{q}_err_s1_{side}"] = r[f"{q}_err_s1"] if r else math.nan
            if L and Rr:
                s = math.hypot(L[f"{q}_err_s1"], Rr[f"{q}_err_s1"])
                row[f"{q}_nsigma"] = (Rr[f"{q}_s1"] - L[f"{q}_s1"]) / s if s > 0 else math.nan
            else:
                row[f"{q}_nsigma"] = math.nan
            cells += [pm(row[f"{q}_s1_lammps"], row[f"{q}_err_s1_lammps"]),
                      pm(row[f"{q}_s1_lmprs"], row[f"{q}_err_s1_lmprs"]) if Rr else "*(pending)*",
                      f"{row[f'{q}_nsigma']:+.1f}" if math.isfinite(row[f"{q}_nsigma"]) else "—"]
        row["wall_lammps"] = L["wall_s"] if L else math.nan
        row["wall_lmprs"] = Rr["wall_s"] if Rr else math.nan
        row["speedup"] = row["wall_lammps"] / row["wall_lmprs"] if L and Rr else math.nan
        tab.append(row)
        md.append(f"| {t} | {cells[0]} | {cells[1]} | {cells[2]} | {cells[3]} | {cells[4]} | {cells[5]} | "
                  f"{row['wall_lammps']:.1f} | " + (f"{row['wall_lmprs']:.1f} | {row['speedup']:.2f} |" if Rr else "*(pending)* | — |"))
    write_csv(tab, Path(out) / "side_by_side.csv", fields)
    (Path(out) / "side_by_side.md").write_text("\n".join(md) + "\n")
    return "\n".join(md)


def summary_table(rows):
    md = ["| engine | run | v_p (m/s) | v_p/√(gD) | v_p/√(gD(1−Rp/R)) | staircase | v_rms (m/s) | v_rms/√(gD) | v_rms/√(gD(1−Rp/R)) | Drude | trapped | α/D | wall s |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ad = r["alpha_D"]
        md.append(f"| {r['engine']} | {r['tag']} | {pm(r['vp'], r['vp_err'])} | {pm(r['vp_s1'], r['vp_err_s1'], 3)} | "
                  f"{pm(r['vp_s2'], r['vp_err_s2'], 3)} | {r['staircase_vp_s2']:.3f} | {pm(r['vrms'], r['vrms_err'])} | "
                  f"{pm(r['vrms_s1'], r['vrms_err_s1'], 3)} | {pm(r['vrms_s2'], r['vrms_err_s2'], 3)} | {r['drude_vrms_s2']:.3f} | "
                  f"{r['n_trapped']}/{r['nfine']} | {ad:.0f} | {r['wall_s']:.1f} |".replace("| inf |", "| ∞ |"))
    return "\n".join(md)


def main(argv=None):
    ap = argparse.ArgumentParser(description="percolation study sweep runner",
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("preset", nargs="?")
    ap.add_argument("--engine", default="lammps", choices=["lammps", "lmp-rs", "both"])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default=None, help="output folder (default scratch/sweeps/PRESET)")
    ap.add_argument("--list", action="store_true", help="list the presets")
    ap.add_argument("--analyze-only", action="store_true", help="do not run, analyse what is done")
    ap.add_argument("--timeout", type=float, default=6 * 3600, help="per-run limit [s]")
    ap.add_argument("--no-figures", action="store_true")
    ap.add_argument("--file", default=None, help="preset file, TOML or YAML (default tools/sweeps.toml)")
    ap.add_argument("--grid", action="append", default=[], metavar="NAME=v1,v2",
                    help="a sweep axis (repeatable): a preset from the command line")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=V", help="a -var common to every job")
    ap.add_argument("--seeds", default=None, metavar="s1,s2", help="repeat every job with these seeds")
    ap.add_argument("--input", default="in.percolate", help="with --grid: the script under inputs/")
    ap.add_argument("--tss", type=float, default=1.0, help="with --grid: start of the steady window [s]")
    ap.add_argument("--relax", type=float, default=0.05, help="with --grid: relaxation after entry [s]")
    ap.add_argument("--name", default="cli", help="with --grid: the preset's name (output folder)")
    ap.add_argument("--mpi-script", type=int, metavar="N", help="write OUT/mpi/run_mpi.sh for N MPI partitions (uloop) and stop")
    ap.add_argument("--mpi", type=int, metavar="N", help="write the MPI partition script and run it here")
    ap.add_argument("--slurm", action="store_true", help="write OUT/slurm/sweep.sbatch (a Slurm job array) and stop")
    ap.add_argument("--per-task", type=int, default=None, help="Slurm: runs per array task")
    ap.add_argument("--max-parallel", type=int, default=None, help="Slurm: array tasks at a time (%%M)")
    ap.add_argument("--time", default="24:00:00", help="Slurm: time limit of one array task")
    a = ap.parse_args(argv)
    if a.file:
        PRESETS.clear()
        PRESETS.update(load_presets(a.file))
    if a.grid:
        PRESETS[a.name] = preset_from_cli(a.grid, a.set, a.input, a.tss, a.relax, a.seeds, a.name)
        a.preset = a.preset or a.name
    elif a.set or a.seeds:
        print("sweep: --set/--seeds need --grid (or put them in a preset file)", file=sys.stderr)
        return 2
    if a.list or not a.preset:
        width = max(len(k) for k in PRESETS)
        for k, p in PRESETS.items():
            print(f"{k:{width}s} {len(p['jobs']):4d} jobs  {p['doc']}")
        return 0
    if a.preset not in PRESETS:
        print(f"unknown preset {a.preset}; try --list", file=sys.stderr)
        return 2
    out = Path(a.out) if a.out else REPO / "scratch" / "sweeps" / a.preset
    out.mkdir(parents=True, exist_ok=True)
    engines = engines_for(a.engine)

    def log(msg):
        print(msg, flush=True)

    cluster = a.mpi_script or a.mpi or a.slurm
    if cluster and a.engine == "both":
        print("--mpi/--mpi-script/--slurm run one engine: give --engine lmp-rs or --engine lammps", file=sys.stderr)
        return 2
    if a.slurm:
        sb = write_slurm(a.preset, a.engine, out, make_bed(a.preset, out, log), a.per_task, a.max_parallel, a.time)
        log(f"wrote {sb}: sbatch it, then tools/sweep.py {a.preset} --engine {a.engine} --analyze-only" if sb
            else "every job is done already")
        return 0
    if a.mpi_script or a.mpi:
        sh = write_mpi_script(a.preset, a.engine, out, a.mpi_script or a.mpi, make_bed(a.preset, out, log))
        if sh is None:
            log("every job is done already")
        elif a.mpi_script:
            log(f"wrote {sh}: run it, then tools/sweep.py {a.preset} --engine {a.engine} --analyze-only")
            return 0
        else:
            log(f"running {sh}")
            rc = subprocess.run([str(sh)]).returncode
            log(f"run_mpi.sh ended with status {rc}")
        a.analyze_only = True
    if a.analyze_only:
        for e in engines:
            n = collect_external(a.preset, e, out, make_bed(a.preset, out, log))
            if n:
                log(f"{e}: {n} jobs run on the cluster collected")
        status = {}
        for e in engines:
            for job in PRESETS[a.preset]["jobs"]:
                f = out / e / job["tag"] / "done.json"
                if f.exists():
                    status[(e, job["tag"])] = json.loads(f.read_text())
    else:
        status = run_sweep(a.preset, a.engine, out, a.jobs, a.timeout, log)
    rows = result_rows(a.preset, out, engines, status, log)
    for e in engines:
        er = [r for r in rows if r["engine"] == e]
        if er:
            write_csv(er, out / f"results_{e}.csv")
            log(f"wrote {out / f'results_{e}.csv'} ({len(er)} runs)")
    log(summary_table(rows))
    if a.engine == "both":
        log(side_by_side(a.preset, rows, out))
    if not a.no_figures and rows:
        import study_figures
        figs = study_figures.sweep_figures(rows, out / "figures", bed=make_bed(a.preset, out, log))
        log("figures: " + ", ".join(str(f) for f in figs))
    failed = [k for k, v in status.items() if v is None]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
