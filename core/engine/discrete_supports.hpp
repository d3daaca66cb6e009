// A discretely supported track (after Zhai's three-layer model): the rail rests on pads at the
// sleepers, each sleeper (a rigid mass) on the ballast, and - in the three-layer form - each
// sleeper's ballast block (a rigid mass) on the subgrade, with shear springs and dampers between
// neighbouring ballast blocks:
//
//   rail w(x_i) --pad--> sleeper z_s,i --ballast--> ballast block z_b,i --subgrade--> ground
//                                                   z_b,i <--shear k_w, c_w--> z_b,i+1
//
// Without ballast blocks (two-layer form) the ballast layer connects the sleeper to the ground.
// Every resilient layer is a law plugin (any law), grouped so that zones of the track (a
// transition, a hanging sleeper) can use other laws. All displacements are positive downward;
// a layer's deformation is u = u_upper - u_lower (- gap) (> 0: compression), its force F acts
// upward on the upper body and downward on the lower one.
//
// Laws are written per unit length (sdk/README.md); a layer hands each element `length` m (default
// 1 m), so a law's per-length parameters read as per element: kelvin_voigt k = 6.5e7 "N/m^2" is a
// pad of 6.5e7 N/m.
#pragma once

#include "plugin/registry.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace trackdyn::engine {

/// One law group of a layer: the elements of `sleepers` share a law instance.
struct SupportGroup {
  std::shared_ptr<const plugin::LawInstance> law;
  std::vector<std::size_t> sleepers;    ///< indices into DiscreteSupports::node
  bool unilateral = false;              ///< carries no tension (lifts off); see foundation/law_host.hpp
  double gap = 0.0;                     ///< m, free play before the element is compressed (unilateral)
  double length = 1.0;                  ///< m, the length the law is evaluated on
  std::string where;                    ///< scenario position, prefix of errors the law raises later
  double shift_a = 1.0, shift_b = 1.0;  ///< time-temperature shift a_T, b_T (foundation/law_host.hpp)
};

enum class SupportLayerKind { pad, ballast, subgrade };

struct DiscreteSupports {
  std::vector<std::size_t> node;     ///< rail mesh node of each sleeper (increasing)
  std::vector<double> sleeper_mass;  ///< kg, per sleeper (the half sleeper under one rail)
  std::vector<double> ballast_mass;  ///< kg per sleeper's ballast block; empty: two-layer form
  std::vector<SupportGroup> pads, ballast, subgrade;
  double shear_stiffness = 0.0;  ///< N/m between neighbouring ballast blocks
  double shear_damping = 0.0;    ///< N s/m between neighbouring ballast blocks
  [[nodiscard]] bool three_layer() const { return !ballast_mass.empty(); }
  [[nodiscard]] std::size_t sleepers() const { return node.size(); }
};

}  // namespace trackdyn::engine
