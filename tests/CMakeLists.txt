# The built-in laws (one per plugin, named like its folder), sorted as the registry lists them.
set(TRACKDYN_BUILTIN_LAWS_SORTED ${TRACKDYN_BUILTIN_PLUGINS})
list(SORT TRACKDYN_BUILTIN_LAWS_SORTED)
list(LENGTH TRACKDYN_BUILTIN_LAWS_SORTED TRACKDYN_BUILTIN_LAW_COUNT)
list(JOIN TRACKDYN_BUILTIN_LAWS_SORTED " " TRACKDYN_BUILTIN_LAWS_SORTED)
# trackdyn tests (doctest, run by ctest). Every test_*.cpp below tests/ joins the unit-test
# executable; files under tests/validation/ form the longer "validation" group.
find_package(doctest REQUIRED)
include(${doctest_DIR}/doctest.cmake)

file(GLOB_RECURSE TRACKDYN_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
list(FILTER TRACKDYN_UNIT_TESTS EXCLUDE REGEX "/(validation|benchmarks)/")
file(GLOB TRACKDYN_VALIDATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/test_*.cpp)

# Test plugins: deliberately broken ones for the loader tests, built into their own folder so
# the normal search path never sees them.
set(TRACKDYN_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/CMakeLists.txt)
  add_subdirectory(plugins)
endif()

# The doctest main, compiled once for every test executable.
add_library(trackdyn_doctest_main OBJECT main.cpp)
target_link_libraries(trackdyn_doctest_main PRIVATE doctest::doctest)

# Unity batches: the test sources share heavy headers (doctest, Eigen, core), parsed once per
# batch of TRACKDYN_UNITY_BATCH files instead of once per file. The law tests each define their
# own small helpers under common names (Params, psi, print_report) and stay single files.
set(TRACKDYN_UNITY_BATCH 8)
file(GLOB TRACKDYN_SINGLE_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/laws/test_*.cpp)
# (the tests of loads, initial states and zones too: they keep the batches as they were, so no two
# files' anonymous helpers of the same name meet in one batch)
list(APPEND TRACKDYN_SINGLE_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_initial_state.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_point_forces.cpp ${CMAKE_CURRENT_SOURCE_DIR}/recorder/test_summary.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/scenario/test_load_keys.cpp)

# The sanitizer pass (scripts/sanitize.sh) links the unit-test executable from another build's
# test objects (the Release build's, compiled once) against this build's instrumented core; the
# objects find this build's plugins through the environment that sanitize.sh sets
# (TRACKDYN_TEST_BUILTIN_PLUGIN_DIR, TRACKDYN_TEST_PLUGIN_DIR: tests/support/build_paths.hpp).
set(TRACKDYN_TEST_OBJECTS_FROM "" CACHE PATH
    "Build folder whose trackdyn_tests objects to link instead of compiling the test sources")

function(trackdyn_test_executable name)
  set(sources ${ARGN})
  set(main_object $<TARGET_OBJECTS:trackdyn_doctest_main>)
  if(TRACKDYN_TEST_OBJECTS_FROM AND name STREQUAL "trackdyn_tests")
    # That build's objects: the single files by name, the unity batches (below) by number, in
    # the order CMake forms them (consecutive runs of the batch size over the listed sources).
    set(dir ${TRACKDYN_TEST_OBJECTS_FROM}/tests/CMakeFiles/trackdyn_tests.dir)
    load_cache(${TRACKDYN_TEST_OBJECTS_FROM} READ_WITH_PREFIX from_ TRACKDYN_UNITY_BUILD)
    set(objects "")
    set(batched 0)
    foreach(src IN LISTS sources)
      if(src IN_LIST TRACKDYN_SINGLE_TESTS OR NOT from_TRACKDYN_UNITY_BUILD)
        file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
        list(APPEND objects ${dir}/${rel}.o)
      else()
        math(EXPR batched "${batched} + 1")
      endif()
    endforeach()
    math(EXPR batches "(${batched} + ${TRACKDYN_UNITY_BATCH} - 1) / ${TRACKDYN_UNITY_BATCH}")
    if(batches GREATER 0)
      math(EXPR last "${batches} - 1")
      foreach(k RANGE ${last})
        list(APPEND objects ${dir}/Unity/unity_${k}_cxx.cxx.o)
      endforeach()
    endif()
    set(main_object ${TRACKDYN_TEST_OBJECTS_FROM}/tests/CMakeFiles/trackdyn_doctest_main.dir/main.cpp.o)
    foreach(obj IN LISTS objects main_object)
      if(NOT EXISTS ${obj})
        message(FATAL_ERROR "TRACKDYN_TEST_OBJECTS_FROM: ${obj} is missing; build that folder's trackdyn_tests first")
      endif()
    endforeach()
    set_source_files_properties(${objects} ${main_object} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
    set(sources ${objects})
  endif()
  add_executable(${name} ${main_object} ${sources})
  if(NOT TRACKDYN_TEST_OBJECTS_FROM)
    # The heavy headers every test includes, parsed once per executable (precompiled), and the
    # test code itself at -O1: the code under test is core's, at the build's optimisation.
    target_precompile_headers(${name} PRIVATE <doctest/doctest.h> <Eigen/Dense> <nlohmann/json.hpp>
                              <toml++/toml.h> <spdlog/spdlog.h> <filesystem> <string> <vector>)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE trackdyn::app doctest::doctest)
  target_compile_options(${name} PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/support/build_paths.hpp)
  target_compile_definitions(${name} PRIVATE
    TRACKDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRACKDYN_COMPILED_TEST_PLUGIN_DIR="${TRACKDYN_TEST_PLUGIN_DIR}"
    TRACKDYN_COMPILED_BUILTIN_PLUGIN_DIR="${TRACKDYN_PLUGIN_OUTPUT_DIR}"
    TRACKDYN_COMPILED_CLI="$<TARGET_FILE:trackdyn>"
    TRACKDYN_BUILTIN_LAWS="${TRACKDYN_BUILTIN_LAWS_SORTED}"
    TRACKDYN_BUILTIN_LAW_COUNT=${TRACKDYN_BUILTIN_LAW_COUNT})
  if(TRACKDYN_TEST_OBJECTS_FROM)
    add_dependencies(${name} ${TRACKDYN_TEST_PLUGIN_TARGETS})  # the CLI tests run in the other build
  else()
    add_dependencies(${name} trackdyn ${TRACKDYN_TEST_PLUGIN_TARGETS})
  endif()
  foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
    add_dependencies(${name} trackdyn_plugin_${law})
  endforeach()
endfunction()

trackdyn_test_executable(trackdyn_tests ${TRACKDYN_UNIT_TESTS})
if(NOT TRACKDYN_TEST_OBJECTS_FROM AND TRACKDYN_UNITY_BUILD)
  set_target_properties(trackdyn_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${TRACKDYN_UNITY_BATCH})
  set_source_files_properties(${TRACKDYN_SINGLE_TESTS} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
doctest_discover_tests(trackdyn_tests PROPERTIES LABELS "unit")
# ctest cuts a test name at ';' (a CMake list separator) and then runs a filter that matches no
# case, which passes: no test case may have one in its name.
add_test(NAME test_names
         COMMAND bash -c "! $<TARGET_FILE:trackdyn_tests> --list-test-cases --no-version | grep ';'")
set_tests_properties(test_names PROPERTIES LABELS "unit")

# The validation group: long runs, on demand (ctest -L validation). CI runs only the cases named
# "validation_ci: ..." (label validation_ci), within the budget stated in the README's test
# section; every other case is named "validation: ...". A check refuses any other name, so no
# case goes undiscovered. Labels are regular expressions to ctest: "validation_ci" is also in
# -L validation and -LE validation. (doctest_discover_tests takes one label: a list reaches
# set_tests_properties as separate arguments and shifts every property after it.)
option(TRACKDYN_BUILD_VALIDATION "Build the validation group (long runs)" ON)
if(TRACKDYN_VALIDATION_TESTS AND TRACKDYN_BUILD_VALIDATION)
  trackdyn_test_executable(trackdyn_validation ${TRACKDYN_VALIDATION_TESTS})
  doctest_discover_tests(trackdyn_validation TEST_SPEC "validation: *" PROPERTIES LABELS "validation"
                         TEST_LIST trackdyn_validation_on_demand)
  doctest_discover_tests(trackdyn_validation TEST_SPEC "validation_ci: *" PROPERTIES LABELS "validation_ci"
                         TEST_LIST trackdyn_validation_in_ci)
  add_test(NAME validation_names
           COMMAND bash -c "! $<TARGET_FILE:trackdyn_validation> --list-test-cases --no-version | grep -v '^\\[doctest\\]' | grep -v '^=*$' | grep -Ev '^validation(_ci)?: '")
  set_tests_properties(validation_names PROPERTIES LABELS "unit")
endif()

# Command-line behaviour (exit codes, messages, no partial results), as a user meets it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:trackdyn>
           ${PROJECT_SOURCE_DIR} ${TRACKDYN_TEST_PLUGIN_DIR})
  # (COST: ctest -j starts the longest tests first, even on a fresh clone without timing data, so
  # the 75 s of this script do not run alone at the end of the suite)
  set_tests_properties(cli PROPERTIES LABELS "unit;cli" COST 1000)
endif()

# `trackdyn sweep`: serial, pool, mpirun -n 2 and shards give the same cases; kill and resume;
# failing cases reported; bad input refused.
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:trackdyn>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sweep PROPERTIES LABELS "unit;cli" COST 500 ENVIRONMENT "TRACKDYN_PLUGIN_PATH=")

