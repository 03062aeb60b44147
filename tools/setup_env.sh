#!/usr/bin/env bash
# Set a machine up for the test suite: a Python venv (.venv) with the real LAMMPS 22 Jul 2025
# (PyPI lammps[mpi], whose mpich wheel provides libmpi.so.12), numpy, pytest and the study
# tools' scipy + matplotlib; maturin and nbclient/ipykernel for the Python module and its
# notebook; then the release build of lmp-rs and the Python module `lmp_rs` (pip install
# ./python, into .venv). Idempotent: an existing .venv with LAMMPS is kept (a fresh machine
# installs in about a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
if ! .venv/bin/python -c "import lammps, numpy, scipy, matplotlib, pytest" >/dev/null 2>&1; then
  [ -x .venv/bin/python ] || python3 -m venv .venv
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q "lammps[mpi]==2025.7.22.4.0" numpy pytest scipy matplotlib
fi
# The reader matrix of tools/test_all.sh (tools/ecosystem_check.sh: other programs reading
# lmp-rs's files): MDAnalysis, ase, lammps-logfile and PyYAML, ~100 MB, about a minute from PyPI.
# CI_NO_READERS=1 skips them (test_all.sh then reports the matrix as skipped, or fails under
# CI=true); CI_OVITO=1 also installs OVITO (~0.5 GB; its column is skipped without it).
if [ "${CI_NO_READERS:-0}" != 1 ] && ! .venv/bin/python -c "import MDAnalysis, ase, lammps_logfile, yaml" >/dev/null 2>&1; then
  .venv/bin/python -m pip install -q "MDAnalysis==2.11.0" "ase==3.30.0" lammps-logfile pyyaml
fi
if [ "${CI_OVITO:-0}" = 1 ]; then
  .venv/bin/python -m pip install -q ovito
fi
if ! .venv/bin/python -c "import maturin, nbclient, nbformat, ipykernel" >/dev/null 2>&1; then
  .venv/bin/python -m pip install -q maturin nbclient nbformat ipykernel
fi
echo "venv ready after $(( $(date +%s) - t0 )) s"
cargo build --release
echo "build done after $(( $(date +%s) - t0 )) s"
# the Python module (python/, PyO3 + maturin; a workspace member, so the library just built
# is reused), with maturin from .venv/bin; a failed build does not stop the setup
# (python/tests then fail, naming it)
PATH="$(pwd)/.venv/bin:$PATH" .venv/bin/python -m pip install -q --no-build-isolation ./python ||
  echo "setup_env: building the Python module (pip install ./python) FAILED"
echo "python module installed after $(( $(date +%s) - t0 )) s"
