#!/usr/bin/env bash
# Kill-and-resume test (docs/reliability.md): a series killed with SIGKILL at a random moment, or stopped with
# SIGINT, and then resumed with `shearbox series --resume` must give bit-identical outputs to an
# uninterrupted run, and must not recompute a test that had finished.
# Usage: kill_and_resume.sh SHEARBOX CONFIG WORKDIR [SEED]
set -euo pipefail
bin=$1 config=$2 work=$3 seed=${4:-$RANDOM}
echo "kill_and_resume: seed $seed (rerun with this seed as the 4th argument to repeat the kill times)"
RANDOM=$seed
rm -rf "$work" && mkdir -p "$work"
sets=(--set protocol.shear_distance=0.002 --set "series.normal_loads=[100.0,200.0]" --set series.threads=2)

start=$(date +%s.%N)
"$bin" series --config "$config" "${sets[@]}" --out "$work/straight" --quiet > "$work/straight.log"
took=$(python3 -c "import time; print(time.time() - $start)")
echo "uninterrupted run: $took s"

compare() {  # every output that does not carry a wall-clock time must be identical, bit for bit
  local a=$1 b=$2 f
  for f in peaks.csv 100/timeseries.csv 100/breaks.csv 200/timeseries.csv 200/breaks.csv; do
    cmp "$a/$f" "$b/$f" || { echo "FAIL: $b/$f differs from the uninterrupted run"; exit 1; }
  done
  python3 - "$a/summary.json" "$b/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    d.pop("run_time_s")
if a != b:
    sys.exit("FAIL: summary.json differs from the uninterrupted run")
PY
}

# 1. SIGKILL at a random moment between 10 % and 90 % of the run, twice, then resume to the end.
"$bin" series --config "$config" "${sets[@]}" --out "$work/killed" --checkpoint-every 0.3 --quiet > "$work/killed.log" &
pid=$!
wait_s=$(python3 -c "import random; random.seed($seed); print(round($took * random.uniform(0.1, 0.9), 2))")
sleep "$wait_s"
kill -KILL $pid || true
wait $pid 2>/dev/null || true
echo "killed with SIGKILL after $wait_s s; checkpoints: $(ls "$work"/killed/*/checkpoint.state 2>/dev/null | wc -l)"
"$bin" series --resume "$work/killed" --checkpoint-every 0.3 --quiet > "$work/resumed1.log" &
pid=$!
wait_s=$(python3 -c "import random; random.seed($seed + 1); print(round($took * random.uniform(0.1, 0.5), 2))")
sleep "$wait_s"
kill -KILL $pid || true
wait $pid 2>/dev/null || true
echo "resumed, killed again after $wait_s s"
"$bin" series --resume "$work/killed" --quiet > "$work/resumed2.log"
cat "$work/resumed2.log" | grep -E "reused|not recomputed|resumed from" || true
compare "$work/straight" "$work/killed"
echo "SIGKILL + resume: bit-identical"

# 2. SIGINT: stops cleanly (exit 130) after writing checkpoints; resume finishes it.
"$bin" series --config "$config" "${sets[@]}" --out "$work/stopped" --quiet > "$work/stopped.log" 2>&1 &
pid=$!
sleep "$(python3 -c "print(round($took * 0.5, 2))")"
kill -INT $pid
code=0
wait $pid || code=$?
[ "$code" -eq 130 ] || { echo "FAIL: SIGINT gave exit status $code, expected 130"; cat "$work/stopped.log"; exit 1; }
grep -q "shearbox series --resume" "$work/stopped.log" || { echo "FAIL: no resume hint after SIGINT"; exit 1; }
[ "$(ls "$work"/stopped/*/checkpoint.state | wc -l)" -ge 1 ] || { echo "FAIL: no checkpoint after SIGINT"; exit 1; }
tail -2 "$work/stopped/log.txt" | grep -q "interrupted" || { echo "FAIL: log.txt does not end with the interruption"; exit 1; }
"$bin" series --resume "$work/stopped" --quiet > "$work/stopped_resumed.log"
compare "$work/straight" "$work/stopped"
grep -q "^--- resumed" "$work/stopped/log.txt" || { echo "FAIL: the resumed run did not continue log.txt"; exit 1; }
echo "SIGINT + resume: bit-identical"

# 3. A finished run resumed recomputes nothing and still gives the same outputs.
"$bin" series --resume "$work/straight" --quiet > "$work/again.log"
[ "$(grep -c "not recomputed" "$work/again.log")" -eq 2 ] || { echo "FAIL: a finished test was recomputed"; exit 1; }
echo "PASS"
