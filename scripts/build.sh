#!/usr/bin/env bash
# Configure and build trackdyn (Release) into build/. Safe to rerun (incremental).
#   scripts/build.sh               everything: trackdyn, the plugins, the tests, the benchmarks
#   scripts/build.sh TARGET...     only those CMake targets (and what they need), e.g. the seed
#                                  study's: trackdyn trackdyn_plugin_zener_preload
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${TRACKDYN_JOBS:-2}"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f "$root/build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$root/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release
else
  cmake -S "$root" -B "$root/build" >/dev/null
fi
targets=()
[ "$#" -gt 0 ] && targets=(--target "$@")
cmake --build "$root/build" -j "$jobs" "${targets[@]}"
