#!/bin/bash
# Side-by-side benchmark of the DEM engine and LAMMPS on the seed-003 dry case (N = 864,
# phi = 0.6, mu = 0.3, e = 0.8, K_n = 40000, gamma_dot = 0.1, same dt = t_c/50): prints the
# microseconds per particle-step of both (wall time of the stepping loop, and CPU time of
# the whole process) and their ratio, and the steady contact stress of both with standard
# errors (10 block averages over [END/2, END]).
#
# usage: benchmarks/dem_vs_lammps.sh [END_TIME=100] [CELLS=6 (N = 4 CELLS^3)] [BUILD_DIR=build-dem]
# needs: the grainflow executable (cmake --build BUILD --target grainflow) and `lmp`
# (Debian package lammps). LAMMPS is only needed here, never to build or test grainflow.
set -euo pipefail
END=${1:-100}
CELLS=${2:-6}
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
BUILD=${3:-$ROOT/build-dem}
GF="$BUILD/grainflow"
LMP=$(command -v lmp || command -v lmp_serial || true)
[ -x "$GF" ] || { echo "no grainflow executable at $GF" >&2; exit 2; }
[ -n "$LMP" ] || { echo "LAMMPS (lmp) not found: apt-get install lammps" >&2; exit 2; }
N=$((4 * CELLS * CELLS * CELLS))
WORK=$(mktemp -d /tmp/dem_vs_lammps.XXXXXX)
AVG=$(awk -v e="$END" 'BEGIN{print e/2}')

echo "case: seed-003 dry, N = $N, phi = 0.6, mu = 0.3, e = 0.8, Kn = 40000, gamma_dot = 0.1, t = 0..$END, average over [$AVG, $END]"
echo "work directory: $WORK"

# --- grainflow ---------------------------------------------------------------------------
/usr/bin/time -f "%U %S" -o "$WORK/gf.time" "$GF" dem "$ROOT/examples/dem/seed003_steady.prm" \
  -s "Particles/Number=$N" -s "Shear/End time=$END" -s "Run/Average start=$AVG" -s "Run/Statistics=stress" \
  -s "Run/Checkpoint interval=0" --no-progress -o "$WORK/grainflow" > "$WORK/gf.log"
DT=$(python3 -c "import json;print(repr(json.load(open('$WORK/grainflow/summary.json'))['time_step']))")
read GF_US GF_STEPS GF_SXY GF_SXY_SE GF_SYY GF_SYY_SE < <(python3 - "$WORK/grainflow/summary.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
m, s = j["steady"]["mean"], j["steady"]["stderr"]
print(j["performance"]["us_per_particle_step"], j["performance"]["steps"], m["sxy"], s["sxy"], m["syy"], s["syy"])
PY
)
GF_CPU=$(awk -v s="$GF_STEPS" -v n="$N" '{print 1e6*($1+$2)/(s*n)}' "$WORK/gf.time")

# --- LAMMPS ------------------------------------------------------------------------------
( cd "$WORK" && /usr/bin/time -f "%U %S" -o lmp.time "$LMP" -in "$HERE/dem_vs_lammps.in" -log lmp.log \
    -var dt "$DT" -var gd 0.1 -var tend "$END" -var cells "$CELLS" -screen none )
read LMP_LOOP LMP_STEPS < <(awk '/^Loop time of/{print $4, $9}' "$WORK/lmp.log" | tail -1)
LMP_US=$(awk -v l="$LMP_LOOP" -v s="$LMP_STEPS" -v n="$N" 'BEGIN{print 1e6*l/(s*n)}')
LMP_CPU=$(awk -v s="$LMP_STEPS" -v n="$N" '{print 1e6*($1+$2)/(s*n)}' "$WORK/lmp.time")
# Steady contact stress of LAMMPS (virial part, tension positive), 10 blocks over [AVG, END].
read LMP_SXY LMP_SXY_SE LMP_SYY LMP_SYY_SE < <(python3 - "$WORK/stress_lammps.txt" "$AVG" <<'PY'
import sys, math
t0 = float(sys.argv[2])
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
rows = [r for r in rows if r[0] >= t0 - 1e-9]
def block(x, nb=10):
    n = len(x); L = n // nb
    mean = sum(x) / n
    ms = [sum(x[b*L:(b+1)*L]) / L for b in range(nb)]
    mm = sum(ms) / nb
    var = sum((v - mm) ** 2 for v in ms) / (nb - 1)
    return mean, math.sqrt(var / nb)
sxy = block([r[4] for r in rows]); syy = block([r[2] for r in rows])
print(sxy[0], sxy[1], syy[0], syy[1])
PY
)

# --- report ------------------------------------------------------------------------------
python3 - "$GF_US" "$GF_CPU" "$LMP_US" "$LMP_CPU" "$GF_SXY" "$GF_SXY_SE" "$GF_SYY" "$GF_SYY_SE" \
          "$LMP_SXY" "$LMP_SXY_SE" "$LMP_SYY" "$LMP_SYY_SE" "$N" "$DT" <<'PY'
import sys, math
a = [float(v) for v in sys.argv[1:13]]
gw, gc, lw, lc, gs, gse, gy, gyse, ls, lse, ly, lyse = a
print(f"N = {sys.argv[13]}, dt = {float(sys.argv[14]):.6g}")
print(f"{'':10s} {'us/particle-step (wall)':>24s} {'(cpu)':>8s} {'sigma_xy (contact)':>22s} {'sigma_yy (contact)':>22s}")
print(f"{'grainflow':10s} {gw:24.4f} {gc:8.4f} {gs:12.3f} +- {gse:6.3f} {gy:12.3f} +- {gyse:6.3f}")
print(f"{'LAMMPS':10s} {lw:24.4f} {lc:8.4f} {ls:12.3f} +- {lse:6.3f} {ly:12.3f} +- {lyse:6.3f}")
print(f"speed ratio LAMMPS/grainflow: wall {lw/gw:.2f}, cpu {lc/gc:.2f} (aim >= 1.5)")
dxy = (gs - ls) / math.hypot(gse, lse); dyy = (gy - ly) / math.hypot(gyse, lyse)
print(f"stress difference in combined standard errors: sigma_xy {dxy:+.2f}, sigma_yy {dyy:+.2f} (agree if |.| < 2)")
PY
