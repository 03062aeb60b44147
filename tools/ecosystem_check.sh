#!/bin/bash
# Ecosystem proof (issue 6): write lmp-rs outputs under the file names of
# shared/golden/ecosystem/samples/ (same inputs, columns and dump_modify settings as
# make_samples.py there) and run that folder's run_all.py over them, which feeds every file
# to MDAnalysis, ASE, OVITO, LAMMPS itself (read_dump / rerun / read_data) and the log
# readers, and reports a REGRESSION for any check that passes on LAMMPS's own sample but not
# on the lmp-rs file (exit 1). Readers that are not installed are reported as skipped.
#
#   bash tools/ecosystem_check.sh [OUTDIR]       # default: a fresh temporary folder
#
# Env: LMP_RS (binary, default target/release/lmp-rs), PYTHON (default .venv/bin/python,
# else python3), LMP_SHARED (default <repo>/../shared, as for the Rust tests).
# Needs: lammps[mpi] (for the LAMMPS checks), MDAnalysis, ase, ovito (tools/setup_env.sh
# installs them); lammps-logfile optional. Takes about 40 s on 2 cores.
#
# data.atomic comes from make_samples.py's atomic_data script (atom_style atomic, no run).
# The triclinic samples (dump.triclinic.lammpstrj,
# dump.triclinic_scaled.lammpstrj, data.triclinic, log.triclinic.lammps) come from
# make_samples.py's triclinic_run script; dump.lammps.yaml and dump.extxyz from the main run.
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
LMP_RS=${LMP_RS:-$ROOT/target/release/lmp-rs}
if [ -z "${PYTHON:-}" ]; then
  if [ -x "$ROOT/.venv/bin/python" ]; then PYTHON=$ROOT/.venv/bin/python
  else PYTHON=python3; fi
fi
if [ -z "${LMP_SHARED:-}" ]; then
  LMP_SHARED=$ROOT/../shared
fi
ECO=$LMP_SHARED/golden/ecosystem
OUT=${1:-$(mktemp -d /tmp/lmprs_ecosystem.XXXXXX)}
mkdir -p "$OUT"
[ -x "$LMP_RS" ] || { echo "ecosystem_check: no lmp-rs binary at $LMP_RS (cargo build --release)"; exit 2; }
[ -f "$ECO/run_all.py" ] || { echo "ecosystem_check: no $ECO/run_all.py"; exit 2; }

# the main granular system of make_samples.py (GRAN)
gran() {
  cat <<'EOF'
units           si
atom_style      sphere
dimension       3
boundary        p p f
comm_modify     vel yes
region          box block 0 0.01 0 0.01 0 0.02 units box
create_box      2 box
create_atoms    1 single 0.0025 0.0025 0.004 units box
create_atoms    2 single 0.0075 0.0025 0.006 units box
create_atoms    1 single 0.0025 0.0075 0.008 units box
create_atoms    2 single 0.0075 0.0075 0.010 units box
create_atoms    1 single 0.0050 0.0050 0.012 units box
create_atoms    2 single 0.0099 0.0050 0.014 units box
create_atoms    1 single 0.0001 0.0050 0.016 units box
create_atoms    2 single 0.0050 0.00005 0.018 units box
set             type 1 diameter 0.001
set             type 2 diameter 0.0008
set             group all density 2500
velocity        all set 0.05 -0.03 0.0 units box
set             type 1 omega 10.0 -20.0 5.0
pair_style      granular
pair_coeff      * * hertz/material 1e7 0.3 0.3 tangential linear_history 1.0 0.0 0.5 damping tsuji
fix             wall all wall/gran granular hertz/material 1e7 0.3 0.3 tangential linear_history 1.0 0.0 0.5 damping tsuji zplane 0.0 NULL
fix             grav all gravity 9.81 vector 0 0 -1
fix             integ all nve/sphere
timestep        1e-6
neighbor        0.0002 bin
neigh_modify    delay 0
compute         ke all ke
compute         rke all erotate/sphere
thermo_style    custom step atoms ke c_rke
thermo          500
thermo_modify   norm no
EOF
}

