"""The Python module against the command line and the C++ model (docs/python.md). Each test names the
mistake of a binding it catches."""
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import shearbox

SOURCE = os.environ.get("SHEARBOX_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", ".."))
REDUCED = os.path.join(SOURCE, "data", "synthetic", "reduced.toml")
SHEARBOX = os.environ.get("SHEARBOX", os.path.join(os.path.dirname(shearbox.__file__), "..", "..", "shearbox"))
# The reduced specimen sheared 1 mm: a few seconds a test.
SHORT = {"protocol.shear_distance": 1e-3, "series.normal_loads": [100.0], "series.threads": 1}


def test_version_and_commit_are_the_command_line_ones():
    # Kills: a module built from other sources than the executable (a stale build/python).
    out = subprocess.run([SHEARBOX, "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "shearbox %s (commit %s)" % (shearbox.version, shearbox.commit)
    assert shearbox.reference_law in shearbox.laws()


def test_overrides_reach_the_configuration_and_bad_ones_are_refused():
    # Kills: overrides dropped or mistyped on the way to TOML (a float written as an int, a list as str).
    cfg = shearbox.load_config(REDUCED, set={"protocol.shear_distance": 0.0025, "series.normal_loads": [60, 90.5],
                                             "bonds.enabled": False, "geometry.disk_face": "plate"})
    assert cfg.normal_loads == [60.0, 90.5]
    text = cfg.toml()
    assert re.search(r"^shear_distance = 0\.0025\b", text, re.M)
    assert re.search(r"^enabled = false\b", text, re.M)
    assert cfg.shear_area_m2 == pytest.approx(np.pi * 0.016 ** 2, rel=1e-12)  # area = "box" in reduced.toml
    with pytest.raises(shearbox.ConfigError, match="protocol.shear_sped"):
        shearbox.load_config(REDUCED, set={"protocol.shear_sped": 1.0})
    with pytest.raises(shearbox.ConfigError, match="protocol.dt"):
        shearbox.load_config(REDUCED, set={"protocol.dt": -1.0})
    with pytest.raises(TypeError, match="override value"):
        shearbox.load_config(REDUCED, set={"protocol.dt": None})
    assert "[geometry]" in shearbox.default_config_toml()


def test_one_test_is_the_series_test_and_read_run_reads_it(tmp_path):
    # Kills: run_test on another sample or protocol than the series (seed, threads, load train), and a
    # read_run that mixes up columns, loads or packings.
    cfg = shearbox.load_config(REDUCED, set=SHORT)
    one = shearbox.run_test(cfg, 100.0)
    rec = one["records"]
    assert one["seed"] == cfg.seed and one["sample"]["particles"] > 150
    assert len(rec["shear_force_N"]) > 20 and rec["shear_displacement_m"][-1] == pytest.approx(1e-3, rel=0.05)
    sets = dict(SHORT)
    sets["series.threads"] = 2
    out = shearbox.run_series(str(tmp_path / "run"), config=REDUCED, set=sets, seeds=2)
    run = shearbox.read_run(out["folder"])
    assert [t["seed"] for t in run["tests"]] == [cfg.seed, cfg.seed + 1]
    first = run["tests"][0]
    np.testing.assert_allclose(first["shear_force_N"], rec["shear_force_N"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(first["dilation_m"], rec["dilation_m"], rtol=1e-9, atol=1e-12)
    assert not np.array_equal(run["tests"][1]["shear_force_N"], first["shear_force_N"])  # another packing
    assert run["summary"]["loads"][0]["peak_per_seed_N"][0] == pytest.approx(one["peak_N"], rel=1e-9)
    assert out["peak_mean_N"][0] == pytest.approx(run["summary"]["loads"][0]["peak_shear_force_N"], rel=1e-12)
    assert run["config"]["protocol"]["shear_distance"] == 1e-3
    assert not out["fitted"]  # one load: no envelope


def test_runner_batches_are_deterministic_and_ordered():
    # Kills: results in the wrong (seed, load) order, and batches whose numbers depend on what ran before.
    cfg = shearbox.load_config(REDUCED, set=SHORT)
    runner = shearbox.Runner(threads=2)
    first = runner.shear(cfg, [50.0, 150.0], seeds=[7, 8])
    assert [(t["seed"], t["load_N"]) for t in first] == [(7, 50.0), (7, 150.0), (8, 50.0), (8, 150.0)]
    assert runner.tests_run == 4
    again = shearbox.Runner(threads=1).shear(cfg, [150.0], seeds=[8])[0]
    np.testing.assert_array_equal(again["shear_force_N"], first[3]["shear_force_N"])
    assert first[1]["peak_N"] > first[0]["peak_N"] and first[3]["peak_N"] > first[2]["peak_N"]
    one = shearbox.run_test(cfg, 150.0, seed=8)
    assert again["peak_N"] == pytest.approx(one["peak_N"], rel=1e-12)  # no load train in the base
    # Kills: a sample report of another packing than the one asked for.
    for key in ("particles", "porosity", "bed_height_m"):
        assert runner.sample(cfg, 8)[key] == one["sample"][key]
    assert runner.sample(cfg, 7)["porosity"] != one["sample"]["porosity"]
    with pytest.raises(shearbox.ConfigError, match="loads"):
        runner.shear(cfg, [50.0, 50.0], seeds=[7])
    # Kills: a runner that hands out a packing settled for another rig or step (its cache keys packings
    # by seed, stiffness, contact radius and friction only).
    other = shearbox.load_config(REDUCED, set=dict(SHORT, **{"particles.radius_max": 0.0024}))
    with pytest.raises(ValueError, match="particles.radius_max = 0.0025 \\(here 0.0024\\)"):
        runner.shear(other, [50.0], seeds=[7])
    bonds = shearbox.load_config(REDUCED, set=dict(SHORT, **{"bonds.normal_strength": 4e5}))
    assert len(runner.shear(bonds, [50.0], seeds=[7])) == 1  # bonds are formed per test: allowed


def test_the_load_train_maps_a_ring_curve_as_the_runner_records_it():
    # Kills: a binding that reads another configuration's extensions, drops the normal load (box
    # friction adds mu_b N) or returns the ring curve unchanged.
    cfg = shearbox.load_config(REDUCED, set=SHORT)
    ext = shearbox.load_config(REDUCED, set=dict(SHORT, **{"extensions.box_friction": 0.1,
                                                            "extensions.seating_offset": 2e-4}))
    runner = shearbox.Runner(threads=1)
    ring = runner.shear(cfg, [100.0], seeds=[7])[0]
    recorded = runner.shear(ext, [100.0], seeds=[7])[0]
    mapped = shearbox.record_through_load_train(ext, 100.0, ring["shear_displacement_m"], ring["shear_force_N"])
    np.testing.assert_array_equal(mapped["shear_displacement_m"], recorded["shear_displacement_m"])
    np.testing.assert_array_equal(mapped["shear_force_N"], recorded["shear_force_N"])
    assert mapped["shear_force_N"].max() == pytest.approx(ring["shear_force_N"].max() + 0.1 * 100.0, rel=1e-12)
    same = shearbox.record_through_load_train(cfg, 100.0, ring["shear_displacement_m"], ring["shear_force_N"])
    np.testing.assert_array_equal(same["shear_displacement_m"], ring["shear_displacement_m"])
    np.testing.assert_array_equal(same["shear_force_N"], ring["shear_force_N"])
    with pytest.raises(ValueError, match="same length"):
        shearbox.record_through_load_train(cfg, 100.0, [0.0, 1e-3], [0.0])


def test_verify_is_the_catalogue_of_the_command_line():
    # Kills: a binding that runs another law, skips groups or loses the pass flag.
    cases = shearbox.verify(groups=["chung_ooi_1"])
    cli = json.loads(subprocess.run([SHEARBOX, "verify", "--json", "--group", "chung_ooi_1"],
                                    capture_output=True, text=True, check=True).stdout)
    assert [c["name"] for c in cases] == [c["name"] for c in cli["cases"]]
    assert [c["measured"] for c in cases] == pytest.approx([c["measured"] for c in cli["cases"]], rel=1e-12)
    assert all(c["pass"] for c in cases) and cases
    with pytest.raises(ValueError, match="allowed: "):
        shearbox.verify(law="no_such_law")
    with pytest.raises(ValueError, match="not a catalogue group"):
        shearbox.verify(groups=["no_such_group"])


def test_the_docs_example_is_the_kept_script_and_runs_as_written():
    # Kills: a docs page whose code has drifted from what is tested.
    page = open(os.path.join(SOURCE, "docs", "python.md"), encoding="utf-8").read()
    blocks = re.findall(r"```python\n(.*?)```", page, re.S)
    script = os.path.join(SOURCE, "apps", "python", "examples", "calibration_loop.py")
    assert open(script, encoding="utf-8").read() in blocks
    done = subprocess.run([sys.executable, script], capture_output=True, text=True, env=dict(os.environ), timeout=900)
    assert done.returncode == 0, done.stderr
    assert re.search(r"calibrated friction [0-9.]+ ", done.stdout), done.stdout
