#!/bin/bash
# The two MPI measurements of Run/Engine = lammps (docs/lammps.md, examples/lammps/README.md):
#
#   part 1  the same seed-003 steady scene (N = 864) serially and under mpirun -n 2, SEEDS
#           seeds each, steady window [START, END]: per seed and as seed means, sigma_xy, p,
#           Z, mu_eff with standard errors and their difference in combined standard errors,
#           unpaired and paired by seed; the scatter of the seed means against the block
#           errors (are they honest?). The two rank counts sum the forces in different orders,
#           so the trajectories part through round-off and only the statistics can agree; the
#           script also says whether stress.csv is bitwise equal.
#   part 2  N = BIG_N = 110592 (48^3) at the time step of seed 003: LAMMPS on 2 ranks, the
#           embedded engine on 2 threads, then 1 rank / 1 thread of each, alternated REPEATS
#           times (A B C D A B C D ...); per run: us per particle-step wall (the run loop) and
#           CPU (user + sys of the process tree / particle-steps), and the load average before
#           it; medians over the repeats. BIG_START=sheared (default): the cost with contacts.
#           The lattice is sheared at 10 gamma_dot for 1350 steps (strain 0.3: it jams),
#           then at gamma_dot (Shear/Protocol = rate_step, the homogeneous velocity switch);
#           each configuration runs to step PRE_STEPS and, right after, to PRE_STEPS +
#           WINDOW_STEPS from the same start: the difference of the two costs is the cost of
#           the window steps alone (start-up and pre-shear cancel), Z over the window from the
#           long run's stress.csv. BIG_START=lattice: BIG_STEPS steps from the lattice, which
#           end before the first contact (Z = 0) for BIG_STEPS < ~4000.
#
# Runs are niced and one at a time (the 2 cores are shared). Cost at load 2-9: part 1 28-45 s
# serial and 40-160 s on 2 ranks per seed (END=60); part 2 (sheared) ~9 min per repeat at load 3-9.
# Seeds already finished in OUT are kept: SEEDS=6 after SEEDS=3 runs seeds 4-6 only.
#
# usage: examples/lammps/mpi_checks.sh [-h|--help] [OUT=out/lammps_mpi] [BUILD=build] [PART=all|1|2]
#   env: SEEDS=3 END=60 START=20 REPEATS=3 BIG_START=sheared PRE_STEPS=1575 WINDOW_STEPS=900
#        BIG_STEPS=300 (lattice) BIG_N=110592
set -euo pipefail
if [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then
  sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'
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
REPEATS=${REPEATS:-3}
BIG_START=${BIG_START:-sheared}
PRE_STEPS=${PRE_STEPS:-1575}
WINDOW_STEPS=${WINDOW_STEPS:-900}
BIG_N=${BIG_N:-110592}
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
# -n 1 and -n 2 of one seed start from the same packing and stay equal for ~4 time units: if
# the seed's start leaves a state that outlasts that, the two are correlated and the paired
# differences (their mean and its standard error from their own scatter) are the sharper test.
print("paired by seed (-n 2 minus -n 1; r = correlation of the two seed means over the seeds):")
for key in ("sigma_xy", "p", "Z", "mu_eff"):
    a, b = [r[key][0] for r in runs["np1"]], [r[key][0] for r in runs["np2"]]
    dm, dse = mean_se([y - x for x, y in zip(a, b)])
    ma, mb = sum(a) / n, sum(b) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    r = cov / math.sqrt(sum((x - ma) ** 2 for x in a) * sum((y - mb) ** 2 for y in b)) if n > 1 else float("nan")
    print(f"  {key:8s} {dm:+9.4g} +- {dse:7.2g}   d/se {dm / dse:+5.2f}   r {r:+.2f}")
print("  -n 2 above -n 1 in: " + ", ".join(
    f"{key} {sum(runs['np2'][s][key][0] > runs['np1'][s][key][0] for s in range(n))}/{n}" for key in ("sigma_xy", "p", "Z", "mu_eff")) + " seeds")
# If each seed's block error is honest, the seed means scatter by it: sd over the seeds /
# rms of the block errors is 1 within about 1/sqrt(2 (n - 1)) (the sd of n normal values).
if n > 1: print(f"honest block errors? sd of the seed means / rms block error (1 +- {1 / math.sqrt(2 * (n - 1)):.2f} if honest):")
for key in ("sigma_xy", "p", "Z") if n > 1 else ():
    cells = []
    for label, sets in (("-n 1", ["np1"]), ("-n 2", ["np2"]), ("both", ["np1", "np2"])):
        vals = [r[key] for k in sets for r in runs[k]]
        m = sum(v for v, _ in vals) / len(vals)
        sd = math.sqrt(sum((v - m) ** 2 for v, _ in vals) / (len(vals) - 1))
        rms = math.sqrt(sum(e * e for _, e in vals) / len(vals))
        cells.append(f"{label} {sd:7.3g} / {rms:7.3g} = {sd / rms:4.2f}")
    print(f"  {key:8s} " + "   ".join(cells))
PY
fi

if [ "$PART" = all ] || [ "$PART" = 2 ]; then
  # BIG_N = 110592 = 48^3 grains on the fcc lattice at phi = 0.6; the time
  # step of seed 003 (auto = t_c/50, as in its summary.json) written out so that the run
  # lengths are whole steps; stress and pressure only.
  DT=0.00022270381053747683
  at() { python3 -c "print(repr($1 * $DT))"; }
  BIG=(-s "Particles/Number=$BIG_N" -s "Run/Time step=$DT" -s "Run/Statistics=stress, pressure"
       -s "Run/Checkpoint interval=0" --no-progress --yes)
  if [ "$BIG_START" = lattice ]; then
    # BIG_STEPS from the lattice, samples every 50 steps; one run per configuration
    BIG+=(-s "Shear/Switch time=$(at "$BIG_STEPS")" -s "Shear/End time=$(at "$BIG_STEPS")"
          -s "Run/Sample interval=$(at 50)")
    LENGTHS=(run)
  else
    # 10 gamma_dot to step 1350 (the switch half a step early: k dt crosses it at k = 1350
    # whatever the rounding), then gamma_dot; samples every 225 steps (PRE_STEPS and
    # WINDOW_STEPS multiples of it, so both runs sample at the window's ends)
    BIG+=(-s Shear/Protocol=rate_step -s "Shear/Shear rate=1" -s "Shear/Rate factor=0.1"
          -s "Shear/Switch time=$(at 1349.5)" -s "Run/Sample interval=$(at 225)")
    LENGTHS=(pre window)
  fi
  length_args() {  # the End time of run length $1
    case $1 in
      run) ;;
      pre) echo "Shear/End time=$(at "$PRE_STEPS")" ;;
      window) echo "Shear/End time=$(at "$((PRE_STEPS + WINDOW_STEPS))")" ;;
    esac
  }
  big() {  # configuration, repeat, then the engine's arguments
    local name=$1 r=$2; shift 2
    for len in "${LENGTHS[@]}"; do
      local label=big_${name}_${r}_$len extra=()
      [ "$len" = run ] || extra=(-s "$(length_args "$len")")
      timed "$label" "${LAUNCH[@]}" "$GF" dem "$SCENE" "${BIG[@]}" "${extra[@]}" "$@" -o "$OUT/$label"
    done
  }
  for r in $(seq 1 "$REPEATS"); do
    LAUNCH=(mpirun -n 2); big lammps_np2 "$r" -s Run/Engine=lammps
    LAUNCH=();            big grainflow_t2 "$r" -s Run/Threads=2
    LAUNCH=();            big lammps_np1 "$r" -s Run/Engine=lammps
    LAUNCH=();            big grainflow_t1 "$r" -s Run/Threads=1
  done
  python3 - "$OUT" "$BIG_START" "$PRE_STEPS" "$DT" <<'PY'
