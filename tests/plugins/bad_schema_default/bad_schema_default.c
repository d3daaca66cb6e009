/* A well-formed plugin whose schema contradicts itself: parameter 'k_bad' has default 5 outside its
 * bounds [0, 1]. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL},
    {"k_bad", "N/m^2", "default outside the bounds", TD_PARAM_REAL, 0, 5.0, 0.0, 1.0, NULL}};
static const td_law laws[] = {TD_TEST_LAW("bad_default_law", 2, params)};

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static const td_plugin plugin = {TRACKDYN_ABI_MAJOR, TRACKDYN_ABI_MINOR, sizeof(td_plugin), sizeof(td_law),
                                   "trackdyn.test.bad_schema_default", "1.0.0", "default outside bounds", 1,
                                   laws};
  return &plugin;
}
