#!/usr/bin/env python3
"""Fails when a file includes a project header of a higher layer (the layers of model/CMakeLists.txt).

Layers, bottom up: core physics (model/core ... model/integrate) < rig (model/experiments) <
workflows (model/runner, numerics, analysis, calibration, diagnosis) and the verification catalogue <
io (model/io) < run folders (model/runs) and MPI (model/cluster) < the tests and benchmarks < the command line (apps/). A header is named by its path under model/ (or,
inside apps/, under apps/). Usage: check_layers.py REPO_ROOT
"""
import pathlib
import re
import sys

LAYERS = {
    **{d: 0 for d in ("core", "materials", "particles", "contact", "walls", "neighbours", "bonds", "integrate")},
    "experiments": 1,
    **{d: 2 for d in ("runner", "numerics", "analysis", "calibration", "diagnosis")},
    "catalogue": 2,
    "io": 3,
    "runs": 4,
    "cluster": 4,
    "tests": 5,
    "apps": 6,
}
NAMES = {0: "core physics", 1: "rig", 2: "workflows", 3: "io", 4: "run folders", 5: "tests and benchmarks", 6: "apps"}


def layer_of_file(rel):
    parts = rel.parts
    if parts[0] == "model":
        return LAYERS.get(parts[1])
    if parts[0] == "verification":
        return LAYERS["catalogue"] if parts[1] == "catalogue" else LAYERS["tests"]
    if parts[0] in ("validation", "benchmarks"):
        return LAYERS["tests"]
    if parts[0] == "apps":
        return LAYERS["apps"]
    return None


def layer_of_header(name):
    first = name.split("/")[0]
    if first == "commands" or name in ("paper_reference.hpp", "version.hpp"):
        return LAYERS["apps"] if first == "commands" else LAYERS["io"]
    if first == "catalogue":
        return LAYERS["catalogue"]
    return LAYERS.get(first)


def main(root):
    root = pathlib.Path(root)
    bad = []
    files = 0
    for path in sorted(root.glob("*/**/*")):
        if path.suffix not in (".hpp", ".cpp", ".h") or "build" in path.parts[0]:
            continue
        rel = path.relative_to(root)
        own = layer_of_file(rel)
        if own is None:
            continue
        files += 1
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            name = m.group(1)
            if ".." in name:
                bad.append(f"{rel}:{n}: includes {name} by a relative path across folders")
                continue
            other = layer_of_header(name)
            if other is not None and other > own:
                bad.append(f"{rel}:{n}: {NAMES[own]} includes {name} of the higher layer {NAMES[other]}")
    for b in bad:
        print(b)
    print(f"check_layers: {files} files, {len(bad)} include(s) across layers the wrong way")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
