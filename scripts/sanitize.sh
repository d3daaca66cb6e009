#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (clang), then the libFuzzer
# targets: every corpus input replayed, and a short fuzz run of each target.
#   bash scripts/sanitize.sh [FUZZ_RUNS]     (default 20000 executions per target)
# Uses build-san/ (separate from build/). Long fuzz runs: see README "Sanitizers and fuzzing".
#
# What is instrumented: every core module (engines, readers, fits), the commands (trackdyn_app,
# app/commands and app/figures: the unit tests link them), the plugins (the laws and the SDK
# adapters compiled into them) and the fuzz targets (the trackdyn executable is not built here: its
# process tests run in the Release pass). The unit tests are not compiled
# again: the Release build's test objects (build/, scripts/test.sh; brought up to date here) are
# linked against the instrumented core and commands with the sanitizer runtime, and find the instrumented
# plugins through TRACKDYN_TEST_BUILTIN_PLUGIN_DIR / TRACKDYN_TEST_PLUGIN_DIR
# (tests/support/build_paths.hpp). Their own code is not what is checked.
# Not built: the benchmarks, the validation group and the allocation test.
# What runs: every doctest unit test (core, readers, laws, SDK adapters, engines, fits). Not run
# here (they run in build/ by scripts/test.sh): the command-line process tests (label cli: exit
# codes, messages, signals; the code they drive is the code the unit tests and fuzzers cover), the
# out-of-tree SDK build (system compiler), clang-format, and the malloc-counting allocation test
# (it replaces malloc, which ASan owns).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-20000}"
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O1 with line tables: the optimisation ASan's documentation recommends, and line numbers in every
# report, at a fraction of -O2 -g's compile time. The fuzzers' coverage hooks go on the readers only.
# The Release build's test objects, current (a no-op after scripts/test.sh).
if [ ! -f "$root/build/CMakeCache.txt" ]; then bash "$root/scripts/build.sh"; fi
cmake --build "$root/build" -j 2 --target trackdyn_tests
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-san" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  -DTRACKDYN_BUILD_BENCH=OFF -DTRACKDYN_BUILD_VALIDATION=OFF -DTRACKDYN_BUILD_FUZZ=ON \
  "-DTRACKDYN_TEST_OBJECTS_FROM=$root/build" \
  "-DTRACKDYN_READER_COVERAGE_FLAGS=-fsanitize=fuzzer-no-link" \
  "-DTRACKDYN_SANITIZE_FLAGS=$san" > /dev/null
# Only what runs here: the unit-test executable (with the plugins and test plugins it depends on)
# and the fuzz targets; the command line's process tests run in the Release pass.
ninja -C "$root/build-san" -j 2 trackdyn_tests fuzz_scenario fuzz_measured
# LeakSanitizer stays on. Fast (frame-pointer) unwinding on malloc: every allocation records its
# stack cheaply (the code keeps frame pointers); a leak in a plugin unloaded at exit is still
# reported, with the plugin's frames as module offsets.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Run in the Release pass only: the passages that repeat, at several sizes, what the other engine
# tests cover (each 40-300 s under ASan, 1-8 s in Release).
release_only="fixed-matrix iteration matches a fully converged Newton|engine irregularity: a long smooth dip|engine irregularity: a cosine dip|passage converges in the (time step|mesh)"
TRACKDYN_TEST_BUILTIN_PLUGIN_DIR="$root/build-san/plugins" TRACKDYN_TEST_PLUGIN_DIR="$root/build-san/tests/test_plugins" \
  ctest --test-dir "$root/build-san" --output-on-failure -j 2 -L unit -LE "cli|sdk|format|alloc" -E "$release_only"
for target in scenario measured; do
  bin="$root/build-san/fuzz/fuzz_$target"
  corpus="$root/fuzz/corpus/$target"
  "$bin" -runs=0 "$corpus" 2>&1 | tail -1                       # regression: every corpus input
  work="$(mktemp -d)"
  "$bin" -runs="$runs" -max_len=8192 -seed=1 "$work" "$corpus" 2>&1 | tail -1  # short fuzz run
  rm -rf "$work"
done
echo "sanitize: unit tests and fuzz targets clean"
