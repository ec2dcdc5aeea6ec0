#!/usr/bin/env bash
# A cylindrical Couette flow with the state-spanning coefficient table of the regime map, and
# which of the map's regimes its gap crosses (docs/map.md, "The coefficient table"; issue #15).
#   1. the table: examples/map/table_check.sh writes TABLE_DIR/grid/table.json and map.csv
#      (run it first; its default grid is C = 0.57 ... 0.62 step 0.01 x K* = 1e3 ... 1e5 every
#      half decade);
#   2. `grainflow flow`: inner cylinder R_i = 1 turning at U, outer R_o fixed, the `table` law
#      at the scene's solid fraction C, started from its steady profile (docs/flow.md), the
#      profile at t = 0 and after a short run (it must stay steady);
#   3. at every quadrature point of the steady profile: gamma_dot(r), the local stiffness number
#      K*(r) = K*_ref (gamma_dot_ref / gamma_dot)^2 (the map sets K* through the shear rate at
#      fixed K_n, so K* gamma_dot^2 is the same for every row of map.csv), and the map's rate
#      index c, coordination number Z and contact-time number m' there, bilinear in (C, ln K*)
#      between the map's grid points. Regime by c (seed 004: 0 solid-like, 1 gas-like), with
#      the convention c < 1/3 solid-like, c > 2/3 gas-like, else transitional. Points outside
#      the table's rates (the law then continues its end tangents: Extrapolate = true, stated in
#      the report) are counted.
# Usage: examples/map/couette_regimes.sh [GRAINFLOW_BINARY] [TABLE_DIR] [OUTPUT_DIR]
#   env: C=0.58 R_O=2.5 U=1.5
set -euo pipefail
GF=${1:-build/grainflow}
TABLE=${2:-out/map_table_check}
OUT=${3:-out/map_couette}
C=${C:-0.58}
R_O=${R_O:-2.5}
U=${U:-1.5}
[ -f "$TABLE/grid/table.json" ] || { echo "couette_regimes.sh: no $TABLE/grid/table.json (run examples/map/table_check.sh first)" >&2; exit 1; }
mkdir -p "$OUT"
cat > "$OUT/scene.prm" <<PRM
subsection Geometry
  set Type         = cylindrical
  set Inner radius = 1
  set Outer radius = $R_O
end
subsection Boundary
  set Protocol      = startup
  set Wall speed    = $U
  set End time      = 0.5
  set Initial state = steady
end
subsection Material
  set Model           = zhang_rauenzahn
  set Coefficient law = table
  set Density         = $C
  set Volume fraction = $C
  subsection table
    set Calibration file = $(cd "$TABLE/grid" && pwd)/table.json
    # the steady-profile inversion probes the flow curve beyond the rates it ends up using
    set Extrapolate = true
  end
end
subsection Discretization
  set Cells     = 24
  set Degree    = 2
  set Time step = 0.01
end
subsection Output
  set Interval    = 0.1
  set Profiles at = 0, 0.5
  set VTU = false
end
PRM
"$GF" flow "$OUT/scene.prm" -o "$OUT/flow" --quiet >/dev/null

python3 - "$TABLE/grid/map.csv" "$OUT/flow/profiles.csv" "$C" "$R_O" "$U" > "$OUT/regimes.md" <<'PY'
import csv, math, sys
map_rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1]))]
prof = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[2]))]
C, R_o, U = float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
kg2 = map_rows[0]["K_star"] * map_rows[0]["gamma_dot"] ** 2  # K* gamma_dot^2, one value for the map
cs = sorted({r["C"] for r in map_rows})
ks = sorted({r["K_star"] for r in map_rows})
at = {(r["C"], r["K_star"]): r for r in map_rows}
def bracket(v, grid):
    # the grid interval holding v (the end interval outside the grid)
    i = sum(1 for g in grid[1:-1] if g <= v)
    return grid[i], grid[i + 1]
def interp(key, c, k):
    c0, c1 = bracket(c, cs)
    k0, k1 = bracket(k, ks)
    wc = (c - c0) / (c1 - c0)
    wk = (math.log(k) - math.log(k0)) / (math.log(k1) - math.log(k0))
    wk = min(max(wk, 0.0), 1.0)  # outside the map's K*: its end value (counted as outside)
    v = lambda cc, kk: at[(cc, kk)][key]
    return ((1 - wc) * ((1 - wk) * v(c0, k0) + wk * v(c0, k1)) + wc * ((1 - wk) * v(c1, k0) + wk * v(c1, k1)))
def regime(c):
    return "solid-like" if c < 1 / 3 else ("gas-like" if c > 2 / 3 else "transitional")
steady = [p for p in prof if p["t"] == 0]
last = [p for p in prof if p["t"] == max(q["t"] for q in prof)]
drift = max(abs(a["sxy"] - b["sxy"]) for a, b in zip(steady, last)) / max(abs(a["sxy"]) for a in steady)
g_lo, g_hi = min(r["gamma_dot"] for r in map_rows), max(r["gamma_dot"] for r in map_rows)
print(f"# Cylindrical Couette with the map's coefficient table: the regimes across the gap\n")
print(f"C = {C}, R_i = 1, R_o = {R_o}, U = {U}; table rates [{g_lo:.4g}, {g_hi:.4g}] "
      f"(K* {min(ks):.3g} ... {max(ks):.3g}); the steady profile moves by {drift:.1e} of its stress over the run.\n")
print("| r | gamma_dot | K* | rate index c | Z | m' | regime |")
print("|---|---|---|---|---|---|---|")
counts, outside = {}, 0
for i, p in enumerate(steady):
    g = abs(p["gamma_dot"])
    k = kg2 / g ** 2
    if not (g_lo <= g <= g_hi): outside += 1
    c = interp("rate_index", C, k)
    counts[regime(c)] = counts.get(regime(c), 0) + 1
    if i % max(1, len(steady) // 12) == 0 or i == len(steady) - 1:
        print(f"| {p['r']:.3f} | {g:.3g} | {k:.3g} | {c:.3f} | {interp('Z', C, k):.3f} | {interp('m_prime', C, k):.2f} | {regime(c)} |")
n = len(steady)
print(f"\nQuadrature points by regime: " + ", ".join(f"{k} {v} of {n}" for k, v in sorted(counts.items()))
      + f"; outside the table's rates (extrapolated): {outside} of {n}.")
PY
cat "$OUT/regimes.md"
