#!/usr/bin/env python3
"""Which part of the fast protocol shifts the peaks (docs/benchmarks.md, the fast protocol).

On the same settled packings, every load sheared three ways: the configuration's own protocol, the fast
profile's step alone (protocol.test_dt at the step protocol.profile = "fast" chooses) and its shear speed
alone (the speed and record interval it chooses at that load, on the configuration's step). Prints per
load and variant the mean paired relative difference of the peaks, its standard error over the packings
and the differences themselves.

With --step-factors F1,F2,... it runs instead, at one load (--load), the step alone at those multiples
of the configuration's step: how the shift depends on the step.

  PYTHONPATH=build/python /usr/bin/python3 scripts/protocol_bias.py [--config F] [--packings N] [--threads T]
      [--first-packing K] [--step-factors F1,F2,... --load N]
"""
import argparse

import numpy as np

import shearbox


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default="data/synthetic/reduced.toml")
    ap.add_argument("--packings", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--first-packing", type=int, default=0, help="packings from the configuration's seed + K")
    ap.add_argument("--step-factors", help="comma-separated multiples of the step, run at --load")
    ap.add_argument("--load", type=float, help="the load [N] of --step-factors")
    a = ap.parse_args()
    base = shearbox.load_config(a.config)
    fast = shearbox.load_config(a.config, set={"protocol.profile": "fast"})
    seeds = [base.seed + a.first_packing + k for k in range(a.packings)]
    runner = shearbox.Runner(threads=a.threads)

    def peaks(sets, load):
        tests = runner.shear(shearbox.load_config(a.config, set=sets), [load], seeds=seeds)
        return np.array([t["peak_N"] for t in tests])

    def row(name, d, dt, v, load):
        se = d.std(ddof=1) / np.sqrt(len(d))
        print(f"| {load:g} | {name} | {dt:.3g} | {v * 1e3:.3g} | {d.mean():+.3f} % | {se:.3f} % | "
              + " ".join(f"{x:+.2f}" for x in d) + " |", flush=True)

    print(f"{a.config}, packings {seeds[0]}-{seeds[-1]}\n")
    if a.step_factors:
        if a.load is None:
            ap.error("--step-factors needs --load")
        own = base.test_protocol(a.load)
        print("| load [N] | step factor | step [s] | speed [mm/s] | mean Δ peak | se | Δ peak per packing [%] |")
        print("|---|---|---|---|---|---|---|")
        ref = peaks({}, a.load)
        for f in (float(x) for x in a.step_factors.split(",")):
            d = 100 * (peaks({"protocol.test_dt": f * own["test_dt_s"]}, a.load) / ref - 1)
            row(f"{f:g}", d, f * own["test_dt_s"], own["shear_speed_m_s"], a.load)
        return
    print("| load [N] | variant | step [s] | speed [mm/s] | mean Δ peak | se | Δ peak per packing [%] |")
    print("|---|---|---|---|---|---|---|")
    pooled = []
    for load in base.normal_loads:
        own, f = base.test_protocol(load), fast.test_protocol(load)
        ref = peaks({}, load)
        variants = (("step only", {"protocol.test_dt": f["test_dt_s"]}, f["test_dt_s"], own["shear_speed_m_s"]),
                    ("speed only", {"protocol.shear_speed": f["shear_speed_m_s"],
                                    "protocol.record_interval": f["record_interval_s"]},
                     own["test_dt_s"], f["shear_speed_m_s"]),
                    ("fast", {"protocol.profile": "fast"}, f["test_dt_s"], f["shear_speed_m_s"]))
        for name, sets, dt, v in variants:
            d = 100 * (peaks(sets, load) / ref - 1)
            row(name, d, dt, v, load)
            if name == "fast":
                pooled.extend(d)
    d = np.array(pooled)  # as the gate pools them: every packing at every load
    se = d.std(ddof=1) / np.sqrt(len(d))
    print(f"\nfast, all {len(d)} pairs: mean Δ peak {d.mean():+.3f} % (se {se:.3f} %, t = {d.mean() / se:+.2f})")


if __name__ == "__main__":
    main()
