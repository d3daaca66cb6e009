# The plugin template (sdk/template/) is embedded in the executable for `trackdyn plugins new`.
set(_td_template_dir ${PROJECT_SOURCE_DIR}/sdk/template)
set(_td_template_files CMakeLists.txt my_law.cpp lab.toml scenario.toml README.md)
set(TRACKDYN_TEMPLATE_ENTRIES "")
list(LENGTH _td_template_files TRACKDYN_TEMPLATE_COUNT)
foreach(_f IN LISTS _td_template_files)
  file(READ ${_td_template_dir}/${_f} _content)
  string(APPEND TRACKDYN_TEMPLATE_ENTRIES "    {\"${_f}\", R\"td_tpl(${_content})td_tpl\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_td_template_dir}/${_f})
endforeach()
configure_file(template_files.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/template_files.hpp @ONLY)

add_executable(trackdyn main.cpp plugin_commands.cpp)
target_include_directories(trackdyn PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(trackdyn PRIVATE trackdyn::core CLI11::CLI11)
# `plugins new --from LAW` in the build tree: the laws' sources (installed: share/trackdyn/examples).
target_compile_definitions(trackdyn PRIVATE TRACKDYN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/plugins"
                                            TRACKDYN_EXAMPLE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios/laws")
install(TARGETS trackdyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
