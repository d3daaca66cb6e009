/* A plugin built against ABI 1.0: abi_minor 0 and a td_law that ends before harmonic_stiffness
 * (appended in 1.1). The host must load it and must not read the missing member. The law table is
 * a byte image of 1.0-sized entries, so reading past it would read the next (garbage) entry. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};

#define TD_LAW_SIZE_1_0 offsetof(td_law, harmonic_stiffness)

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  /* Two 1.0-sized laws back to back; the second's first bytes would be the first's harmonic_stiffness. */
  static unsigned char image[2 * TD_LAW_SIZE_1_0 + sizeof(td_law)];
  static const char* const names[] = {"abi10_law", "abi10_law_b"};
  static td_plugin plugin;
  static int made = 0;
  if (!made) {
    const td_law law = TD_TEST_LAW("abi10_law", 1, params);
    td_test_old_plugin(&plugin, image, sizeof image, law, names, 2, TD_LAW_SIZE_1_0, 0,
                       "trackdyn.test.abi_1_0", "1.0.0", "built against ABI 1.0");
    made = 1;
  }
  return &plugin;
}
