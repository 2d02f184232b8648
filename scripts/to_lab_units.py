#!/usr/bin/env python3
"""Write curves in SI (normal_load_N,displacement_m,shear_force_N[,dilation_m], as `shearbox synth` makes
them) the way a laboratory exports a direct shear test: one file per stage, stresses in kPa on the box's
area, displacements in mm (docs/user-guide.md, a square box in laboratory units).

    python3 scripts/to_lab_units.py synth.csv --area 1.024e-3 --out-prefix stage_

writes stage_<load>N.csv for each load. Standard library only; it does not use the project's reader.
"""
import argparse
import csv
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("curves", help="CSV in SI: normal_load_N,displacement_m,shear_force_N[,dilation_m]")
    ap.add_argument("--area", type=float, required=True, help="shear area of the box [m^2] (> 0)")
    ap.add_argument("--out-prefix", required=True, help="path prefix of the files written (PREFIX<load>N.csv)")
    a = ap.parse_args()
    if not a.area > 0:
        sys.exit(f"--area {a.area}: must be > 0 [m^2]")
    with open(a.curves, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, data = rows[0], rows[1:]
    need = ["normal_load_N", "displacement_m", "shear_force_N"]
    if header[:3] != need:
        sys.exit(f"{a.curves}: header {header}; expected {need} first")
    dilation = len(header) > 3 and header[3] == "dilation_m"
    stages = {}
    for r in data:
        stages.setdefault(r[0], []).append(r)
    for load, rs in stages.items():
        path = f"{a.out_prefix}{float(load):g}N.csv"
        tmp = path + ".tmp"
        with open(tmp, "w") as out:
            out.write(f"# stage at {float(load):g} N on {a.area:g} m^2, written by scripts/to_lab_units.py\n")
            out.write("normal_stress_kPa,displacement_mm,shear_stress_kPa" + (",vertical_displacement_mm" if dilation else "") + "\n")
            for r in rs:
                cols = [float(r[0]) / a.area / 1e3, float(r[1]) * 1e3, float(r[2]) / a.area / 1e3]
                if dilation:
                    cols.append(float(r[3]) * 1e3)
                out.write(",".join(f"{v:.9g}" for v in cols) + "\n")
        os.replace(tmp, path)
        print(path)


if __name__ == "__main__":
    main()
