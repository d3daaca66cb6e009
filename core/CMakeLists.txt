# trackdyn core: one library, one folder per module (README, "What is here").
set(TRACKDYN_ANALYSIS_SOURCES "")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()

add_library(trackdyn_core STATIC
  solver/band_matrix.cpp
  solver/spd_solver.cpp
  track/beam.cpp
  plugin/registry.cpp
  foundation/law_host.cpp
  integrator/schemes.cpp
  integrator/stability.cpp
  integrator/linear_stepper.cpp
  recorder/recorder.cpp
  engine/simulation.cpp
  engine/general_simulation.cpp
  engine/rail_system.cpp
  engine/static_equilibrium.cpp
  engine/contact_coupling.cpp
  input/input_error.cpp
  input/reader.cpp
  scenario/scenario.cpp
  model/build.cpp
  irregularity/irregularity.cpp
  vehicle/static_state.cpp
  vehicle/wheelsets.cpp
  vehicle/half_car.cpp
  vehicle/sprung_mass.cpp
  vehicle/force_signal.cpp
  io/csv_writer.cpp
  io/atomic_dir.cpp
  io/interrupt.cpp
  io/fnv1a.cpp
  io/text.cpp
  io/numeric_csv.cpp
  io/json_file.cpp
  io/gnuplot.cpp
  recorder/standard.cpp
  recorder/sleeper.cpp
  runner/run_study.cpp
  lab/harmonic_test.cpp
  lab/periodic_fit.cpp
  lab/protocol.cpp
  lab/measured_table.cpp
  lab/frf.cpp
  lab/measured_histories.cpp
  lab/measured_columns.cpp
  lab/measured_data.cpp
  fit/law_fit.cpp
  fit/fit_command.cpp
  temperature/shift.cpp
  temperature/shift_keys.cpp
  diagnose/diagnose.cpp
  diagnose/temperature_analysis.cpp
  diagnose/kramers_kronig.cpp
  diagnose/diagnose_figures.cpp
  diagnose/diagnose_command.cpp
  diagnose/hidden_effect.cpp
  diagnose/campaign.cpp
  diagnose/campaign_command.cpp
  sweep/definition.cpp
  sweep/store.cpp
  sweep/schedule.cpp
  sweep/collect.cpp
  sweep/mpi_world.cpp
  sweep/sweep_command.cpp
  io/csv_reader.cpp
  parallel/parallel_for.cpp
  random/rng.cpp
  solver/band_eigen.cpp
  input/keys.cpp
  scenario/scenario_keys.cpp
  ${TRACKDYN_CORE_EXTRA_SOURCES}
  ${TRACKDYN_ANALYSIS_SOURCES})
add_library(trackdyn::core ALIAS trackdyn_core)
# Unity batches (TRACKDYN_UNITY_BUILD, on by default): the core sources share heavy headers and
# template instantiations (Eigen, toml++, fmt), compiled once per batch instead of once per file.
# Sources with their own compile options (the readers under the fuzzers' coverage, the MPI
# source) stay single files. Off for quick incremental edits: -DTRACKDYN_UNITY_BUILD=OFF.
if(TRACKDYN_UNITY_BUILD)
  set_target_properties(trackdyn_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
# The fuzzers' coverage instrumentation (scripts/sanitize.sh sets -fsanitize=fuzzer-no-link) goes
# on the sources the fuzz targets read with only: the scenario, measured-data, io and plugin readers.
# The rest of core runs the unit tests under the sanitizers without the coverage hooks' cost.
set(TRACKDYN_READER_COVERAGE_FLAGS "" CACHE STRING
    "Extra compile flags for the reader sources only (the fuzzers' coverage)")
if(TRACKDYN_READER_COVERAGE_FLAGS)
  separate_arguments(_td_cov UNIX_COMMAND "${TRACKDYN_READER_COVERAGE_FLAGS}")
  file(GLOB _td_reader_sources ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/input/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/plugin/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lab/measured_*.cpp)
  set_source_files_properties(${_td_reader_sources} PROPERTIES COMPILE_OPTIONS "${_td_cov}")
endif()
target_include_directories(trackdyn_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(trackdyn_core PUBLIC
  trackdyn::sdk Eigen3::Eigen Boost::filesystem spdlog::spdlog tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json Ceres::ceres ${CHOLMOD_LIBRARY} ${LAPACK_LIBRARIES} ${CMAKE_DL_LIBS})
target_compile_definitions(trackdyn_core PRIVATE
  TRACKDYN_BUILTIN_PLUGIN_DIR="${TRACKDYN_PLUGIN_OUTPUT_DIR}"
  TRACKDYN_INSTALLED_PLUGIN_SUBDIR="${TRACKDYN_PLUGIN_INSTALL_DIR}"
  TRACKDYN_VERSION="${PROJECT_VERSION}")

# MPI (Debian's OpenMPI) for `mpirun -n N trackdyn sweep ...`; only sweep/mpi_world.cpp uses it,
# and only when an MPI launcher started the process. Without MPI the sweep runs in one process.
option(TRACKDYN_WITH_MPI "Distribute sweeps over MPI ranks when launched by mpirun" ON)
if(TRACKDYN_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(trackdyn_core PRIVATE MPI::MPI_CXX)
  set_source_files_properties(sweep/mpi_world.cpp PROPERTIES COMPILE_DEFINITIONS TRACKDYN_WITH_MPI)
  message(STATUS "trackdyn: sweeps over MPI ${MPI_CXX_VERSION}")
else()
  message(STATUS "trackdyn: no MPI found: `mpirun trackdyn sweep` is refused, --jobs/--shard still work")
endif()
