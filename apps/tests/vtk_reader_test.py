#!/usr/bin/env python3
"""The ParaView output of a series, read back with VTK's own XML reader (Debian's python3-vtk9).

Runs a short series of the golden small rig with VTK frames, then for every frame of particles.pvd,
bonds.pvd and walls.pvd: the file parses (binary appended, zlib-compressed arrays), has one point per
particle of the sample, ids 0 ... n-1, diameter = 2 radius within the configured radii, points inside
the box; bonds are lines between valid particles with intact flags 0/1; walls are the rig's six.
Then the same with output.vtk_phases = "all": the loading frames precede the shear frames at negative
times, and the settling of the sample is a series of its own in samples/, ending with its bonds.
Usage: vtk_reader_test.py SHEARBOX CONFIG WORKDIR
"""
import json
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy


def fail(msg):
    sys.exit("FAIL: " + msg)


def read(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(f"{path}: the VTK reader reports error {reader.GetErrorCode()}")
    return reader.GetOutput()


def main(shearbox, config, work):
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    # Every phase first (its sample's settling is a series too), then the shear only, on the same sample.
    every = work / "every_phase"
    subprocess.run([shearbox, "series", "--config", config, "--set", "protocol.shear_distance=4e-4",
                    "--set", "output.vtk_interval=0.02", "--set", 'output.vtk_phases="all"', "--quiet",
                    "--out", str(every)], check=True, stdout=subprocess.DEVNULL)
    run = work / "run"
    subprocess.run([shearbox, "series", "--config", config, "--set", "protocol.shear_distance=4e-4",
                    "--set", "output.vtk_interval=0.1", "--sample", str(every / "samples" / "seed_7.sample"),
                    "--quiet", "--out", str(run)], check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((run / "summary.json").read_text())
    n = summary["samples"][0]["particles"]
    bonds_formed = summary["samples"][0]["bonds_formed"]
    toml = (run / "config.toml").read_text()
    rmin = float(toml.split("radius_min = ")[1].split()[0])
    rmax = float(toml.split("radius_max = ")[1].split()[0])
    test = run / "100"
    times = {}
    for kind in ("particles", "bonds", "walls"):
        sets = ET.parse(test / f"{kind}.pvd").getroot().find("Collection").findall("DataSet")
        if len(sets) < 2 or any("/load_" in d.get("file") for d in sets):
            fail(f"{kind}.pvd has {len(sets)} frame(s), expected several of the shear only")
        times[kind] = [float(d.get("timestep")) for d in sets]
        for d in sets:
            data = read(test / d.get("file"))
            if kind == "particles":
                if data.GetNumberOfPoints() != n:
                    fail(f"{d.get('file')}: {data.GetNumberOfPoints()} points for {n} particles")
                pd = data.GetPointData()
                ids = vtk_to_numpy(pd.GetArray("id"))
                if list(ids) != list(range(n)):
                    fail(f"{d.get('file')}: ids are not 0 ... {n - 1}")
                r = vtk_to_numpy(pd.GetArray("radius"))
                if (vtk_to_numpy(pd.GetArray("diameter")) != 2 * r).any():
                    fail(f"{d.get('file')}: diameter is not twice the radius")
                if r.min() < rmin or r.max() > rmax:
                    fail(f"{d.get('file')}: radii {r.min()} ... {r.max()} outside {rmin} ... {rmax}")
                for name in ("velocity", "spin", "force"):
                    if pd.GetArray(name).GetNumberOfComponents() != 3:
                        fail(f"{d.get('file')}: {name} is not a vector")
                z = vtk_to_numpy(data.GetPoints().GetData())[:, 2]
                if z.min() < 0.0:
                    fail(f"{d.get('file')}: a particle below the base (z = {z.min()})")
            elif kind == "bonds":
                if data.GetNumberOfLines() != bonds_formed:
                    fail(f"{d.get('file')}: {data.GetNumberOfLines()} bonds for {bonds_formed} formed")
                conn = vtk_to_numpy(data.GetLines().GetConnectivityArray())
                if len(conn) and (conn.min() < 0 or conn.max() >= n):
                    fail(f"{d.get('file')}: a bond to a particle that does not exist")
                intact = vtk_to_numpy(data.GetCellData().GetArray("intact"))
                if not set(intact.tolist()) <= {0, 1}:
                    fail(f"{d.get('file')}: intact flags other than 0/1")
            else:
                walls = set(vtk_to_numpy(data.GetCellData().GetArray("wall")).tolist())
                if walls != set(range(6)):
                    fail(f"{d.get('file')}: walls {sorted(walls)}, expected the rig's 0 ... 5")
    if not times["particles"] == times["bonds"] == times["walls"]:
        fail("the three .pvd series have different times")
    print(f"PASS: {len(times['particles'])} frames of {n} particles and {bonds_formed} bonds read by VTK")

    for folder, prefix, phases in ((every / "100", "", ("load", "step")), (every / "samples", "seed_7_", ("step",))):
        for kind in ("particles", "bonds", "walls"):
            sets = ET.parse(folder / f"{prefix}{kind}.pvd").getroot().find("Collection").findall("DataSet")
            t = [float(d.get("timestep")) for d in sets]
            if t != sorted(t) or len(set(t)) != len(t):
                fail(f"{folder}/{prefix}{kind}.pvd: times {t} do not increase")
            names = [d.get("file") for d in sets]
            for phase in phases:
                if not any(f"/{phase}_" in f for f in names):
                    fail(f"{folder}/{prefix}{kind}.pvd has no {phase} frames")
            if folder.name == "100" and not all((x < 0) == ("/load_" in f) for x, f in zip(t, names)):
                fail(f"{folder}/{kind}.pvd: load frames must be the ones at negative times")
            frames = [read(folder / f) for f in names]
            if kind == "particles" and any(f.GetNumberOfPoints() != n for f in frames):
                fail(f"{folder}/{prefix}particles.pvd: a frame without the sample's {n} particles")
            if kind == "bonds" and folder.name == "samples":
                lines = [f.GetNumberOfLines() for f in frames]
                if lines[0] != 0 or lines[-1] != bonds_formed:
                    fail(f"settling frames: bonds {lines[0]} ... {lines[-1]}, expected 0 ... {bonds_formed}")
        print(f"PASS: {len(t)} frames in {folder}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
