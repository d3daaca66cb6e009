# Built-in foundation-law plugins, one folder each; all land in ${TRACKDYN_PLUGIN_OUTPUT_DIR}.
set(TRACKDYN_BUILTIN_PLUGINS kelvin_voigt zener_preload cubic prony friction_zener fractional_zener zener_extended)
foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
  trackdyn_add_foundation_plugin(${law}
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${law}/${law}.cpp
    OUTPUT_DIRECTORY ${TRACKDYN_PLUGIN_OUTPUT_DIR})
  install(TARGETS trackdyn_plugin_${law} LIBRARY DESTINATION ${TRACKDYN_PLUGIN_INSTALL_DIR})
endforeach()
set(TRACKDYN_BUILTIN_PLUGINS ${TRACKDYN_BUILTIN_PLUGINS} PARENT_SCOPE)
