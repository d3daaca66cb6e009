/* A plugin frozen at ABI 1.1: abi_minor 1 and a td_law that ends right after harmonic_stiffness
 * (everything from extension_count on was appended in 1.2). The host must load it, offer its
 * harmonic stiffness, and read none of the 1.2 members: the law table is a byte image of 1.1-sized
 * entries followed by 0xA5 garbage, so reading past an entry would read the next one (or garbage)
 * as extensions, relations, parameter_use, state_name or set_log. Frozen: do not update it with
 * the ABI; it is what a plugin built against trackdyn's 1.1 SDK looks like. */
#include "../common_law.h"

static const td_param_spec params[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 2e6, 0.0, HUGE_VAL, NULL}};

/* K = l k (1 + a / (1 mm)) + i l k 1e-3: an amplitude-dependent law, so that a host that ignores
 * the member (or reads it from the wrong offset) is seen. */
static int32_t abi11_harmonic(const void* instance, double omega, double static_force, double amplitude,
                              double length, double* re, double* im, td_message* message) {
  (void)instance;
  (void)omega;
  (void)static_force;
  (void)message;
  *re = length * 2e6 * (1.0 + amplitude / 1e-3);
  *im = length * 2e6 * 1e-3;
  return TD_OK;
}
static int32_t abi11_complex(const void* instance, double omega, double static_force, double length,
                             double* re, double* im, td_message* message) {
  return abi11_harmonic(instance, omega, static_force, 0.0, length, re, im, message);
}

#define TD_LAW_SIZE_1_1 offsetof(td_law, extension_count)

const td_plugin* trackdyn_plugin_abi1(void);
const td_plugin* trackdyn_plugin_abi1(void) {
  static unsigned char image[2 * TD_LAW_SIZE_1_1 + sizeof(td_law)];
  static const char* const names[] = {"abi11_law", "abi11_law_b"};
  static td_plugin plugin;
  static int made = 0;
  if (!made) {
    td_law law = TD_TEST_LAW("abi11_law", 1, params);
    law.complex_stiffness = abi11_complex;
    law.harmonic_stiffness = abi11_harmonic;
    td_test_old_plugin(&plugin, image, sizeof image, law, names, 2, TD_LAW_SIZE_1_1, 1,
                       "trackdyn.test.abi_1_1", "1.1.0", "built against ABI 1.1");
    made = 1;
  }
  return &plugin;
}
