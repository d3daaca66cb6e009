#!/usr/bin/env bash
# The SDK works out of tree, as sdk/README.md says: install trackdyn into a temporary prefix; write
# plugin projects with `trackdyn plugins new` (the SDK template, and `--from bouc_wen`: a
# rate-independent hysteretic law from the installed examples); build them with find_package(trackdyn
# <ABI>); load them through TRACKDYN_PLUGIN_PATH; run the contract suite on them with their defaults
# (`plugins check`, nothing weakened); use the template in the lab and in a passage. A misspelt
# parameter fails the compile, naming it.
#   test_out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
td="$work/prefix/bin/trackdyn"
# The installed trackdyn finds its own built-in plugins next to it, and the examples are installed.
"$td" plugins | grep -q zener_preload || fail "installed built-ins missing"
[[ -f $work/prefix/share/trackdyn/examples/bouc_wen/bouc_wen.cpp && -f $work/prefix/share/trackdyn/examples/bouc_wen/README.md ]] \
  || fail "the law examples are not installed"
# The package's version is the ABI's: find_package(trackdyn <major>) and (<major>.<minor>) both work,
# and the template asks for exactly the ABI it is written for.
abi_major=$(sed -n 's/^#define TRACKDYN_ABI_MAJOR \([0-9]*\).*/\1/p' "$src/sdk/include/trackdyn/abi.h")
abi_minor=$(sed -n 's/^#define TRACKDYN_ABI_MINOR \([0-9]*\).*/\1/p' "$src/sdk/include/trackdyn/abi.h")
grep -q "find_package(trackdyn $abi_major.$abi_minor REQUIRED)" "$src/sdk/template/CMakeLists.txt" \
  || fail "the template does not ask for find_package(trackdyn $abi_major.$abi_minor REQUIRED)"
mkdir -p "$work/major"  # configure only: no compiler needed
printf 'cmake_minimum_required(VERSION 3.20)\nproject(p LANGUAGES NONE)\nfind_package(trackdyn %s REQUIRED)\n' "$abi_major" \
  > "$work/major/CMakeLists.txt"
cmake -S "$work/major" -B "$work/major/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/major.log" 2>&1 \
  || { cat "$work/major.log"; fail "find_package(trackdyn $abi_major REQUIRED) fails"; }

# The template: `trackdyn plugins new` writes a project that builds, passes the contract suite and
# runs in the lab bench and in a passage as it is.
"$td" plugins new my_pad --dir "$work/my_pad" > /dev/null
cmake -S "$work/my_pad" -B "$work/my_pad/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/tconfigure.log"
cmake --build "$work/my_pad/build" > "$work/tbuild.log"
export TRACKDYN_PLUGIN_PATH="$work/my_pad/build"
"$td" plugins describe my_pad | grep -q "example.my_pad 0.1.0" || fail "template plugin not described"
"$td" plugins check my_pad > "$work/check.log" || { cat "$work/check.log"; fail "template fails the contract suite"; }
grep -q "^PASS" "$work/check.log" || fail "no PASS line from plugins check"
(cd "$work/my_pad" && "$td" lab lab.toml --out lab_out --quiet > /dev/null)
[[ -s $work/my_pad/lab_out/table.csv ]] || fail "template lab run wrote no table"
(cd "$work/my_pad" && "$td" run scenario.toml --out run_out --quiet > /dev/null)
[[ -s $work/my_pad/run_out/run.json ]] || fail "template passage wrote no results"

# A rate-independent hysteretic law out of tree: the installed Bouc-Wen example renamed, built
# against the installed SDK, passing the contract suite with its defaults.
"$td" plugins new oot_hyst --dir "$work/oot_hyst" --from bouc_wen > /dev/null
grep -q 'name = "oot_hyst"' "$work/oot_hyst/oot_hyst.cpp" || fail "--from bouc_wen did not rename the law"
cmake -S "$work/oot_hyst" -B "$work/oot_hyst/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/hconfigure.log"
cmake --build "$work/oot_hyst/build" > "$work/hbuild.log" || { cat "$work/hbuild.log"; fail "the hysteretic law does not build"; }
export TRACKDYN_PLUGIN_PATH="$work/oot_hyst/build"
"$td" plugins check oot_hyst > "$work/hcheck.log" || { cat "$work/hcheck.log"; fail "the out-of-tree hysteretic law fails the contract suite"; }
grep -q "harmonic_stiffness: worst" "$work/hcheck.log" || fail "the hysteretic law's harmonic runs did not run"
grep -q "^PASS" "$work/hcheck.log" || fail "no PASS line for the hysteretic law"

# A misspelt parameter fails the build, naming it (a syntax-only compile of the template's source
# against the installed headers: the check is in the compiler's front end; a declared parameter that
# is never read is refused at load by the in-tree bad-input row plugin_unread_parameter).
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
sed 's/p\.get<"c">()/p.get<"cc">()/' "$work/my_pad/my_pad.cpp" > "$work/typo.cpp"
grep -q 'get<"cc">' "$work/typo.cpp" || fail "could not plant the misspelt parameter"
if "${cxx:-c++}" -std=c++20 -fsyntax-only -I"$work/prefix/include" "$work/typo.cpp" > "$work/typo.log" 2>&1; then
  fail "a misspelt parameter compiled"
fi
grep -q 'schema_does_not_declare_real_parameter<.*"cc"' "$work/typo.log" \
  || { cat "$work/typo.log"; fail "the build error does not name the misspelt parameter"; }
echo "PASS: the template and a Bouc-Wen law from the installed examples build out of tree and pass the contract suite; a misspelt parameter is caught with its name"
