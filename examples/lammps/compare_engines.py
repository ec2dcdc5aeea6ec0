#!/usr/bin/env python3
"""Seed ensembles of the two engines side by side (examples/lammps/README.md).

usage: compare_engines.py DIR_A1 [DIR_A2 ...] -- DIR_B1 [DIR_B2 ...]

Each DIR is a run folder of a reversal run (summary.json, stress.csv). For each ensemble:
steady means over the seeds of sigma_xy, p (total stress), Z, mu_eff, A_dev, A_angle (from
summary.json's steady window) with the standard error of the seed mean; the reversal
transient of each seed (strain after the switch where sigma_xy crosses zero, the minimum of p
after the switch, and the residual sigma_xy / steady sigma_xy one strain unit after it) with
its seed mean and standard error. Prints the difference of the ensemble means in combined
standard errors (agree if |d| < 2).
"""
import csv, json, math, sys


def mean_se(x):
    n = len(x)
    m = sum(x) / n
    if n < 2:
        return m, float("nan")
    return m, math.sqrt(sum((v - m) ** 2 for v in x) / (n - 1) / n)


def run_numbers(d):
    j = json.load(open(d + "/summary.json"))
    m = j["steady"]["mean"]
    ts = j["protocol"]["switch_time"]
    rows = list(csv.DictReader(open(d + "/stress.csv")))
    t = [float(r["t"]) for r in rows]
    txy = [float(r["sxy"]) + float(r["kxy"]) for r in rows]
    p = [float(r["p"]) for r in rows]
    g = abs(j["shear_rate"])
    steady_xy = m["txy"]
    after = [k for k in range(len(t)) if t[k] > ts]
    k0 = next((k for k in after if txy[k] <= 0), None)
    zero = g * (t[k0] - ts) if k0 is not None else float("nan")
    kmin = min(after, key=lambda k: p[k])
    k1 = min(after, key=lambda k: abs(g * (t[k] - ts) - 1.0))
    return {
        "sigma_xy": steady_xy,
        "p": -(m["txx"] + m["tyy"] + m["tzz"]) / 3,
        "Z": m["Z"],
        "mu_eff": j["dimensionless"]["mu_effective"],
        "A_dev": m.get("A_dev", float("nan")),
        "A_angle": m.get("A_angle", float("nan")),
        "zero_crossing_strain": zero,
        "p_min_after_reversal": p[kmin],
        "residual_at_strain_1": -txy[k1] / steady_xy,
    }


def main(argv):
    if "--" not in argv:
        sys.exit(__doc__)
    k = argv.index("--")
    groups = [argv[:k], argv[k + 1:]]
    nums = [[run_numbers(d) for d in g] for g in groups]
    keys = list(nums[0][0].keys())
    print(f"{'':24s} {'A (n=%d)' % len(nums[0]):>22s} {'B (n=%d)' % len(nums[1]):>22s} {'d/se':>6s}")
    for key in keys:
        a = mean_se([n[key] for n in nums[0]])
        b = mean_se([n[key] for n in nums[1]])
        d = (a[0] - b[0]) / math.hypot(a[1], b[1])
        print(f"{key:24s} {a[0]:12.4g} +- {a[1]:7.2g} {b[0]:12.4g} +- {b[1]:7.2g} {d:+6.2f}")


if __name__ == "__main__":
    main(sys.argv[1:])
