// Where the test executables find this build's plugins, test plugins and command line. Force-
// included into every test source (tests/CMakeLists.txt), so the three macros the tests use name
// the folders of the build that compiled them, unless the environment names others:
//
//   TRACKDYN_BUILTIN_PLUGIN_DIR   <- $TRACKDYN_TEST_BUILTIN_PLUGIN_DIR, else the compiled path
//   TRACKDYN_TEST_PLUGIN_DIR      <- $TRACKDYN_TEST_PLUGIN_DIR, else the compiled path
//   TRACKDYN_CLI                  <- $TRACKDYN_TEST_CLI, else the compiled path
//
// The sanitizer pass (scripts/sanitize.sh) links the Release build's test objects against the
// instrumented core and points them at the instrumented plugins this way, so no test source is
// compiled twice. Each macro is a `const char*` expression (not a literal: no concatenation).
#pragma once

#include <cstdlib>

namespace trackdyn::testing {

inline const char* build_path(const char* variable, const char* compiled) {
  const char* v = std::getenv(variable);
  return v != nullptr && *v != '\0' ? v : compiled;
}

}  // namespace trackdyn::testing

#define TRACKDYN_BUILTIN_PLUGIN_DIR \
  (::trackdyn::testing::build_path("TRACKDYN_TEST_BUILTIN_PLUGIN_DIR", TRACKDYN_COMPILED_BUILTIN_PLUGIN_DIR))
#define TRACKDYN_TEST_PLUGIN_DIR \
  (::trackdyn::testing::build_path("TRACKDYN_TEST_PLUGIN_DIR", TRACKDYN_COMPILED_TEST_PLUGIN_DIR))
#define TRACKDYN_CLI (::trackdyn::testing::build_path("TRACKDYN_TEST_CLI", TRACKDYN_COMPILED_CLI))
