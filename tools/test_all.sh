#!/usr/bin/env bash
# The project's one test command (README): Rust tests, harness unit tests, reference
# reproduction check, and the live LAMMPS-vs-lmp-rs validation over inputs/validation/*.in.
#
# Validation cases count as required only when listed in $LMP_RS_VALIDATE_ONLY ("case1 case2")
# or, if that is unset, in inputs/validation/PASSING (one name per line, # comments); other
# cases are run and reported but do not fail the suite. Set LMP_RS_VALIDATE_ONLY=all to
# require every case. Python: $PYTHON, else .venv/bin/python, else python3.
# Skips: SKIP_CARGO=1, SKIP_REFCHECK=1, SKIP_VALIDATE=1, SKIP_MPI=1 (the MPI build's tests).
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
  # mpiexec -np 2 and -np 3, and the threaded partitions of its one-rank start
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

echo "== pytest -q tools/tests"
if "$PY" -m pytest -q tools/tests; then ok "pytest tools/tests"; else bad "pytest tools/tests"; fi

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
echo "$pass passed, $fail failed"
[ $fail = 0 ]
