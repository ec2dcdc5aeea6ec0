#!/bin/sh
# DEM data set of the structure-law study: for seeds 1..NSEEDS, from an unjammed packing at
# rest, a shear reversal (gamma_dot = 0.1, reversed at t = 40, to t = 70) and a cessation
# (stopped at t = 40, to t = 60); for seeds 1..6 also a steady start-up to t = 40 from a
# jammed packing (long enough for the steady-window test of the ZR calibration). Scene: examples/structure/dem_base.prm (seed-003 dry case, N = 864 by default).
#
#   examples/structure/run_dem_ensemble.sh BUILD_DIR OUT_DIR NSEEDS [N]
#
# One run at a time (each is one core). A run whose OUT_DIR/<run>/summary.json exists is
# skipped; an interrupted run resumes from its checkpoint (every 10 time units).
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 BUILD_DIR OUT_DIR NSEEDS [N]" >&2
  exit 2
fi
build=$1
out=$2
nseeds=$3
n=${4:-864}
here=$(cd "$(dirname "$0")" && pwd)
base=$here/dem_base.prm
bin=$build/grainflow
[ -x "$bin" ] || { echo "$0: no $bin" >&2; exit 1; }
mkdir -p "$out"

# run NAME SEED -s ... : one grainflow dem run into OUT_DIR/NAME
run() {
  name=$1
  seed=$2
  shift 2
  dir=$out/$name
  if [ -f "$dir/summary.json" ]; then
    echo "skip $name (summary.json exists)"
    return 0
  fi
  echo "run  $name"
  "$bin" dem "$base" -s "Particles/Number=$n" -s "Run/Seed=$seed" "$@" -o "$dir" --resume --no-progress
}

seed=1
while [ "$seed" -le "$nseeds" ]; do
  tag=$(printf 's%02d' "$seed")
  run "reversal_$tag" "$seed" -s "Preparation/Protocol=unjammed" -s "Shear/Protocol=reversal" \
    -s "Shear/Switch time=40" -s "Shear/End time=70"
  run "cessation_$tag" "$seed" -s "Preparation/Protocol=unjammed" -s "Shear/Protocol=cessation" \
    -s "Shear/Switch time=40" -s "Shear/End time=60"
  if [ "$seed" -le 6 ]; then
    run "jammed_steady_s$seed" "$seed" -s "Preparation/Protocol=jammed" -s "Shear/Protocol=steady" -s "Shear/End time=40"
  fi
  seed=$((seed + 1))
done
echo "done: $out"
