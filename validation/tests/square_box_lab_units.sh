#!/usr/bin/env bash
# A square box in laboratory units, end to end (docs/user-guide.md): `shearbox synth` makes curves with a
# hidden box friction on a 32 x 32 mm box, scripts/to_lab_units.py writes them as a laboratory would
# (one file per stage, kPa and mm), and `shearbox diagnose` reads both files back with the box's
# configuration. Gated: the hidden effect named, its value within 20 % and inside the reported ci95 (which
# contains the fit's own interval and says how it was made), the chosen effect set holding it, and the
# curve parts reported for both loads (with the dilation the files carry), on diagnose's default protocol.
set -euo pipefail
shearbox=$1 data=$2 scripts=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work"
cfg=$data/configurations/square_small.toml
"$shearbox" synth --config "$cfg" --loads 50,100 --effect box_friction=0.06 --seed 31 --noise 0.01 --out synth.csv
python3 "$scripts/to_lab_units.py" synth.csv --area 1.024e-3 --out-prefix stage_
"$shearbox" diagnose --measured stage_100N.csv stage_50N.csv --config "$cfg" --packings 3 --json d.json
python3 - <<'PY'
import json, sys
d = json.load(open("d.json"))
truth = 0.06
p = d["parameter"]
print("named", d["effect"], p)
ok = d["effect"] == "box_friction" and abs(p["value"] / truth - 1) <= 0.2 and p["ci95"][0] <= truth <= p["ci95"][1]
# the interval says how it was made; the effect sets hold the chosen one, which contains the hidden effect
ok = ok and p["ci_method"] == "profile_likelihood+packing_refits" and p["ci95"][0] <= p["ci95_fit"][0] <= p["ci95_fit"][1] <= p["ci95"][1]
chosen = [e for e in d["effects"] if e["chosen"]]
print("effect set", d["effect_set"], "of", len(d["effects"]), "sets")
ok = ok and len(chosen) == 1 and chosen[0]["names"] == d["effect_set"] and "box_friction" in d["effect_set"]
# diagnose's default protocol (--protocol fast), said in the JSON
print("protocol", d.get("protocol_profile"))
ok = ok and d.get("protocol_profile") == "fast"
parts = d["curve_parts"]
ok = ok and [c["normal_load_N"] for c in parts] == [50.0, 100.0] and all(c["dilation"]["measured_m"] is not None for c in parts)
for c in parts:
    print(c["normal_load_N"], "N: stiffness", round(c["initial_stiffness"]["relative_error"], 3), "peak", round(c["peak"]["relative_error"], 3))
sys.exit(0 if ok else 1)
PY
