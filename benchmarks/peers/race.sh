#!/usr/bin/env bash
# The peer race: ours against Debian's LIGGGHTS 3.8.0 and LAMMPS 20220106 on the same packings with
# the same physics, one thread each, runs alternated; see race.py for what "the same" means.
# Usage: bash benchmarks/peers/race.sh [OUT_DIR] [--repeats R] [--workloads A,C1000,C10000,C100000]
# (after bash scripts/setup.sh). Writes OUT_DIR/race.json and race.md (default benchmarks/results/peers-<date>).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-benchmarks/results/peers-$(date -u +%Y%m%d-%H%M%S)}
[ $# -gt 0 ] && shift
missing=()
for p in liggghts lammps; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || { echo "race: installing ${missing[*]} needs root" >&2; exit 1; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi
cmake --build build --target race_ours -j "$(nproc)" > /dev/null
python3 benchmarks/peers/race.py build "$out" "$@"
echo "wrote $out/race.json and $out/race.md"
