#!/bin/bash
# Side-by-side benchmark of the DEM engine and LAMMPS on the seed-003 dry case (N = 864,
# phi = 0.6, mu = 0.3, e = 0.8, K_n = 40000, gamma_dot = 0.1, same dt = t_c/50, same skin
# 0.3 d = 0.6 in length units): in one run, REPS repetitions of
#   grainflow Run/Threads=1   against  LAMMPS serial,
#   grainflow Run/Threads=2   against  LAMMPS mpirun -n 2 (the Debian LAMMPS has no OPENMP
#                                       package, so no /omp styles),
# interleaved so that both see the same machine load. Prints the median microseconds per
# particle-step (wall time of the stepping loop; CPU time of the whole process), the ratios,
# the load average before and after, and the steady contact stress of the one-thread runs
# with standard errors (10 block averages over [END/2, END]).
#
# usage: benchmarks/dem_vs_lammps.sh [END_TIME=10] [CELLS=6 (N = 4 CELLS^3)] [BUILD_DIR=build] [REPS=3]
# needs: the grainflow executable (cmake --build BUILD --target grainflow), `lmp` and
# `mpirun` (Debian packages lammps, openmpi-bin). LAMMPS is only needed here.
set -euo pipefail
END=${1:-10}
CELLS=${2:-6}
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$HERE")"
BUILD=${3:-$ROOT/build}
REPS=${4:-3}
GF="$BUILD/grainflow"
LMP=$(command -v lmp || command -v lmp_serial || true)
[ -x "$GF" ] || { echo "no grainflow executable at $GF" >&2; exit 2; }
[ -n "$LMP" ] || { echo "LAMMPS (lmp) not found: apt-get install lammps" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Waiting threads: libgomp's default (spin a while, then sleep), which is what a user's run
# gets. On a machine shared with other jobs set OMP_WAIT_POLICY=passive from outside; on this
# idle virtual machine passive waiting made two threads 5 x slower than one, and a shorter
# spin (GOMP_SPINCOUNT=10000) cost 3 % (docs/dem.md).
N=$((4 * CELLS * CELLS * CELLS))
WORK=$(mktemp -d /tmp/dem_vs_lammps.XXXXXX)
AVG=$(awk -v e="$END" 'BEGIN{print e/2}')
echo "case: seed-003 dry, N = $N, phi = 0.6, mu = 0.3, e = 0.8, Kn = 40000, gamma_dot = 0.1, t = 0..$END, $REPS repetitions"
echo "work directory: $WORK"
echo "load before: $(uptime); OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset} GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-unset}"

# One grainflow run: prints "wall_us cpu_us" per particle-step.
gf_run() {  # threads tag
  local d="$WORK/gf_$2"
  /usr/bin/time -f "%U %S" -o "$d.time" "$GF" dem "$ROOT/examples/dem/seed003_steady.prm" \
    -s "Particles/Number=$N" -s "Shear/End time=$END" -s "Run/Average start=$AVG" -s "Run/Statistics=stress" \
    -s "Run/Checkpoint interval=0" -s "Run/Threads=$1" --no-progress -o "$d" > "$d.log"
  python3 - "$d/performance.json" "$d.time" "$N" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); u, s = map(float, open(sys.argv[2]).read().split()[-2:])
steps = j["steps"]
print(j["us_per_particle_step"], 1e6 * (u + s) / (steps * int(sys.argv[3])))
PY
}
# One LAMMPS run: prints "wall_us cpu_us" per particle-step (wall: LAMMPS's loop time).
lmp_run() {  # ranks tag
  local d="$WORK/lmp_$2"
  mkdir -p "$d"
  local launch=("$LMP")
  [ "$1" -gt 1 ] && launch=(mpirun -n "$1" --oversubscribe "$LMP")
  ( cd "$d" && /usr/bin/time -f "%U %S" -o lmp.time "${launch[@]}" -in "$HERE/dem_vs_lammps.in" -log lmp.log \
      -var dt "$DT" -var gd 0.1 -var tend "$END" -var cells "$CELLS" -screen none > /dev/null )
  awk -v n="$N" '/^Loop time of/{l=$4; s=$9} END{getline t < "'"$d"'/lmp.time"; split(t, a, " "); print 1e6*l/(s*n), 1e6*(a[1]+a[2])/(s*n)}' "$d/lmp.log"
}

