#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: install dependencies, build, run every
# test (unit tests, plugin contract, CLI behaviour, then the validation group) with ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j 2 -LE validation
if ctest --test-dir "$root/build" -N -L validation | grep -q "Total Tests: [1-9]"; then
  ctest --test-dir "$root/build" --output-on-failure -j 2 -L validation
fi
