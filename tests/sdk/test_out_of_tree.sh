#!/usr/bin/env bash
# The SDK works out of tree: install trackdyn into a temporary prefix, build the example plugin
# with find_package(trackdyn), load it through TRACKDYN_PLUGIN_PATH and describe it.
#   test_out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src/sdk/examples/linear_spring" -B "$work/plugin" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/plugin" > "$work/build.log"
test -f "$work/plugin/trackdyn_linear_spring.so" || { echo "FAIL: plugin not built"; exit 1; }
out="$(TRACKDYN_PLUGIN_PATH="$work/plugin" "$work/prefix/bin/trackdyn" plugins describe linear_spring)"
echo "$out"
grep -q "example.linear_spring 0.1.0" <<<"$out" || { echo "FAIL: plugin id/version not shown"; exit 1; }
grep -q "unilateral" <<<"$out" || { echo "FAIL: schema not shown"; exit 1; }
# The installed trackdyn finds its own built-in plugins next to it.
"$work/prefix/bin/trackdyn" plugins | grep -q zener_preload || { echo "FAIL: installed built-ins missing"; exit 1; }
echo "PASS: out-of-tree plugin built with find_package(trackdyn) and loaded"
