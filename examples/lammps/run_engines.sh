#!/bin/bash
# The seed-003 steady state and reversal through both engines (examples/lammps/README.md):
# SEEDS seeds each, N = 864, steady shear to t = 30 (strain 3) and a reversal to t = 36; two
# runs at a time (one per core), niced; then compare_engines.py prints both ensembles.
# With NP=2, also the seed-1 LAMMPS run under mpirun -n 2 against the serial one.
#
# usage: examples/lammps/run_engines.sh [OUT=out/lammps_engines] [SEEDS=6] [BUILD=build]
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$(dirname "$HERE")")"
OUT=${1:-out/lammps_engines}
SEEDS=${2:-6}
GF=${3:-$ROOT/build}/grainflow
SCENE="$ROOT/examples/dem/seed003_reversal.prm"
COMMON=(-s "Shear/Switch time=30" -s "Shear/End time=36" -s "Run/Statistics=stress, pressure, fabric"
        -s "Run/Checkpoint interval=0" -s "Run/Threads=1" --no-progress)
mkdir -p "$OUT"
for seed in $(seq 1 "$SEEDS"); do
  nice "$GF" dem "$SCENE" "${COMMON[@]}" -s "Run/Seed=$seed" -o "$OUT/grainflow_$seed" > "$OUT/grainflow_$seed.log" &
  nice "$GF" dem "$SCENE" "${COMMON[@]}" -s "Run/Seed=$seed" -s Run/Engine=lammps -o "$OUT/lammps_$seed" > "$OUT/lammps_$seed.log"
  wait
done
python3 "$HERE/compare_engines.py" "$OUT"/grainflow_* -- "$OUT"/lammps_*
if [ "${NP:-0}" = 2 ]; then
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 nice mpirun -n 2 "$GF" dem "$SCENE" "${COMMON[@]}" \
    -s Run/Seed=1 -s Run/Engine=lammps -o "$OUT/lammps_1_np2" > "$OUT/lammps_1_np2.log"
  python3 "$HERE/compare_engines.py" "$OUT/lammps_1" -- "$OUT/lammps_1_np2"
fi
