/* A plugin built against ABI 1.0: abi_minor 0 and a td_law that ends before harmonic_stiffness
 * (appended in 1.1). The host must load it and must not read the missing member. The law table is
 * a byte image of 1.0-sized entries, so reading past it would read the next (garbage) entry. */
#include "../common_law.h"

#include <string.h>

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, NULL}};

#define TD_LAW_SIZE_1_0 offsetof(td_law, harmonic_stiffness)

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  /* Two 1.0-sized laws back to back; the second's first bytes would be the first's harmonic_stiffness. */
  static unsigned char image[2 * TD_LAW_SIZE_1_0 + sizeof(td_law)];
  static td_plugin plugin;
  static int made = 0;
  if (!made) {
    td_law law = TD_TEST_LAW("abi10_law", 1, params);
    law.struct_size = (uint32_t)TD_LAW_SIZE_1_0;
    memset(image, 0xA5, sizeof image);
    memcpy(image, &law, TD_LAW_SIZE_1_0);
    law.name = "abi10_law_b";
    memcpy(image + TD_LAW_SIZE_1_0, &law, TD_LAW_SIZE_1_0);
    plugin.abi_major = TRACKDYN_ABI_MAJOR;
    plugin.abi_minor = 0;
    plugin.struct_size = sizeof(td_plugin);
    plugin.law_struct_size = (uint32_t)TD_LAW_SIZE_1_0;
    plugin.plugin_id = "trackdyn.test.abi_1_0";
    plugin.plugin_version = "1.0.0";
    plugin.description = "built against ABI 1.0";
    plugin.law_count = 2;
    plugin.laws = (const td_law*)(const void*)image;
    made = 1;
  }
  return &plugin;
}
