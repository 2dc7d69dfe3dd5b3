#!/usr/bin/env bash
# The test job: set up, build, then run the unit and validation tests (label 'slow' is left out;
# run it with: ctest --test-dir build -L slow).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
ctest --test-dir "$root/build" -L "unit|validation" --output-on-failure -j "$(nproc)" "$@"