# name|style|columns|dump_modify ("-" = sort -1, descending id)
VARIANTS='dump.unscaled.lammpstrj|custom|id type x y z vx vy vz radius|
dump.scaled.lammpstrj|custom|id type xs ys zs vx vy vz radius|
dump.image.lammpstrj|custom|id type x y z ix iy iz vx vy vz radius|
dump.unwrapped.lammpstrj|custom|id type xu yu zu vx vy vz radius|
dump.scaled_unwrapped.lammpstrj|custom|id type xsu ysu zsu vx vy vz radius|
dump.atom.lammpstrj|atom||
dump.full.lammpstrj|custom|id type mass diameter x y z vx vy vz fx fy fz omegax omegay omegaz|
dump.unscaled.lammpstrj.gz|custom/gz|id type x y z vx vy vz radius|
dump.precise.lammpstrj|custom|id type x y z ix iy iz vx vy vz radius|format float %.17g
dump.timeunits.lammpstrj|custom|id type x y z vx vy vz radius|units yes time yes
dump.element.lammpstrj|custom|id type element x y z vx vy vz radius|element C O
dump.unsorted.lammpstrj|custom|id type x y z vx vy vz radius|-
dump.lammps.yaml|yaml|id type x y z vx vy vz radius|
dump.xyz|xyz||
dump.extxyz|extxyz||element C O'

main_input() {
  gran
  local i=0 vname style cols mod
  while IFS="|" read -r vname style cols mod; do
    [ -z "$vname" ] && continue
    echo "dump            d$i all $style 1000 $vname $cols"
    if [ "$mod" = "-" ]; then echo "dump_modify     d$i sort -1"
    else echo "dump_modify     d$i sort id $mod"; fi
    i=$((i+1))
  done <<< "$VARIANTS"
  echo "run             3000"
  for j in $(seq 0 $((i-1))); do echo "undump          d$j"; done
  cat <<'EOF2'
run             1000
variable        zmin equal bound(all,zmin)
thermo_style    custom step time atoms ke c_rke v_zmin cpu
run             1000
write_data      data.sphere
EOF2
}

varn_input() {
  gran
  cat <<'EOF'
dump            dv all custom 500 dump.varN.lammpstrj id type x y z vx vy vz radius
dump_modify     dv sort id
run             1000
create_atoms    2 single 0.005 0.005 0.0185 units box
set             atom 9 diameter 0.0008 density 2500
run             1000
EOF
}

# make_samples.py triclinic_run: a shifted triclinic box tilted in xy and xz
triclinic_input() {
  cat <<'EOF'
units           si
atom_style      sphere
boundary        p p p
comm_modify     vel yes
region          box prism -0.005 0.005 -0.002 0.008 0.001 0.011 0.002 0.001 0.0 units box
create_box      1 box
create_atoms    1 single 0.0 0.0 0.003 units box
create_atoms    1 single 0.004 0.003 0.006 units box
create_atoms    1 single 0.0055 0.007 0.009 units box
create_atoms    1 single -0.003 0.001 0.0105 units box
set             type 1 diameter 0.001
set             group all density 2500
velocity        all set 0.2 0.1 -0.05 units box
pair_style      granular
pair_coeff      * * hooke 1e3 0.5 tangential linear_nohistory 1.0 0.5 damping mass_velocity
fix             integ all nve/sphere
timestep        1e-5
thermo          100
dump            dt all custom 100 dump.triclinic.lammpstrj id type x y z ix iy iz vx vy vz radius
dump            ds all custom 100 dump.triclinic_scaled.lammpstrj id type xs ys zs vx vy vz radius
dump_modify     dt sort id
dump_modify     ds sort id
run             300
write_data      data.triclinic
EOF
}

# make_samples.py atomic_data: a plain atom_style atomic data file
atomic_input() {
  cat <<'EOF'
units lj
atom_style atomic
region box block 0 4 0 4 0 4
create_box 2 box
create_atoms 1 single 0.5 0.5 0.5
create_atoms 2 single 1.5 1.5 1.5
create_atoms 1 single 3.9 2.0 2.0
mass * 1.0
velocity all set 0.1 0.2 0.3
write_data data.atomic
EOF
}

