#!/usr/bin/env bash
# Set a machine up for the test suite: a Python venv (.venv) with the real LAMMPS 22 Jul 2025
# (PyPI lammps[mpi], whose mpich wheel provides libmpi.so.12), numpy, pytest and the study
# tools' scipy + matplotlib; maturin and nbclient/ipykernel for the Python module and its
# notebook; then the release build of lmp-rs (no MPI) and the Python module `lmp_rs` (pip
# install ./python, into .venv); then the MPI build (cargo feature `mpi`, into
# target/mpi/release/lmp-rs) against the system's MPICH, whose Debian packages (mpich
# libmpich-dev, and libclang-dev for rsmpi's bindgen) are installed with apt-get when missing
# and we are root. SKIP_MPI=1 skips the MPI part. Idempotent: an existing .venv with LAMMPS is
# kept (a fresh machine installs in about a minute).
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
# CI=true). OVITO (pinned; ~210 MB download with PySide6-Essentials, ~520 MB installed, about
# 15 s on a fast link) is installed too, so that its column of the matrix runs; CI_NO_OVITO=1
# skips it (the column is then reported as not checked, and a CI=true run fails).
if [ "${CI_NO_READERS:-0}" != 1 ] && ! .venv/bin/python -c "import MDAnalysis, ase, lammps_logfile, yaml" >/dev/null 2>&1; then
  .venv/bin/python -m pip install -q "MDAnalysis==2.11.0" "ase==3.30.0" lammps-logfile pyyaml
fi
if [ "${CI_NO_READERS:-0}" != 1 ] && [ "${CI_NO_OVITO:-0}" != 1 ] && ! .venv/bin/python -c "import ovito" >/dev/null 2>&1; then
  .venv/bin/python -m pip install -q "ovito==3.17.2"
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
if [ "${SKIP_MPI:-0}" != 1 ]; then
  # the system MPI, never the venv's (its mpicc would make the binary need the wheel's libmpi)
  if ! command -v mpicc.mpich >/dev/null 2>&1 || ! command -v mpiexec.mpich >/dev/null 2>&1 \
     || ! ls /usr/lib/llvm-*/lib/libclang-[0-9]*.so* >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
      echo "installing MPICH and libclang (Debian packages mpich libmpich-dev libclang-dev)"
      if ! { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive \
             apt-get install -y -q mpich libmpich-dev libclang-dev >/dev/null; }; then
        echo "WARNING: apt-get could not install MPICH; the MPI build is skipped"
      fi
    else
      echo "note: no MPICH development files (apt-get install mpich libmpich-dev libclang-dev as root); MPI build skipped"
    fi
  fi
  if command -v mpicc.mpich >/dev/null 2>&1; then
    if MPICC=$(command -v mpicc.mpich) cargo build --release --features mpi --target-dir target/mpi; then
      echo "MPI build (target/mpi/release/lmp-rs) done after $(( $(date +%s) - t0 )) s"
    else
      # not fatal here: tools/test_all.sh then reports the MPI build's tests as failed
      echo "WARNING: the MPI build (cargo build --release --features mpi) failed"
    fi
  fi
fi
