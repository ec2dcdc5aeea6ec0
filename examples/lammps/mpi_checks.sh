#!/bin/bash
# The two MPI measurements of Run/Engine = lammps (docs/lammps.md, examples/lammps/README.md):
#
#   part 1  the same seed-003 steady scene (N = 864) serially and under mpirun -n 2, SEEDS
#           seeds each, steady window [START, END]: per seed and as seed means, sigma_xy, p,
#           Z, mu_eff with standard errors and their difference in combined standard errors.
#           The two rank counts sum the forces in different orders, so the trajectories part
#           through round-off and only the statistics can agree; the script also says whether
#           stress.csv is bitwise equal.
#   part 2  N = 110592 (48^3 fcc cells), BIG_STEPS steps at the time step of seed 003:
#           LAMMPS on 2 ranks, the embedded engine on 2 threads, then 1 rank / 1 thread of
#           each, alternated REPEATS times (A B C D A B C D ...); per run: us per particle-step
#           wall (summary.json) and CPU (user + sys of the process tree / particle-steps), and
#           the load average before it; medians over the repeats.
#
# Runs are niced and one at a time (the 2 cores are shared). Cost at load 3-6: part 1 35-50 s
# serial and 100-130 s on 2 ranks per seed (END=60); part 2 about 30 s per repeat. Seeds
# already finished in OUT are kept: SEEDS=6 after SEEDS=3 runs seeds 4-6 only. The 300 steps
# of part 2 start from the lattice and end before the first contacts (Z = 0): they measure the
# cost per particle without contact forces (docs/lammps.md).
#
# usage: examples/lammps/mpi_checks.sh [-h|--help] [OUT=out/lammps_mpi] [BUILD=build] [PART=all|1|2]
#   env: SEEDS=3 END=60 START=20 BIG_STEPS=300 REPEATS=1
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then
  sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(dirname "$(dirname "$HERE")")"
OUT=${1:-out/lammps_mpi}
GF=${2:-$ROOT/build}/grainflow
PART=${3:-all}
SEEDS=${SEEDS:-3}
END=${END:-60}
START=${START:-20}
BIG_STEPS=${BIG_STEPS:-300}
REPEATS=${REPEATS:-1}
SCENE="$ROOT/examples/dem/seed003_steady.prm"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
[ -x "$GF" ] || { echo "mpi_checks.sh: no executable $GF (give the build directory as 2nd argument)" >&2; exit 1; }
mkdir -p "$OUT"

# one run, timed: LABEL, then the command; the CPU time of the whole process tree (mpirun
# waits for its ranks) goes to OUT/LABEL.time, the load average before it to OUT/LABEL.load
timed() {
  local label=$1; shift
  # a fresh folder for every repeat (each timing starts from the same empty state)
  rm -rf "${OUT:?}/$label"
  uptime > "$OUT/$label.load"
  /usr/bin/time -f "%e %U %S" -o "$OUT/$label.time" nice "$@" > "$OUT/$label.log" 2>&1
}

if [ "$PART" = all ] || [ "$PART" = 1 ]; then
  COMMON=(-s "Shear/Switch time=$END" -s "Shear/End time=$END" -s "Run/Average start=$START"
          -s "Run/Average end=$END" -s "Run/Statistics=stress, pressure, fabric"
          -s "Run/Checkpoint interval=0" -s Run/Engine=lammps --no-progress)
  for seed in $(seq 1 "$SEEDS"); do
    # a seed already finished in OUT is kept (SEEDS=6 after SEEDS=3 adds seeds 4-6)
    [ -f "$OUT/np1_$seed/summary.json" ] ||
      timed np1_$seed "$GF" dem "$SCENE" "${COMMON[@]}" -s "Run/Seed=$seed" -o "$OUT/np1_$seed"
    [ -f "$OUT/np2_$seed/summary.json" ] ||
      timed np2_$seed mpirun -n 2 "$GF" dem "$SCENE" "${COMMON[@]}" -s "Run/Seed=$seed" -o "$OUT/np2_$seed"
    if cmp -s "$OUT/np1_$seed/stress.csv" "$OUT/np2_$seed/stress.csv"; then
      echo "seed $seed: stress.csv of -n 1 and -n 2 bitwise equal"
    else
      echo "seed $seed: stress.csv of -n 1 and -n 2 differ from row" \
           "$(cmp "$OUT/np1_$seed/stress.csv" "$OUT/np2_$seed/stress.csv" | sed 's/.*line //') (header = row 1)"
    fi
  done
  # mu_eff has no block error in summary.json: its seed scatter alone is compared
  python3 - "$OUT" "$SEEDS" <<'PY'
