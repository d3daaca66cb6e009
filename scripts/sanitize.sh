#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (clang), then the
# libFuzzer targets: every corpus input replayed, and a short fuzz run of each target.
#   bash scripts/sanitize.sh [FUZZ_RUNS]     (default 20000 executions per target)
# Uses build-san/ (separate from build/). Long fuzz runs: see README "Robustness".
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-20000}"
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-san" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTRACKDYN_BUILD_BENCH=OFF -DTRACKDYN_BUILD_FUZZ=ON \
  "-DCMAKE_C_FLAGS=$san" "-DCMAKE_CXX_FLAGS=$san -fsanitize=fuzzer-no-link" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined" > /dev/null
ninja -C "$root/build-san" -j 2
# LeakSanitizer stays on; plugins are unloaded at exit, so keep their symbols for reports.
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Not here: the out-of-tree SDK test (system compiler, against build/), clang-format (done in build/)
# and the allocation counter (it replaces malloc, which ASan owns).
ctest --test-dir "$root/build-san" --output-on-failure -j 2 -LE validation -E "sdk_out_of_tree|clang_format|no_allocation_in_step_loop"
for target in scenario measured; do
  bin="$root/build-san/fuzz/fuzz_$target"
  corpus="$root/fuzz/corpus/$target"
  "$bin" -runs=0 "$corpus" 2>&1 | tail -1                       # regression: every corpus input
  work="$(mktemp -d)"
  "$bin" -runs="$runs" -max_len=8192 -seed=1 "$work" "$corpus" 2>&1 | tail -1  # short fuzz run
  rm -rf "$work"
done
echo "sanitize: test suite and fuzz targets clean"
