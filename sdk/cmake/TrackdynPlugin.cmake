# trackdyn_add_foundation_plugin(<name> SOURCES <file>... [OUTPUT_DIRECTORY <dir>])
#
# Builds a foundation-law plugin: a MODULE library named trackdyn_<name>.so that links only the
# trackdyn SDK (header-only), exports only its entry point and is placed where trackdyn finds it
# (OUTPUT_DIRECTORY, default: the current binary dir; point TRACKDYN_PLUGIN_PATH at it).
function(trackdyn_add_foundation_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "trackdyn_add_foundation_plugin(${name}): SOURCES is required")
  endif()
  set(target trackdyn_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE trackdyn::sdk)
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "trackdyn_${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  endif()
endfunction()
