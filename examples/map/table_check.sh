#!/usr/bin/env bash
# The coefficient table of the regime map against the DEM (docs/map.md, "The coefficient
# table"): a 3 x 3 grid (C = 0.58, 0.60, 0.62 x K* = 1e3, 1e4, 1e5; N = 256, strain 5, one
# seed) is mapped and tabulated, then `grainflow point` (steady shear, `table` law) is run
#   - at every grid point: the table must give back the DEM's steady sigma_xy and p (z ~ 0);
#   - at two held-out states C = 0.59, 0.61 at K* = 10^3.5 (between the tabulated rates),
#     run by a separate `grainflow map` and not in the table: z = (table - DEM) / se with
#     se^2 = se_DEM^2 + se_table^2, se_table the bilinear weights (in C and ln gamma_dot, as
#     the law interpolates) applied to the standard errors of the four bracketing grid points.
# Usage: [SEEDS=n] [GRID_C="0.58, 0.60, 0.62"] [HELD_C="0.59, 0.61"] examples/map/table_check.sh
#        [GRAINFLOW_BINARY] [OUTPUT_DIR]
# GRID_C, HELD_C: the tabulated and the held-out solid fractions (a finer GRID_C tests the
# linear interpolation in C on a finer table).
# Finished DEM runs are kept (rerun after deleting OUTPUT_DIR to remake everything).
set -euo pipefail
GF=${1:-build/grainflow}
OUT=${2:-out/map_table_check}
SEEDS=${SEEDS:-1}  # runs per state (grid and held-out); the errors are then the seeds' spread
GRID_C=${GRID_C:-0.58, 0.60, 0.62}
HELD_C=${HELD_C:-0.59, 0.61}
export OMP_NUM_THREADS=1  # one thread per run: see docs/map.md, "Cores"
mkdir -p "$OUT"
start=$(date +%s)

# 1. The grid and its table (OUT/grid/table.json, read by the `table` law).
"$GF" map --quiet -s "Map/Volume fractions=$GRID_C" -s "Map/Stiffness numbers=1e3, 1e4, 1e5" \
  -s "Map/Particles=256" -s "Map/Strain=5" -s "Map/Seeds=$SEEDS" -s "Map/Jobs=1" -s "Map/Table file=table.json" -o "$OUT/grid"
# 2. The held-out states: the same DEM scene, not in the table.
"$GF" map --quiet -s "Map/Volume fractions=$HELD_C" -s "Map/Stiffness numbers=3162.2776601683795" \
  -s "Map/Particles=256" -s "Map/Strain=5" -s "Map/Seeds=$SEEDS" -s "Map/Jobs=1" -o "$OUT/heldout"

# 3. The table law in steady shear at every DEM state (grid and held-out).
run_point() {  # C gamma_dot dir
  "$GF" point -s "Material/Model=zhang_rauenzahn" -s "Material/Coefficient law=table" \
    -s "Material/table/Calibration file=$OUT/grid/table.json" -s "Material/Volume fraction=$1" \
    -s "Loading/Protocol=steady" -s "Loading/Initial state=steady" -s "Loading/Shear rate=$2" \
    -s "Loading/End time=1" -o "$3" >/dev/null
}
for set in grid heldout; do
  tail -n +2 "$OUT/$set/map.csv" | cut -d, -f1,3 | while IFS=, read -r c g; do
    run_point "$c" "$g" "$OUT/point/${set}_C${c}_g${g}"
  done
done

# 4. z-scores of sigma_xy and p.
python3 - "$OUT" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
def rows(path):
    res = []
    for r in csv.DictReader(open(path)):
        r = {k: float(v) for k, v in r.items()}
        p = -(r["sigma_xx"] + r["sigma_yy"] + r["sigma_zz"]) / 3
        # p_star = p / (rho D^2 gamma_dot^2): the same scale converts its standard error.
        r["p"], r["p_se"] = p, r["p_star_se"] * p / r["p_star"]
        res.append(r)
    return res
def table(set, r):
    s = json.load(open(f"{out}/point/{set}_C{r['C']:g}_g{r['gamma_dot']:g}/summary.json"))["steady"]
    return s["sxy"], s["pressure"]
grid, held = rows(f"{out}/grid/map.csv"), rows(f"{out}/heldout/map.csv")
print(f"{'set':8s} {'C':>5s} {'K*':>8s} {'sxy DEM':>10s} {'sxy table':>10s} {'z':>6s} {'p DEM':>10s} {'p table':>10s} {'z':>6s}")
for r in grid:
    sxy, p = table("grid", r)
    print(f"{'grid':8s} {r['C']:5.3f} {r['K_star']:8.3g} {r['sigma_xy']:10.4g} {sxy:10.4g} {(sxy - r['sigma_xy']) / r['sigma_xy_se']:6.2f}"
          f" {r['p']:10.4g} {p:10.4g} {(p - r['p']) / r['p_se']:6.2f}")
Cs = sorted({g["C"] for g in grid}); lg = sorted({math.log(g["gamma_dot"]) for g in grid})
def bracket(v, xs):
    for a, b in zip(xs, xs[1:]):
        if a <= v <= b: return a, b, (v - a) / (b - a)
    raise SystemExit(f"held-out value {v} outside the grid {xs}")
for r in held:
    sxy, p = table("heldout", r)
    ca, cb, wc = bracket(r["C"], Cs); ga, gb, wg = bracket(math.log(r["gamma_dot"]), lg)
    var = {"sigma_xy_se": 0.0, "p_se": 0.0}
    for c, w1 in ((ca, 1 - wc), (cb, wc)):
        for g, w2 in ((ga, 1 - wg), (gb, wg)):
            corner = next(x for x in grid if abs(x["C"] - c) < 1e-9 and abs(math.log(x["gamma_dot"]) - g) < 1e-6)
            for k in var: var[k] += (w1 * w2 * corner[k]) ** 2
    zs = (sxy - r["sigma_xy"]) / math.hypot(r["sigma_xy_se"], math.sqrt(var["sigma_xy_se"]))
    zp = (p - r["p"]) / math.hypot(r["p_se"], math.sqrt(var["p_se"]))
    print(f"{'held-out':8s} {r['C']:5.3f} {r['K_star']:8.4g} {r['sigma_xy']:10.4g} {sxy:10.4g} {zs:6.2f} {r['p']:10.4g} {p:10.4g} {zp:6.2f}")
PY
echo "run time: $(( $(date +%s) - start )) s"