import csv, glob, os, statistics, sys
out, start, pre, dt = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
def cost(d):
    """steps, particles, wall seconds of the run loop, CPU seconds of the process tree, load"""
    # the last line of the log: "N steps of P particles, dt = ..., W us per particle-step"
    # (summary.json of the embedded engine has no performance entry); ranks print one each
    line = [l for l in open(d + ".log") if "us per particle-step" in l][-1]
    steps, particles = int(line.split(" steps of ")[0].split()[-1]), int(line.split(" steps of ")[1].split()[0])
    wall = 1e-6 * float(line.split(" us per particle-step")[0].split()[-1]) * steps * particles
    e, u, s = map(float, open(d + ".time").read().split()[-3:])
    load = open(d + ".load").read().split("load average:")[1].split(",")[0].strip()
    return steps, particles, wall, u + s, load
def window_rows(d, t0):
    rows = list(csv.DictReader(open(d + "/stress.csv")))
    return [r for r in rows if float(r["t"]) >= t0 * (1 - 1e-9)]
rows = {}
print(f"{'run':26s} {'steps':>6s} {'wall us/(particle-step)':>24s} {'CPU':>8s} {'Z':>6s} {'p':>7s}  load (1 min) before")
for d in sorted(glob.glob(out + "/big_*_[0-9]*_" + ("run" if start == "lattice" else "window"))):
    if not os.path.isdir(d):
        continue
    name = os.path.basename(d)
    steps, n, wall, cpu, load = cost(d)
    if start == "lattice":
        t0, loads = 0.0, load
    else:
        # the window alone: this run minus the run to PRE_STEPS made just before it
        s0, _, w0, c0, l0 = cost(d[: -len("window")] + "pre")
        steps, wall, cpu, loads = steps - s0, wall - w0, cpu - c0, f"{l0}, {load}"
        t0 = pre * dt
    win = window_rows(d, t0)
    z = statistics.mean(float(r["Z"]) for r in win)
    p = statistics.mean(float(r["p"]) for r in win)
    w, c = 1e6 * wall / (steps * n), 1e6 * cpu / (steps * n)
    print(f"{name:26s} {steps:6d} {w:24.3f} {c:8.3f} {z:6.3f} {p:7.1f}  {loads}")
    rows.setdefault(name.rsplit("_", 2)[0], []).append((w, c))
print("medians over the repeats (range), us per particle-step:", "CPU includes the set-up" if start == "lattice"
      else "window steps only (long run minus short run)")
for k, v in rows.items():
    ws, cs = [w for w, _ in v], [c for _, c in v]
    print(f"  {k:20s} wall {statistics.median(ws):.3f} ({min(ws):.3f}-{max(ws):.3f})"
          f"   CPU {statistics.median(cs):.3f} ({min(cs):.3f}-{max(cs):.3f})")
PY
fi