DT=""
for r in $(seq 1 "$REPS"); do
  echo "$(gf_run 1 t1_$r)" >> "$WORK/gf1.txt"
  [ -n "$DT" ] || DT=$(python3 -c "import json;print(repr(json.load(open('$WORK/gf_t1_1/summary.json'))['time_step']))")
  echo "$(lmp_run 1 n1_$r)" >> "$WORK/lmp1.txt"
  echo "$(gf_run 2 t2_$r)" >> "$WORK/gf2.txt"
  echo "$(lmp_run 2 n2_$r)" >> "$WORK/lmp2.txt"
  echo "repetition $r done"
done
echo "load after: $(uptime)"

# Steady contact stress of the first one-thread runs of both (10 blocks over [AVG, END]).
python3 - "$WORK" "$AVG" "$N" "$DT" <<'PY'
import json, math, statistics, sys
work, t0 = sys.argv[1], float(sys.argv[2])
def med(name, col):
    return statistics.median(float(l.split()[col]) for l in open(f"{work}/{name}.txt"))
print(f"N = {sys.argv[3]}, dt = {float(sys.argv[4]):.6g}; medians of the repetitions, us per particle-step")
print(f"{'':28s} {'wall':>9s} {'cpu':>9s}")
rows = [("grainflow, 1 thread", "gf1"), ("LAMMPS serial", "lmp1"), ("grainflow, 2 threads", "gf2"), ("LAMMPS mpirun -n 2", "lmp2")]
v = {k: (med(k, 0), med(k, 1)) for _, k in rows}
for label, k in rows:
    print(f"{label:28s} {v[k][0]:9.4f} {v[k][1]:9.4f}")
print(f"LAMMPS serial / grainflow 1 thread:   wall {v['lmp1'][0]/v['gf1'][0]:.2f}, cpu {v['lmp1'][1]/v['gf1'][1]:.2f} (goal >= 1.5)")
print(f"LAMMPS 2 ranks / grainflow 2 threads: wall {v['lmp2'][0]/v['gf2'][0]:.2f}, cpu {v['lmp2'][1]/v['gf2'][1]:.2f} (goal > 1)")
print(f"grainflow 2 threads / 1 thread speed-up (wall): {v['gf1'][0]/v['gf2'][0]:.2f} (goal >= 1.7 on an idle machine)")
j = json.load(open(f"{work}/gf_t1_1/summary.json"))
gm, gs = j["steady"]["mean"], j["steady"]["stderr"]
rows = [list(map(float, l.split())) for l in open(f"{work}/lmp_n1_1/stress_lammps.txt") if l.strip() and not l.startswith("#")]
rows = [r for r in rows if r[0] >= t0 - 1e-9]
def block(x, nb=10):
    n = len(x); L = n // nb
    ms = [sum(x[b*L:(b+1)*L]) / L for b in range(nb)]
    mm = sum(ms) / nb
    return sum(x) / n, math.sqrt(sum((m - mm) ** 2 for m in ms) / (nb - 1) / nb)
ls, ly = block([r[4] for r in rows]), block([r[2] for r in rows])
print(f"steady contact stress over [{t0:g}, END]: grainflow sigma_xy {gm['sxy']:.3f} +- {gs['sxy']:.3f}, sigma_yy {gm['syy']:.3f} +- {gs['syy']:.3f}; "
      f"LAMMPS sigma_xy {ls[0]:.3f} +- {ls[1]:.3f}, sigma_yy {ly[0]:.3f} +- {ly[1]:.3f}")
PY
