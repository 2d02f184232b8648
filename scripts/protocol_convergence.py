#!/usr/bin/env python3
"""Convergence of the shear test in its time step and shear speed (docs/benchmarks.md, protocol).

Runs one packing of a configuration at one load with the test's time step (protocol.test_dt) and the
shear speed varied one at a time and together (the record interval scaled with the speed, so that
every run records at the same displacements), on the same settled sample, and prints a Markdown row
per protocol: peak, initial gradient (least-squares slope of the shear force over the first 0.5 mm),
dilation at the end, and their change against the first (reference) protocol; the steps per test
against the reference's (the cost, exactly) and the wall time (run one after another: on a shared
machine it is not a side-by-side comparison).

  PYTHONPATH=build/python /usr/bin/python3 scripts/protocol_convergence.py [--config F] [--load N]
      [--seed S] [--protocols "DT:SPEEDUP,..."]
"""
import argparse
import time

import numpy as np

import shearbox


def gradient(x, f, upto=0.5e-3):
    m = x <= upto
    return np.polyfit(x[m], f[m], 1)[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default="")
    ap.add_argument("--load", type=float, default=400.0)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--protocols", default="1e-5:1,2e-5:1,3e-5:1,1e-5:4,3e-5:4",
                    help="test_dt:speed factor pairs; the first is the reference")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    base = shearbox.load_config(a.config)
    seed = base.seed if a.seed is None else a.seed
    toml = base.toml()
    speed = float(toml.split("shear_speed = ")[1].split()[0])
    record = float(toml.split("record_interval = ")[1].split()[0])
    runner = shearbox.Runner(threads=a.threads)
    configs = []
    for item in a.protocols.split(","):
        dt, factor = item.split(":")
        configs.append((float(dt), float(factor), shearbox.load_config(a.config, set={
            "protocol.test_dt": float(dt), "protocol.shear_speed": speed * float(factor),
            "protocol.record_interval": record / float(factor)})))
    t0 = time.time()
    runner.shear(configs[0][2], [a.load], seeds=[seed])  # settles the sample once (not timed below)
    print(f"settled packing {seed} in {time.time() - t0:.0f} s")
    rows = []
    for dt, factor, cfg in configs:
        t0 = time.time()
        t = runner.shear(cfg, [a.load], seeds=[seed])[0]
        wall = time.time() - t0
        x, f, dz = t["shear_displacement_m"], t["shear_force_N"], t["dilation_m"]
        rows.append((dt, factor, t["peak_N"], gradient(x, f), dz[-1], wall))
    ref = rows[0]
    print(f"\nload {a.load:g} N, packing {seed}\n")
    print("| test_dt [s] | shear speed [mm/s] | peak [N] | Δ peak | gradient [N/mm] | Δ gradient | dilation [mm] | Δ dilation | shear steps (of the reference's) | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for dt, factor, peak, grad, dil, wall in rows:
        print(f"| {dt:g} | {speed * factor * 1e3:.3g} | {peak:.1f} | {100 * (peak / ref[2] - 1):+.1f} % | {grad * 1e-3:.1f} | "
              f"{100 * (grad / ref[3] - 1):+.1f} % | {dil * 1e3:.3f} | {100 * (dil / ref[4] - 1):+.1f} % | "
              f"1/{dt * factor / (ref[0] * ref[1]):.1f} | {wall:.0f} |")


if __name__ == "__main__":
    main()
