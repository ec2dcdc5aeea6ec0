#!/usr/bin/env bash
# Regenerates the checked-in results, as ASPECT regenerates its reference outputs:
#
#   scripts/make_references.sh [BUILD_DIR] [--all]
#
# Always (seconds), and compared by ctest (tests/unit/app/reference_test.cc):
#   docs/reference/<command>.prm   grainflow <command> --print-parameters (scripts/make_docs.sh)
#   examples/point/result/<case>/  grainflow point examples/point/<case>.prm (point.csv, summary.json)
#
# With --all also the expensive ones (DEM runs), compared only here: after the run, `git diff`
# shows what moved (numbers of a DEM run change with the compiler and the thread count, so
# these are looked at, not tested):
#   examples/calibration/<case>/result/  grainflow calibrate (a few DEM runs, 2-6 min each)
#   docs/images/reversal.png             the demo's held-out reversal plot (grainflow demo, ~15 min)
#   examples/structure/*.png             the DEM ensemble and the study (~20 min + ~1 min)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$here/build
all=false
for a in "$@"; do
  case $a in
    --all) all=true ;;
    -h | --help) sed -n '2,17p' "$0"; exit 0 ;;
    *) build=$(cd "$a" && pwd) ;;
  esac
done
bin=$build/grainflow
[ -x "$bin" ] || { echo "$0: no $bin (give the build directory)" >&2; exit 1; }

"$here/scripts/make_docs.sh" "$bin"

for prm in "$here"/examples/point/*.prm; do
  case_name=$(basename "$prm" .prm)
  out=$here/examples/point/result/$case_name
  tmp=$(mktemp -d)
  "$bin" point "$prm" -o "$tmp" > /dev/null
  mkdir -p "$out"
  cp "$tmp/point.csv" "$tmp/summary.json" "$out/"
  rm -rf "$tmp"
done
echo "examples/point/result/ regenerated"

if $all; then
  for d in "$here"/examples/calibration/*/; do
    "$bin" calibrate "$d/calibrate.prm" -o "$d/result"
  done
  demo=$(mktemp -d)
  "$bin" demo --scene "$here/examples/demo/dry.prm" -o "$demo"
  cp "$demo"/calibration/plots/validation_*_reversal.png "$here/docs/images/reversal.png"
  ens=$(mktemp -d)
  sh "$here/examples/structure/run_dem_ensemble.sh" "$build" "$ens/ensemble" 12
  sh "$here/examples/structure/run_study.sh" "$build" "$ens/ensemble" "$ens/study" 12
  for s in A A2 B2; do cp "$ens/study/$s/plots/structure_reversal.png" "$here/examples/structure/heldout_$s.png"; done
  cp "$ens/study/B1/plots/structure_reversal.png" "$here/examples/structure/in_sample_B1.png"
  echo "expensive references regenerated (demo in $demo, structure study in $ens)"
fi
git -C "$here" status --short -- docs/reference examples docs/images 2> /dev/null || true
