# The SDK: the only thing a plugin compiles against (plain-C ABI header + header-only C++ layer).
add_library(trackdyn_sdk INTERFACE)
add_library(trackdyn::sdk ALIAS trackdyn_sdk)
target_include_directories(trackdyn_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(trackdyn_sdk INTERFACE cxx_std_20)
set_target_properties(trackdyn_sdk PROPERTIES EXPORT_NAME sdk)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/TrackdynPlugin.cmake)

# Installable CMake package: find_package(trackdyn 1.2) for out-of-tree plugins. The package's version
# is the plugin ABI's (read from abi.h), not the program's: what a plugin needs is the ABI, and a
# plugin built against 1.x loads in every trackdyn of ABI major 1 and minor >= x (SameMajorVersion).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/trackdyn/abi.h _td_abi REGEX "^#define TRACKDYN_ABI_M(AJOR|INOR) ")
string(REGEX REPLACE ".*TRACKDYN_ABI_MAJOR ([0-9]+).*" "\\1" TRACKDYN_ABI_MAJOR "${_td_abi}")
string(REGEX REPLACE ".*TRACKDYN_ABI_MINOR ([0-9]+).*" "\\1" TRACKDYN_ABI_MINOR "${_td_abi}")
set(TRACKDYN_ABI_VERSION ${TRACKDYN_ABI_MAJOR}.${TRACKDYN_ABI_MINOR} PARENT_SCOPE)
include(CMakePackageConfigHelpers)
install(TARGETS trackdyn_sdk EXPORT trackdynTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT trackdynTargets NAMESPACE trackdyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
configure_package_config_file(cmake/trackdynConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/trackdynConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/trackdynConfigVersion.cmake
  VERSION ${TRACKDYN_ABI_MAJOR}.${TRACKDYN_ABI_MINOR}.0 COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/trackdynConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/trackdynConfigVersion.cmake
  cmake/TrackdynPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
