#!/usr/bin/env python3
"""K_e, the network_extension_stiffness of structured_zr, from the DEM's steady shear.

    python3 examples/structure/extension_stiffness.py DATA_DIR [PHI_REF]

By the stress-force-fabric relation the pressure of a packing whose contacts deform with the
flow changes at dp/dt = (Z phi k_n / (pi d)) (-a:D'), a the fabric deviator (docs/structure.md,
"Why K_e"). With the fabric of steady shear, -a:D' = m g, so K_e = Z phi k_n m / (pi d). Every
factor is measured in the steady part (second half of the strain) of the start-ups
DATA_DIR/phi*/steady_s*/ (a fitted protocol; no turn enters): Z, phi, m = -A_xy (u_x = g y:
a:D' = A_xy g), k_n and d = 2 x radius from summary.json. Prints one line per state, then the
value at the state nearest PHI_REF (default 0.6, the law's network_break_phi_reference) alone
on the last line.
"""
import csv
import glob
import json
import math
import os
import sys


def state_values(state_dir):
    zs, ms = [], []
    kn = d = phi = None
    for run in sorted(glob.glob(os.path.join(state_dir, "steady_s*"))):
        stress, summary = os.path.join(run, "stress.csv"), os.path.join(run, "summary.json")
        if not (os.path.isfile(stress) and os.path.isfile(summary)):
            continue
        with open(summary) as f:
            s = json.load(f)
        kn = s["contact_law"]["parameters"]["kn"]
        d = 2 * s["particles"]["radius"]
        phi = s["preparation"]["volume_fraction"]
        with open(stress) as f:
            rows = list(csv.DictReader(f))
        end = float(rows[-1]["strain"])
        steady = [r for r in rows if float(r["strain"]) >= 0.5 * end]
        zs.append(sum(float(r["Z"]) for r in steady) / len(steady))
        ms.append(-sum(float(r["Axy"]) for r in steady) / len(steady))
    if not zs:
        return None
    Z, m = sum(zs) / len(zs), sum(ms) / len(ms)
    return phi, Z, m, kn, d, Z * phi * kn * m / (math.pi * d), len(zs)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    phi_ref = float(sys.argv[2]) if len(sys.argv) > 2 else 0.6
    states = [v for v in (state_values(s) for s in sorted(glob.glob(os.path.join(sys.argv[1], "phi*")))) if v]
    if not states:
        sys.exit("%s: no steady_s*/stress.csv with summary.json under %s/phi*" % (sys.argv[0], sys.argv[1]))
    for phi, Z, m, kn, d, ke, n in states:
        print("# phi %.4g: %d runs, Z %.4g, m %.4g, k_n %.6g, d %.4g: K_e %.4g" % (phi, n, Z, m, kn, d, ke),
              file=sys.stderr)
    nearest = min(states, key=lambda v: abs(v[0] - phi_ref))
    print("%.6g" % nearest[5])


if __name__ == "__main__":
    main()
