/* A plugin (ABI 1.2) whose law declares a relation naming a parameter its schema lacks ("k <= k_max"
 * with no k_max): an invalid schema, refused at load naming the relation and the parameter. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL},
    {"c", "N s/m^2", "damping", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};
static const td_relation relations[] = {{"c <= 2 * k", "fine"},
                                        {"k <= k_max", "a typo: the schema says k_limit"}};

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static td_law law = TD_TEST_LAW("relation_law", 2, params);
  static td_plugin plugin;
  static int made = 0;
  if (!made) {
    law.relation_count = 2;
    law.relations = relations;
    plugin.abi_major = TRACKDYN_ABI_MAJOR;
    plugin.abi_minor = TRACKDYN_ABI_MINOR;
    plugin.struct_size = sizeof(td_plugin);
    plugin.law_struct_size = sizeof(td_law);
    plugin.plugin_id = "trackdyn.test.bad_relation";
    plugin.plugin_version = "1.0.0";
    plugin.description = "a relation naming an undeclared parameter";
    plugin.law_count = 1;
    plugin.laws = &law;
    made = 1;
  }
  return &plugin;
}
