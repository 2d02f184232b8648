#!/usr/bin/env python3
"""Prints the diagnostic tables of docs/validation.md from a `shearbox series` run folder:
per load the bed, bonds, peak and the shear force split by source at the peak; and a histogram of the
heights at which bonds broke during shear (all loads and seeds).
Usage: python3 scripts/evidence.py RUNDIR"""
import csv
import glob
import json
import os
import sys
import tomllib

run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
cfg = tomllib.load(open(os.path.join(run, "config.toml"), "rb"))
# bed_height_loaded_m is the disk's plate; a disk faced with spheres touches the bed 2.001 sphere radii
# lower (the face spheres and their gaps of 1e-3 radius, docs/theory.md, the rig).
face = 2.001 * cfg["geometry"]["disk_sphere_radius"] if cfg["geometry"].get("disk_face") == "spheres" else 0.0
bed_loaded = {l["normal_load_N"]: l["bed_height_loaded_m"] - face for l in s["loads"]}
print("| N [N] | peak [N] (sd) | peaked before 8 mm | bed under load [mm] | bonds at shear start | crossing shear plane | broken in shear | ring | rim | disk | bonds across plane |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for l in s["loads"]:
    a = l["at_peak"]
    tot = a["force_ring_N"] + a["force_rim_N"] + a["force_disk_N"]
    print(f"| {l['normal_load_N']:.0f} | {l['peak_shear_force_N']:.1f} ({l['peak_shear_force_sd_N']:.1f}) | "
          f"{'yes' if l['peaked_before_end'] else 'no'} | {1e3 * bed_loaded[l['normal_load_N']]:.2f} | {l['bonds_at_shear_start']} | "
          f"{l['bonds_crossing_shear_plane']} | {l['bonds_broken_in_shear']} | {100 * a['force_ring_N'] / tot:.0f} % | "
          f"{100 * a['force_rim_N'] / tot:.0f} % | {100 * a['force_disk_N'] / tot:.0f} % | {a['bond_shear_N']:.2f} N |")
mc = s.get("mohr_coulomb")
if mc:
    print(f"\nMohr-Coulomb: c = {mc['cohesion_Pa']:.4g} Pa (sd over seeds {mc['cohesion_sd_over_seeds_Pa']:.3g}), "
          f"phi = {mc['friction_angle_deg']:.2f} deg (sd {mc['friction_angle_sd_over_seeds_deg']:.2f}), "
          f"R^2 = {mc['r_squared']:.4f}, area {mc['area_m2']:.4e} m^2, intercept {mc['intercept_N']:.2f} N")
for smp in s["samples"]:
    print(f"sample seed {smp['seed']}: {smp['particles']} spheres, bed {1e3 * smp['bed_height_m']:.2f} mm, "
          f"porosity {smp['porosity']:.3f}, gravity {smp['gravity_settling_s']:.2f} s + damped {smp['damped_settling_s']:.2f} s, "
          f"settled {smp['settled']}, {smp['bonds_formed']} bonds")
# Inertial number I = gamma_dot d / sqrt(P / rho) (GDR MiDi 2004), gamma_dot = v / (bed height under load),
# d = mean diameter of a radius-uniform distribution, P = N / A: I < 1e-3 is the quasi-static regime.
v = cfg["protocol"]["shear_speed"]
d = cfg["particles"]["radius_min"] + cfg["particles"]["radius_max"]
rho = cfg["material"]["density"]
area = 3.14159265358979 * cfg["geometry"]["box_radius"] ** 2
print(f"\nshear speed {v * 1e3:.2f} mm/s; inertial number per load: " + ", ".join(
    f"{l['normal_load_N']:.0f} N: {v / bed_loaded[l['normal_load_N']] * d / (l['normal_load_N'] / area / rho) ** 0.5:.2e}"
    for l in s["loads"]))
heights = []
for f in glob.glob(os.path.join(run, "*", "breaks.csv")) + glob.glob(os.path.join(run, "*", "seed_*", "breaks.csv")):
    for r in csv.DictReader(open(f)):
        heights.append(float(r["z_m"]))
if heights:
    print(f"\nBond breaks during shear by height of the bond's contact point ({len(heights)} breaks; shear plane at 12.7 mm):")
    print("| z [mm] | breaks |\n|---|---|")
    lo, hi, w = 0.0, 34.0, 2.0
    z = lo
    while z < hi:
        n = sum(1 for h in heights if z <= 1e3 * h < z + w)
        print(f"| {z:.0f}-{z + w:.0f} | {n} {'#' * (n // 5)} |")
        z += w
