#!/usr/bin/env bash
# The project's one test command (README): Rust tests, harness unit tests, reference
# reproduction check, and the live LAMMPS-vs-lmp-rs validation over inputs/validation/*.in.
#
# Validation cases count as required only when listed in $LMP_RS_VALIDATE_ONLY ("case1 case2")
# or, if that is unset, in inputs/validation/PASSING (one name per line, # comments); other
# cases are run and reported but do not fail the suite. Set LMP_RS_VALIDATE_ONLY=all to
# require every case. Python: $PYTHON, else .venv/bin/python, else python3.
# The reader matrix (tools/ecosystem_check.sh + ecosystem_compare.py: MDAnalysis, ase, LAMMPS's
# read_dump/read_data, lammps.formats.LogFile, lammps-logfile, OVITO when installed, on lmp-rs's
# files) runs last when MDAnalysis and ase import (setup_env.sh installs them, and OVITO); without
# them it is reported as skipped, and under CI=true it fails (also when OVITO is missing:
# CI_NO_OVITO=1 accepts that).
# Skips: SKIP_CARGO=1, SKIP_PYTEST=1, SKIP_REFCHECK=1, SKIP_VALIDATE=1, SKIP_READERS=1, SKIP_PYTHON=1 (the Python
# module's tests and the notebook), SKIP_MPI=1 (the MPI build's tests).
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
# a new machine: venv with the real LAMMPS, release build (SKIP_SETUP=1 to skip)
if [ "${SKIP_SETUP:-0}" != 1 ]; then
  bash tools/setup_env.sh || { echo "setup failed"; echo "0 passed, 1 failed"; exit 1; }
fi
if [ -n "${PYTHON:-}" ]; then PY=$PYTHON
elif [ -x .venv/bin/python ]; then PY=.venv/bin/python
else PY=python3; fi
pass=0; fail=0; soft=0
ok()  { pass=$((pass+1)); echo "PASS  $1"; }
bad() { fail=$((fail+1)); echo "FAIL  $1"; }

if [ "${SKIP_CARGO:-0}" != 1 ]; then
  echo "== cargo test --release"
  if cargo test --release; then ok "cargo test"; else bad "cargo test"; fi
fi

if [ "${SKIP_CARGO:-0}" != 1 ] && [ "${SKIP_MPI:-0}" != 1 ]; then
  # the MPI build (feature mpi; tools/setup_env.sh installs MPICH): partitions over
  # mpiexec -np 2 and -np 3, one frozen-bed run over 1/2/3 ranks, and the threaded
  # partitions of its one-rank start
  if command -v mpicc.mpich >/dev/null 2>&1 && command -v mpiexec.mpich >/dev/null 2>&1; then
    echo "== cargo test --release --features mpi (target/mpi)"
    if MPICC=$(command -v mpicc.mpich) LMP_RS_MPIEXEC=$(command -v mpiexec.mpich) \
       cargo test --release --features mpi --target-dir target/mpi --test mpi --test partition --test accel_switches; then
      ok "cargo test --features mpi"; else bad "cargo test --features mpi"; fi
  else
    echo "info  no MPICH (mpicc.mpich, mpiexec.mpich): the MPI build is not tested (tools/setup_env.sh installs it)"
  fi
fi

if [ "${SKIP_CARGO:-0}" != 1 ]; then
  # the fuzz target (fuzz/README.md) keeps building; running the fuzzer needs nightly
  echo "== cargo check --manifest-path fuzz/Cargo.toml"
  if cargo check --manifest-path fuzz/Cargo.toml; then ok "fuzz target builds"; else bad "fuzz target builds"; fi
fi

if [ "${SKIP_PYTEST:-0}" != 1 ]; then
  echo "== pytest -q tools/tests"
  if "$PY" -m pytest -q tools/tests; then ok "pytest tools/tests"; else bad "pytest tools/tests"; fi
fi

if [ "${SKIP_PYTHON:-0}" != 1 ]; then
  # the Python module (installed by tools/setup_env.sh): the same script under LAMMPS's
  # module and lmp-rs's, and the notebook executed end to end
  echo "== pytest -q python/tests"
  t=$(date +%s)
  if "$PY" -m pytest -q python/tests; then ok "pytest python/tests"; else bad "pytest python/tests"; fi
  echo "python module tests took $(( $(date +%s) - t )) s"
