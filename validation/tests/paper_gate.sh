#!/usr/bin/env bash
# The gated comparison with the paper's Tables 2 and 3 (docs/validation.md, the paper configuration):
#   paper_gate.sh SHEARBOX SOURCE_DIR kept RUNDIR   the kept run meets the gate and was made with today's default
#   paper_gate.sh SHEARBOX SOURCE_DIR full WORKDIR  runs the default series with three packings, then the same
set -euo pipefail
shearbox=$1 src=$2 mode=$3 dir=$4
expected=$(mktemp)
trap 'rm -f "$expected"' EXIT
"$shearbox" config --dump > "$expected"
case "$mode" in
  kept) run=$dir ;;
  full)
    rm -rf "$dir"
    "$shearbox" series --seeds 3 --out "$dir" --quiet
    run=$dir ;;
  *) echo "paper_gate.sh: mode '$mode' is not allowed; allowed: kept, full" >&2; exit 2 ;;
esac
python3 "$src/scripts/paper_gate.py" "$run" --expect-config "$expected"
