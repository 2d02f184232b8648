#!/usr/bin/env python3
"""A packing exported by `shearbox export`, read by Debian's LAMMPS (read_data) and dumped back.

Prepares the golden small rig's sample, exports it as a LAMMPS data file and a CSV, lets `lmp` read the
data file (units si, atom_style sphere) and write every atom's id, position, diameter and mass, and
checks the count and each value against the CSV (positions to 1e-12 m, diameters and masses to
1e-12 relative). Then back: the data file LAMMPS writes (write_data) and the CSV each go to
`series --sample`; both give the same packing (identical summaries), whose bed is the exported one's
after this code settles it again, and packings of another material or outside the rig are refused.
Usage: lammps_read_test.py SHEARBOX CONFIG WORKDIR
"""
import json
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
                                  "format float %.17g\nwrite_data back.data\n")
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

    original = json.loads((run / "summary.json").read_text())
    summaries = []
    for name in ("back.data", "p.csv"):
        out = work / ("from_" + name.replace(".", "_"))
        # A settled bed needs little settling again: a short one keeps the test quick (also under the sanitizers).
        subprocess.run([shearbox, "series", "--config", config, "--set", "protocol.shear_distance=2e-4", "--quiet",
                        "--set", "protocol.settle_time_max=0.06", "--set", "protocol.settle_damping=0",
                        "--sample", str(work / name), "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
        summaries.append(json.loads((out / "summary.json").read_text()))
        if not (out / "samples" / "seed_7.sample").is_file():
            fail(f"the run from {name} did not keep its sample for --resume")
    a, b = summaries
    if a["samples"] != b["samples"] or a["loads"] != b["loads"]:
        fail("the LAMMPS data file and the CSV of one packing gave different runs")
    s0, s1 = original["samples"][0], a["samples"][0]
    if s1["particles"] != n:
        fail(f"the imported sample has {s1['particles']} spheres, the packing {n}")
    if abs(s1["bed_height_m"] - s0["bed_height_m"]) > 0.01 * s0["bed_height_m"]:
        fail(f"the imported bed is {s1['bed_height_m']} m high, the exported one {s0['bed_height_m']} m")
    rows = (work / "p.csv").read_text().splitlines()
    cols = rows[0].split(",")
    for name, column, value, message in (("dense.csv", "density_kg_m3", lambda v: 2 * float(v), "is not the run's material.density"),
                                         ("outside.csv", "x_m", lambda v: float(v) + 1.0, "is not inside the rig")):
        k = cols.index(column)
        bad = [rows[0]] + [",".join(str(value(f)) if j == k else f for j, f in enumerate(r.split(","))) for r in rows[1:]]
        (work / name).write_text("\n".join(bad) + "\n")
        done = subprocess.run([shearbox, "series", "--config", config, "--quiet", "--sample", str(work / name), "--out",
                               str(work / ("refused_" + name))], capture_output=True, text=True)
        if done.returncode != 2 or message not in done.stderr or name not in done.stderr:
            fail(f"--sample {name}: exit {done.returncode}, {done.stderr.strip()!r}; expected exit 2 and '{message}'")
        if (work / ("refused_" + name)).exists():
            fail(f"--sample {name} was refused after writing its folder")
    print(f"PASS: the packing back from LAMMPS (write_data) and from the CSV: {n} spheres, bed "
          f"{s1['bed_height_m'] * 1e3:.3f} mm (exported {s0['bed_height_m'] * 1e3:.3f} mm); wrong ones refused")


if __name__ == "__main__":
    main(*sys.argv[1:4])
