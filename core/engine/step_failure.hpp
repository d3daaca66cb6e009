// The messages both engines give when a step fails (see NumericalFailure in engine/simulation.hpp):
// where ("at t = ... s (step n, wheel at x = ... m)"), no convergence, a diverging response.
#pragma once

#include "engine/simulation.hpp"
#include "foundation/law_host.hpp"

#include <cstdio>
#include <string>

namespace trackdyn::engine::failure {

inline std::string number(const char* format, double value) {
  char b[64];
  std::snprintf(b, sizeof b, format, value);
  return b;
}

/// "at t = T s (step N[, wheel at x = X m])".
inline std::string where(double t, std::size_t step, bool has_wheel, double wheel_x) {
  std::string w = "at t = " + number("%.6g", t) + " s (step " + std::to_string(step);
  if (has_wheel) w += ", wheel at x = " + number("%.4g", wheel_x) + " m";
  return w + ")";
}

inline NumericalFailure not_converged(int max_iterations, const std::string& where, double last_correction,
                                      double rtol, double t, std::size_t step) {
  return NumericalFailure(
      "nonlinear solve did not converge in " + std::to_string(max_iterations) + " iterations " + where +
          ": last correction " + number("%.3g", last_correction) + " m, tolerance rtol = " +
          number("%.3g", rtol) + " (reduce the time step or raise [integrator] max_iterations)",
      t, step);
}

inline NumericalFailure diverging(const std::string& where, double umax, double max_deflection, double t,
                                  std::size_t step) {
  return NumericalFailure("diverging response " + where + ": max |displacement| = " + number("%.3g", umax) +
                              " m exceeds max_deflection = " + number("%.3g", max_deflection) +
                              " m (time step too large or parameters unstable?)",
                          t, step);
}

/// "law 'NAME' (plugin ID VERSION)": the law and the plugin that provides it.
inline std::string law_name(const foundation::LawHost& host) {
  const auto& law = host.law().law();
  return "law '" + law.name() + "' (plugin " + law.plugin().id + " " + law.plugin().version + ")";
}

/// A law's update failed during a step: "numerical failure WHERE: PREFIXlaw 'NAME' (plugin ID
/// VERSION)[ failed at ELEMENT]: MESSAGE". `prefix`: the scenario position of the law's table
/// ("" when it has none); `element`: the failing support ("node 12 (x = 3.6 m)"), "" if unknown.
inline NumericalFailure law_failed(const foundation::LawHost& host, const std::string& where,
                                   const std::string& prefix, const std::string& element, double t,
                                   std::size_t step) {
  std::string msg = "numerical failure " + where + ": " + prefix + law_name(host);
  if (!element.empty()) msg += " failed at " + element;
  return NumericalFailure(msg + ": " + host.message(), t, step);
}

/// A law's evaluation failed before the first step: `state` is "at rest" or "at the initial state".
inline NumericalFailure law_failed_at_start(const foundation::LawHost& host, const std::string& prefix,
                                            const std::string& state) {
  return NumericalFailure(prefix + law_name(host) + " failed " + state + " (t = 0): " + host.message(), 0.0,
                          0);
}

/// "node N (x = X m)" / "sleeper N (x = X m)": a support for the messages above.
inline std::string support_at(const char* kind, std::size_t index, double x) {
  return std::string(kind) + " " + std::to_string(index) + " (x = " + number("%.4g", x) + " m)";
}

}  // namespace trackdyn::engine::failure
