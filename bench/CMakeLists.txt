# Benchmark programs (built with the project, not part of the tests). See bench/RESULTS.md.
add_executable(bench_passage bench_passage.cpp)
target_link_libraries(bench_passage PRIVATE trackdyn::core)
target_compile_definitions(bench_passage PRIVATE TRACKDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
  add_dependencies(bench_passage trackdyn_plugin_${law})
endforeach()