multi_input() { gran; printf 'thermo_style multi\nthermo_modify norm no\nrun 1000\nrun 500\n'; }
yaml_input() { gran; printf 'thermo_style custom step atoms ke c_rke\nthermo_modify line yaml\nthermo_modify norm no\nrun 1000\nrun 500\n'; }

NOTES=()
# run_case NAME LOG: writes in.NAME from NAME_input, runs lmp-rs in OUT; if lmp-rs lacks
# fix wall/gran, runs again without it (the floor is never touched in these 5000 steps:
# the lowest sphere starts 3.5 mm above it and falls 0.12 mm) and says so.
run_case() {
  local name=$1 log=$2
  "${name}_input" > "$OUT/in.$name"
  ( cd "$OUT" && "$LMP_RS" -in "in.$name" -log "$log" -screen none ) > "$OUT/err.$name" 2>&1
  local rc=$?
  if [ $rc -ne 0 ] && grep -q "Unrecognized fix style 'wall/gran'" "$OUT/$log" "$OUT/err.$name" 2>/dev/null; then
    grep -v "^fix             wall " "$OUT/in.$name" > "$OUT/in.$name.nowall"
    mv "$OUT/in.$name.nowall" "$OUT/in.$name"
    ( cd "$OUT" && "$LMP_RS" -in "in.$name" -log "$log" -screen none ) > "$OUT/err.$name" 2>&1
    rc=$?
    NOTES+=("$name: ran without fix wall/gran (not in this lmp-rs build; inactive in this run)")
  fi
  return $rc
}

# run_or_report NAME LOG: run_case, and note a failure (its files are then missing)
run_or_report() {
  if ! run_case "$1" "$2"; then
    NOTES+=("$1: lmp-rs FAILED ($(grep -h "^ERROR" "$OUT/$2" "$OUT/err.$1" 2>/dev/null | head -1)); its files are missing or partial")
  fi
}

# main run: a dump variant lmp-rs cannot write yet is dropped (and reported), so the
# others are still checked
for try in 1 2 3 4 5 6 7 8; do
  run_case main log.custom.lammps && break
  err=$(grep -h "^ERROR" "$OUT/log.custom.lammps" "$OUT/err.main" 2>/dev/null | head -1)
  [ -z "$err" ] && break
  drop=""
  if [[ $err =~ Invalid\ attribute\ ([^ ]+)\ in\ dump ]]; then drop=" ${BASH_REMATCH[1]} "
  elif [[ $err =~ dump_modify\ keyword\ \'([^\']+)\' ]]; then drop=" ${BASH_REMATCH[1]} "
  elif [[ $err =~ Unrecognized\ dump\ style\ \'([^\']+)\' ]]; then drop="|${BASH_REMATCH[1]}|"
  fi
  if [ -z "$drop" ]; then NOTES+=("main: lmp-rs FAILED ($err); its files are missing or partial"); break; fi
  kept=""
  while IFS= read -r v; do
    [ -z "$v" ] && continue
    if [[ " ${v//|/ | } " == *"$drop"* ]]; then NOTES+=("not written: ${v%%|*} (lmp-rs: $err)")
    else kept="$kept$v"$'\n'; fi
  done <<< "$VARIANTS"
  VARIANTS=$kept
  rm -f "$OUT"/dump.* "$OUT"/data.sphere
done
run_or_report varn log.varN.lammps
run_or_report multi log.multi.lammps
run_or_report yaml log.yaml.lammps
run_or_report triclinic log.triclinic.lammps
run_or_report atomic log.atomic.lammps
rm -f "$OUT"/err.* "$OUT"/log.lammps "$OUT"/log.atomic.lammps
echo "ecosystem_check: lmp-rs outputs in $OUT"
if [ ${#NOTES[@]} -gt 0 ]; then echo "notes:"; printf '  %s\n' "${NOTES[@]}" | sort -u; fi
"$PYTHON" "$ECO/run_all.py" --samples "$OUT" --python "$PYTHON"
rc=$?
exit $rc
