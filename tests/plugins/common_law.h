/* Shared pieces of the hand-written (raw C) test plugins: one trivially valid law, so that each
 * broken plugin is broken in exactly one documented way. Not a trackdyn SDK header. */
#ifndef TRACKDYN_TEST_COMMON_LAW_H
#define TRACKDYN_TEST_COMMON_LAW_H

#include <trackdyn/abi.h>

#include <math.h>
#include <stddef.h>
#include <string.h>

static int32_t td_test_create(const double* values, void** instance, td_message* message) {
  static int token = 0;
  (void)values;
  (void)message;
  *instance = &token;
  return TD_OK;
}
static void td_test_destroy(void* instance) { (void)instance; }
static int32_t td_test_state_size(const void* instance) {
  (void)instance;
  return 0;
}
static int32_t td_test_init_state(const void* instance, int64_t count, const double* length, double* state,
                                  td_message* message) {
  (void)instance;
  (void)count;
  (void)length;
  (void)state;
  (void)message;
  return TD_OK;
}
static int32_t td_test_evaluate(const void* instance, td_batch* batch, td_message* message) {
  int64_t i;
  (void)instance;
  (void)message;
  for (i = 0; i < batch->count; ++i) {
    batch->force[i] = 1e6 * batch->length[i] * batch->u[i];
    batch->dfdu[i] = 1e6 * batch->length[i];
    batch->dfdv[i] = 0.0;
  }
  batch->failed_index = -1;
  return TD_OK;
}

/* A td_law with the given name and schema and valid function pointers (every optional member
 * NULL or 0). */
#define TD_TEST_LAW(NAME, COUNT, PARAMS)                                                                    \
  {                                                                                                         \
    sizeof(td_law), 0, NAME, "test law", "F = 1e6 l u", COUNT, PARAMS, td_test_create, td_test_destroy,     \
        td_test_state_size, td_test_init_state, td_test_evaluate, NULL, NULL, 0, 0, NULL, NULL, NULL, NULL, \
        0, 0, NULL, NULL, NULL, NULL                                                                        \
  }

/* The law table of a plugin built against an older ABI: `count` copies of `law` renamed from
 * `names`, each `size` bytes (the old sizeof(td_law)), packed into `image` after filling it with
 * 0xA5 garbage, so a host that reads past an entry reads garbage. */
static inline void td_test_old_plugin(td_plugin* plugin, unsigned char* image, size_t image_size, td_law law,
                                      const char* const* names, int count, size_t size, uint32_t minor,
                                      const char* id, const char* version, const char* description) {
  int i;
  law.struct_size = (uint32_t)size;
  memset(image, 0xA5, image_size);
  for (i = 0; i < count; ++i) {
    law.name = names[i];
    memcpy(image + (size_t)i * size, &law, size);
  }
  plugin->abi_major = TRACKDYN_ABI_MAJOR;
  plugin->abi_minor = minor;
  plugin->struct_size = sizeof(td_plugin);
  plugin->law_struct_size = (uint32_t)size;
  plugin->plugin_id = id;
  plugin->plugin_version = version;
  plugin->description = description;
  plugin->law_count = count;
  plugin->laws = (const td_law*)(const void*)image;
}

#endif
