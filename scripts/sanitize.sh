#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (CMake preset "sanitize",
# folder build-sanitize/) and runs the verification tests and the golden shear-box run under them.
# Run after scripts/setup.sh (which installs the packages). Any sanitizer report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset sanitize > /dev/null
cmake --build build-sanitize -j "$(nproc)" --target verification_tests shearbox validation_tests example_law
ctest --preset sanitize
