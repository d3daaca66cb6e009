# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DTRACKDYN_BUILD_FUZZ=ON \
#     -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fsanitize=fuzzer-no-link"
# (scripts/fuzz.sh does this, runs the corpus regression and a short fuzz run).
foreach(target IN ITEMS fuzz_scenario fuzz_measured)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE trackdyn::core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
    add_dependencies(${target} trackdyn_plugin_${law})
  endforeach()
endforeach()
