#!/usr/bin/env bash
# Regenerates data/golden/small_100N.csv from data/golden/small.toml. Run only after an intended
# physics change, and say in the commit message what changed and why.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
./build/shearbox series --config data/golden/small.toml --out "$out" --quiet > /dev/null
cp "$out/100/timeseries.csv" data/golden/small_100N.csv
rm -rf "$out"
echo "data/golden/small_100N.csv regenerated"
