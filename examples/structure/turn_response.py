#!/usr/bin/env python3
"""The DEM's response to a turn of the shear direction, by angle, and what the fitted turns say of it.

    python3 examples/structure/turn_response.py DATA_DIR [MAX_SEEDS]

DATA_DIR is what examples/structure/run_states.sh writes: DATA_DIR/phi*/<branch>_sNN/stress.csv
and summary.json for the branches rotation45, rotation60, rotation90 (in the fit), rotation135
and reversal (held out). For each state each branch is averaged over its seeds (at most
MAX_SEEDS, default all) sample by sample. The measures are those of the structure study's
tables (app/calibrate/structure_study.cc): 5-sample running means that do not mix samples
across the turn, steady values the means over the 5 % of the time before the turn, strains
counted from the turn.

Per branch:
  p_min (strain)      the pressure's minimum over its steady value, and where
  Z_min (strain)      the same for the coordination number
  p 90 %, Z 90 %      strain at which 90 % of the dip is made good again (nan: no dip of 1 %)
  s 90 %              the same for the shear stress along the new shear direction,
                      e_u . sigma . e_y with e_u = cos(theta) e_x + sin(theta) e_z, whose
                      steady value is the steady sigma_xy before the turn

Then what a law fitted on turns up to 90 degrees could know: the losses 1 - p_min and 1 - Z_min
and the rebuild strain p 90 % fitted, through the origin, as proportional to (1 - cos theta)/2
(the share of the old compression the turn undoes; what a law sees through functions odd in
the turn) on 45, 60 and 90 degrees only, extrapolated to 135 and 180 degrees beside what the DEM
did there. This is an analysis of the DEM, not a fit of a law: the held-out series are read
only to be printed beside the extrapolation.
"""
import csv
import glob
import json
import math
import os
import sys

BRANCHES = [("rotation45", 45.0), ("rotation60", 60.0), ("rotation90", 90.0), ("rotation135", 135.0), ("reversal", 180.0)]
FITTED = (45.0, 60.0, 90.0)


def read(path):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def ensemble(state_dir, branch, max_seeds):
    runs = sorted(glob.glob(os.path.join(state_dir, branch + "_s*[0-9]")))
    runs = [r for r in runs if os.path.isfile(os.path.join(r, "summary.json"))][:max_seeds]
    if not runs:
        return None, 0, None
    with open(os.path.join(runs[0], "summary.json")) as f:
        summary = json.load(f)
    switch = (summary["protocol"].get("switch_time"), abs(summary["shear_rate"]))
    series = [read(os.path.join(r, "stress.csv")) for r in runs]
    n = min(len(s) for s in series)
    keys = ("t", "strain", "p", "Z", "sxy", "syz")
    mean = [{k: sum(s[i][k] for s in series) / len(series) for k in keys} for i in range(n)]
    return mean, len(series), switch


def running_mean(x, k0, width=5):
    """Centred running mean that does not mix samples across the turn at k0 (calibration/validation.cc)."""
    h, n, out = width // 2, len(x), []
    for i in range(n):
        lo, hi = (0, k0) if i < k0 else (k0, n)
        w = x[max(lo, i - h):min(hi, i + h + 1)]
        out.append(sum(w) / len(w))
    return out


def minimum_and_rebuild(g, x, k0, ss):
    """The study's definitions (app/calibrate/structure_study.cc, minimum_and_rebuild): on 5-sample
    running means, the minimum after the turn over ss, its strain, and the strain at which 90 % of
    the dip is made good again (nan where the series does not dip by 1 %)."""
    m = running_mean(x, k0)
    imin = min(range(k0, len(m)), key=m.__getitem__)
    ratio = m[imin] / ss
    if ratio > 0.99:
        return ratio, float("nan"), float("nan")
    for i in range(imin, len(m)):
        if m[i] >= m[imin] + 0.9 * (ss - m[imin]):
            return ratio, g[imin], g[i]
    return ratio, g[imin], float("nan")


def measure(mean, switch, theta):
    t_switch, rate = switch
    c, s = math.cos(math.radians(theta)), math.sin(math.radians(theta))
    k0 = next(i for i, r in enumerate(mean) if r["t"] > t_switch + 1e-9)
    g = [rate * (r["t"] - t_switch) for r in mean]  # strain since the turn
    before = [r for r in mean[:k0] if r["t"] >= 0.95 * t_switch]
    out = {}
    for key, x in (("p", [r["p"] for r in mean]), ("Z", [r["Z"] for r in mean]),
                   ("s", [c * r["sxy"] + s * r["syz"] for r in mean])):
        ss = sum(r["sxy" if key == "s" else key] for r in before) / len(before)
        out[key + "_min"], out[key + "_min_at"], out[key + "90"] = minimum_and_rebuild(g, x, k0, ss)
    return out


LEVELS = (0.1, 0.2, 0.4, 0.6, 0.8)


def fmt(v):
    return "-" if math.isnan(v) else "%.3f" % v


def z_at_pressure_levels(p, z, start):
    """Z where p first reaches each of LEVELS from `start` on (running means; nan if never, or
    if p starts at or above the level: a dip that does not reach it)."""
    out = []
    for level in LEVELS:
        if p[start] >= level:
            out.append(float("nan"))
            continue
        i = next((i for i in range(start, len(p)) if p[i] >= level), None)
        out.append(float("nan") if i is None else z[i])
    return out


