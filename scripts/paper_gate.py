#!/usr/bin/env python3
"""The gated comparison of a series run with the paper's Tables 2 and 3 (docs/validation.md).

  python3 scripts/paper_gate.py RUNDIR [--expect-config FILE]

Gated (exit 1 when any fails): at least three packings of the loads 200, 400, 600 N; every mean peak
within +-20 % of the paper's simulated peak (Table 2); the friction angle within +-3 deg of 17.06 deg
and the cohesion within +-25 % of 3.82e4 Pa on the Ø60 mm area that the paper's Table 3 implies
(Table 3). Reported, not gated: the same against the laboratory (Table 2 and 3 measured), and the
cohesion on the stated Ø64 mm area. With --expect-config, the run's config.toml must hold exactly
the key = value lines of FILE (comments aside), so that a kept run cannot silently stand for a
configuration that has since changed; the [output] section is left out (its keys choose which files
a run writes, such as VTK frames and figure axes, and change none of its numbers).
"""
import argparse
import csv
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER = os.path.join(HERE, "..", "data", "kotrocz2016")
PEAK_TOLERANCE = 0.20       # relative, on each peak of Table 2
ANGLE_TOLERANCE_DEG = 3.0   # absolute, on phi of Table 3
COHESION_TOLERANCE = 0.25   # relative, on c of Table 3 (Ø60 mm area)
AREA_60 = math.pi * 0.030 ** 2
AREA_64 = math.pi * 0.032 ** 2
# Keys added after a kept run was made, with the value that keeps the earlier behaviour: a run without
# the key ran as with this value (protocol.test_dt = 0: the test on protocol.dt, as before the key).
ADDED_SINCE = [("[protocol]", "test_dt", "0.0"), ("[protocol]", "profile", "\"paper\""), ("[series]", "normal_stresses", "[]")]


