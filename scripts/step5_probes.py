#!/usr/bin/env python3
"""Step 5's probes of a `shearbox calibrate --out DIR` run, read back from its probe journal.

Usage: scripts/step5_probes.py DIR/probes MEASURED.csv [--window 5]

For every bond radius probed: the packing-mean peak at each load (the peak as the series defines it:
maximum of the centred moving average of `window` records) and the sum of squared relative errors
against the measured peaks that step 5 minimises. Shows how noisy that sum is between nearby radii.
Probes of another bond shear strength or ball-ball friction (a leave-one-load-out rerun refits step 2
on the other loads' cohesion; step 6 moves the friction) are listed apart, under their own heading.
"""
import collections
import csv
import glob
import os
import re
import sys


def peak(forces, window):
    half = window // 2
    best = float("-inf")
    for k in range(len(forces)):
        seg = forces[max(0, k - half): min(len(forces), k + half + 1)]
        best = max(best, sum(seg) / len(seg))
    return best


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    probes, measured_csv = argv[1], argv[2]
    window = int(argv[argv.index("--window") + 1]) if "--window" in argv else 5
    with open(measured_csv) as f:
        measured = {float(r["normal_load_N"]): float(r["peak_shear_force_N"]) for r in csv.DictReader(f)}
    runs = collections.defaultdict(dict)  # (tau_c, mu, radius) -> (seed, load) -> peak
    for path in glob.glob(os.path.join(probes, "*.csv")):
        key, _, rows = open(path).read().partition("\n#end-of-key\n")
        radius = float(re.search(r"\[bonds\][^\[]*?\nradius = ([0-9.eE+-]+)", key).group(1))
        seed = int(re.search(r"\nseed = (\d+)", key).group(1))
        tau_c = float(re.search(r"\[bonds\][^\[]*?\nshear_strength = ([0-9.eE+-]+)", key).group(1))
        mu = float(re.search(r"\nfriction_particle = ([0-9.eE+-]+)", key).group(1))
        load = float(re.search(r"# load ([0-9.eE+-]+)", key).group(1))
        forces = [float(line.split(",")[1]) for line in rows.strip().splitlines()]
        runs[(tau_c, mu, radius)][(seed, load)] = peak(forces, window)
    loads = sorted(measured)
    heading = None
    for tau_c, mu, radius in sorted(runs):
        if (tau_c, mu) != heading:
            heading = (tau_c, mu)
            print(f"bond shear strength {tau_c:.6g} Pa, ball-ball friction {mu:g}")
            print("R_B [mm]  " + "  ".join(f"{l:>7g} N" for l in loads) + "   sum of squared relative errors")
        row, sse, cells = runs[(tau_c, mu, radius)], 0.0, []
        for load in loads:
            per = [v for (s, l), v in row.items() if l == load]
            if not per:
                cells.append(f"{'-':>9}")
                sse = float("nan")
                continue
            mean = sum(per) / len(per)
            cells.append(f"{mean:9.2f}")
            sse += (mean / measured[load] - 1.0) ** 2
        print(f"{radius * 1e3:8.4f}  " + "  ".join(cells) + f"   {sse:.5f}")


if __name__ == "__main__":
    main(sys.argv)
