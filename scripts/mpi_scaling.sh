#!/usr/bin/env bash
# Strong scaling of a calibration over MPI (docs/cluster.md): the same calibration (reduced specimen, 2
# packings, 3 loads, about 60 shear tests in batches of up to 6) on one thread without MPI, then under
# mpirun with 1, 2 and 3 worker ranks (-n 2, 3, 4; on a 2-core machine -n 4 is oversubscribed). Prints
# the wall time, the speed-up over the local run, rank 0's message count and bytes per job, and checks
# that every run's summary.json equals the local one.
# Usage: bash scripts/mpi_scaling.sh [OUT_DIR]     (about 8 minutes on two cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/shearbox
out=${1:-$root/benchmarks/results/mpi-scaling-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe)
args=(--measured "$root/data/golden/small_peaks.csv" --config "$root/data/golden/small.toml"
      --set protocol.shear_distance=0.001 --set series.threads=1 --packings 2 --no-leave-one-out)
run() {  # name, command...
  local name=$1
  shift
  local t0
  t0=$(date +%s.%N)
  "$@" calibrate "${args[@]}" --out "$work/$name" > "$work/$name.log" 2>&1
  python3 -c "import time; print(round(time.time() - $t0, 1))"
}
{
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(nproc) cores, commit $(git -C "$root" rev-parse --short HEAD): bash scripts/mpi_scaling.sh"
  printf "%-26s %8s %9s %10s %12s %12s %14s %12s\n" run ranks wall_s speed_up msgs_per_job MB_per_job rank0_ms_per_job job_s
  local_s=$(run local "$bin")
  tests=$(grep -o "^[0-9]* shear tests run" "$work/local.log" | cut -d' ' -f1)
  printf "%-26s %8s %9s %10s %12s %12s %14s %12s\n" "local, 1 thread" - "$local_s" 1.00 - - - -
  for n in 2 3 4; do
    s=$(run "mpi$n" "${mpi[@]}" -n "$n" "$bin")
    line=$(grep "MPI, $n ranks" "$work/mpi$n.log")
    msgs=$(echo "$line" | sed -E 's/.*MB and ([0-9.]+) messages a job.*/\1/')
    mb=$(echo "$line" | sed -E 's/.*\(([0-9.e+-]+) MB and.*/\1/')
    ms=$(echo "$line" | sed -E "s/.*, ([0-9.e+-]+) ms of rank 0's work a job.*/\1/")
    jobs=$(echo "$line" | sed -E 's/.*: ([0-9]+) jobs on.*/\1/')
    job_s=$(echo "$line" | sed -E 's/.*, ([0-9.e+-]+) s of jobs seen.*/\1/')
    python3 - "$work/local/summary.json" "$work/mpi$n/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
if a != b:
    sys.exit("FAIL: " + sys.argv[2] + " differs from the local run")
PY
    printf "%-26s %8s %9s %10s %12s %12s %14s %12s\n" "mpirun -n $n, $((n - 1)) worker(s)" "$n" "$s" \
      "$(python3 -c "print(f'{$local_s / $s:.2f}')")" "$msgs" "$mb" "$ms" "$(python3 -c "print(f'{$job_s / $jobs:.2f}')")"
  done
  echo "# $tests shear tests (and the preparations: jobs); job_s: a job's time seen from rank 0, its transfer included;"
  echo "# rank0_ms_per_job: rank 0 encoding, sending and decoding a job. Every MPI run's summary.json equals the local one."
} | tee "$out/scaling.txt"
