"""A calibration loop in Python: the sphere-sphere friction of a cohesionless soil from its peaks.

The specimen is the reduced one (data/synthetic/reduced.toml) without bonds. The "measured" peaks are
simulated at friction 0.4 on packings 11 and 12, which the loop never runs; the loop finds the friction
coefficient whose mean peaks over two other packings (7 and 8) match them, by bisection on the mean
misfit over the three loads. Packing-to-packing scatter is why the answer is not exactly 0.4.
"""
import os

import shearbox

source = os.environ.get("SHEARBOX_SOURCE_DIR", ".")
reduced = os.path.join(source, "data", "synthetic", "reduced.toml")
loads = [50.0, 100.0, 150.0]
runner = shearbox.Runner(threads=2)


def mean_peaks(friction, seeds):
    """The peak at each load, averaged over the packings `seeds`."""
    cfg = shearbox.load_config(reduced, set={"contact.friction_particle": friction, "bonds.enabled": False})
    tests = runner.shear(cfg, loads, seeds=seeds)
    return [sum(t["peak_N"] for t in tests if t["load_N"] == load) / len(seeds) for load in loads]


measured = mean_peaks(0.4, seeds=[11, 12])
print("measured peaks (packings 11, 12):", ", ".join("%.1f N" % p for p in measured))


def misfit(friction):
    simulated = mean_peaks(friction, seeds=[7, 8])
    m = sum(s - p for s, p in zip(simulated, measured)) / len(loads)
    print("  friction %.4f: mean misfit %+.2f N" % (friction, m))
    return m


# Bisection: the peaks grow with the friction coefficient.
low, high = 0.1, 1.0
if misfit(low) > 0 or misfit(high) < 0:
    raise SystemExit("the measured peaks are not bracketed by friction %.2f and %.2f" % (low, high))
for _ in range(5):
    mid = 0.5 * (low + high)
    if misfit(mid) < 0:
        low = mid
    else:
        high = mid
friction = 0.5 * (low + high)
print("calibrated friction %.3f (truth 0.4: %+.1f %%), %d tests run" % (friction, 100 * (friction / 0.4 - 1),
                                                                       runner.tests_run))
