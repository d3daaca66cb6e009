/* A plugin built for a future ABI 2: it exports trackdyn_plugin_abi2, not trackdyn_plugin_abi1.
 * trackdyn must refuse it without calling the entry point, saying which major it found. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};
static const td_law laws[] = {TD_TEST_LAW("abi2_law", 1, params)};

const td_plugin* trackdyn_plugin_abi2(void);
const td_plugin* trackdyn_plugin_abi2(void) {
  static const td_plugin plugin = {2, 0, sizeof(td_plugin), sizeof(td_law), "trackdyn.test.wrong_abi_major",
                                   "2.0.0", "exports the ABI 2 entry point", 1, laws};
  return &plugin;
}
