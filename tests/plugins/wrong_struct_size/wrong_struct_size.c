/* Right ABI numbers, but struct_size says the plugin's td_plugin is 8 bytes larger than the host's
 * (as if built against a modified header). */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};
static const td_law laws[] = {TD_TEST_LAW("struct_size_law", 1, params)};

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static const td_plugin plugin = {TRACKDYN_ABI_MAJOR, TRACKDYN_ABI_MINOR, sizeof(td_plugin) + 8, sizeof(td_law),
                                   "trackdyn.test.wrong_struct_size", "1.0.0", "struct_size + 8", 1, laws};
  return &plugin;
}
