/* Exports the ABI 1 entry point but its descriptor says abi_major = 2. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};
static const td_law laws[] = {TD_TEST_LAW("abi_field_law", 1, params)};

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static const td_plugin plugin = {2, 0, sizeof(td_plugin), sizeof(td_law),
                                   "trackdyn.test.wrong_abi_major_field", "1.0.0",
                                   "abi1 entry point, abi_major = 2 in the descriptor", 1, laws};
  return &plugin;
}
