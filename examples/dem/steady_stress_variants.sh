#!/bin/bash
# The steady stress of the seed-003 case must not depend on the engine's speed-ups: runs the
# ensemble Run/Seeds = SEEDS (default 1..4) of examples/dem/seed003_steady.prm in three
# variants and prints the ensemble means of the steady total stress with their standard
# errors and the differences in combined standard errors (agree if |.| < 2):
#   reference: Run/Threads = 1, Run/Sort = false, Run/Contact shell = 0, every statistic of the scene;
#   threads:   Run/Threads = 2, Run/Sort = false, Run/Contact shell = 0;
#   sorted:    Run/Threads = 1, Run/Sort = true, the default contact shell, Run/Statistics = stress (the skips).
# usage: [OUT=dir] examples/dem/steady_stress_variants.sh [BUILD_DIR=build] [END_TIME=100] [SEEDS=1..4]
# (a variant whose ensemble_steady.csv is already in OUT is not run again)
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$(dirname "$HERE")")"
BUILD=${1:-$ROOT/build}
END=${2:-100}
SEEDS=${3:-1..4}
OUT=${OUT:-$(mktemp -d /tmp/steady_stress_variants.XXXXXX)}
# Waiting threads sleep rather than spin: on a machine shared with other jobs libgomp's
# default spinning made the two-thread runs many times slower than one (docs/dem.md).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
GF="$BUILD/grainflow"
[ -x "$GF" ] || { echo "no grainflow executable at $GF" >&2; exit 2; }
common=(-s "Shear/End time=$END" -s "Run/Seeds=$SEEDS" -s "Run/Checkpoint interval=0" --no-progress)
[ -f "$OUT/reference/ensemble_steady.csv" ] ||
  "$GF" dem "$HERE/seed003_steady.prm" "${common[@]}" -s Run/Threads=1 -s Run/Sort=false -s "Run/Contact shell=0" -o "$OUT/reference"
[ -f "$OUT/threads/ensemble_steady.csv" ] ||
  "$GF" dem "$HERE/seed003_steady.prm" "${common[@]}" -s Run/Threads=2 -s Run/Sort=false -s "Run/Contact shell=0" -o "$OUT/threads"
[ -f "$OUT/sorted/ensemble_steady.csv" ] ||
  "$GF" dem "$HERE/seed003_steady.prm" "${common[@]}" -s Run/Threads=1 -s Run/Sort=true -s Run/Statistics=stress \
  -o "$OUT/sorted"
python3 - "$OUT" <<'PY'
import csv, math, sys
out = sys.argv[1]
def load(v):
    return {r["quantity"]: (float(r["mean"]), float(r["stderr"]), int(r["seeds"]))
            for r in csv.DictReader(open(f"{out}/{v}/ensemble_steady.csv"))}
ref = load("reference")
for v in ("threads", "sorted"):
    o = load(v)
    for q in ("txy", "tyy", "txx", "tzz"):
        (a, sa, n), (b, sb, _) = ref[q], o[q]
        z = (b - a) / math.hypot(sa, sb) if sa or sb else 0.0
        print(f"{v:8s} {q}: reference {a:10.3f} +- {sa:6.3f}, {v} {b:10.3f} +- {sb:6.3f} ({n} seeds): {z:+.2f} combined se")
PY
