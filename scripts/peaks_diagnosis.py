#!/usr/bin/env python3
"""What three measured peaks can say about the base model (docs/diagnosis.md, the paper's soil).

`shearbox diagnose` compares curves; the paper gives only three peaks, which it refuses. This script
does the part that peaks allow, with the same criterion (BIC, delta_BIC <= -10 to name an effect),
from a series run of the base model with several packings (its summary.json: peak_per_seed_N) and
the measured peaks CSV (normal_load_N,peak_shear_force_N):

  residual r_l = measured - mean of the K packings, variance v_l = sd_l^2 (1 + 1/K) (the data come
  from a packing the model did not see); chi2 = sum r_l^2 / v_l; three independent points.
  Catalogue effects on the peaks: machine_compliance and seating_offset move displacements only, so
  they leave the peaks unchanged (not identifiable); box_friction adds mu_b N (one parameter, fitted by
  weighted least squares); rolling_resistance needs DEM runs (reported as not evaluated).
  For reading the residuals, not a catalogue effect: a constant offset (a missing cohesion share).

Usage: scripts/peaks_diagnosis.py SUMMARY.json MEASURED.csv
"""
import csv
import json
import math
import sys


def main(summary_path, measured_path):
    summary = json.load(open(summary_path))
    base = {round(l["normal_load_N"], 6): l["peak_per_seed_N"] for l in summary["loads"]}
    rows = [r for r in csv.reader(l for l in open(measured_path) if not l.startswith("#"))]
    header, rows = rows[0], rows[1:]
    if header[:2] != ["normal_load_N", "peak_shear_force_N"]:
        sys.exit(f"{measured_path}: expected the header normal_load_N,peak_shear_force_N, got {header}")
    loads, meas = [float(r[0]) for r in rows], [float(r[1]) for r in rows]
    res, var = [], []
    print(f"base model: {summary_path} ({len(next(iter(base.values())))} packings per load)")
    print("   N [N]  measured [N]  base mean [N]  packing sd [N]  residual [N]  residual / sd")
    for L, m in zip(loads, meas):
        if round(L, 6) not in base:
            sys.exit(f"the base run has no load {L} N")
        p = base[round(L, 6)]
        k = len(p)
        mu = sum(p) / k
        sd = math.sqrt(sum((x - mu) ** 2 for x in p) / (k - 1))
        v = sd * sd * (1 + 1 / k)
        res.append(m - mu)
        var.append(v)
        print(f"{L:8.0f} {m:13.2f} {mu:14.2f} {sd:15.2f} {m - mu:13.2f} {(m - mu) / math.sqrt(v):14.2f}")
    n = len(loads)
    chi2_none = sum(r * r / v for r, v in zip(res, var))

    def fit_linear(basis):  # weighted least squares of res on one basis function: (coef, chi2)
        num = sum(b * r / v for b, r, v in zip(basis, res, var))
        den = sum(b * b / v for b, v in zip(basis, var))
        c = num / den
        return c, sum((r - c * b) ** 2 / v for b, r, v in zip(basis, res, var))

    mu_b, chi2_box = fit_linear(loads)
    offset, chi2_off = fit_linear([1.0] * n)
    pen = math.log(n)
    print(f"\nchi2 of the base model: {chi2_none:.2f} on {n} points")
    print("candidate             parameter        delta_BIC   named?")
    print(f"machine_compliance    -                {pen:9.2f}   no: peaks do not depend on it")
    print(f"seating_offset        -                {pen:9.2f}   no: peaks do not depend on it")
    print(f"box_friction          mu_b = {mu_b:.4f}  {chi2_box - chi2_none + pen:9.2f}   "
          f"{'yes' if chi2_box - chi2_none + pen <= -10 else 'no'}")
    print("rolling_resistance    -                      -     not evaluated (needs full-size DEM runs)")
    print(f"(not in the catalogue) constant offset {offset:.1f} N: delta_BIC {chi2_off - chi2_none + pen:.2f}")
    rmse = lambda r: math.sqrt(sum(x * x for x in r) / len(r))
    print(f"\nRMSE of the base model {rmse(res):.2f} N; with box_friction {rmse([r - mu_b * L for r, L in zip(res, loads)]):.2f} N;"
          f" with the constant offset {rmse([r - offset for r in res]):.2f} N")
    # Leave-one-load-out for box friction: fit on two loads, predict the third.
    loo = []
    for j in range(n):
        keep = [i for i in range(n) if i != j]
        num = sum(loads[i] * res[i] / var[i] for i in keep)
        den = sum(loads[i] ** 2 / var[i] for i in keep)
        loo.append(res[j] - num / den * loads[j])
    print(f"leave-one-load-out RMSE with box_friction {rmse(loo):.2f} N (base {rmse(res):.2f} N)")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
