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

# The application layer, above every core module: the commands (commands/: what each
# subcommand reads, runs and writes, its report and run.json) and the figure scripts (figures/:
# gnuplot). main.cpp only parses the command line; the tests link the commands too.
add_library(trackdyn_app STATIC
  commands/plugin_commands.cpp
  commands/fit_command.cpp
  commands/campaign_command.cpp
  commands/diagnose_command.cpp
  commands/sweep_command.cpp
  commands/sweep_collect.cpp
  figures/gnuplot.cpp
  figures/diagnose_figures.cpp)
add_library(trackdyn::app ALIAS trackdyn_app)
if(TRACKDYN_UNITY_BUILD)
  set_target_properties(trackdyn_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
target_include_directories(trackdyn_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(trackdyn_app PUBLIC trackdyn::core)
# `plugins new --from LAW` in the build tree: the laws' sources (installed: share/trackdyn/examples).
target_compile_definitions(trackdyn_app PRIVATE TRACKDYN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/plugins"
                                                TRACKDYN_EXAMPLE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios/laws"
                                                TRACKDYN_VERSION="${PROJECT_VERSION}")

add_executable(trackdyn main.cpp)
target_link_libraries(trackdyn PRIVATE trackdyn::app CLI11::CLI11)
install(TARGETS trackdyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
