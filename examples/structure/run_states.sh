#!/bin/sh
# DEM data of the several-state structure study (issue #14): for each volume fraction and
# seeds 1..NSEEDS, from an unjammed packing at rest (gamma_dot = 0.1, scene dem_base.prm):
#   cessation   stopped at t = 40 (strain 4), to t = 60                 -> in the fit
#   reversal    reversed at t = 40, to t = 70 (reversed strain 3)       -> held out
#   jammed_steady  (seeds 1, 2) a start-up from a jammed packing to t = 40 -> in the fit
# and with ROTATION=1 (a DEM with the rotation protocol) also
#   rotation90  shear direction turned by 90 degrees at t = 40, to 70   -> in the fit
#   rotation135 turned by 135 degrees at t = 40, to t = 70              -> held out
#
#   examples/structure/run_states.sh BUILD_DIR OUT_DIR NSEEDS "0.58 0.60 0.62" [JOBS] [N]
#
# Runs go to OUT_DIR/phi<PHI>/<protocol>_sNN (log beside it); a run whose summary.json exists
# is skipped, an interrupted one resumes from its checkpoint. JOBS runs at a time (default 1;
# each is one core). The seeds vary slowest, so an interrupted data set has every protocol
# and state at the first seeds.
set -eu
here=$(cd "$(dirname "$0")" && pwd)

if [ "${1:-}" = "--one" ]; then
  # --one BIN DIR PHI SEED PROTOCOL END ANGLE N: one run.
  bin=$2 dir=$3 phi=$4 seed=$5 protocol=$6 end=$7 angle=$8 n=$9
  if [ -f "$dir/summary.json" ]; then
    echo "skip $dir"
    exit 0
  fi
  mkdir -p "$(dirname "$dir")"
  echo "run  $dir"
  prep=unjammed
  case $dir in */jammed_*) prep=jammed ;; esac
  set -- -s "Particles/Number=$n" -s "Particles/Volume fraction=$phi" -s "Run/Seed=$seed" \
    -s "Preparation/Protocol=$prep" -s "Shear/Protocol=$protocol" -s "Shear/End time=$end"
  if [ "$protocol" != steady ]; then set -- "$@" -s "Shear/Switch time=40"; fi
  if [ "$protocol" = rotation ]; then set -- "$@" -s "Shear/Rotation angle=$angle"; fi
  "$bin" dem "$here/dem_base.prm" "$@" -o "$dir" --resume --no-progress >"$dir.log" 2>&1 ||
    echo "FAILED $dir (see $dir.log)"
  exit 0
fi

if [ $# -lt 4 ]; then
  echo "usage: $0 BUILD_DIR OUT_DIR NSEEDS \"PHI ...\" [JOBS] [N]" >&2
  exit 2
fi
bin=$(cd "$1" && pwd)/grainflow
out=$2
nseeds=$3
phis=$4
jobs=${5:-1}
n=${6:-864}
[ -x "$bin" ] || { echo "$0: no $bin" >&2; exit 1; }
mkdir -p "$out"
out=$(cd "$out" && pwd)

list=$out/runs.txt
: >"$list"
seed=1
while [ "$seed" -le "$nseeds" ]; do
  for phi in $phis; do
    tag=$(printf 's%02d' "$seed")
    echo "$bin $out/phi$phi/cessation_$tag $phi $seed cessation 60 0 $n" >>"$list"
    echo "$bin $out/phi$phi/reversal_$tag $phi $seed reversal 70 0 $n" >>"$list"
    # A steady start-up from a jammed packing for the first two seeds (the ZR calibration's
    # steady window, and a second preparation in the fit).
    if [ "$seed" -le 2 ]; then echo "$bin $out/phi$phi/jammed_steady_$tag $phi $seed steady 40 0 $n" >>"$list"; fi
    if [ "${ROTATION:-0}" = 1 ]; then
      for a in 90 135; do
        echo "$bin $out/phi$phi/rotation${a}_$tag $phi $seed rotation 70 $a $n" >>"$list"
      done
    fi
  done
  seed=$((seed + 1))
done
xargs -P "$jobs" -L 1 "$here/run_states.sh" --one <"$list"
echo "done: $out"
