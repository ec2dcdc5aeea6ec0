#!/bin/sh
# DEM data of the several-state structure study (issue #14): for each volume fraction and
# seeds 1..NSEEDS, from an unjammed packing at rest (gamma_dot = 0.1, scene dem_base.prm), a
# parent sheared steadily to t = SWITCH (default 100: strain 10) and, branched from its
# final checkpoint (grainflow dem --branch-from, docs/dem.md "Branches"; each branch is the
# run its protocol makes from t = 0, byte for byte, without paying for the start-up again):
#   cessation    stopped at SWITCH, to SWITCH + 20                    -> in the fit
#   rotation90   shear direction turned by 90 degrees at SWITCH, + 30  -> in the fit
#   rotation45, rotation60  turned by 45 and 60 degrees, + 30           -> in the fit
#   reversal     reversed at SWITCH, to SWITCH + 30 (reversed strain 3) -> held out
#   rotation135  turned by 135 degrees at SWITCH, to SWITCH + 30        -> held out
# and for seeds 1..4 a start-up from a jammed packing to t = 40         -> in the fit.
# The parent (steady_sNN) is the start-up every branch already contains; the study does not
# use it as a run of its own.
#
#   examples/structure/run_states.sh BUILD_DIR OUT_DIR NSEEDS "0.58 0.60 0.62" [JOBS] [N]
#
# Runs go to OUT_DIR/phi<PHI>/<protocol>_sNN (log beside it); a run whose summary.json exists
# is skipped, one without it (killed) is made again from the start. Two invocations at once
# must not share a state and seed: each would make the same run into the same folder.
# BRANCHES="reversal rotation135" makes only those branches (and their parents): the held-out
# series need more seeds for a low noise floor than the fitted ones do. JOBS seed-states at
# a time (default 1; each is one core). The seeds vary slowest, so an interrupted data set has
# every protocol and state at the first seeds.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
switch=${SWITCH:-100}

run() {  # DIR [extra -s ...]: one run of the base scene into DIR unless finished
  dir=$1
  shift
  if [ -f "$dir/summary.json" ]; then return 0; fi
  mkdir -p "$dir"
  "$bin" dem "$here/dem_base.prm" -s "Particles/Number=$n" -s "Particles/Volume fraction=$phi" -s "Run/Seed=$seed" \
    -s "Run/Threads=1" "$@" -o "$dir" --no-progress >"$dir.log" 2>&1 || echo "FAILED $dir (see $dir.log)"
}

if [ "${1:-}" = "--one" ]; then
  # --one BIN OUT PHI SEED N: the parent, its branches and (seeds 1..4) the jammed start-up.
  bin=$2 out=$3 phi=$4 seed=$5 n=$6
  tag=$(printf 's%02d' "$seed")
  d=$out/phi$phi
  echo "phi $phi seed $seed"
  # The parent's window is the one its branches get automatically, [SWITCH/2, SWITCH].
  run "$d/steady_$tag" -s "Shear/Protocol=steady" -s "Shear/End time=$switch" -s "Run/Checkpoint interval=$switch" \
    -s "Run/Average start=$(awk "BEGIN { print $switch / 2 }")" -s "Run/Average end=$switch"
  branch() {  # NAME PROTOCOL END ANGLE
    case " ${BRANCHES:-$1} " in *" $1 "*) ;; *) return 0 ;; esac
    run "$d/${1}_$tag" -s "Shear/Protocol=$2" -s "Shear/Switch time=$switch" -s "Shear/End time=$3" \
      -s "Shear/Rotation angle=$4" --branch-from "$d/steady_$tag"
  }
  branch reversal reversal $((switch + 30)) 180
  branch rotation135 rotation $((switch + 30)) 135
  branch cessation cessation $((switch + 20)) 180
  branch rotation90 rotation $((switch + 30)) 90
  # Smaller turns leave the fabric partly aligned with the new compression (alignment
  # cos(theta) at the turn): with the 90-degree turn (alignment 0) and the start-ups they
  # show how destruction grows as the alignment falls, without a turn beyond 90 degrees.
  branch rotation45 rotation $((switch + 30)) 45
  branch rotation60 rotation $((switch + 30)) 60
  if [ "$seed" -le 4 ] && [ -z "${BRANCHES:-}" ]; then
    run "$d/jammed_steady_$tag" -s "Preparation/Protocol=jammed" -s "Shear/Protocol=steady" -s "Shear/End time=40"
  fi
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

# The work list is this invocation's own: two invocations on one OUT_DIR (say, other states
# or branches side by side) once shared a runs.txt, and the second's list rewrote the file
# the first's xargs was reading (it went on with the second's seeds).
list=$(mktemp "$out/runs.XXXXXX")
trap 'rm -f "$list"' EXIT
seed=1
while [ "$seed" -le "$nseeds" ]; do
  for phi in $phis; do echo "$bin $out $phi $seed $n" >>"$list"; done
  seed=$((seed + 1))
done
xargs -P "$jobs" -L 1 "$here/run_states.sh" --one <"$list"
echo "done: $out"
