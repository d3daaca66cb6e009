cmake_minimum_required(VERSION 3.25)
project(trackdyn VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Railway wheelset-track dynamic interaction with plugin foundation laws")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRACKDYN_WERROR "Treat warnings as errors" ON)
option(TRACKDYN_BUILD_TESTS "Build the test suite" ON)
option(TRACKDYN_BUILD_BENCH "Build the benchmark programs" ON)
option(TRACKDYN_UNITY_BUILD "Compile core and tests in unity batches (faster full builds)" ON)
option(TRACKDYN_BUILD_FUZZ "Build the libFuzzer targets (clang, see fuzz/CMakeLists.txt)" OFF)
# The time loop is latency bound (banded substitutions, law updates): FMA and wider vectors of
# x86-64-v3 (AVX2 + FMA, any x86 CPU since ~2015) help. Set to "" for a baseline build.
set(TRACKDYN_ARCH_FLAGS "-march=x86-64-v3" CACHE STRING "Architecture flags for trackdyn's own code")

# Warnings as errors for everything trackdyn builds (plugins included).
if(TRACKDYN_ARCH_FLAGS)
  separate_arguments(_td_arch UNIX_COMMAND "${TRACKDYN_ARCH_FLAGS}")
  add_compile_options(${_td_arch})
endif()
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict false positives inside std::string concatenation at -O3 (GCC PR105329).
  add_compile_options(-Wno-restrict)
endif()
if(TRACKDYN_WERROR)
  add_compile_options(-Werror)
endif()

include(GNUInstallDirs)
# Built-in plugin folder: build tree during development, install tree after `cmake --install`.
set(TRACKDYN_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
set(TRACKDYN_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/trackdyn/plugins)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(LAPACK REQUIRED)
find_package(Ceres 2.1 REQUIRED)  # bounded least squares + covariance for `trackdyn fit`
find_library(CHOLMOD_LIBRARY NAMES cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

# Sanitizer build (scripts/sanitize.sh): TRACKDYN_SANITIZE_FLAGS instruments what the sanitizers
# check — core (engines, readers, fits), the plugins (the laws and the SDK adapters compiled into
# them), the command line and the fuzz targets. Test sources are compiled without it (their own
# code is not what is checked) and every executable and module links the sanitizer runtime.
set(TRACKDYN_SANITIZE_FLAGS "" CACHE STRING "Sanitizer compile flags for core, plugins, app and fuzz targets")
if(TRACKDYN_SANITIZE_FLAGS)
  separate_arguments(_td_sanitize UNIX_COMMAND "${TRACKDYN_SANITIZE_FLAGS}")
  add_link_options(${_td_sanitize})
endif()

add_subdirectory(sdk)
get_property(_td_options_before DIRECTORY PROPERTY COMPILE_OPTIONS)
if(TRACKDYN_SANITIZE_FLAGS)
  add_compile_options(${_td_sanitize})  # core, plugins, app (fuzz: fuzz/CMakeLists.txt)
endif()
add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(app)
set_property(DIRECTORY PROPERTY COMPILE_OPTIONS "${_td_options_before}")  # not tests or bench

if(TRACKDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRACKDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TRACKDYN_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRACKDYN_BUILD_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
  endif()
  add_subdirectory(fuzz)
endif()
