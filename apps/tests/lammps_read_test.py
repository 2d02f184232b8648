#!/usr/bin/env python3
"""A packing exported by `shearbox export`, read by Debian's LAMMPS (read_data) and dumped back.

Prepares the golden small rig's sample, exports it as a LAMMPS data file and a CSV, lets `lmp` read the
data file (units si, atom_style sphere) and write every atom's id, position, diameter and mass, and
checks the count and each value against the CSV (positions to 1e-12 m, diameters and masses to
1e-12 relative). Usage: lammps_read_test.py SHEARBOX CONFIG WORKDIR
"""
import csv
import math
import pathlib
import shutil
import subprocess
import sys


def fail(msg):
    sys.exit("FAIL: " + msg)


def main(shearbox, config, work):
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    run = work / "run"
    subprocess.run([shearbox, "series", "--config", config, "--set", "protocol.shear_distance=2e-4", "--quiet",
                    "--out", str(run)], check=True, stdout=subprocess.DEVNULL)
    sample = next((run / "samples").glob("seed_*.sample"))
    subprocess.run([shearbox, "export", str(sample), "--lammps", str(work / "p.data"), "--csv", str(work / "p.csv")],
                   check=True, stdout=subprocess.DEVNULL)
    (work / "in.read").write_text("units si\natom_style sphere\nboundary f f f\nread_data p.data\n"
                                  "write_dump all custom out.dump id x y z diameter mass modify sort id "
                                  "format float %.17g\n")
    lmp = subprocess.run(["lmp", "-in", "in.read", "-log", "none", "-screen", "none"], cwd=work, capture_output=True,
                         text=True)
    if lmp.returncode != 0:
        fail(f"LAMMPS could not read the data file (exit {lmp.returncode}): {lmp.stdout[-500:]} {lmp.stderr[-500:]}")
    ours = list(csv.DictReader(open(work / "p.csv")))
    lines = (work / "out.dump").read_text().splitlines()
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    if n != len(ours):
        fail(f"LAMMPS read {n} atoms, the CSV has {len(ours)}")
    start = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    for line, p in zip(lines[start:start + n], ours):
        i, x, y, z, d, m = line.split()
        if int(i) != int(p["id"]) + 1:
            fail(f"atom {i} is not particle {p['id']} + 1")
        r = float(p["radius_m"])
        for got, want in ((float(x), float(p["x_m"])), (float(y), float(p["y_m"])), (float(z), float(p["z_m"]))):
            if abs(got - want) > 1e-12:
                fail(f"atom {i}: position {got} against {want}")
        if abs(float(d) - 2 * r) > 1e-12 * r:
            fail(f"atom {i}: diameter {d} against {2 * r}")
        mass = float(p["density_kg_m3"]) * 4 / 3 * math.pi * r ** 3
        if abs(float(m) - mass) > 1e-12 * mass:
            fail(f"atom {i}: mass {m} against {mass}")
    print(f"PASS: LAMMPS read {n} spheres, positions, diameters and masses as exported")


if __name__ == "__main__":
    main(*sys.argv[1:4])
