#!/usr/bin/env bash
# Fuzzes the input readers with libFuzzer (clang) under ASan + UBSan: the TOML configuration (series
# and impact) and the measured-data CSV. Starts from the corpus in verification/corpus, which the
# regular tests also run. Any finding is left as crash-*/leak-*/timeout-* in build-fuzz/findings.
# Usage: bash scripts/fuzz.sh [SECONDS_PER_TARGET]     (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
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
  mkdir -p "$work"
  log=build-fuzz/fuzz_$t.log
  # -timeout: an input taking over 5 s is a hang; -rss_limit_mb bounds memory.
  if ! build-fuzz/verification/fuzz/fuzz_$t "$work" "verification/corpus/$t" -max_total_time="$seconds" \
       -timeout=5 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix=build-fuzz/findings/${t}- > "$log" 2>&1; then
    status=1
    echo "fuzz_$t: FINDING (see $log and build-fuzz/findings)"
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz_$t: $runs executions in ${seconds} s, $(ls "$work" | wc -l) corpus entries"
done
exit $status
