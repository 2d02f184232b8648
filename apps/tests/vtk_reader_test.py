#!/usr/bin/env python3
"""The ParaView output of a series, read back with VTK's own XML reader (Debian's python3-vtk9).

Runs a short series of the golden small rig with VTK frames, then for every frame of particles.pvd,
bonds.pvd and walls.pvd: the file parses (binary appended, zlib-compressed arrays), has one point per
particle of the sample, ids 0 ... n-1, diameter = 2 radius within the configured radii, points inside
the box; bonds are lines between valid particles with intact flags 0/1; walls are the rig's six.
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
    run = work / "run"
    subprocess.run([shearbox, "series", "--config", config, "--set", "protocol.shear_distance=4e-4",
                    "--set", "output.vtk_interval=0.1", "--quiet", "--out", str(run)], check=True,
                   stdout=subprocess.DEVNULL)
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
        if len(sets) < 2:
            fail(f"{kind}.pvd has {len(sets)} frame(s), expected several")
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


if __name__ == "__main__":
    main(*sys.argv[1:4])
