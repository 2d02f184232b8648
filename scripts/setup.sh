#!/usr/bin/env bash
# Installs every Debian package the project needs (as root), then configures and builds it in build/.
# Usage: bash scripts/setup.sh        (idempotent; re-running only rebuilds what changed)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake catch2 libeigen3-dev libgsl-dev libbenchmark-dev
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev gnuplot-nox python3
          python3-numpy python3-vtk9 lammps liggghts pybind11-dev python3-pytest python3-dev
          libopenmpi-dev openmpi-bin libxsimd-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
