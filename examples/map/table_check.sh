#!/usr/bin/env bash
# The coefficient table of the regime map against the DEM (docs/map.md, "The coefficient
# table", "Interpolation error"): a grid inside the jamming transition (by default C = 0.57 ...
# 0.62 step 0.01 x K* = 1e3 ... 1e5 every half decade; N = 256, strain 5, 8 seeds) is mapped
# and tabulated, held-out states strictly between its points (C = 0.575 ... 0.605 x K* at the
# quarter decades between the tabulated rates) are run by a separate `grainflow map` that
# enters no table, and `grainflow point` (steady shear, `table` law) is run at every state:
#   - at every grid point the table must give back the DEM's steady sigma_xy and p (z ~ 0);
#   - at every held-out state z = (table - DEM) / se, se^2 = se_DEM^2 + se_table^2, se_table
#     the grid's standard errors carried through the table (`Map/Held-out map`,
#     table_check.csv of the grid).
# The grid's own leave-one-out figures (table_check.csv, kinds "rate" and "phi") are printed
# as `grainflow map` reports them.
# Usage: [SEEDS=n] [JOBS=n] [GRID_C=...] [GRID_K=...] [HELD_C=...] [HELD_K=...]
#        examples/map/table_check.sh [GRAINFLOW_BINARY] [OUTPUT_DIR]
# Finished DEM runs are kept (rerun after deleting OUTPUT_DIR to remake everything).
set -euo pipefail
GF=${1:-build/grainflow}
OUT=${2:-out/map_table_check}
SEEDS=${SEEDS:-8}  # runs per state (grid and held-out); the errors are the seeds' spread
JOBS=${JOBS:-1}    # DEM runs at once (one thread each)
GRID_C=${GRID_C:-0.57, 0.58, 0.59, 0.60, 0.61, 0.62}
GRID_K=${GRID_K:-1e3, 3162.2776601683795, 1e4, 31622.776601683795, 1e5}
HELD_C=${HELD_C:-0.575, 0.585, 0.595, 0.605}
HELD_K=${HELD_K:-1778.2794100389228, 5623.413251903491, 17782.794100389228, 56234.13251903491}
export OMP_NUM_THREADS=1  # one thread per run: see docs/map.md, "Cores"
mkdir -p "$OUT"
start=$(date +%s)
common=(-s "Map/Particles=256" -s "Map/Strain=5" -s "Map/Seeds=$SEEDS" -s "Map/Jobs=$JOBS")

# 1. The held-out states: the same DEM scene, not in the table.
"$GF" map --quiet -s "Map/Volume fractions=$HELD_C" -s "Map/Stiffness numbers=$HELD_K" "${common[@]}" -o "$OUT/heldout"
# 2. The grid, its table (OUT/grid/table.json, read by the `table` law) and the comparison
#    of the table with the held-out map (OUT/grid/table_check.csv).
"$GF" map --quiet -s "Map/Volume fractions=$GRID_C" -s "Map/Stiffness numbers=$GRID_K" "${common[@]}" \
  -s "Map/Table file=table.json" -s "Map/Held-out map=$OUT/heldout/map.csv" -o "$OUT/grid"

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

# 4. z-scores of sigma_xy and p: the `point` runs' stress against the DEM, with the table's
#    standard errors from table_check.csv (whose own table values the point runs must equal).
python3 - "$OUT" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
def point(set, c, g):
    s = json.load(open(f"{out}/point/{set}_C{c}_g{g}/summary.json"))["steady"]
    return s["sxy"], s["pressure"]
def raw(set):  # C and gamma_dot as map.csv spells them (the point directories' names)
    return [(r["C"], r["gamma_dot"]) for r in csv.DictReader(open(f"{out}/{set}/map.csv"))]
grid = list(csv.DictReader(open(f"{out}/grid/map.csv")))
print(f"{'set':8s} {'C':>5s} {'K*':>8s} {'sxy DEM':>14s} {'sxy table':>14s} {'z':>6s} {'p DEM':>14s} {'p table':>14s} {'z':>6s}")
for r, (c, g) in zip(grid, raw("grid")):
    sxy, p = point("grid", c, g)
    p_dem = -(float(r["sigma_xx"]) + float(r["sigma_yy"]) + float(r["sigma_zz"])) / 3
    p_se = float(r["p_star_se"]) * p_dem / float(r["p_star"])
    d, se = float(r["sigma_xy"]), float(r["sigma_xy_se"])
    print(f"{'grid':8s} {float(c):5.3f} {float(r['K_star']):8.4g} {d:8.4g} +- {se:4.2g} {sxy:14.4g} {(sxy - d) / se:6.2f}"
          f" {p_dem:8.4g} +- {p_se:4.2g} {p:14.4g} {(p - p_dem) / p_se:6.2f}")
checks = list(csv.DictReader(open(f"{out}/grid/table_check.csv")))
held = [r for r in checks if r["kind"] == "held-out"]
worst = 0
for r, (c, g) in zip(held, raw("heldout")):
    sxy, p = point("heldout", c, g)
    f = {k: float(v) for k, v in r.items() if k != "kind"}
    # The point solver and the map's own evaluation of the law agree to rounding.
    assert abs(sxy / f["sigma_xy_table"] - 1) < 1e-6 and abs(p / f["p_table"] - 1) < 1e-6, (c, g, sxy, f["sigma_xy_table"])
    zs = (sxy - f["sigma_xy_dem"]) / math.hypot(f["sigma_xy_dem_se"], f["sigma_xy_table_se"])
    zp = (p - f["p_dem"]) / math.hypot(f["p_dem_se"], f["p_table_se"])
    worst = max(worst, abs(zs), abs(zp))
    print(f"{'held-out':8s} {f['C']:5.3f} {f['K_star']:8.4g} {f['sigma_xy_dem']:8.4g} +- {f['sigma_xy_dem_se']:4.2g}"
          f" {sxy:8.4g} +- {f['sigma_xy_table_se']:4.2g} {zs:6.2f} {f['p_dem']:8.4g} +- {f['p_dem_se']:4.2g}"
          f" {p:8.4g} +- {f['p_table_se']:4.2g} {zp:6.2f}")
print(f"held-out: largest |z| {worst:.2f}; {sum(1 for r in held if max(abs(float(r['z_sigma_xy'])), abs(float(r['z_p']))) > 2)}"
      f" of {len(held)} states beyond 2")
for kind in ("rate", "phi"):
    rows = [r for r in checks if r["kind"] == kind]
    if rows:
        print(f"leave-one-out ({kind}): " + ", ".join(f"C {float(r['C']):.3f} K* {float(r['K_star']):.3g}: "
              f"{float(r['z_sigma_xy']):+.1f}/{float(r['z_p']):+.1f}" for r in rows))
PY
echo "run time: $(( $(date +%s) - start )) s"