fi

if [ "${SKIP_REFCHECK:-0}" != 1 ]; then
  echo "== make_reference.py --check"
  if "$PY" tools/make_reference.py --check; then ok "make_reference --check"; else bad "make_reference --check"; fi
fi

if [ "${SKIP_VALIDATE:-0}" != 1 ]; then
  echo "== validate.py over inputs/validation"
  if [ -n "${LMP_RS_VALIDATE_ONLY+x}" ]; then required=" ${LMP_RS_VALIDATE_ONLY} "
  elif [ -f inputs/validation/PASSING ]; then required=" $(sed 's/#.*//' inputs/validation/PASSING | tr '\n' ' ') "
  else required=" "; fi
  summary=()
  for inp in inputs/validation/*.in; do
    c=$(basename "$inp" .in)
    out=$("$PY" tools/validate.py "$inp" -q 2>&1); rc=$?
    case $rc in 0) verdict=agree;; 1) verdict=DISAGREE;; 2) verdict=SIDE-FAILED;; *) verdict="rc=$rc";; esac
    if [[ "$required" == *" all "* || "$required" == *" $c "* ]]; then
      if [ $rc = 0 ]; then ok "validate $c"; else bad "validate $c ($verdict)"; echo "$out" | tail -15; fi
    else
      if [ $rc = 0 ]; then ok "validate $c (not yet in PASSING)"
      else soft=$((soft+1)); echo "info  validate $c: $verdict (not in PASSING: not counted)"; echo "$out" | tail -4 | sed 's/^/      /'; fi
    fi
    summary+=("$c:$verdict")
  done
  echo "validation summary: ${summary[*]}"
  echo "$soft validation case(s) outside PASSING did not agree (reported only)"
fi
if [ "${SKIP_READERS:-0}" != 1 ]; then
  echo "== reader matrix: tools/ecosystem_check.sh + tools/ecosystem_compare.py"
  if "$PY" -c "import MDAnalysis, ase" >/dev/null 2>&1; then
    t0=$(date +%s)
    eco=$(mktemp -d "${TMPDIR:-/tmp}/lmprs_readers.XXXXXX")
    case $PY in /*) apy=$PY;; */*) apy=$ROOT/$PY;; *) apy=$PY;; esac
    PYTHON="$apy" bash tools/ecosystem_check.sh "$eco/out" > "$eco/matrix.log" 2>&1; rc1=$?
    summary=$("$PY" tools/ecosystem_compare.py "$eco/matrix.log"); rc2=$?
    echo "$summary"
    # a matrix that checked nothing is a failure, not a pass
    if [[ "$summary" =~ ^ecosystem:\ 0\ reader ]]; then rc2=1; fi
    # under CI every reader column runs, OVITO's included (setup_env.sh installs it)
    if [[ "${CI:-}" =~ ^(true|1|yes)$ ]] && [ "${CI_NO_OVITO:-0}" != 1 ] && ! "$PY" -c "import ovito" >/dev/null 2>&1; then
      rc2=1; echo "OVITO is not installed (bash tools/setup_env.sh installs it; CI_NO_OVITO=1 to run without it)"
    fi
    if [ $rc1 = 0 ] && [ $rc2 = 0 ]; then ok "reader matrix ($(( $(date +%s) - t0 )) s)"
    else bad "reader matrix (check rc=$rc1, compare rc=$rc2)"; grep -E "REGRESSION|FAIL|ERROR" "$eco/matrix.log" | head -20; fi
    rm -rf "$eco"
  elif [[ "${CI:-}" =~ ^(true|1|yes)$ ]]; then
    bad "reader matrix (MDAnalysis/ase not installed: bash tools/setup_env.sh installs them)"
  else
    echo "info  reader matrix skipped: MDAnalysis/ase not installed (bash tools/setup_env.sh installs them)"
  fi
fi
echo "$pass passed, $fail failed"
[ $fail = 0 ]