# The catalogue of bad inputs (tests/bad_inputs/catalogue.toml): every row's exit code, one-line
# message and no results left behind; docs/bad-inputs.md must be what the catalogue generates.
find_package(Python3 3.11 COMPONENTS Interpreter REQUIRED)
add_test(NAME bad_inputs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/catalogue.py check
         $<TARGET_FILE:trackdyn> ${PROJECT_SOURCE_DIR} ${TRACKDYN_TEST_PLUGIN_DIR})
set_tests_properties(bad_inputs PROPERTIES LABELS "unit;cli")

# The benchmark rows (tests/benchmarks/): the field's benchmark cases against closed forms and
# independent solutions. Each row is two cases: "validation_ci: benchmark: ..." (the stated run
# against its reference and tolerances; label validation_ci_benchmark: in CI, within its budget)
# and "validation: benchmark: ..., convergence" (the same with twice the element length and twice
# the time step; label validation_benchmark, on demand). Each writes its measured result to the
# results folder; benchmarks_report (on demand, with the whole group: ctest -L benchmark) then
# requires docs/benchmarks.md to be what tests/benchmarks/report.py makes of them.
file(GLOB TRACKDYN_BENCHMARK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/test_*.cpp)
# (built with the validation group: TRACKDYN_BUILD_VALIDATION)
if(TRACKDYN_BENCHMARK_TESTS AND TRACKDYN_BUILD_VALIDATION)
  set(TRACKDYN_BENCHMARK_RESULTS ${CMAKE_CURRENT_BINARY_DIR}/benchmarks/results)
  trackdyn_test_executable(trackdyn_benchmarks ${TRACKDYN_BENCHMARK_TESTS})
  if(TRACKDYN_UNITY_BUILD)  # one batch: the rows share the engine, the references and doctest
    set_target_properties(trackdyn_benchmarks PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  doctest_discover_tests(trackdyn_benchmarks TEST_SPEC "validation_ci: benchmark: *"
                         PROPERTIES LABELS "validation_ci_benchmark" FIXTURES_SETUP benchmark_results
                         ENVIRONMENT "TRACKDYN_BENCHMARK_RESULTS=${TRACKDYN_BENCHMARK_RESULTS}"
                         TEST_LIST trackdyn_benchmarks_in_ci)
  doctest_discover_tests(trackdyn_benchmarks TEST_SPEC "validation: benchmark: *"
                         PROPERTIES LABELS "validation_benchmark" FIXTURES_SETUP benchmark_results
                         ENVIRONMENT "TRACKDYN_BENCHMARK_RESULTS=${TRACKDYN_BENCHMARK_RESULTS}"
                         TEST_LIST trackdyn_benchmarks_on_demand)
  add_test(NAME benchmark_names
           COMMAND bash -c "! $<TARGET_FILE:trackdyn_benchmarks> --list-test-cases --no-version | grep -v '^\\[doctest\\]' | grep -v '^=*$' | grep -Ev '^validation(_ci)?: benchmark: '")
  add_test(NAME benchmarks_report
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/report.py check
                   ${TRACKDYN_BENCHMARK_RESULTS} $<TARGET_FILE:trackdyn_benchmarks>)
  set_tests_properties(benchmark_names PROPERTIES LABELS "unit")
  set_tests_properties(benchmarks_report PROPERTIES LABELS "validation_benchmark" FIXTURES_REQUIRED benchmark_results)
endif()

# The layers are enforced by the build (core/CMakeLists.txt, docs/design.md "Layers"): a probe
# compiled with a module's own include root and flags compiles with a header of a module it
# declares and fails ("no such file") with one of a module it does not declare. The probes are
# built by the test (not by `all`); one at a time, as they run the build tool in this build folder.
set(TRACKDYN_LAYER_PROBE_DIR ${CMAKE_CURRENT_BINARY_DIR}/layer_probes)
function(trackdyn_layer_probe module allowed forbidden)
  foreach(kind allowed forbidden)
    set(target trackdyn_layer_probe_${module}_${kind})
    set(src ${TRACKDYN_LAYER_PROBE_DIR}/${target}.cpp)
    file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${${kind}}\"\n")
    add_library(${target} OBJECT EXCLUDE_FROM_ALL ${src})
    # Exactly what the module's own sources compile with: its include root, options, definitions
    # and its dependencies' usage requirements.
    target_include_directories(${target} PRIVATE $<TARGET_PROPERTY:trackdyn_${module},INCLUDE_DIRECTORIES>)
    target_compile_options(${target} PRIVATE $<TARGET_PROPERTY:trackdyn_${module},COMPILE_OPTIONS>)
    target_compile_definitions(${target} PRIVATE $<TARGET_PROPERTY:trackdyn_${module},COMPILE_DEFINITIONS>)
    target_link_libraries(${target} PRIVATE $<TARGET_PROPERTY:trackdyn_${module},LINK_LIBRARIES>)
  endforeach()
  add_test(NAME "layers: ${module} cannot include ${forbidden}"
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DMODULE=${module} -DALLOWED=${allowed}
                   -DFORBIDDEN=${forbidden} -DPROBE_DIR=${TRACKDYN_LAYER_PROBE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/probe.cmake)
  set_tests_properties("layers: ${module} cannot include ${forbidden}" PROPERTIES LABELS "unit;layers"
                       RESOURCE_LOCK build_tool)
endfunction()
# A module above (solver must not see the time loop), and the cycle that was broken: input reads
# with io's text helpers, so io must not see input.
trackdyn_layer_probe(track solver/band_matrix.hpp engine/simulation.hpp)
trackdyn_layer_probe(io io/text.hpp input/input_error.hpp)
trackdyn_layer_probe(solver solver/band_matrix.hpp engine/simulation.hpp)

# Nothing lost: SIGINT/SIGTERM during every writer command, a full disk, an unwritable output, a
# plugin whose destructor throws, and a rerun from the scenario copy that run.json names.
add_test(NAME faults COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/faults/test_faults.py
         $<TARGET_FILE:trackdyn> ${PROJECT_SOURCE_DIR} ${TRACKDYN_TEST_PLUGIN_DIR})
set_tests_properties(faults PROPERTIES LABELS "unit;cli" COST 500)

# The SDK out of tree: install, build the template (trackdyn plugins new) with find_package(trackdyn).
add_test(NAME sdk_out_of_tree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk/test_out_of_tree.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk_out_of_tree PROPERTIES LABELS "unit;sdk")

# Formatting is part of the code standard: every C/C++ source must match .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND bash -c "cd '${PROJECT_SOURCE_DIR}' && git ls-files '*.cpp' '*.hpp' '*.h' | xargs '${CLANG_FORMAT}' --dry-run --Werror"
           )
  set_tests_properties(clang_format PROPERTIES LABELS "unit;format")
endif()

# No allocation in the step loop (counts operator new in its own executable; not in the sanitizer
# pass, whose allocator ASan owns).
if(NOT TRACKDYN_TEST_OBJECTS_FROM)
  add_executable(trackdyn_alloc_test alloc/alloc_main.cpp)
  target_include_directories(trackdyn_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(trackdyn_alloc_test PRIVATE trackdyn::core doctest::doctest)
  target_compile_definitions(trackdyn_alloc_test PRIVATE TRACKDYN_BUILTIN_PLUGIN_DIR="${TRACKDYN_PLUGIN_OUTPUT_DIR}")
  add_dependencies(trackdyn_alloc_test trackdyn_plugin_zener_preload)
  add_test(NAME no_allocation_in_step_loop COMMAND trackdyn_alloc_test)
  set_tests_properties(no_allocation_in_step_loop PROPERTIES LABELS "unit;alloc")
endif()
