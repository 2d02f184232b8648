#!/usr/bin/env bash
# Kill-and-resume test of `shearbox calibrate` (docs/reliability.md): a calibration killed with SIGKILL at a random
# moment (the seed is logged) and continued with --resume gives the same summary.json as an
# uninterrupted one, and the resumed run takes the finished tests from the probe journal.
# Usage: kill_and_resume_calibrate.sh SHEARBOX DATA_DIR WORKDIR [SEED]
set -euo pipefail
bin=$1 data=$2 work=$3 seed=${4:-$RANDOM}
echo "kill_and_resume_calibrate: seed $seed"
rm -rf "$work" && mkdir -p "$work"
args=(--measured "$data/golden/small_peaks.csv" --config "$data/golden/small.toml" --set protocol.shear_distance=0.001
      --set series.threads=2 --packings 1 --fit one_load --no-leave-one-out)
start=$(date +%s.%N)
"$bin" calibrate "${args[@]}" --out "$work/straight" > "$work/straight.log"
took=$(python3 -c "import time; print(time.time() - $start)")
echo "uninterrupted calibration: $took s"
"$bin" calibrate "${args[@]}" --out "$work/killed" > "$work/killed.log" 2>&1 &
pid=$!
wait_s=$(python3 -c "import random; random.seed($seed); print(round($took * random.uniform(0.3, 0.8), 2))")
sleep "$wait_s"
kill -KILL $pid || true
wait $pid 2>/dev/null || true
echo "killed after $wait_s s with $(ls "$work/killed/probes" 2>/dev/null | wc -l) finished tests in the journal"
"$bin" calibrate --resume "$work/killed" > "$work/resumed.log"
grep "taken from the probe journal" "$work/resumed.log"
python3 - "$work/straight/summary.json" "$work/killed/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    d["calibration"].pop("shear_tests_run")
if a.get("protocol_profile") != "fast":  # calibrate's default (--protocol), kept by --resume
    sys.exit("FAIL: protocol_profile is %r, not calibrate's default \"fast\"" % a.get("protocol_profile"))
if a != b:
    sys.exit("FAIL: the resumed calibration differs from the uninterrupted one")
PY
cmp "$work/straight/calibrated.toml" "$work/killed/calibrated.toml"
echo PASS
