// unread_parameter: a by-name law (the SDK's Parameters<L>) that declares a parameter it never
// reads, for the load-time check that every declared parameter is read for some combination of
// the CHOICE values: trackdyn refuses the plugin, naming `legacy` (tests/plugin/test_sdk2.cpp; its
// counterpart that reads a parameter for one choice only, test_conditional, is in logging/).
#include <trackdyn/sdk/law.hpp>

#include "../spring_law.hpp"

namespace {

using namespace trackdyn::sdk;

struct TestUnread : trackdyn::testing::Spring {
  static constexpr const char* name = "test_unread";
  static constexpr const char* summary = "spring that declares a parameter it never reads (test plugin)";
  static constexpr const char* equations = "F = l k u";
  static constexpr std::array<td_param_spec, 2> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 1e7, 0.0, unbounded),
      real_param("legacy", "-", "a parameter left in the schema after its use was removed", 1.0, 0.0, 2.0)};
  explicit TestUnread(const Parameters<TestUnread>& p) { k = p.get<"k">(); }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.test.unread_parameter", "1.0.0",
                "Test plugin: a law with a parameter it never reads", TestUnread)
