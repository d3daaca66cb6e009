#!/usr/bin/env bash
# The whole test suite as CI runs it, from a fresh Debian 12 machine: install dependencies, build
# (Release), run the default group (every test not labelled validation: unit tests, plugin
# contract, CLI behaviour, bad-input catalogue, faults, out-of-tree SDK, formatting), then the
# validation cases inside the CI budget (label validation_ci). The rest of the validation group
# runs on demand: ctest --test-dir build -L validation (README, "Tests").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j 2 -LE validation
if ctest --test-dir "$root/build" -N -L validation_ci | grep -q "Total Tests: [1-9]"; then
  ctest --test-dir "$root/build" --output-on-failure -j 2 -L validation_ci
fi
