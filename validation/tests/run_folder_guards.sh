#!/usr/bin/env bash
# Output folders, saved samples and checkpoints under a careful, hostile user (docs/reliability.md):
# a second run into a folder in use is refused at once; a fresh run into an old run's folder is refused
# unless --overwrite; an --overwrite run that fails (here: a file-size limit, as a full disk) leaves
# the old results byte-identical and no temporary file behind; --sample refuses the keys that shape the
# sample and applies the test's own; a corrupt checkpoint is refused before any work; a run describes
# itself and its figures draw every packing.
# Usage: run_folder_guards.sh SHEARBOX CONFIG WORKDIR
set -euo pipefail
bin=$1 config=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
short=(--config "$config" --set protocol.shear_distance=2e-4 --quiet)
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect CODE PATTERN -- command...: exit status and message
  local code=$1 pattern=$2 rc=0; shift 3
  "$@" > out.log 2>&1 || rc=$?
  [ "$rc" -eq "$code" ] || { cat out.log; fail "'$*' exited $rc, expected $code"; }
  grep -qF -- "$pattern" out.log || { cat out.log; fail "'$*' does not say '$pattern'"; }
}
same_tree() { diff -r --exclude=.shearbox.lock "$1" "$2" > /dev/null || fail "$2 differs from $1"; }

"$bin" series "${short[@]}" --out a > /dev/null
cp -a a a.copy

# 1. A fresh run into an old run's folder is refused, and nothing there changes.
expect 2 "already holds files of another run" -- "$bin" series "${short[@]}" --out a
same_tree a.copy a
echo "non-empty folder: refused, unchanged"

# 2. --overwrite under a file-size limit (a disk that fills up): refused writes, old results whole.
rc=0
(ulimit -f 100; "$bin" series "${short[@]}" --set "series.normal_loads=[50.0]" --out a --overwrite > out.log 2>&1) || rc=$?
[ "$rc" -eq 1 ] || { cat out.log; fail "--overwrite under a size limit exited $rc, expected 1"; }
grep -q "File too large" out.log || { cat out.log; fail "the write failure is not named"; }
same_tree a.copy a
[ -z "$(find a -name '*.tmp')" ] || fail "temporary files left in a"
[ -z "$(find a.staging -name '*.tmp' 2>/dev/null)" ] || fail "temporary files left in a.staging"
echo "failed --overwrite: old results byte-identical, no temporary file"

# 3. --overwrite that finishes replaces the old run whole (no old load folder left beside the new summary).
"$bin" series "${short[@]}" --set "series.normal_loads=[50.0]" --out a --overwrite > /dev/null
[ -d a/50 ] && [ ! -e a/100 ] && [ ! -e a.staging ] || fail "--overwrite did not replace the folder whole"
grep -q '"normal_load_N": 50.0' a/summary.json || fail "summary.json is not the new run's"
echo "--overwrite: replaced whole"

# 4. Two runs into one folder at once: the second is refused at once, the first finishes as alone.
"$bin" series "${short[@]}" --out c > c.log 2>&1 &
pid=$!
for _ in $(seq 100); do [ -e c/.shearbox.lock ] && break; sleep 0.05; done
expect 2 "another shearbox run" -- "$bin" series "${short[@]}" --out c
wait $pid || fail "the first of two concurrent runs failed: $(cat c.log)"
cmp a.copy/peaks.csv c/peaks.csv || fail "the first of two concurrent runs differs from a run alone"
cmp a.copy/100/timeseries.csv c/100/timeseries.csv || fail "the first of two concurrent runs differs from a run alone"
echo "concurrent runs: second refused, first identical to a run alone"

# 5. --sample: the keys that shape the sample must match it (refused before any work, naming them) ...
sample=a.copy/samples/seed_7.sample
expect 2 "protocol.dt = 1e-05 (here 5e-06)" -- "$bin" series "${short[@]}" --sample "$sample" --set protocol.dt=5e-6 --out s1
expect 2 "extensions.rolling_resistance = 0.0 (here 0.5)" -- \
  "$bin" series "${short[@]}" --sample "$sample" --set extensions.rolling_resistance=0.5 --out s2
[ ! -e s1 ] && [ ! -e s2 ] || fail "a refused --sample run created its folder"
# ... and the test's own keys apply: the guard, and the shear distance.
expect 1 "above 0.01 x the smaller radius" -- \
  "$bin" series "${short[@]}" --sample "$sample" --set protocol.max_overlap_fraction=0.01 --out s3
"$bin" series "${short[@]}" --sample "$sample" --set protocol.shear_distance=1e-4 --out s4 > /dev/null
python3 - s4/100/timeseries.csv <<'PY' || fail "--sample did not apply protocol.shear_distance"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
x = float(rows[-1]["shear_displacement_m"])
sys.exit(0 if abs(x - 1e-4) < 2e-5 else f"sheared {x} m, asked 1e-4 m")
PY
echo "--sample: sample keys refused by name, test keys applied"

