#!/usr/bin/env python3
"""Grain scale: how the calibrated parameters and the peaks move with the sphere size (docs/calibration.md,
grain scale).

One synthetic truth is made with `shearbox synth` on the finest spheres (the "real" grains), then
calibrated back with spheres of each size given (coarse graining: radius_min and radius_max scaled by
the same factor, the box, bed height and loads unchanged), as a user whose sand is finer than what the
machine affords would do. For each size it also shears the truth's own parameters, unchanged, on the
calibration's packings: what the peaks do when the fine-scale parameters are simply kept.

    /usr/bin/python3 scripts/grain_scale_study.py OUTDIR [--shearbox ./build/shearbox]
        [--config data/synthetic/reduced.toml] [--scales 0.8,1.0,1.25] [--truth-scale 0.8]
        [--bond-radius 7e-4] [--shear-modulus 4.5e6] [--seed 4242] [--packings 3]

Every calibration runs `shearbox calibrate --bond-strength configured --no-fit-friction
--no-leave-one-out` (the settings of the synthetic-truth test); the table goes to stdout and to
OUTDIR/grain_scale.md. Standard library only.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time
import tomllib


def peaks(path):
    """Peak shear force per normal load of a CSV of curves written by `shearbox synth`."""
    with open(path, newline="") as f:
        rows = [r for r in f if not r.startswith("#")]
    out = {}
    for r in csv.DictReader(rows):
        n = float(r["normal_load_N"])
        out[n] = max(out.get(n, float("-inf")), float(r["shear_force_N"]))
    return [out[n] for n in sorted(out)]


def run(cmd, log):
    t0 = time.monotonic()
    with open(log, "w") as f:
        subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, check=True)
    return time.monotonic() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--shearbox", default="./build/shearbox")
    ap.add_argument("--config", default="data/synthetic/reduced.toml")
    ap.add_argument("--scales", default="0.8,1.0,1.25")
    ap.add_argument("--truth-scale", type=float, default=0.8)
    ap.add_argument("--bond-radius", type=float, default=7e-4, help="the truth's R_B [m]")
    ap.add_argument("--shear-modulus", type=float, default=4.5e6, help="the truth's G [Pa]")
    ap.add_argument("--seed", type=int, default=4242, help="the truth's packing (never a calibration's)")
    ap.add_argument("--packings", type=int, default=3)
    a = ap.parse_args()
    scales = [float(s) for s in a.scales.split(",")]
    if not all(s > 0 for s in scales + [a.truth_scale]):
        sys.exit(f"--scales {a.scales} / --truth-scale {a.truth_scale}: every factor must be > 0")
    with open(a.config, "rb") as f:
        cfg = tomllib.load(f)
    rmin, rmax = cfg["particles"]["radius_min"], cfg["particles"]["radius_max"]
    base_seed = cfg["particles"].get("seed", 7)
    loads = ",".join(f"{x:g}" for x in cfg["series"]["normal_loads"])
    os.makedirs(a.out, exist_ok=True)

    def size(s):
        return ["--set", f"particles.radius_min={rmin * s:.6g}", "--set", f"particles.radius_max={rmax * s:.6g}"]

    truth = ["--set", f"bonds.radius={a.bond_radius:g}", "--set", f"material.shear_modulus={a.shear_modulus:g}"]
    truth_csv = os.path.join(a.out, "truth.csv")
    if not os.path.exists(truth_csv):
        run([a.shearbox, "synth", "--config", a.config, "--loads", loads, "--seed", str(a.seed), "--out", truth_csv]
            + size(a.truth_scale) + truth, truth_csv + ".log")
    measured = peaks(truth_csv)

    rows = []
    for s in scales:
        tag = f"scale_{s:g}"
        cal = os.path.join(a.out, tag, "calibration")
        if not os.path.exists(os.path.join(cal, "summary.json")):
            os.makedirs(os.path.dirname(cal), exist_ok=True)
            t = run([a.shearbox, "calibrate", "--measured", truth_csv, "--config", a.config, "--packings",
                     str(a.packings), "--bond-strength", "configured", "--no-fit-friction", "--no-leave-one-out",
                     "--out", cal] + size(s), cal + ".log")
            with open(os.path.join(a.out, tag, "calibrate_wall_s"), "w") as f:
                f.write(f"{t:.1f}\n")
        with open(os.path.join(cal, "summary.json")) as f:
            d = json.load(f)
        with open(os.path.join(a.out, tag, "calibrate_wall_s")) as f:
            wall = float(f.read())
        c = d["calibration"]
        calibrated = [x["peak_shear_force_N"] for x in d["loads"]]
        # The truth's parameters kept unchanged on this size's calibration packings (seeds base+100 ...).
        kept = []
        for k in range(a.packings):
            p = os.path.join(a.out, tag, f"truth_parameters_seed{base_seed + 100 + k}.csv")
            if not os.path.exists(p):
                run([a.shearbox, "synth", "--config", a.config, "--loads", loads, "--seed", str(base_seed + 100 + k),
                     "--out", p] + size(s) + truth, p + ".log")
            kept.append(peaks(p))
        kept_mean = [sum(col) / len(col) for col in zip(*kept)]
        rows.append(dict(scale=s, rmin=rmin * s, rmax=rmax * s, G=c["shear_modulus_Pa"]["value"],
                         G_ci=c["shear_modulus_Pa"]["ci95"], R_B=c["bond_radius_m"]["value"], R_B_ci=c["bond_radius_m"]["ci95"],
                         S=c["bond_stiffness_Pa_m"], du=c["stretch_allowance_m"], tests=c["shear_tests_run"],
                         wall=wall, calibrated=calibrated, kept=kept_mean))

    def pct(x, ref):
        return " / ".join(f"{100 * (u / v - 1):+.1f}" for u, v in zip(x, ref))

    lines = [f"truth: {a.config} with spheres x{a.truth_scale:g} ({rmin * a.truth_scale * 1e3:.3g}-"
             f"{rmax * a.truth_scale * 1e3:.3g} mm), R_B {a.bond_radius:g} m, G {a.shear_modulus:g} Pa, packing "
             f"{a.seed}, R_B / radius_min {a.bond_radius / (rmin * a.truth_scale):.3f}; peaks "
             + " / ".join(f"{p:.1f}" for p in measured) + f" N at {loads} N",
             "",
             "| spheres | radii [mm] | G [MPa] (95 % interval) | R_B [mm] (95 % interval) | R_B / radius_min | step 4: du [mm], S [Pa/m] "
             "| calibrated peaks vs truth [%] | truth's parameters kept, peaks vs truth [%] | tests, wall [s] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| x{r['scale']:g} | {r['rmin'] * 1e3:.3g}-{r['rmax'] * 1e3:.3g} | {r['G'] / 1e6:.3g} "
                     f"({r['G_ci'][0] / 1e6:.2g}-{r['G_ci'][1] / 1e6:.2g}) | {r['R_B'] * 1e3:.3g} "
                     f"({r['R_B_ci'][0] * 1e3:.2g}-{r['R_B_ci'][1] * 1e3:.2g}) | "
                     f"{r['R_B'] / r['rmin']:.3f} | {r['du'] * 1e3:.3g}, {r['S']:.3g} | {pct(r['calibrated'], measured)} | "
                     f"{pct(r['kept'], measured)} | {r['tests']}, {r['wall']:.0f} |")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    tmp = os.path.join(a.out, "grain_scale.md.tmp")
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, os.path.join(a.out, "grain_scale.md"))


if __name__ == "__main__":
    main()
