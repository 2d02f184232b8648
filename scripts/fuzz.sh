#!/usr/bin/env bash
# Fuzzes the input readers with libFuzzer (clang) under ASan + UBSan: the TOML configuration (series
# and impact) and the measured-data CSV. Starts from the corpus in verification/corpus, which the
# regular tests also run. Any finding is left as crash-*/leak-*/timeout-* in build-fuzz/findings.
# Usage: bash scripts/fuzz.sh [SECONDS_PER_TARGET]     (default 60)
#        bash scripts/fuzz.sh --runs N                 (N inputs per target from seed 1: the CI smoke)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--runs" ]; then
  limit=(-runs="${2:?--runs needs a number}" -seed=1)
  what="${2} inputs"
else
  limit=(-max_total_time="${1:-60}")
  what="${1:-60} s"
fi
packages=(clang libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || { echo "fuzz: installing ${missing[*]} needs root" >&2; exit 1; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz -j "$(nproc)"
mkdir -p build-fuzz/findings
status=0
for t in config measured; do
  work=build-fuzz/corpus_$t
  log=build-fuzz/fuzz_$t.log
  # -timeout: an input taking over 20 s is a hang (every corpus input takes well under 1 s alone; a
  # shorter limit gave one false report on this shared machine); -rss_limit_mb bounds memory.
  # A fresh working corpus each time, so that the CI smoke is the same run every time.
  rm -rf "$work" && mkdir -p "$work"
  if ! build-fuzz/verification/fuzz/fuzz_$t "$work" "verification/corpus/$t" "${limit[@]}" \
       -timeout=20 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix=build-fuzz/findings/${t}- > "$log" 2>&1; then
    status=1
    echo "fuzz_$t: FINDING (see $log and build-fuzz/findings)"
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz_$t: $runs executions ($what), $(ls "$work" | wc -l) corpus entries, status $([ $status -eq 0 ] && echo clean || echo FINDING)"
done
exit $status
