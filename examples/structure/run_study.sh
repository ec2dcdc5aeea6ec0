#!/bin/sh
# The structure-law study of issue #7 on the DEM ensemble of run_dem_ensemble.sh: three
# `grainflow calibrate` runs (Structure/Fit = true), each writing structure.md, structure.prm,
# structure_comparison.csv and plots/structure_reversal.png into OUT_DIR/<study>/.
#
#   examples/structure/run_study.sh BUILD_DIR DATA_DIR OUT_DIR [NSEEDS]
#
#   A   the calibration protocol alone: the law with one fabric (network_viscous = 0,
#       network_alignment = 0, no load-bearing fabric), fitted on the jammed start-up and the
#       unjammed start-up + cessation runs of every seed; every reversal is held out.
#   A2  the same protocol with every structure key free (start values of B1's): what the
#       start-ups and cessations can and cannot determine; every reversal held out.
#   B1  every structure key free, with the reversals of the second half of the seeds IN the
#       objective (in sample: this is how the keys only a reversal can show are calibrated;
#       its comparison is not a prediction).
#   B2  those keys (network_fabric_rate, network_creation_alignment, network_viscous,
#       network_alignment) fixed at their B1 values, the others refitted on the start-ups and
#       cessations; the reversals of the first half of the seeds held out (seed 1 is the
#       `grainflow demo` run, so the demo's reversal is in no fit).
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 BUILD_DIR DATA_DIR OUT_DIR [NSEEDS]" >&2
  exit 2
fi
bin=$1/grainflow
data=$(cd "$2" && pwd)
out=$3
nseeds=${4:-12}
half=$((nseeds / 2))
[ -x "$bin" ] || { echo "$0: no $bin" >&2; exit 1; }
mkdir -p "$out/scenes"

# runs KIND FIRST LAST: comma-separated run directories KIND_sNN that exist
runs() {
  s=$2
  list=""
  while [ "$s" -le "$3" ]; do
    d=$(printf '%s/%s_s%02d' "$data" "$1" "$s")
    [ -f "$d/summary.json" ] && list="$list${list:+, }$d"
    s=$((s + 1))
  done
  echo "$list"
}
jammed=""
for d in "$data"/jammed_steady_s*; do [ -f "$d/summary.json" ] && jammed="$jammed${jammed:+, }$d"; done

# scene NAME RUNS FREE [key=value ...]: a calibration scene with subsection Structure
scene() {
  name=$1 list=$2 free=$3
  shift 3
  f=$out/scenes/$name.prm
  {
    echo "# structure study $name (examples/structure/run_study.sh)"
    echo "subsection Sweep"
    echo "  set Runs = $list"
    echo "end"
    echo "subsection Fit"
    echo "  set Mode = steady"
    echo "  set Power laws = false"
    echo "  set Rest shear rate = 1e-4"
    echo "end"
    echo "subsection Structure"
    echo "  set Fit = true"
    echo "  set Free parameters = $free"
    for kv in "$@"; do echo "  set ${kv%%=*} = ${kv#*=}"; done
    echo "end"
  } >"$f.tmp"
  mv "$f.tmp" "$f"
  echo "$f"
}

# value KEY FILE: the value of `set KEY = v` in a structure.prm
value() { sed -n "s/^ *set $1 = //p" "$2"; }

base="fabric_rate, fabric_amplitude, network_build, network_break, Z_ss"
all_c=$(runs cessation 1 "$nseeds")

echo "== A: calibration protocol alone, all $nseeds reversals held out"
"$bin" calibrate "$(scene A "$jammed, $all_c, $(runs reversal 1 "$nseeds")" "$base")" -o "$out/A" --quiet

full="$base, network_break_exponent, fabric_renewal, network_fabric_rate, network_creation_alignment, network_viscous, network_alignment"
# network_viscous_floor: 5 % of the viscous part stays when the network is gone, set a
# priori (without it a Couette flow loses all rate dependence after a reversal and localizes).
start="network_build=100 network_break=10 network_break_exponent=2 network_fabric_rate=3 network_creation_alignment=2 network_viscous=1 network_alignment=1 network_viscous_floor=0.05 fabric_renewal=0.1"
echo "== A2: calibration protocol alone, every key free, all reversals held out"
# shellcheck disable=SC2086
"$bin" calibrate "$(scene A2 "$jammed, $all_c, $(runs reversal 1 "$nseeds")" "$full" $start)" -o "$out/A2" --quiet

echo "== B1: every key free, reversals $((half + 1))..$nseeds in the fit (diagnostic)"
"$bin" calibrate "$(scene B1 "$jammed, $all_c, $(runs reversal $((half + 1)) "$nseeds")" \
  "$full" "Fit reversal=true" $start)" -o "$out/B1" --quiet

p=$out/B1/structure.prm
echo "== B2: reversal keys from B1, the rest refitted; reversals 1..$half held out"
"$bin" calibrate "$(scene B2 "$jammed, $all_c, $(runs reversal 1 "$half")" \
  "$base, network_break_exponent, fabric_renewal" \
  "fabric_renewal=$(value fabric_renewal "$p")" \
  "network_build=$(value network_build "$p")" "network_break=$(value network_break "$p")" \
  "network_break_exponent=$(value network_break_exponent "$p")" \
  "network_fabric_rate=$(value network_fabric_rate "$p")" \
  "network_creation_alignment=$(value network_creation_alignment "$p")" \
  "network_viscous=$(value network_viscous "$p")" "network_alignment=$(value network_alignment "$p")" \
  "network_viscous_floor=$(value network_viscous_floor "$p")")" \
  -o "$out/B2" --quiet

for s in A A2 B1 B2; do
  echo "-- $s"
  grep '^| DEM\|^| noise\|^| ZR\|^| structured_zr' "$out/$s/structure.md"
done
