#!/usr/bin/env bash
# The decision table of docs/validation.md (the paper configuration): the default series (the paper
# configuration) and, one choice changed at a time, the same series; each three packings, the full
# protocol (about 20 minutes each on two cores), then the gated comparison of each with the paper:
#   paper_config                 the default: frictionless deposition to porosity 0.415, disk of spheres,
#                                bonds after settling, disk moving with the ring
#   gravity_fill                 the loose fill settled with the test's friction (porosity ~0.47 in the rings)
#   plate_disk                   a smooth plate instead of the disk of spheres
#   bonds_after_consolidation    bonds formed after the normal load
#   plate_disk_held_in_x         a smooth plate held in x by the frame (a disk of spheres cannot be held)
# Usage: bash scripts/decision_table.sh OUTDIR [SHEARBOX_BINARY [NAME...]]   (names: all by default)
set -euo pipefail
out=${1:?usage: scripts/decision_table.sh OUTDIR [SHEARBOX_BINARY [NAME...]]}
bin=${2:-./build/shearbox}
names=("${@:3}")
[ ${#names[@]} -gt 0 ] || names=(paper_config gravity_fill plate_disk bonds_after_consolidation plate_disk_held_in_x)
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
for name in "${names[@]}"; do
  case "$name" in
    paper_config) args=() ;;
    gravity_fill) args=(--set particles.preparation=gravity_fill) ;;
    plate_disk) args=(--set geometry.disk_face=plate) ;;
    bonds_after_consolidation) args=(--set bonds.stage=after_consolidation) ;;
    plate_disk_held_in_x) args=(--set geometry.disk_face=plate --set protocol.disk_moves_with_ring=false) ;;
    *) echo "decision_table.sh: '$name' is not a known run" >&2; exit 2 ;;
  esac
  echo "== $name: ${args[*]:-(the default)}"
  [ -f "$out/$name/summary.json" ] || "$bin" series --quiet --seeds 3 --out "$out/$name" "${args[@]}" > /dev/null
  python3 "$here/paper_gate.py" "$out/$name" || true
done
