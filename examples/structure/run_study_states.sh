#!/bin/sh
# The structure study of issue #14 on the data of run_states.sh: ONE structured_zr parameter
# set for every state in DATA_DIR (phi*/), fitted by the global search on the jammed
# start-ups, the unjammed start-ups + cessations and the rotations by 45, 60 and 90 degrees
# (those the data have); the reversals and the 135-degree rotations of every state are held
# out of the fit, its start values and its fixed keys. The coefficient law (ZR calibration)
# is tabulated over the states; each state maps zeta to Z with its own measured steady Z.
#
#   examples/structure/run_study_states.sh BUILD_DIR DATA_DIR OUT_DIR [SEED]
#
# CONTACT_BREAK=1 also fits network_break_contact (destruction by the contact fabric),
# ALIGNED_PRODUCTION=1 network_load_alignment (production gated by the fabric's alignment).
#
# The fit's robustness (issue #14): SEED is the global search's seed; START_SCALE=1.5 (or 0.5)
# multiplies every start value; ROUND=6 fits a copy of the data rounded to six significant
# digits (OUT_DIR/rounded/). The held-out numbers of such variants should agree within 1 point.
#
# Writes OUT_DIR/scene.prm and OUT_DIR/fit/ (structure.md: parameters, identifiability,
# the held-out tables with the noise floor, excess and band coverage; plots/). LAW=FILE (below)
# scores a law fitted before instead of fitting one.
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 BUILD_DIR DATA_DIR OUT_DIR [SEED]" >&2
  exit 2
fi
bin=$1/grainflow
data=$(cd "$2" && pwd)
out=$3
seed=${4:-1}
[ -x "$bin" ] || { echo "$0: no $bin" >&2; exit 1; }
mkdir -p "$out"
scale=${START_SCALE:-1}
if [ -n "${ROUND:-}" ]; then
  # Every number of every stress.csv to ROUND significant digits; the rest copied as it is.
  python3 - "$data" "$out/rounded" "$ROUND" <<'PY'
import os, shutil, sys
src, dst, digits = sys.argv[1], sys.argv[2], int(sys.argv[3])
for root, dirs, files in os.walk(src, followlinks=True):  # subsets of runs may be links
    rel = os.path.relpath(root, src)
    os.makedirs(os.path.join(dst, rel), exist_ok=True)
    for f in files:
        a, b = os.path.join(root, f), os.path.join(dst, rel, f)
        if f == "stress.csv":
            with open(a) as fi, open(b, "w") as fo:
                fo.write(fi.readline())
                for line in fi:
                    fo.write(",".join("%.*g" % (digits, float(x)) for x in line.strip().split(",")) + "\n")
        elif f != "checkpoint.bin":
            shutil.copy(a, b)
PY
  data=$(cd "$out/rounded" && pwd)
fi

