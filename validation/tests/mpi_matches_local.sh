#!/usr/bin/env bash
# The MPI backend's gate (docs/cluster.md): under `mpirun -n 3` a series, a calibration and synth give the same
# bytes as on one machine (summary.json minus its run time, every curve, sample, checkpoint and journal
# file); a job whose worker rank is killed with SIGKILL, or which is stopped whole with SIGTERM (a batch
# scheduler at the end of its allocation), and is then resumed under mpirun gives the same results again.
# Usage: mpi_matches_local.sh SHEARBOX MPIEXEC DATA_DIR WORKDIR [SEED]
set -euo pipefail
bin=$1 mpiexec=$2 data=$3 work=$4 seed=${5:-$RANDOM}
echo "mpi_matches_local: seed $seed (rerun with this seed as the 5th argument to repeat the kill times)"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
mpi=("$mpiexec" --oversubscribe -n 3)
[ "$(id -u)" -eq 0 ] && mpi=("$mpiexec" --allow-run-as-root --oversubscribe -n 3)

same_files() {  # every file of run $1 but the ones that carry a wall-clock time, byte for byte in run $2
  local a=$1 b=$2 f n=0
  diff <(cd "$a" && find . -type f ! -name '*.png' | sort) <(cd "$b" && find . -type f ! -name '*.png' | sort) ||
    { echo "FAIL: $b and $a do not hold the same files"; exit 1; }
  while IFS= read -r f; do
    case "$f" in *.png|*/log.txt|*/command.json|*/summary.json|*/.shearbox.lock) continue ;; esac
    cmp "$a/$f" "$b/$f" || { echo "FAIL: $b/$f differs from $a/$f"; exit 1; }
    n=$((n + 1))
  done < <(cd "$a" && find . -type f | sort)
  python3 - "$a/summary.json" "$b/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    d.pop("run_time_s", None)
    d.get("calibration", {}).pop("shear_tests_run", None)  # a resumed calibration runs fewer
if a != b:
    sys.exit("FAIL: " + sys.argv[2] + " differs from " + sys.argv[1])
PY
  echo "  $b: $n files and summary.json identical to $a"
}
# The pid of rank $2 of the job whose mpirun is $1 (empty until it has started).
rank_pid() {
  local p
  for p in $(pgrep -P "$1" || true); do
    tr '\0' '\n' < "/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && { echo "$p"; return; }
  done
}
random_wait() { python3 -c "import random; random.seed($seed + $2); print(round($1 * random.uniform(0.3, 0.7), 2))"; }

series=(--config "$data/golden/small.toml" --set protocol.shear_distance=0.002 --set "series.normal_loads=[100.0,200.0,300.0]"
        --set series.threads=2 --seeds 2 --quiet)
calib=(--measured "$data/golden/small_peaks.csv" --config "$data/golden/small.toml" --set protocol.shear_distance=0.001
       --set series.threads=2 --packings 1 --fit one_load --no-leave-one-out)

# 1. Byte-identical to the local run. local_and_mpi COMMAND NAME ARGS...: runs both into NAME_local and
#    NAME_mpi, compares them, and leaves the local run's time in $took.
local_and_mpi() {
  local command=$1 name=$2 start
  shift 2
  start=$(date +%s.%N)
  "$bin" "$command" "$@" --out "${name}_local" > "${name}_local.log"
  took=$(python3 -c "import time; print(time.time() - $start)")
  "${mpi[@]}" "$bin" "$command" "$@" --out "${name}_mpi" > "${name}_mpi.log"
  grep "MPI, 3 ranks" "${name}_mpi.log"
  same_files "${name}_local" "${name}_mpi"
}
local_and_mpi series series "${series[@]}"
took_series=$took
local_and_mpi calibrate calib "${calib[@]}"
took_calib=$took

# synth (curves with a hidden effect and noise): the same bytes.
synth=(--config "$data/golden/small.toml" --set protocol.shear_distance=0.001 --loads 50,100,150
       --effect machine_compliance=20000 --noise 0.01)
"$bin" synth "${synth[@]}" --out synth_local.csv > synth_local.log
"${mpi[@]}" "$bin" synth "${synth[@]}" --out synth_mpi.csv > synth_mpi.log
cmp synth_local.csv synth_mpi.csv || { echo "FAIL: synth under mpirun differs from the local run"; exit 1; }
echo "  synth_mpi.csv identical to synth_local.csv"

# 2. A worker rank killed mid-calibration: the job ends; --resume under mpirun takes the finished tests
#    from the journal rank 0 kept and ends with the same calibration.
"${mpi[@]}" "$bin" calibrate "${calib[@]}" --out calib_killed > calib_killed.log 2>&1 &
job=$!
# While tests remain: once the journal holds its first finished test, after a random part of one test's
# time (a fraction of the local run's time missed a job that ran faster than the local run had beside
# another test, and found no rank to kill).
until [ "$(ls calib_killed/probes 2>/dev/null | wc -l)" -ge 1 ] || ! kill -0 $job 2>/dev/null; do sleep 0.05; done
sleep "$(random_wait "$(python3 -c "print($took_calib / 9)")" 1)"
victim=$(rank_pid $job 2)
[ -n "$victim" ] || { echo "FAIL: rank 2 of the calibration was not found"; exit 1; }
kill -KILL "$victim"
wait $job 2>/dev/null && { echo "FAIL: the job went on without its rank 2"; exit 1; }
echo "  rank 2 killed with SIGKILL: the job ended with $(ls calib_killed/probes | wc -l) tests in the journal"
"${mpi[@]}" "$bin" calibrate --resume calib_killed > calib_resumed.log
grep "taken from the probe journal" calib_resumed.log
same_files calib_local calib_killed

# 3. The whole series job stopped with SIGTERM (mpirun hands it to every rank): rank 0 writes the
#    checkpoints its ranks send and exits 130; --resume under mpirun finishes with the same bytes.
"${mpi[@]}" "$bin" series "${series[@]}" --out series_stopped --checkpoint-every 0.3 > series_stopped.log 2>&1 &
job=$!
sleep "$(random_wait "$took_series" 2)"
kill -TERM $job 2>/dev/null || true  # the job may have finished before the signal (said below)
code=0
wait $job || code=$?
echo "  series job stopped with SIGTERM: exit $code, $(ls series_stopped/*/checkpoint.state series_stopped/*/*/checkpoint.state 2>/dev/null | wc -l) checkpoints"
[ "$code" -ne 0 ] || echo "  (it had finished before the signal)"
"${mpi[@]}" "$bin" series --resume series_stopped --quiet > series_resumed.log
same_files series_local series_stopped
echo PASS
