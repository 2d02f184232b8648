#!/usr/bin/env python3
"""Packing scatter against specimen size, beside the size of the diagnosis' effects (docs/diagnosis.md,
the twin specimen).

The reduced specimen (data/synthetic/reduced.toml, a box 32 mm across) is widened to each box radius given,
its spheres, bed height and normal stress unchanged (the loads scale with the box's area), and sheared
on several packings. For each size it prints, per load and over all loads:
  - the packing scatter: the standard deviation of the peaks over the packings, and the rms over the
    curve of the standard deviation of the force at the same recorded displacement, both over the
    mean peak;
  - each effect at the low end of the twin experiments' ranges (machine_compliance 1e5 N/m,
    seating_offset 0.3 mm, box_friction 0.1 through the load train; rolling_resistance 0.1 in the DEM):
    the change of the packing-mean peak and the rms change of the packing-mean curve, over the mean
    peak.
The specimen is large enough when the scatter is at most half the smallest effect.

  PYTHONPATH=build/python /usr/bin/python3 scripts/scatter_vs_size.py [--radii 16,22.6,32]
      [--packings 6] [--threads 2] [--set key=value ...]
"""
import argparse
import math
import tomllib

import numpy as np

import shearbox

EFFECTS_LOAD_TRAIN = {"machine_compliance": 1e5, "seating_offset": 3e-4, "box_friction": 0.1}
ROLLING = 0.1


def value_of(text):
    try:
        return float(text)
    except ValueError:
        return text


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default="data/synthetic/reduced.toml")
    ap.add_argument("--radii", default="16,22.6,32", help="box radii [mm]")
    ap.add_argument("--packings", type=int, default=6)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], help="section.key=value, for every size")
    a = ap.parse_args()
    sets = {}
    for s in a.set:
        key, _, val = s.partition("=")
        sets[key] = value_of(val)
    base = shearbox.load_config(a.config, set=sets)
    r0 = tomllib.loads(base.toml())["geometry"]["box_radius"]
    seeds = [base.seed + k for k in range(a.packings)]
    print(f"{a.config} {sets}, packings {seeds[0]}-{seeds[-1]}; loads scaled with the box's area\n")
    print("| box radius [mm] | spheres | loads [N] | peak sd / peak | curve sd / peak | "
          + " | ".join(f"{e} Δcurve (Δpeak)" for e in list(EFFECTS_LOAD_TRAIN) + ["rolling_resistance"])
          + " | smallest effect / scatter |")
    print("|---|---|---|---|---|" + "---|" * (len(EFFECTS_LOAD_TRAIN) + 1) + "---|")
    for radius_mm in (float(x) for x in a.radii.split(",")):
        scale = (radius_mm * 1e-3 / r0) ** 2
        loads = [round(L * scale, 1) for L in base.normal_loads]
        size = dict(sets, **{"geometry.box_radius": radius_mm * 1e-3, "series.normal_loads": loads})
        cfg = shearbox.load_config(a.config, set=size)
        runner = shearbox.Runner(threads=a.threads)  # a runner settles for one rig
        tests = runner.shear(cfg, loads, seeds=seeds)
        roll_cfg = shearbox.load_config(a.config, set=dict(size, **{"extensions.rolling_resistance": ROLLING}))
        roll = runner.shear(roll_cfg, loads, seeds=seeds)
        spheres = np.mean([runner.sample(cfg, s)["particles"] for s in seeds])
        peak_sd, curve_sd, effect_curve, effect_peak = [], [], {}, {}
        for load in loads:
            own = [t for t in tests if t["load_N"] == load]
            # a common displacement grid: where every packing's record reaches
            x = np.linspace(0.0, min(t["shear_displacement_m"][-1] for t in own), 101)[1:]
            F = np.array([np.interp(x, t["shear_displacement_m"], t["shear_force_N"]) for t in own])
            peaks = np.array([t["peak_N"] for t in own])
            mean_peak = peaks.mean()
            peak_sd.append(peaks.std(ddof=1) / mean_peak)
            curve_sd.append(math.sqrt(np.mean(F.std(axis=0, ddof=1) ** 2)) / mean_peak)
            variants = {}
            for name, v in EFFECTS_LOAD_TRAIN.items():
                ext = shearbox.load_config(a.config, set=dict(size, **{"extensions." + name: v}))
                rec = [shearbox.record_through_load_train(ext, load, t["shear_displacement_m"], t["shear_force_N"])
                       for t in own]
                variants[name] = rec
            variants["rolling_resistance"] = [t for t in roll if t["load_N"] == load]
            for name, rec in variants.items():
                # compared where the base and the variant both reach
                xr = x[x <= min(r["shear_displacement_m"][-1] for r in rec)]
                G = np.array([np.interp(xr, r["shear_displacement_m"], r["shear_force_N"]) for r in rec])
                d = G.mean(axis=0) - F[:, : len(xr)].mean(axis=0)
                effect_curve.setdefault(name, []).append(math.sqrt(np.mean(d ** 2)) / mean_peak)
                effect_peak.setdefault(name, []).append(
                    (np.mean([r["shear_force_N"].max() for r in rec]) - mean_peak) / mean_peak)
        rms = lambda v: math.sqrt(np.mean(np.square(v)))
        scatter = rms(curve_sd)
        smallest = min(rms(v) for v in effect_curve.values())
        print(f"| {radius_mm:g} | {spheres:.0f} | {', '.join(f'{L:g}' for L in loads)} | {100 * rms(peak_sd):.1f} % | "
              f"{100 * scatter:.1f} % | "
              + " | ".join(f"{100 * rms(effect_curve[e]):.1f} % ({100 * np.mean(effect_peak[e]):+.1f} %)"
                           for e in effect_curve)
              + f" | {smallest / scatter:.2f} |", flush=True)


if __name__ == "__main__":
    main()
