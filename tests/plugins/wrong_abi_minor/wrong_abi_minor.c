/* Built against a newer minor of ABI 1 than this trackdyn knows (abi_minor = TRACKDYN_ABI_MINOR + 1). */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};
static const td_law laws[] = {TD_TEST_LAW("abi_minor_law", 1, params)};

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static const td_plugin plugin = {TRACKDYN_ABI_MAJOR, TRACKDYN_ABI_MINOR + 1, sizeof(td_plugin), sizeof(td_law),
                                   "trackdyn.test.wrong_abi_minor", "1.0.0", "newer ABI minor", 1, laws};
  return &plugin;
}
