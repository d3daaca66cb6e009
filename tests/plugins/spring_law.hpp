// Shared piece of the SDK test plugins (tests/plugins/*/): a linear spring-dashpot base for laws
// that differ only in how they read their parameters. Not a trackdyn SDK header.
#pragma once

#include <trackdyn/sdk/law.hpp>

namespace trackdyn::testing {

/// F = l (k u + c v), no state; the derived law sets k and c in its constructor.
struct Spring {
  double k = 0.0, c = 0.0;
  [[nodiscard]] int state_size() const { return 0; }
  void init_state(double /*length*/, double* /*state*/) const {}
  [[nodiscard]] bool evaluate(sdk::Point& p) const {
    p.force = p.length * (k * p.u + c * p.v);
    p.dfdu = p.length * k;
    p.dfdv = p.length * c;
    return true;
  }
};

}  // namespace trackdyn::testing
