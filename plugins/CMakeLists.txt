# Built-in foundation-law plugins, one folder each; all land in ${TRACKDYN_PLUGIN_OUTPUT_DIR}.
set(TRACKDYN_BUILTIN_PLUGINS kelvin_voigt zener_preload cubic prony friction_zener fractional_zener zener_extended
    bouc_wen)
foreach(law IN LISTS TRACKDYN_BUILTIN_PLUGINS)
  trackdyn_add_foundation_plugin(${law}
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${law}/${law}.cpp
    OUTPUT_DIRECTORY ${TRACKDYN_PLUGIN_OUTPUT_DIR})
  install(TARGETS trackdyn_plugin_${law} LIBRARY DESTINATION ${TRACKDYN_PLUGIN_INSTALL_DIR})
  # The law's source, README, lab protocol and passage, installed as an example to start from
  # (`trackdyn plugins new NAME --from LAW`, sdk/README.md).
  set(_td_example ${CMAKE_CURRENT_SOURCE_DIR}/${law}/${law}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/${law}/README.md)
  foreach(_f lab.toml passage.toml)
    if(EXISTS ${PROJECT_SOURCE_DIR}/scenarios/laws/${law}/${_f})
      list(APPEND _td_example ${PROJECT_SOURCE_DIR}/scenarios/laws/${law}/${_f})
    endif()
  endforeach()
  install(FILES ${_td_example} DESTINATION ${CMAKE_INSTALL_DATADIR}/trackdyn/examples/${law})
endforeach()
set(TRACKDYN_BUILTIN_PLUGINS ${TRACKDYN_BUILTIN_PLUGINS} PARENT_SCOPE)
