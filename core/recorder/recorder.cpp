#include "recorder/recorder.hpp"

namespace trackdyn::recorder {

double StepView::rail_field(std::span<const double> dofs, double x) const {
  std::size_t e = 0;
  double xi = 0.0;
  mesh->locate(x, e, xi);
  const auto s = rail ? track::rail_shape(*rail, xi, mesh->h) : track::hermite_shape(xi, mesh->h);
  const std::size_t b = 2 * e;
  return s.n[0] * dofs[b] + s.n[1] * dofs[b + 1] + s.n[2] * dofs[b + 2] + s.n[3] * dofs[b + 3];
}

double StepView::foundation_force(std::size_t node) const {
  if (!support_force.empty()) return support_force[node];
  const double l = mesh->tributary_length(node);
  if (!winkler_node_stiffness.empty())
    return l * (winkler_node_stiffness[node] * u[2 * node] + winkler_node_damping[node] * v[2 * node]);
  return l * (winkler_stiffness * u[2 * node] + winkler_damping * v[2 * node]);
}

}  // namespace trackdyn::recorder
