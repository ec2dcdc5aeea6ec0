#!/usr/bin/env bash
# End to end from LAMMPS: the seed-003 dry case run by LAMMPS from the shipped input
# (in.seed003_branches: steady shear from the lattice, i.e. a start-up, to strain 10, a
# write_restart, then a reversal and a cessation branch read back from the restart), SEEDS
# seeds, each imported with `grainflow dem import lammps` and all calibrated together with
# `grainflow calibrate` (calibrate_from_lammps.prm), with the report.
#
#   examples/lammps/calibrate_from_lammps.sh [OUT] [SEEDS]
#
# OUT (default out/lammps_calibration) holds lammps/s<seed>/ (LAMMPS's files), imported/s<seed>/
# (steady, reversal, cessation run folders) and calibrate/ (parameters.json, report.md, ...).
# A step whose output exists is not redone (delete OUT/lammps/s<seed> to rerun LAMMPS).
# N = 864 (cells = 6); per seed about 9e5 steps, about 5 minutes of one core.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-out/lammps_calibration}"
seeds="${2:-2}"
grainflow="${GRAINFLOW:-$root/build/grainflow}"
lmp="${LMP:-lmp}"
dt=0.000222704   # the `timestep` of the input (t_c/50 of the reference pair)
ts=100           # restart time: strain 10 at gamma_dot = 0.1
tb=50            # length of each branch
tages=90         # the contact dump covers [tages, ts] of the steady run
cdt=0.0055       # contact dump interval (t_c/2: 4e6 dump lines per seed instead of 4e7)
mkdir -p "$out"
out="$(cd "$out" && pwd)"
runs=()
for s in $(seq 1 "$seeds"); do
  l="$out/lammps/s$s"
  if [ ! -s "$l/stress.cessation" ] || ! grep -q "^Total wall time" "$l/log.lammps" 2>/dev/null; then
    mkdir -p "$l"
    cp "$here/in.seed003_branches" "$here/in.seed003_observe" "$l/"
    echo "LAMMPS seed $s -> $l"
    (cd "$l" && nice "$lmp" -in in.seed003_branches -var ts $ts -var tb $tb -var cells 6 \
        -var tages $tages -var cdt $cdt -var seed $((4710 + s)) -screen none -log log.lammps)
  fi
  i="$out/imported/s$s"
  if [ ! -s "$i/cessation/summary.json" ]; then
    # The branch folders keep the last half of the steady run before the restart (their
    # steady window) and say initial_state = steady; all folders are replicas of one scene.
    "$grainflow" dem import lammps -s "Run/Time step=$dt" -s "Shear/Switch time=$ts" -s "Run/Seed=$s" \
        --stress "$l/stress.steady" --branches "reversal=$l/stress.reversal,cessation=$l/stress.cessation" \
        --branch-lead $((ts / 2)) --replica-of "seed003 (examples/lammps/in.seed003_branches)" \
        --contacts "$l/contacts.dump" -o "$i"
  fi
  runs+=("$i/steady" "$i/cessation" "$i/reversal")
done
list="$(IFS=,; echo "${runs[*]}")"
"$grainflow" calibrate "$here/calibrate_from_lammps.prm" -s "Sweep/Runs=$list" -o "$out/calibrate"
echo "report: $out/calibrate/report.md"
