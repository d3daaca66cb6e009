# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-san -DTRACKDYN_BUILD_FUZZ=ON \
#     -DTRACKDYN_SANITIZE_FLAGS="-fsanitize=address,undefined" \
#     -DTRACKDYN_READER_COVERAGE_FLAGS=-fsanitize=fuzzer-no-link
# (scripts/sanitize.sh does this, runs the corpus regression and a short fuzz run).
foreach(target IN ITEMS fuzz_scenario fuzz_measured)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE trackdyn::core)
  target_compile_options(${target} PRIVATE ${_td_sanitize} -fsanitize=fuzzer-no-link)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
    add_dependencies(${target} trackdyn_plugin_${law})
  endforeach()
endforeach()