def settings(path):
    """The key = value lines of a TOML file by section, comments stripped."""
    out, section = set(), ""
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip() if not line.lstrip().startswith("#") else ""
            if not line:
                continue
            if line.startswith("["):
                section = line
            else:
                key, _, value = line.partition("=")
                out.add((section, key.strip(), value.strip()))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--expect-config", help="a TOML file whose settings the run's config.toml must equal")
    ap.add_argument("--row", metavar="NAME", help="also print the run as a row of the decision table (Markdown)")
    a = ap.parse_args()

    summary = json.load(open(os.path.join(a.run, "summary.json")))
    table2 = {float(r["normal_load_N"]): r for r in csv.DictReader(open(os.path.join(PAPER, "table2.csv")))}
    table3 = {r["quantity"]: r for r in csv.DictReader(open(os.path.join(PAPER, "table3.csv")))}
    failures = []

    if a.expect_config:
        # The number of packings is checked from the samples below, so series.seeds may differ; the
        # [output] keys change no number of a run.
        ignored = lambda t: (t[0] == "[series]" and t[1] == "seeds") or t[0] == "[output]"
        got = {t for t in settings(os.path.join(a.run, "config.toml")) if not ignored(t)}
        # Keys added since a run was made, at the value that is the behaviour before them.
        for s, k, v in ADDED_SINCE:
            if not any(ss == s and kk == k for ss, kk, _ in got):
                got.add((s, k, v))
        want = {t for t in settings(a.expect_config) if not ignored(t)}
        for s, k, v in sorted(want - got):
            failures.append(f"config: {s} {k} = {v} expected, the run has "
                            + (", ".join(f"{vv}" for ss, kk, vv in got if ss == s and kk == k) or "no such key"))
        for s, k, v in sorted(got - want):
            if not any(ss == s and kk == k for ss, kk, _ in want):
                failures.append(f"config: the run sets {s} {k} = {v}, which the expected configuration does not have")

    seeds = len(summary.get("samples", []))
    if seeds < 3:
        failures.append(f"packings: {seeds}, at least 3 are required")
    loads = {float(l["normal_load_N"]): l for l in summary["loads"]}
    if sorted(loads) != sorted(table2):
        failures.append(f"loads: {sorted(loads)}, the paper's are {sorted(table2)}")

    print(f"{'N [N]':>6} {'paper sim':>10} {'measured':>9} {'ours (mean +- sd)':>20} {'vs sim':>8} {'vs meas':>8}  gate")
    for n in sorted(table2):
        if n not in loads:
            continue
        ours, sd = loads[n]["peak_shear_force_N"], loads[n]["peak_shear_force_sd_N"]
        sim, meas = float(table2[n]["simulated_peak_N"]), float(table2[n]["measured_peak_N"])
        ok = abs(ours / sim - 1) <= PEAK_TOLERANCE
        if not ok:
            failures.append(f"peak at {n:g} N: {ours:.2f} N is {100 * (ours / sim - 1):+.1f} % of the paper's {sim} N "
                            f"(allowed +-{100 * PEAK_TOLERANCE:g} %)")
        print(f"{n:6g} {sim:10.2f} {meas:9.2f} {ours:12.2f} +- {sd:5.2f} {100 * (ours / sim - 1):+7.1f}% "
              f"{100 * (ours / meas - 1):+7.1f}%  {'pass' if ok else 'FAIL'}")

    mc = summary["mohr_coulomb"]
    phi, intercept = mc["friction_angle_deg"], mc["intercept_N"]
    c60, c64 = intercept / AREA_60, intercept / AREA_64
    phi_sim, phi_soil = float(table3["friction_angle"]["model"]), float(table3["friction_angle"]["soil"])
    c_sim, c_soil = float(table3["cohesion"]["model"]), float(table3["cohesion"]["soil"])
    phi_ok = abs(phi - phi_sim) <= ANGLE_TOLERANCE_DEG
    c_ok = abs(c60 / c_sim - 1) <= COHESION_TOLERANCE
    if not phi_ok:
        failures.append(f"friction angle {phi:.2f} deg is {phi - phi_sim:+.2f} deg from the paper's {phi_sim} "
                        f"(allowed +-{ANGLE_TOLERANCE_DEG:g})")
    if not c_ok:
        failures.append(f"cohesion {c60:.4g} Pa (Ø60 area) is {100 * (c60 / c_sim - 1):+.1f} % of the paper's "
                        f"{c_sim:g} Pa (allowed +-{100 * COHESION_TOLERANCE:g} %)")
    print(f"phi: {phi:.2f} deg (sd over packings {mc.get('friction_angle_sd_over_seeds_deg', float('nan')):.2f}), "
          f"paper sim {phi_sim}, {phi - phi_sim:+.2f} deg {'pass' if phi_ok else 'FAIL'}; lab {phi_soil}, "
          f"{phi - phi_soil:+.2f} deg")
    print(f"c: {c60:.4g} Pa on the Ø60 area (intercept {intercept:.1f} N), paper sim {c_sim:g}, "
          f"{100 * (c60 / c_sim - 1):+.1f} % {'pass' if c_ok else 'FAIL'}; lab {c_soil:g}, "
          f"{100 * (c60 / c_soil - 1):+.1f} %; on the Ø64 area {c64:.4g} Pa")
    for l in summary["loads"]:
        print(f"  {l['normal_load_N']:g} N: peaked before the end of the shear: {l['peaked_before_end']}, "
              f"peak at {1e3 * l['peak_at_m']:.2f} mm")

    if a.row:
        peaks = " | ".join(f"{loads[n]['peak_shear_force_N']:.1f} ± {loads[n]['peak_shear_force_sd_N']:.1f} "
                           f"({100 * (loads[n]['peak_shear_force_N'] / float(table2[n]['simulated_peak_N']) - 1):+.1f} %)"
                           for n in sorted(table2) if n in loads)
        rings = [x["porosity_in_rings"] for x in summary["samples"] if "porosity_in_rings" in x]
        # The bed's top under load: the disk's plate, less the face spheres of a disk of spheres (2.001 radii:
        # the spheres and their gaps of 1e-3 radius, docs/theory.md, the rig).
        geometry = {k: v.strip('"') for s, k, v in settings(os.path.join(a.run, "config.toml")) if s == "[geometry]"}
        face = 2.001 * float(geometry["disk_sphere_radius"]) if geometry.get("disk_face") == "spheres" else 0.0
        bed = " / ".join(f"{1e3 * (loads[n]['bed_height_loaded_m'] - face):.1f}" for n in sorted(table2) if n in loads)
        print(f"| {a.row} | {min(rings):.3f}-{max(rings):.3f} | {bed} | {peaks} | {c60:.3g} ({100 * (c60 / c_sim - 1):+.1f} %) | "
              f"{phi:.2f} ± {mc.get('friction_angle_sd_over_seeds_deg', float('nan')):.2f} ({phi - phi_sim:+.2f}°) | "
              f"{'pass' if not failures else 'fail'} |")

    if failures:
        print("GATE FAILED:\n  " + "\n  ".join(failures))
        return 1
    print("gate passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