# 6. A corrupt checkpoint is refused before any work, naming the file; stale temporaries are removed.
cp -a a.copy k
python3 - k/100/checkpoint.state <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, "rb").read()); b[len(b) // 2] ^= 0x10; open(p, "wb").write(b)
PY
touch k/100/timeseries.csv.tmp
expect 2 "k/100/checkpoint.state: corrupt shear-test checkpoint file: the payload's CRC-32" -- "$bin" series --resume k --quiet
cp a.copy/100/checkpoint.state k/100/checkpoint.state
"$bin" series --resume k --quiet > /dev/null
[ ! -e k/100/timeseries.csv.tmp ] || fail "a stale temporary file was not removed on --resume"
cmp a.copy/100/timeseries.csv k/100/timeseries.csv || fail "the resumed run differs"
echo "corrupt checkpoint: refused; stale .tmp removed"
# 7. series.threads is every thread the run uses: with 1, no OpenMP team beside it (OMP_NUM_THREADS unset).
env -u OMP_NUM_THREADS "$bin" series "${short[@]}" --set series.threads=1 --out t1 > /dev/null
python3 - t1/summary.json <<'PY' || fail "series.threads = 1 ran more than one thread"
import json, sys
t = json.load(open(sys.argv[1]))["threads"]
sys.exit(0 if t == {"configured": 1, "tests_side_by_side_max": 1, "openmp_threads_per_test_max": 1} else str(t))
PY
echo "threads = 1: one thread in all"

# 8. A run describes itself: version, commit, law, protocol, warnings in summary.json; --version.
python3 - t1/summary.json "$("$bin" --version)" <<'PY' || fail "summary.json does not describe its run"
import json, re, sys
s = json.load(open(sys.argv[1]))
assert re.fullmatch(r"\d+\.\d+\.\d+", s["version"]), s["version"]
assert s["commit"] and s["commit"] in sys.argv[2], (s["commit"], sys.argv[2])
assert s["law"] == "hertz_mindlin" and s["protocol"]["dt_s"] == 1e-5, (s["law"], s["protocol"])
assert any("no peak before the end" in w for w in s["warnings"]), s["warnings"]
PY
echo "summary.json: version, commit, law, protocol, warnings"
# ... and log.txt holds what it printed (the tables too), command.json the command and the build.
grep -q "^Table 2: peak shear force" t1/log.txt && grep -q "sample seed 7" t1/log.txt || fail "log.txt lacks what the run printed"
python3 - t1/command.json "$("$bin" --version)" <<'PY' || fail "command.json does not describe the command"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["command"] == "series" and c["commit"] in sys.argv[2] and c["out"].endswith("/t1"), c
assert "series.threads=1" in c["set"], c["set"]
PY
echo "log.txt and command.json: the run's output and command"

# 9. The figures of a run with several packings draw every packing (they used to show the first only).
"$bin" series "${short[@]}" --seeds 2 --out f2 > /dev/null
for f in shear_force.png dilation.png; do
  [ -s "a.copy/$f" ] && [ -s "f2/$f" ] || fail "$f was not drawn"
  if cmp -s "a.copy/$f" "f2/$f"; then fail "$f of a 2-packing run is the 1-packing run's"; fi
done
grep -q "seed_8/timeseries.csv" f2/plots.gp || fail "the second packing is not in the figures"
echo "figures: every packing drawn"

# 10. Stress axes: the figures in kPa on the Mohr-Coulomb area, the legend's c the summary's in kPa.
"$bin" series "${short[@]}" --set 'series.normal_loads=[50,100]' --set 'output.figure_axes="stress"' --out s2 > /dev/null
grep -q "normal stress \[kPa\]" s2/plots.gp && grep -q "shear stress \[kPa\]" s2/plots.gp || fail "no stress axes in plots.gp"
python3 - s2 <<'PY' || fail "the stress figures do not match summary.json"
import json, math, re, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
g = open(sys.argv[1] + "/plots.gp").read()
mc = s["mohr_coulomb"]
c = float(re.search(r"c = ([0-9.e+-]+) kPa", g).group(1))
assert math.isclose(c, mc["cohesion_Pa"] / 1e3, rel_tol=5e-4), (c, mc["cohesion_Pa"])  # 4 significant digits
k = 1e-3 / mc["area_m2"]
assert "($3*%s)" % re.search(r"\(\$3\*([0-9.e+-]+)\)", g).group(1) in g
assert math.isclose(float(re.search(r"\(\$3\*([0-9.e+-]+)\)", g).group(1)), k, rel_tol=1e-12), k
PY
[ -s s2/mohr_coulomb.png ] || fail "mohr_coulomb.png was not drawn"
echo "figures: stress axes in kPa"
echo PASS
