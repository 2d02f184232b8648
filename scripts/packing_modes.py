#!/usr/bin/env python3
"""How packings of one specimen differ (docs/diagnosis.md, packing strength and stiffness): the clean
curves (no extension) kept in a probe journal, each packing's factor on the packing mean, the singular
values of the deviations, how much of each other packing's deviation lies in the span of the base
packings', and the dilation at the end of each curve.

  /usr/bin/python3 scripts/packing_modes.py JOURNAL/probes [--base 107,108,109,110]

JOURNAL is the probe journal of `shearbox diagnose --work` or of the twin test (SHEARBOX_TWIN_WORK):
one CSV per test, its configuration as TOML, then `# load N`, `#end-of-key` and x,F[,dilation] rows.
The curves are compared on 40 displacements from 0.1 mm to 90 % of the shortest curve, at the loads
every clean packing has.
"""
import argparse
import glob
import tomllib

import numpy as np

EXTENSIONS = ("rolling_resistance", "box_friction", "seating_offset", "machine_compliance")


def read_journal(folder):
    curves = {}  # seed -> load -> array of x, F[, dilation]
    for path in sorted(glob.glob(folder + "/*.csv")):
        text = open(path).read()
        head, _, rest = text.partition("\n# load ")
        cfg = tomllib.loads(head)
        if any(cfg.get("extensions", {}).get(k, 0.0) for k in EXTENSIONS):
            continue
        load = float(rest.split("\n", 1)[0])
        rows = rest.split("#end-of-key\n", 1)[1].strip().split("\n")
        curves.setdefault(cfg["particles"]["seed"], {})[load] = np.array([[float(v) for v in r.split(",")] for r in rows])
    return curves


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("probes")
    ap.add_argument("--base", default="107,108,109,110", help="the base model's packings (seeds)")
    a = ap.parse_args()
    curves = read_journal(a.probes)
    base = [int(s) for s in a.base.split(",")]
    loads = sorted(set.intersection(*(set(c) for c in curves.values())))
    seeds = sorted(curves)
    if not loads or any(s not in curves for s in base):
        raise SystemExit(f"{a.probes}: the base packings {base} and a load every clean packing has are needed")
    reach = min(c[l][-1, 0] for c in curves.values() for l in loads)
    xs = np.linspace(1e-4, 0.9 * reach, 40)

    def vec(seed, column):
        return np.concatenate([np.interp(xs, curves[seed][l][:, 0], curves[seed][l][:, column]) for l in loads])

    F = np.array([vec(s, 1) for s in seeds])
    mean = F.mean(axis=0)
    print(f"{len(seeds)} clean packings at loads {loads} N; base {base}")
    print("singular values of the force deviations [N]:", np.round(np.linalg.svd(F - mean, compute_uv=False), 1))
    B = np.array([vec(s, 1) for s in base])
    _, _, vt = np.linalg.svd(B - B.mean(axis=0), full_matrices=False)
    span = vt[: len(base) - 1]
    has_dz = all(curves[s][l].shape[1] > 2 for s in seeds for l in loads)
    print("packing   factor on the mean   rms deviation from the base mean [N]   share in the base span"
          + ("   end dilation per load [mm]" if has_dz else ""))
    for s, f in zip(seeds, F):
        d = f - B.mean(axis=0)
        share = "(base)" if s in base else f"{(span @ d) @ (span @ d) / (d @ d):.2f}"
        line = f"{s:>7}   {f @ mean / (mean @ mean):>18.3f}   {np.sqrt(np.mean(d ** 2)):>36.2f}   {share:>22}"
        if has_dz:
            line += "   " + " ".join(f"{curves[s][l][-1, 2] * 1e3:+.3f}" for l in loads)
        print(line)


if __name__ == "__main__":
    main()
