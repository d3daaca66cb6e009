/* A well-formed plugin whose schema declares parameter 'k_twice' twice. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k_twice", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL},
    {"c", "N s/m^2", "damping", TD_PARAM_REAL, 0, 0.0, 0.0, HUGE_VAL, NULL},
    {"k_twice", "N/m^2", "the same name again", TD_PARAM_REAL, 0, 2.0, 0.0, HUGE_VAL, NULL}};
static const td_law laws[] = {TD_TEST_LAW("duplicate_param_law", 3, params)};

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static const td_plugin plugin = {TRACKDYN_ABI_MAJOR, TRACKDYN_ABI_MINOR, sizeof(td_plugin), sizeof(td_law),
                                   "trackdyn.test.bad_schema_duplicate", "1.0.0", "parameter declared twice",
                                   1, laws};
  return &plugin;
}
