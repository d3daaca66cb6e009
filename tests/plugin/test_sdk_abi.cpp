// The SDK's ABI 1.2 additions seen from the host: a frozen ABI 1.1 plugin still loads; a law's own
// failure reasons arrive with their own status codes (not converged, numerical, unsupported,
// invalid parameter) and messages; a plugin logs through trackdyn's logger; state doubles have
// names; a by-name law that declares a parameter it never reads is refused at load, naming it.
//
// The fixtures are in tests/plugins/ (abi_1_1, logging, unread_parameter).
#include <doctest/doctest.h>

#include "support/message_checks.hpp"

#include "plugin/registry.hpp"

#include <trackdyn/abi.h>

#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using trackdyn::plugin::Law;
using trackdyn::plugin::PluginError;
using trackdyn::plugin::Registry;

namespace {

fs::path fixture_dir(const std::string& name) { return fs::path(TRACKDYN_TEST_PLUGIN_DIR) / name; }

/// One single-point evaluation of `instance` at u (m), from a zero committed state.
struct OnePoint {
  std::vector<double> committed, trial;
  double u = 0.0, v = 0.0, length = 1.0, force = 0.0, dfdu = 0.0, dfdv = 0.0;
  td_batch batch{};
  td_message message{};
  int32_t run(const trackdyn::plugin::LawInstance& instance, double deflection) {
    const auto s = static_cast<std::size_t>(instance.state_size());
    committed.assign(s + 1, 0.0);
    trial.assign(s + 1, 0.0);
    u = deflection;
    batch = td_batch{1,
                     static_cast<int32_t>(s),
                     0,
                     committed.data(),
                     trial.data(),
                     &u,
                     &v,
                     &length,
                     1e-3,
                     &force,
                     &dfdu,
                     &dfdv,
                     -7};
    message = td_message{};
    return instance.evaluate(batch, message);
  }
};

}  // namespace

TEST_CASE("abi: a plugin frozen at ABI 1.1 loads, its harmonic stiffness is used, no 1.2 member is read") {
  // Expectation: the two 1.1-sized laws are found (the table is walked with the plugin's stride),
  // the harmonic stiffness it offers is the one the host returns (K = l k (1 + a/1 mm) + i l k 1e-3),
  // and the 1.2 members (extensions, relations, parameter use, state names, log) read as absent
  // although the bytes after each entry are 0xA5 garbage.
  Registry reg({fixture_dir("abi_1_1")});
  REQUIRE(reg.rejected().empty());
  REQUIRE(reg.laws().size() == 2);
  for (const char* name : {"abi11_law", "abi11_law_b"}) {
    const Law& law = reg.find(name);
    CHECK(law.plugin().abi_minor == 1);
    CHECK(law.has_harmonic_stiffness());
    CHECK(law.extensions().empty());
    CHECK(law.nested_laws().empty());
    CHECK(law.relations().empty());
    CHECK(!law.raw().parameter_use);
    CHECK(!law.raw().state_name);
    CHECK(!law.raw().set_log);
    const double k = 2e6;
    const auto instance = law.create(std::span<const double>(&k, 1));
    const auto K = instance->harmonic_stiffness(10.0, 0.0, 0.5e-3, 0.6);
    REQUIRE(K.has_value());
    CHECK(K->real() == doctest::Approx(0.6 * 2e6 * 1.5).epsilon(1e-14));
    CHECK(K->imag() == doctest::Approx(0.6 * 2e6 * 1e-3).epsilon(1e-14));
    CHECK(instance->state_name(0) == "state double 0");
  }
}

