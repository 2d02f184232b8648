#!/usr/bin/env python3
"""Compares two Google Benchmark JSON files (e.g. a stored baseline and a new run) benchmark by
benchmark: the ratio of median real times new/old, and a flag when the slowdown exceeds the
run-to-run noise measured from the repetitions (3 x the larger coefficient of variation, at least 5 %).
Usage: python3 benchmarks/compare.py OLD.json NEW.json"""
import json
import statistics
import sys
from collections import defaultdict


def load(path):
    runs = defaultdict(list)
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        runs[b.get("run_name", b["name"])].append(b["real_time"])
    return runs


old, new = load(sys.argv[1]), load(sys.argv[2])
print(f"{'benchmark':60s} {'old':>12s} {'new':>12s} {'new/old':>8s} {'noise':>7s}")
slow = 0
for name in sorted(set(old) & set(new)):
    o, n = statistics.median(old[name]), statistics.median(new[name])
    cv = max((statistics.stdev(v) / statistics.mean(v)) if len(v) > 1 else 0.0 for v in (old[name], new[name]))
    noise = max(0.05, 3 * cv)
    flag = "  SLOWER" if n / o > 1 + noise else ("  faster" if n / o < 1 - noise else "")
    slow += flag == "  SLOWER"
    print(f"{name:60s} {o:12.4g} {n:12.4g} {n / o:8.3f} {noise:7.1%}{flag}")
sys.exit(1 if slow else 0)
