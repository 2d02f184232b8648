#!/usr/bin/env bash
# Runs the benchmark suite with repetitions and writes JSON to benchmarks/results/<date>-<commit>.json.
# Usage: bash benchmarks/run.sh [extra Google Benchmark flags]   (after bash scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
out="benchmarks/results/$(date +%Y%m%d-%H%M%S)-$(git rev-parse --short HEAD 2>/dev/null || echo nogit).json"
./build/dem_benchmarks --benchmark_repetitions=5 --benchmark_report_aggregates_only=false \
  --benchmark_out="$out" --benchmark_out_format=json "$@"
echo "wrote $out"