TEST_CASE("abi: a law's own failures keep their status code and message") {
  // Expectation (tests/plugins/logging): NotConverged -> TD_ERROR_NOT_CONVERGED, NumericalError ->
  // TD_ERROR_NUMERICAL, each with the law's message and the failing point; Unsupported from K* ->
  // TD_ERROR_UNSUPPORTED; InvalidParameter from the harmonic stiffness -> TD_ERROR_INVALID_PARAMETER
  // (before ABI 1.2's SDK it came out as UNSUPPORTED).
  Registry reg({fixture_dir("logging")});
  REQUIRE(reg.rejected().empty());
  const Law& law = reg.find("test_logging");
  const std::vector<double> values{1e7, 1e6, 1e-3, 5e3, 2e-3};  // k, k_low, u_not_converged, P_max, a_max
  const auto instance = law.create(values);
  OnePoint p;
  CHECK(p.run(*instance, 0.5e-3) == TD_OK);
  CHECK(p.run(*instance, 2e-3) == TD_ERROR_NOT_CONVERGED);
  CHECK(p.batch.failed_index == 0);
  CHECK_CONTAINS(p.message.text, "test_logging: the local iteration did not converge at u = 0.002");
  CHECK_CONTAINS(p.message.text, "(point 0: u = 0.002 m");
  CHECK(p.run(*instance, -2e-3) == TD_ERROR_NUMERICAL);
  CHECK_CONTAINS(p.message.text, "test_logging: tension beyond the law's domain");
  // The codes themselves, through the raw descriptor on an instance of its own.
  const td_law& raw = law.raw();
  void* handle = nullptr;
  td_message m{};
  REQUIRE(raw.create(values.data(), &handle, &m) == TD_OK);
  double re = 0.0, im = 0.0;
  CHECK(raw.complex_stiffness(handle, 1.0, 1e4, 1.0, &re, &im, &m) == TD_ERROR_UNSUPPORTED);
  CHECK_CONTAINS(m.text, "no K* above P_max");
  m = td_message{};
  CHECK(raw.harmonic_stiffness(handle, 1.0, 0.0, 3e-3, 1.0, &re, &im, &m) == TD_ERROR_INVALID_PARAMETER);
  CHECK_CONTAINS(m.text, "amplitude above a_max");
  raw.destroy(handle);
  CHECK_THROWS_WITH_AS((void)instance->harmonic_stiffness(1.0, 0.0, 3e-3, 1.0),
                       doctest::Contains("amplitude above a_max"), PluginError);
  CHECK(instance->state_name(0) == "t (state double 0)");
}

TEST_CASE("abi: a plugin logs through trackdyn's logger, prefixed by its law") {
  // Expectation: the law's constructor warns (k below k_low) through sdk::log_message; the host
  // gave it its callback at load, which forwards to spdlog at the warning level.
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  auto logger = std::make_shared<spdlog::logger>("capture", sink);
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  {
    Registry reg({fixture_dir("logging")});
    const std::vector<double> values{5e5, 1e6, 1.0, 1e30, 1.0};
    (void)reg.find("test_logging").create(values);
  }
  spdlog::set_default_logger(previous);
  const auto lines = sink->last_formatted();
  REQUIRE(lines.size() == 1);
  CHECK_CONTAINS(lines[0], "[warning]");
  CHECK_CONTAINS(lines[0], "law 'test_logging': k = 500000 N/m^2 is below k_low: a soft support");
}

TEST_CASE(
    "parameters by name: a parameter read for one CHOICE value only is read, one never read is refused") {
  // Expectation: test_conditional reads c only when mode = viscous and loads; test_unread
  // declares `legacy` and never reads it, and its plugin is refused at load with the name.
  Registry ok({fixture_dir("logging")});
  CHECK(ok.rejected().empty());
  CHECK_NOTHROW((void)ok.find("test_conditional"));
  Registry bad({fixture_dir("unread_parameter")});
  CHECK(bad.laws().empty());
  REQUIRE(bad.rejected().size() == 1);
  const std::string reason = bad.rejected()[0].reason;
  CHECK_CONTAINS(reason, "law 'test_unread' declares parameter 'legacy' but never reads it");
  CHECK_CONTAINS(reason, "remove it from the schema or read it");
  CHECK_THROWS_WITH_AS((void)bad.find("test_unread"), doctest::Contains("'legacy'"), PluginError);
}

TEST_CASE("parameters by name: every library law reads every parameter it declares") {
  // Expectation: the load-time check ran on each (they are by-name laws, except those still on
  // the positional API, which it cannot check) and none was refused.
  Registry reg({TRACKDYN_BUILTIN_PLUGIN_DIR});
  CHECK(reg.rejected().empty());
  for (const Law& law : reg.laws()) {
    CAPTURE(law.name());
    std::vector<double> values = trackdyn::sdk::placeholder_values(law.schema());
    if (law.name() == "prony")
      values[2] = values[3] = 1.0;  // its first branch is used by default: k_1, tau_1 > 0
    std::vector<bool> all(values.size(), true);
    REQUIRE(law.move_inside(values, all));
    const auto use = trackdyn::sdk::parameter_use(law.raw(), values);
    if (!use.available) continue;
    CHECK(use.decided());
    CHECK(use.never_read.empty());
  }
}