list=""
nstates=0
for state in "$data"/phi*; do
  [ -d "$state" ] || continue
  n=0
  for d in "$state"/*_s*; do
    # steady_sNN is the parent whose start-up every branch already holds (run_states.sh).
    case $(basename "$d") in steady_s*) continue ;; esac
    if [ -f "$d/summary.json" ]; then list="$list${list:+, }$d"; n=$((n + 1)); fi
  done
  if [ "$n" -gt 0 ]; then nstates=$((nstates + 1)); fi
  echo "$(basename "$state"): $n runs"
done
[ -n "$list" ] || { echo "$0: no finished runs under $data" >&2; exit 1; }

free="fabric_rate, fabric_amplitude, network_build, network_break, network_break_exponent, fabric_renewal, network_fabric_rate, network_creation_alignment, network_viscous, network_alignment"
# One state: Z_ss is fitted; several: each state's is its measured steady Z.
if [ "$nstates" -eq 1 ]; then free="$free, Z_ss"; fi
# Several states: the destruction rate may depend on phi, k_d exp(-kappa (phi - 0.6)) (start
# kappa = 0, the law without it); PHI_SLOPE=0 keeps kappa = 0 (the same k_d at every state).
if [ "$nstates" -gt 1 ] && [ "${PHI_SLOPE:-1}" = 1 ]; then free="$free, network_break_phi_slope"; fi
# FABRIC_SLOPE=1 (several states): the fabric amplitudes depend on phi too, a_s exp(-lambda
# (phi - 0.6)) (fabric_amplitude_phi_slope, start 0: the law without it). The DEM's steady
# |dev A| is 0.14 / 0.071 / 0.057 at phi 0.58 / 0.60 / 0.62; one amplitude fits 0.061.
if [ "$nstates" -gt 1 ] && [ "${FABRIC_SLOPE:-0}" = 1 ]; then free="$free, fabric_amplitude_phi_slope"; fi
# CONTACT_BREAK=1: the share w of the measured contact fabric in the alignment that destroys
# contacts is free too (network_break_contact, docs/structure.md; start 0.5, the middle
# of [0, 1], a priori); default: w = 0, the law without it.
if [ "${CONTACT_BREAK:-0}" = 1 ]; then free="$free, network_break_contact"; fi
# ALIGNED_PRODUCTION=1: the production of the structural stress is gated by the load-bearing
# fabric's alignment, zeta^n ((1 + s)/2)^q_p (network_load_alignment free, start 1 a priori).
if [ "${ALIGNED_PRODUCTION:-0}" = 1 ]; then free="$free, network_load_alignment"; fi
# JAMMING=1: the stress-force-fabric relation near jamming, p ~ (Z - Z_c)^n: the coordination
# of a packing that carries no stress (Z_offset, start 3 a priori: below the isostatic value
# of frictional spheres, above a rattler-free loose packing) and the exponent n of the
# production zeta^n (start 2) are free; zeta = (Z - Z_offset) / (Z_ss - Z_offset) is then the
# network's share above that threshold. Default: Z_offset = 0, n = 1 (zeta = Z / Z_ss).
if [ "${JAMMING:-0}" = 1 ]; then free="$free, Z_offset, network_exponent"; fi
# UNLOADING=1: network_unloading u free (start 1, the law without it): the structural stress
# is lost at u times the rate the contacts are (after a 90-degree turn the DEM at phi 0.6
# keeps 92 % of its contacts and 53 % of its pressure).
if [ "${UNLOADING:-0}" = 1 ]; then free="$free, network_unloading"; fi
# RIGIDITY=1: network_rigidity zeta_c free: the structural stress is carried only by the
# network above zeta_c, sigma = max(0, zeta - zeta_c)/(1 - zeta_c) sp + v c4 D
# (docs/structure.md). Start RIGIDITY_START, default 0.5 a priori (the middle of its range);
# the 90-degree rotation in the fit alone suggests ~0.83 (examples/structure/README.md).
if [ "${RIGIDITY:-0}" = 1 ]; then free="$free, network_rigidity"; fi
# RIGIDITY_FIXED=Z: zeta_c set to Z and not fitted. The minima of the fitted rotations give it
# without a reversal: p_min/p_ss = (Z_min/Z_ss - zeta_c)/(1 - zeta_c) at 45, 60 and 90
# degrees gives zeta_c = 0.81-0.87 at phi 0.60 and 0.62, mean 0.84 (examples/structure/README.md).
if [ -n "${RIGIDITY_FIXED:-}" ] && [ "${RIGIDITY:-0}" = 1 ]; then
  echo "$0: RIGIDITY=1 fits network_rigidity, RIGIDITY_FIXED fixes it: set one of them" >&2
  exit 2
fi
# COLLAPSE=1: network_collapse k_f free (needs RIGIDITY=1 or RIGIDITY_FIXED; start 10 a
# priori, the middle of its box geometrically): below the rigidity threshold the network
# collapses, k_f g zeta (1 - zeta/zeta_c) on top of the misfit's destruction
# (docs/structure.md, "Collapse below rigidity").
if [ "${COLLAPSE:-0}" = 1 ]; then free="$free, network_collapse"; fi
# PRESSURE_BREAK=1: network_break_pressure_exponent nu free (start 1 a priori: the extension
# that opens a contact is its overlap, proportional to its force): contacts and their stress
# are destroyed at k_d (p_ref/p_n)^nu, faster as the network unloads (docs/structure.md, "Why nu").
if [ "${PRESSURE_BREAK:-0}" = 1 ]; then free="$free, network_break_pressure_exponent"; fi
# LOAD_OPENING=1: network_load_opening k_u and network_load_exponent kappa_u free (starts 10 and
# 0.1 a priori: the DEM's start-ups at phi 0.60 give Z/Z_ss = (p/p_ss)^0.1; k_u = 10: unsupported
# contacts open within a strain of ~0.1): contacts the network's load does not support open (docs/structure.md,
# "Why k_u").
if [ "${LOAD_OPENING:-0}" = 1 ]; then free="$free, network_load_opening, network_load_exponent"; fi
# RIGIDITY_JAMMING=1 (with RIGIDITY=1): the rigidity threshold depends on phi, zeta_c(phi) =
# zeta_c / (1 + exp(-(phi - phi_J)/w)) (network_rigidity_jamming phi_J, start 0.595 a priori:
# the middle of random loose and random close packing, 0.55-0.64; width w, start 0.005 a
# priori: a quarter of the states' spacing). Below jamming the stress follows the number of
# contacts, above it a network above zeta_c carries it (docs/structure.md, "Why phi_J").
if [ "${RIGIDITY_JAMMING:-0}" = 1 ]; then
  [ "${RIGIDITY:-0}" = 1 ] || { echo "$0: RIGIDITY_JAMMING=1 needs RIGIDITY=1" >&2; exit 2; }
  free="$free, network_rigidity_jamming, network_rigidity_jamming_width"
fi
# EXTENSION=1: network_extension_stiffness K_e SET (not fitted: it acts only where the fabric
# points along the extension, past a 90-degree turn, which no fitted protocol shows) from the
# DEM's steady shear by the stress-force-fabric relation, K_e = Z phi k_n m/(pi d), at the state
# nearest phi_ref = 0.6 (extension_stiffness.py; docs/structure.md, "Why K_e"); EXTENSION=K sets K.
extension=""
case ${EXTENSION:-0} in
  0) ;;
  1) extension=$(python3 "$(dirname "$0")/extension_stiffness.py" "$data") ;;
  *) extension=$EXTENSION ;;
esac
# EXTENSION_OPENING=CHI (with EXTENSION): network_extension_opening set to CHI (0.5 a priori: the
# stretched half of the contact directions opens as its forces reach zero; default 0, the
# network density does not follow the extension's unloading).
opening=${EXTENSION_OPENING:-}
if [ -n "$opening" ] && [ -z "$extension" ]; then echo "$0: EXTENSION_OPENING needs EXTENSION" >&2; exit 2; fi
# GAP: start-ups from a packing below jamming are fitted and compared from this strain on,
# after the gaps of the preparation have closed (Structure/Gap closing strain; why: the
# paragraph "Gap closing" of docs/structure.md). Default 0.03 (three samples); GAP=0 fits
# from t = 0, as the studies before it.
gap=${GAP:-0.03}
# LAW=FILE: no fit (Search = none); the structured_zr keys of FILE (the structure.prm of an
# earlier study) are the law, scored on the fitted protocols and compared with the held-out
# runs of DATA_DIR: one law judged on other data. The free keys the flags name (set them as
# for the fit FILE came from) give the covariance at that law, and with it the band: on the
# fitted runs of that fit, the fit's own.
# SEARCH=local: no global phase, one least-squares search from the start values (Starts = 1).
# START_LAW=FILE: the start values are the structured_zr keys of FILE (the structure.prm of an
# earlier fit, which must have seen no held-out run), the keys the flags add but FILE lacks start
# from their a-priori values below: a form that contains FILE's law searched from that law's
# minimum, which a global phase over a larger box need not find.
search=${SEARCH:-global}
case $search in global | local) ;; *) echo "$0: SEARCH=$search: global or local" >&2; exit 2 ;; esac
if [ -n "${START_LAW:-}" ]; then
  [ -f "$START_LAW" ] || { echo "$0: START_LAW=$START_LAW: no such file" >&2; exit 2; }
  [ -z "${LAW:-}" ] || { echo "$0: LAW scores a law, START_LAW starts a fit from one: set one of them" >&2; exit 2; }
fi
if [ -n "${LAW:-}" ]; then
  [ -f "$LAW" ] || { echo "$0: LAW=$LAW: no such file" >&2; exit 2; }
  search=none
fi
f=$out/scene.prm
{
  echo "# structure study over $nstates state(s) (examples/structure/run_study_states.sh)"
  echo "subsection Sweep"
  echo "  set Runs = $list"
  echo "end"
  echo "subsection Fit"
  echo "  set Mode = steady"
  echo "  set Power laws = false"
  echo "  set Rest shear rate = 1e-4"
  # Dozens of runs of 864 grains, each tested for drift in sigma_xy and sigma_yy: their slow
  # fluctuations (correlated over a strain of ~0.5) put single runs past 4 block errors by
  # chance (seen: 4.06 at phi 0.62); a drift of 6 still stops a run that is not steady.
  echo "  set Drift tolerance = ${DRIFT:-6}"
  echo "end"
  echo "subsection Structure"
  echo "  set Fit = true"
  echo "  set Free parameters = $free"
  echo "  set Search = $search"
  if [ "$search" = local ]; then echo "  set Starts = 1"; fi
  echo "  set Seed = $seed"
  echo "  set Gap closing strain = $gap"
  # GLOBAL_EVALS: the global phase's budget (default 600: about three local searches of 11 keys).
  if [ -n "${GLOBAL_EVALS:-}" ]; then echo "  set Global evaluations = $GLOBAL_EVALS"; fi
  # GLOBAL_METHOD (default halton): quasi-random starts over the box, GLOBAL_SAMPLES (64) of
  # them evaluated and the POLISHED (16) best polished by least squares; GLOBAL_METHOD=nlopt:
  # NLopt's MLSL, which starts from the start values and with its 600 evaluations makes two
  # or three local searches (start values x 0.5 ended in another valley, 19 % higher on the
  # objective; examples/structure/README.md, "The gap closing left out").
  echo "  set Global method = ${GLOBAL_METHOD:-halton}"
  echo "  set Global samples = ${GLOBAL_SAMPLES:-64}"
  echo "  set Polished starts = ${POLISHED:-16}"
  # ITERATIONS: Levenberg-Marquardt iterations of the final polish (default 100 per restart).
  if [ -n "${ITERATIONS:-}" ]; then echo "  set Iterations = $ITERATIONS"; fi
  # REWEIGHT=N: N polishes, each run's noise levels raised to its own misfit before each
  # (docs/structure.md, "Reweighting").
  if [ -n "${REWEIGHT:-}" ]; then echo "  set Reweightings = $REWEIGHT"; fi
  # FIT_REVERSAL=1: the reversals and 135-degree rotations IN the fit, an in-sample diagnostic
  # of what the law's form can reach (nothing is held out then).
  if [ "${FIT_REVERSAL:-0}" = 1 ]; then echo "  set Fit reversal = true"; fi
  if [ -n "${LAW:-}" ]; then
    # network_rest is the measured start of each run; phi_ref is not a key of the study (0.6).
    # EXTENSION: K_e set on top of FILE's law (a law fitted without it: where s >= 0 in every
    # fitted run the fitted protocols score the same, so that law is still the fit).
    sed -n '/subsection structured_zr/,/^ *end/p' "$LAW" | grep '^ *set ' | grep -v 'network_rest\|phi_reference' |
      if [ -n "$extension" ]; then grep -v 'network_extension_stiffness\|network_extension_opening'; else cat; fi
    if [ -n "$extension" ]; then echo "  set network_extension_stiffness = $extension"; fi
    if [ -n "$opening" ]; then echo "  set network_extension_opening = $opening"; fi
  else
  {
  # The start values of study A2 (examples/structure/README.md); network_viscous_floor
  # 0.05 a priori (Couette flows through a reversal stay well posed).
  # fabric_rate and fabric_amplitude start from the law's defaults (20, 0.1).
  echo "  set network_viscous_floor = 0.05"
  if [ "${CONTACT_BREAK:-0}" = 1 ]; then echo "  set network_break_contact = $(awk "BEGIN { print 0.5 * ($scale) }")"; fi
  if [ "${JAMMING:-0}" = 1 ]; then
    echo "  set Z offset = $(awk "BEGIN { print 3 * ($scale) }")"
    echo "  set network_exponent = $(awk "BEGIN { print 2 * ($scale) }")"
  fi
  if [ "${RIGIDITY:-0}" = 1 ]; then echo "  set network_rigidity = $(awk "BEGIN { print ${RIGIDITY_START:-0.5} * ($scale) }")"; fi
  if [ -n "${RIGIDITY_FIXED:-}" ]; then echo "  set network_rigidity = $RIGIDITY_FIXED"; fi
  if [ "${COLLAPSE:-0}" = 1 ]; then echo "  set network_collapse = $(awk "BEGIN { print 10 * ($scale) }")"; fi
  if [ "${PRESSURE_BREAK:-0}" = 1 ]; then echo "  set network_break_pressure_exponent = $(awk "BEGIN { print 1 * ($scale) }")"; fi
  if [ "${LOAD_OPENING:-0}" = 1 ]; then
    echo "  set network_load_opening = $(awk "BEGIN { print 10 * ($scale) }")"
    echo "  set network_load_exponent = $(awk "BEGIN { print 0.1 * ($scale) }")"
  fi
  if [ "${RIGIDITY_JAMMING:-0}" = 1 ]; then
    # phi_J is a position, not a size: START_SCALE moves it by (scale - 1) x 0.02 (one state's spacing).
    # RIGIDITY_JAMMING_START: another start; e.g. 0.56 with START_LAW (zeta_c(phi) within 2 %
    # of the constant zeta_c at every state: the search starts at that law).
    echo "  set network_rigidity_jamming = $(awk "BEGIN { print ${RIGIDITY_JAMMING_START:-0.595} + (($scale) - 1) * 0.02 }")"
    echo "  set network_rigidity_jamming_width = $(awk "BEGIN { print 0.005 * ($scale) }")"
  fi
  if [ -n "$extension" ]; then echo "  set network_extension_stiffness = $extension"; fi
  if [ -n "$opening" ]; then echo "  set network_extension_opening = $opening"; fi
  if [ "${ALIGNED_PRODUCTION:-0}" = 1 ]; then echo "  set network_load_alignment = $(awk "BEGIN { print 1 * ($scale) }")"; fi
  for kv in fabric_rate=20 fabric_amplitude=0.1 network_build=100 network_break=10 network_break_exponent=2 \
    network_fabric_rate=3 network_creation_alignment=2 network_viscous=1 network_alignment=1 fabric_renewal=0.1; do
    echo "  set ${kv%%=*} = $(awk "BEGIN { print ${kv#*=} * ($scale) }")"
  done
  } >"$f.apriori"
  if [ -n "${START_LAW:-}" ]; then
    sed -n '/subsection structured_zr/,/^ *end/p' "$START_LAW" | grep '^ *set ' |
      grep -v 'network_rest\|phi_reference' | sed 's/^ */  /' >"$f.start"
    # A key set by a flag (not a start value) is the flag's, not FILE's.
    if [ -n "$extension" ]; then
      grep -v 'network_extension_stiffness\|network_extension_opening' "$f.start" >"$f.start2" && mv "$f.start2" "$f.start"
    fi
    # A key of FILE wins over its a-priori start; the a-priori starts of keys FILE lacks stay.
    cat "$f.start"
    while IFS= read -r line; do
      key=$(echo "$line" | sed 's/^ *set \(.*[^ ]\) *=.*/\1/')
      grep -q "^ *set $key *=" "$f.start" || echo "$line"
    done <"$f.apriori"
    rm -f "$f.start"
  else
    cat "$f.apriori"
  fi
  rm -f "$f.apriori"
  fi
  echo "end"
} >"$f.tmp"
mv "$f.tmp" "$f"
"$bin" calibrate "$f" -o "$out/fit" --quiet
grep '^| DEM\|^| noise\|^| ZR\|^| structured_zr\|^## \|^DEM samples\|^Note' "$out/fit/structure.md"
