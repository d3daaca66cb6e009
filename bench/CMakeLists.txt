# Benchmark programs (built with the project, not part of the tests). See bench/RESULTS.md.
add_executable(bench_passage bench_passage.cpp)
target_link_libraries(bench_passage PRIVATE trackdyn::core)
target_compile_definitions(bench_passage PRIVATE TRACKDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
  add_dependencies(bench_passage trackdyn_plugin_${law})
endforeach()

# Success rate of the diagnosis on synthetic campaigns with hidden effects (README: "Diagnose").
add_executable(bench_diagnose bench_diagnose.cpp)
target_link_libraries(bench_diagnose PRIVATE trackdyn::core)
foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
  add_dependencies(bench_diagnose trackdyn_plugin_${law})
endforeach()