def startup_path(state_dir, max_seeds):
    """The start-ups from rest (the parents steady_sNN, fitted protocol): Z/Z_ss against p/p_ss,
    both over their steady window (the second half of the strain)."""
    runs = sorted(glob.glob(os.path.join(state_dir, "steady_s*[0-9]")))
    runs = [r for r in runs if os.path.isfile(os.path.join(r, "summary.json"))][:max_seeds]
    if not runs:
        return None, 0
    series = [read(os.path.join(r, "stress.csv")) for r in runs]
    n = min(len(s) for s in series)
    p = [sum(s[i]["p"] for s in series) / len(series) for i in range(n)]
    z = [sum(s[i]["Z"] for s in series) / len(series) for i in range(n)]
    half = n // 2
    p_ss, z_ss = sum(p[half:]) / (n - half), sum(z[half:]) / (n - half)
    return z_at_pressure_levels([x / p_ss for x in running_mean(p, 0)], [x / z_ss for x in running_mean(z, 0)], 1), len(series)


def rebuild_path(mean, switch):
    """After the turn, from the pressure's minimum on: Z/Z_ss where p/p_ss reaches LEVELS."""
    t_switch, _ = switch
    k0 = next(i for i, r in enumerate(mean) if r["t"] > t_switch + 1e-9)
    before = [r for r in mean[:k0] if r["t"] >= 0.95 * t_switch]
    p_ss = sum(r["p"] for r in before) / len(before)
    z_ss = sum(r["Z"] for r in before) / len(before)
    p = [x / p_ss for x in running_mean([r["p"] for r in mean], k0)]
    z = [x / z_ss for x in running_mean([r["Z"] for r in mean], k0)]
    imin = min(range(k0, len(p)), key=p.__getitem__)
    return p[imin], z[imin], z_at_pressure_levels(p, z, imin)


def through_origin(xs, ys):
    return sum(x * y for x, y in zip(xs, ys)) / sum(x * x for x in xs)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    max_seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 10 ** 6
    states = sorted(glob.glob(os.path.join(sys.argv[1], "phi*")))
    if not states:
        sys.exit("%s: no phi*/ under %s" % (sys.argv[0], sys.argv[1]))
    for state in states:
        print("\n### %s\n" % os.path.basename(state))
        print("| turn | seeds | p_min (strain) | Z_min (strain) | p 90 % | Z 90 % | s 90 % |")
        print("|---|---|---|---|---|---|---|")
        got, mean_of, switch_of = {}, {}, {}
        for branch, theta in BRANCHES:
            mean, n, switch = ensemble(state, branch, max_seeds)
            if mean is None or switch[0] is None:
                continue
            m = measure(mean, switch, theta)
            got[theta] = m
            mean_of[theta], switch_of[theta] = mean, switch
            tag = "fitted" if theta in FITTED else "held out"
            print("| %g (%s) | %d | %.3f (%.3f) | %.3f (%.3f) | %.2f | %.2f | %.2f |" % (
                theta, tag, n, m["p_min"], m["p_min_at"], m["Z_min"], m["Z_min_at"], m["p90"], m["Z90"], m["s90"]))
        if not got:
            print("%s: no branch with summary.json, skipped" % state, file=sys.stderr)
            continue
        paths = [(theta, rebuild_path(mean_of[theta], switch_of[theta])) for theta in sorted(got)]
        start, n_start = startup_path(state, max_seeds)
        print("\nZ/Z_ss where p/p_ss first reaches %s: on the start-up from rest and after each turn's "
              "pressure minimum (p/p_ss, Z/Z_ss at the minimum first):\n" % ", ".join("%g" % v for v in LEVELS))
        print("| series | minimum p, Z | " + " | ".join("p %g" % v for v in LEVELS) + " |")
        print("|---|---|" + "---|" * len(LEVELS))
        if start is not None:
            print("| start-up (a fitted protocol, %d seeds) | - | %s |" % (n_start, " | ".join(fmt(v) for v in start)))
        for theta, (pm, zm, zs) in paths:
            print("| %g (%s) | %.3f, %.3f | %s |" % (theta, "fitted" if theta in FITTED else "held out", pm, zm,
                                                    " | ".join(fmt(v) for v in zs)))
        fit = [t for t in FITTED if t in got]
        if len(fit) < 2:
            continue
        x = {t: (1 - math.cos(math.radians(t))) / 2 for _, t in BRANCHES}
        print("\nProportional to (1 - cos theta)/2, from the fitted turns %s only, against the DEM:\n"
              % ", ".join("%g" % t for t in fit))
        print("| turn | 1 - p_min: from 45-90 / DEM | 1 - Z_min: from 45-90 / DEM | p 90 %: from 45-90 / DEM |")
        print("|---|---|---|---|")
        kp = through_origin([x[t] for t in fit], [1 - got[t]["p_min"] for t in fit])
        kz = through_origin([x[t] for t in fit], [1 - got[t]["Z_min"] for t in fit])
        rebuilt = [t for t in fit if not math.isnan(got[t]["p90"])]
        kr = through_origin([x[t] for t in rebuilt], [got[t]["p90"] for t in rebuilt]) if rebuilt else float("nan")
        for t in (135.0, 180.0):
            if t in got:
                m = got[t]
                print("| %g | %.3f / %.3f | %.3f / %.3f | %.2f / %.2f |" % (
                    t, min(1.0, kp * x[t]), 1 - m["p_min"], min(1.0, kz * x[t]), 1 - m["Z_min"], kr * x[t], m["p90"]))


if __name__ == "__main__":
    main()
