#!/usr/bin/env bash
# Configure and build trackdyn (Release) into build/. Safe to rerun (incremental).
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
cmake --build "$root/build" -j "$jobs"
