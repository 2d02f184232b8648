"""The shear-box DEM of this project from Python (docs/python.md).

The simulation is the C++ model (the extension ``_shearbox``); this package adds ``read_run``, which
reads a run folder of ``shearbox series`` (or ``run_series``) into numpy arrays.
"""
import json
import os
import tomllib

import numpy as np

from ._shearbox import (ConfigError, Config, Runner, commit, default_config_toml, laws, load_config,
                        record_through_load_train, reference_law, run_series, run_test, verify, version)

__all__ = ["ConfigError", "Config", "Runner", "commit", "default_config_toml", "laws", "load_config",
           "read_run", "record_through_load_train", "reference_law", "run_series", "run_test", "verify",
           "version"]


def _load_folder(load_N):
    # The series names a load's folder as C++'s default stream formatting does (6 significant digits).
    return format(load_N, "g")


def read_run(folder):
    """A run folder as Python objects: ``summary`` (summary.json), ``config`` (config.toml as a dict)
    and ``tests``, one dict per (load, packing) with ``load_N``, ``seed``, ``path`` and every column of
    its timeseries.csv as a numpy array (names as in the file's header, e.g. ``shear_force_N``)."""
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    with open(os.path.join(folder, "config.toml"), "rb") as f:
        config = tomllib.load(f)
    seeds = [s["seed"] for s in summary["samples"]]
    tests = []
    for load in summary["loads"]:
        for k, seed in enumerate(seeds):
            path = os.path.join(folder, _load_folder(load["normal_load_N"]))
            if k > 0:
                path = os.path.join(path, "seed_%d" % seed)
            table = np.genfromtxt(os.path.join(path, "timeseries.csv"), delimiter=",", names=True, ndmin=1)
            test = {"load_N": load["normal_load_N"], "seed": seed, "path": path}
            test.update({name: np.asarray(table[name], dtype=float) for name in table.dtype.names})
            tests.append(test)
    return {"summary": summary, "config": config, "tests": tests}
