# trackdyn core: one static library per module (one folder each), declared bottom-up with the
# modules it uses; docs/design.md, "Layers", gives the order and the reasons.
#
# The layers are enforced by the build: no module sees core/ as an include root. Each module's
# sources compile with one include root of their own, ${CMAKE_BINARY_DIR}/core_layers/<module>/,
# which holds a symlink to the module's folder and to the folders of the modules it declares
# (transitively) and nothing else, so `#include "engine/simulation.hpp"` in solver/ is "No such
# file or directory" (tests/layers/: a probe compiled with a module's own flags). A module can only
# declare modules declared before it, so the graph has no cycle. trackdyn::core (every module, and
# core/ as include root) is for what sits above core: the command line, tests, benchmarks, fuzzers.

# What every module compiles and links against: the SDK and the third-party libraries.
add_library(trackdyn_core_external INTERFACE)
target_include_directories(trackdyn_core_external INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(trackdyn_core_external INTERFACE
  trackdyn::sdk Eigen3::Eigen Boost::filesystem spdlog::spdlog tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json Ceres::ceres ${CHOLMOD_LIBRARY} ${LAPACK_LIBRARIES} ${CMAKE_DL_LIBS})

set(TRACKDYN_LAYERS_DIR ${CMAKE_BINARY_DIR}/core_layers)
set(TRACKDYN_CORE_MODULES "")

# trackdyn_module(NAME SOURCES file... DEPENDS module...): the static library trackdyn_NAME
# (alias trackdyn::NAME; an interface library when it has no sources) from NAME/<file>, linked to
# the modules it DEPENDS on, with its include root (above).
function(trackdyn_module name)
  cmake_parse_arguments(PARSE_ARGV 1 M "" "" "SOURCES;DEPENDS")
  set(closure ${name})
  set(dep_targets "")
  foreach(dep IN LISTS M_DEPENDS)
    if(NOT TARGET trackdyn_${dep})
      message(FATAL_ERROR "core module ${name} depends on '${dep}', which is not a module declared before it "
                          "(modules are declared bottom-up: a dependency comes first, so no cycle can form)")
    endif()
    get_property(dep_closure GLOBAL PROPERTY TRACKDYN_MODULE_CLOSURE_${dep})
    list(APPEND closure ${dep_closure})
    list(APPEND dep_targets trackdyn_${dep})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  list(SORT closure)
  set_property(GLOBAL PROPERTY TRACKDYN_MODULE_CLOSURE_${name} ${closure})

  # The include root: the links of the last configure are replaced (a dependency dropped since
  # must not stay visible).
  set(root ${TRACKDYN_LAYERS_DIR}/${name})
  file(MAKE_DIRECTORY ${root})
  file(GLOB stale LIST_DIRECTORIES true ${root}/*)
  if(stale)
    file(REMOVE ${stale})
  endif()
  foreach(m IN LISTS closure)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${m} ${root}/${m} SYMBOLIC)
  endforeach()

  list(TRANSFORM M_SOURCES PREPEND ${name}/)
  if(M_SOURCES)
    add_library(trackdyn_${name} STATIC ${M_SOURCES})
    target_include_directories(trackdyn_${name} PRIVATE ${root})
    target_link_libraries(trackdyn_${name} PUBLIC ${dep_targets} trackdyn_core_external)
    target_compile_definitions(trackdyn_${name} PRIVATE
      TRACKDYN_BUILTIN_PLUGIN_DIR="${TRACKDYN_PLUGIN_OUTPUT_DIR}"
      TRACKDYN_INSTALLED_PLUGIN_SUBDIR="${TRACKDYN_PLUGIN_INSTALL_DIR}"
      TRACKDYN_VERSION="${PROJECT_VERSION}")
    # Unity batches (TRACKDYN_UNITY_BUILD, on by default): a module's sources share heavy headers
    # and template instantiations (Eigen, toml++, fmt), compiled once per batch of 8 instead of
    # once per file. Sources with their own compile options (the readers under the fuzzers'
    # coverage, the MPI source) stay single files. Off for quick incremental edits.
    if(TRACKDYN_UNITY_BUILD)
      set_target_properties(trackdyn_${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
  else()
    add_library(trackdyn_${name} INTERFACE)
    target_link_libraries(trackdyn_${name} INTERFACE ${dep_targets} trackdyn_core_external)
  endif()
  add_library(trackdyn::${name} ALIAS trackdyn_${name})
  set(TRACKDYN_CORE_MODULES ${TRACKDYN_CORE_MODULES} ${name} PARENT_SCOPE)
endfunction()

# Bottom-up. Foundations without trackdyn dependencies first.
trackdyn_module(io SOURCES text.cpp csv_writer.cpp buffered_file.cpp npy.cpp atomic_dir.cpp interrupt.cpp fnv1a.cpp
                          json_file.cpp)
trackdyn_module(solver SOURCES band_matrix.cpp spd_solver.cpp band_eigen.cpp)
trackdyn_module(random SOURCES rng.cpp)
trackdyn_module(parallel SOURCES parallel_for.cpp)
trackdyn_module(analysis SOURCES signal.cpp)
trackdyn_module(contact)
trackdyn_module(vehicle SOURCES static_state.cpp wheelsets.cpp half_car.cpp sprung_mass.cpp force_signal.cpp)
# Input and the pieces every model part is written against.
trackdyn_module(input SOURCES input_error.cpp reader.cpp keys.cpp csv_reader.cpp numeric_csv.cpp DEPENDS io)
trackdyn_module(plugin SOURCES registry.cpp DEPENDS io)
trackdyn_module(integrator SOURCES schemes.cpp stability.cpp linear_stepper.cpp DEPENDS io)
trackdyn_module(track SOURCES beam.cpp DEPENDS solver)
trackdyn_module(temperature SOURCES shift.cpp shift_keys.cpp DEPENDS input io)
trackdyn_module(foundation SOURCES law_host.cpp DEPENDS plugin)
trackdyn_module(recorder SOURCES recorder.cpp standard.cpp sleeper.cpp anti_alias.cpp table_output.cpp
                DEPENDS analysis io track)
trackdyn_module(irregularity SOURCES irregularity.cpp DEPENDS input io random vehicle)
# The time loop, the scenario that configures it and the model built from the scenario.
trackdyn_module(engine SOURCES simulation.cpp general_simulation.cpp contact_coupling.cpp inverse_columns.cpp rail_system.cpp
                              static_equilibrium.cpp
                DEPENDS contact foundation integrator plugin recorder solver track vehicle)
trackdyn_module(scenario SOURCES scenario.cpp scenario_keys.cpp
                DEPENDS contact input integrator io irregularity plugin recorder temperature track vehicle)
trackdyn_module(model SOURCES build.cpp DEPENDS engine scenario vehicle)
# What runs studies, lab tests, fits, sweeps and diagnoses (the commands are in app/).
trackdyn_module(runner SOURCES run_study.cpp
                DEPENDS analysis engine input io model parallel plugin recorder scenario)
trackdyn_module(lab SOURCES harmonic_test.cpp periodic_fit.cpp protocol.cpp measured_table.cpp frf.cpp
                            measured_histories.cpp measured_columns.cpp measured_data.cpp
                DEPENDS foundation input io parallel plugin scenario temperature)
trackdyn_module(fit SOURCES law_fit.cpp DEPENDS io lab plugin random temperature)
trackdyn_module(sweep SOURCES definition.cpp store.cpp schedule.cpp mpi_world.cpp
                DEPENDS input io plugin random scenario)
trackdyn_module(diagnose SOURCES diagnose.cpp temperature_analysis.cpp kramers_kronig.cpp hidden_effect.cpp
                                 campaign.cpp
                DEPENDS fit input io lab plugin random scenario temperature)

# (campaign.cpp and diagnose.cpp each have their own local median(): the campaign's is the upper
# median, the diagnosis' the mean of the middle two; they stay in separate translation units.)
set_source_files_properties(diagnose/campaign.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# Every module, with core/ as include root: for the layers above core.
add_library(trackdyn_core INTERFACE)
add_library(trackdyn::core ALIAS trackdyn_core)
list(TRANSFORM TRACKDYN_CORE_MODULES PREPEND trackdyn_ OUTPUT_VARIABLE _td_module_targets)
target_link_libraries(trackdyn_core INTERFACE ${_td_module_targets})
target_include_directories(trackdyn_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# The fuzzers' coverage instrumentation (scripts/sanitize.sh sets -fsanitize=fuzzer-no-link) goes
# on the sources the fuzz targets read with only: the scenario, measured-data, input, io and plugin
# readers. The rest of core runs the unit tests under the sanitizers without the coverage hooks' cost.
set(TRACKDYN_READER_COVERAGE_FLAGS "" CACHE STRING
    "Extra compile flags for the reader sources only (the fuzzers' coverage)")
if(TRACKDYN_READER_COVERAGE_FLAGS)
  separate_arguments(_td_cov UNIX_COMMAND "${TRACKDYN_READER_COVERAGE_FLAGS}")
  file(GLOB _td_reader_sources ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/input/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/plugin/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lab/measured_*.cpp)
  set_source_files_properties(${_td_reader_sources} PROPERTIES COMPILE_OPTIONS "${_td_cov}")
endif()

# MPI (Debian's OpenMPI) for `mpirun -n N trackdyn sweep ...`; only sweep/mpi_world.cpp uses it,
# and only when an MPI launcher started the process. Without MPI the sweep runs in one process.
option(TRACKDYN_WITH_MPI "Distribute sweeps over MPI ranks when launched by mpirun" ON)
if(TRACKDYN_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(trackdyn_sweep PRIVATE MPI::MPI_CXX)
  set_source_files_properties(sweep/mpi_world.cpp PROPERTIES COMPILE_DEFINITIONS TRACKDYN_WITH_MPI)
  message(STATUS "trackdyn: sweeps over MPI ${MPI_CXX_VERSION}")
else()
  message(STATUS "trackdyn: no MPI found: `mpirun trackdyn sweep` is refused, --jobs/--shard still work")
endif()
