# Test plugins for the loader, scenario and CLI tests. Each lands in its own subfolder of
# ${TRACKDYN_TEST_PLUGIN_DIR} (named trackdyn_<name>.so, so a Registry scanning that subfolder
# considers it), so a test can point a Registry at exactly one of them. None is on the normal
# search path.
#
#   wrong_abi_major        exports trackdyn_plugin_abi2 instead of trackdyn_plugin_abi1
#   wrong_abi_major_field  exports trackdyn_plugin_abi1, but abi_major = 2 in the descriptor
#   wrong_abi_minor        abi_minor newer than this trackdyn
#   wrong_struct_size      struct_size != sizeof(td_plugin)
#   not_a_plugin           a shared library with no entry point
#   bad_schema_default     a parameter whose default lies outside its bounds
#   bad_schema_duplicate   a parameter declared twice
#   good_extra             valid SDK plugin, law "test_spring"
#   throwing               valid SDK plugin, law "test_throwing" (constructor throws / evaluate fails)
#   abi_1_0                a plugin built against ABI 1.0 (shorter td_law, two laws): must load
#   abi_1_1                a plugin frozen at ABI 1.1 (td_law ends before extension_count): must load
#   unread_parameter       SDK plugin whose law declares a parameter it never reads: refused at load
#   logging                SDK plugin whose law logs through the host and fails with its own messages,
#                          and a law that reads a parameter for one CHOICE value only (test_conditional)
#   bad_relation           a relation naming a parameter the schema lacks

# Raw C plugins: the descriptor is filled by hand, so each can be broken in one way.
set(_td_raw_plugins abi_1_0 abi_1_1 bad_relation wrong_abi_major wrong_abi_major_field wrong_abi_minor wrong_struct_size not_a_plugin
    bad_schema_default bad_schema_duplicate)
set(_td_targets "")
foreach(name IN LISTS _td_raw_plugins)
  set(target trackdyn_test_plugin_${name})
  add_library(${target} MODULE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/${name}.c)
  target_link_libraries(${target} PRIVATE trackdyn::sdk)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "trackdyn_${name}"
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    LIBRARY_OUTPUT_DIRECTORY ${TRACKDYN_TEST_PLUGIN_DIR}/${name})
  list(APPEND _td_targets ${target})
endforeach()

# SDK plugins, built exactly as an out-of-tree plugin would be.
foreach(name IN ITEMS good_extra throwing unread_parameter logging)
  trackdyn_add_foundation_plugin(${name}
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}/${name}.cpp
    OUTPUT_DIRECTORY ${TRACKDYN_TEST_PLUGIN_DIR}/${name})
  list(APPEND _td_targets trackdyn_plugin_${name})
endforeach()

set(TRACKDYN_TEST_PLUGIN_TARGETS ${_td_targets} PARENT_SCOPE)