import json, math, sys
out, n = sys.argv[1], int(sys.argv[2])
def numbers(d):
    j = json.load(open(f"{out}/{d}/summary.json"))
    m, e = j["steady"]["mean"], j["steady"]["stderr"]
    return {"sigma_xy": (m["txy"], e["txy"]), "p": (m["p"], e["p"]), "Z": (m["Z"], e["Z"]),
            "mu_eff": (j["dimensionless"]["mu_effective"], float("nan"))}
runs = {k: [numbers(f"{k}_{s}") for s in range(1, n + 1)] for k in ("np1", "np2")}
def mean_se(x):
    m = sum(x) / len(x)
    return m, (math.sqrt(sum((v - m) ** 2 for v in x) / (len(x) - 1) / len(x)) if len(x) > 1 else float("nan"))
print("per seed (block standard errors of the window):")
for s in range(n):
    for key in ("sigma_xy", "p", "Z"):
        (a, ea), (b, eb) = runs["np1"][s][key], runs["np2"][s][key]
        print(f"  seed {s + 1} {key:8s} -n 1 {a:9.4g} +- {ea:7.2g}   -n 2 {b:9.4g} +- {eb:7.2g}   d/se {(b - a) / math.hypot(ea, eb):+5.2f}")
print(f"seed means ({n} seeds each, standard error of the seed mean):")
for key in ("sigma_xy", "p", "Z", "mu_eff"):
    a = mean_se([r[key][0] for r in runs["np1"]])
    b = mean_se([r[key][0] for r in runs["np2"]])
    print(f"  {key:8s} -n 1 {a[0]:9.4g} +- {a[1]:7.2g}   -n 2 {b[0]:9.4g} +- {b[1]:7.2g}   d/se {(b[0] - a[0]) / math.hypot(a[1], b[1]):+5.2f}")
PY
fi

if [ "$PART" = all ] || [ "$PART" = 2 ]; then
  # 48^3 fcc cells at phi = 0.6 (Particles/Number = 4 n^3 for the lattice start); the time
  # step of seed 003 (auto = t_c/50, as in its summary.json) written out so that End time is
  # BIG_STEPS steps; samples every 50 steps, stress and pressure only.
  DT=0.00022270381053747683
  TEND=$(python3 -c "print($BIG_STEPS * $DT)")
  BIG=(-s Particles/Number=110592 -s "Run/Time step=$DT" -s "Shear/Switch time=$TEND"
       -s "Shear/End time=$TEND" -s "Run/Sample interval=$(python3 -c "print(50 * $DT)")"
       -s "Run/Statistics=stress, pressure" -s "Run/Checkpoint interval=0" --no-progress --yes)
  for r in $(seq 1 "$REPEATS"); do
    timed big_lammps_np2_$r mpirun -n 2 "$GF" dem "$SCENE" "${BIG[@]}" -s Run/Engine=lammps -o "$OUT/big_lammps_np2_$r"
    timed big_grainflow_t2_$r "$GF" dem "$SCENE" "${BIG[@]}" -s Run/Threads=2 -o "$OUT/big_grainflow_t2_$r"
    timed big_lammps_np1_$r "$GF" dem "$SCENE" "${BIG[@]}" -s Run/Engine=lammps -o "$OUT/big_lammps_np1_$r"
    timed big_grainflow_t1_$r "$GF" dem "$SCENE" "${BIG[@]}" -s Run/Threads=1 -o "$OUT/big_grainflow_t1_$r"
  done
  python3 - "$OUT" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
print(f"{'run':22s} {'steps':>6s} {'wall us/(particle-step)':>24s} {'CPU':>8s}  load (1 min) before")
rows = {}
for d in sorted(glob.glob(out + "/big_*_[0-9]*")):
    if not os.path.isdir(d):
        continue
    name = os.path.basename(d)
    # the last line of the log: "N steps of P particles, dt = ..., W us per particle-step"
    # (summary.json of the embedded engine has no performance entry); ranks print one each
    line = [l for l in open(d + ".log") if "us per particle-step" in l][-1]
    steps, particles = int(line.split(" steps of ")[0].split()[-1]), int(line.split(" steps of ")[1].split()[0])
    wall = float(line.split(" us per particle-step")[0].split()[-1])
    e, u, s = map(float, open(d + ".time").read().split()[-3:])
    load = open(d + ".load").read().split("load average:")[1].split(",")[0].strip()
    cpu = 1e6 * (u + s) / (steps * particles)
    print(f"{name:22s} {steps:6d} {wall:24.3f} {cpu:8.3f}  {load}")
    rows.setdefault(name.rsplit("_", 1)[0], []).append((wall, cpu))
print("medians over the repeats (wall, CPU us per particle-step; CPU includes the set-up):")
for k, v in rows.items():
    print(f"  {k:20s} {statistics.median(w for w, _ in v):.3f} {statistics.median(c for _, c in v):.3f}")
PY
fi
