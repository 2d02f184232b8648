#!/usr/bin/env bash
# The studies quoted in docs/validation.md, each a full paper series (8 mm) with one change:
#   rate_1.66, rate_3.32         shear speed 2x and 4x the paper's 0.83 mm/s (the rate study)
#   bonds_after_consolidation    bonds formed after the normal load instead of after settling
#   disk_fixed_in_x              the loading disk does not move with the upper ring
#   contact_radius_1.3           contact radius 1.3 R (the paper's text) instead of 4/3 R (Table 1)
#   fill_to_rings                fewer spheres (fill porosity 0.55): the settled bed just fills both rings
# The kept results (validation/results/studies/) were measured with the earlier default configuration;
# rerun them with: bash scripts/studies.sh OUTDIR ./build/shearbox --config data/configurations/gravity_fill_plate.toml
# The choices of the paper configuration are studied by scripts/decision_table.sh.
# Usage: bash scripts/studies.sh OUTDIR [SHEARBOX_BINARY [OPTIONS FOR EVERY RUN...]]
set -euo pipefail
out=${1:?usage: scripts/studies.sh OUTDIR [SHEARBOX_BINARY [OPTIONS...]]}
bin=${2:-./build/shearbox}
extra=("${@:3}")
mkdir -p "$out"
run() {
  local name=$1; shift
  echo "== $name: $*"
  "$bin" series --quiet --out "$out/$name" "${extra[@]}" "$@" | sed -n '/Table 2/,/friction angle/p'
}
run rate_1.66 --set protocol.shear_speed=1.66e-3
run rate_3.32 --set protocol.shear_speed=3.32e-3
run bonds_after_consolidation --set bonds.stage=after_consolidation
run disk_fixed_in_x --set protocol.disk_moves_with_ring=false
run contact_radius_1.3 --set bonds.contact_radius_factor=1.3
run fill_to_rings --set particles.fill_porosity=0.55
