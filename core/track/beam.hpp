// Rail beam elements on a uniform mesh: Euler–Bernoulli (Hermite cubic) or Timoshenko
// (interdependent interpolation element, below).
//
// DOFs per node: (w, theta) with w the vertical deflection, m, POSITIVE DOWNWARD, and
// theta = dw/dx, rad. Global DOF of node i: 2i (w), 2i + 1 (theta). Element length h, m.
//   stiffness  K_e = EI/h^3 [12 6h -12 6h; 6h 4h^2 -6h 2h^2; -12 -6h 12 -6h; 6h 2h^2 -6h 4h^2]
//   mass       M_e = m h/420 [156 22h 54 -13h; 22h 4h^2 13h -3h^2; 54 13h 156 -22h; -13h -3h^2 -22h 4h^2]
//   Winkler    consistent foundation matrix = (k_f / m) M_e pattern: k_f h/420 [...]
// Shape functions on xi = (x - x_e)/h in [0,1]:
//   N1 = 1 - 3xi^2 + 2xi^3, N2 = h (xi - 2xi^2 + xi^3), N3 = 3xi^2 - 2xi^3, N4 = h (xi^3 - xi^2).
//
// Timoshenko (shear-deformable) rail, same DOFs (w, psi) with psi the ROTATION OF THE CROSS
// SECTION, rad (psi = dw/dx only without shear). Shear strain gamma = dw/dx - psi; bending moment
// EI dpsi/dx, shear force kappa G A gamma. Strong form (on a Winkler foundation k_f):
//   m w'' - kGA (w_xx - psi_x) + k_f w = q,   rhoI psi'' - EI psi_xx - kGA (w_x - psi) = 0.
// Element: the interdependent interpolation element (IIE; Friedman & Kosmatka 1993, Reddy 1997):
// cubic w, quadratic psi, both interpolations solving the homogeneous static equations, so the
// static stiffness is exact and there is no shear locking. phi = 12 EI / (kGA h^2):
//   K_e = EI/((1+phi) h^3) [12 6h -12 6h; 6h (4+phi)h^2 -6h (2-phi)h^2; -12 -6h 12 -6h;
//                           6h (2-phi)h^2 -6h (4+phi)h^2]
//   w   = [(1+phi) - phi xi - 3xi^2 + 2xi^3, h((1+phi/2)xi - (2+phi/2)xi^2 + xi^3),
//          phi xi + 3xi^2 - 2xi^3, h(-(phi/2)xi - (1-phi/2)xi^2 + xi^3)] / (1+phi) . d_e
//   psi = [6(xi^2 - xi)/h, (1+phi) - (4+phi)xi + 3xi^2, -6(xi^2 - xi)/h, 3xi^2 - (2-phi)xi] / (1+phi) . d_e
//   M_e = int (m N_w^T N_w + rhoI N_psi^T N_psi) dx  (consistent, with rotary inertia; 4-point Gauss, exact).
// phi = 0 and rhoI = 0 give the Euler-Bernoulli element exactly.
#pragma once

#include "solver/band_matrix.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace trackdyn::track {

using Matrix4 = std::array<std::array<double, 4>, 4>;

[[nodiscard]] Matrix4 beam_stiffness(double EI, double h);
[[nodiscard]] Matrix4 beam_consistent_mass(double mass_per_length, double h);

/// Hermite shape functions and their derivatives at xi in [0,1] for element length h.
struct ShapeValues {
  std::array<double, 4> n;    ///< w = n . d_e
  std::array<double, 4> dn;   ///< dw/dx
  std::array<double, 4> d2n;  ///< d2w/dx2
};
[[nodiscard]] ShapeValues hermite_shape(double xi, double h);

enum class EndCondition { pinned, clamped, free };

/// A uniform mesh of `elements` elements of length h on [0, L].
struct Mesh {
  double length = 0.0;  ///< L, m
  std::size_t elements = 0;
  double h = 0.0;  ///< element length, m
  [[nodiscard]] std::size_t nodes() const { return elements + 1; }
  [[nodiscard]] std::size_t dofs() const { return 2 * nodes(); }
  [[nodiscard]] double node_position(std::size_t i) const { return static_cast<double>(i) * h; }
  /// Tributary length of node i: h inside, h/2 at the ends.
  [[nodiscard]] double tributary_length(std::size_t i) const;
  /// Element index and local coordinate of position x (clamped to [0, L]).
  void locate(double x, std::size_t& element, double& xi) const;
  /// Uniform mesh with element length as close as possible to h_target.
  [[nodiscard]] static Mesh uniform(double length, double h_target);
};

/// The rail's assembled matrices (band width 3) and its constrained DOFs.
struct RailMatrices {
  solver::SymmetricBandMatrix stiffness;
  solver::SymmetricBandMatrix mass;
  std::vector<std::size_t> constrained;  ///< DOFs held at zero
};

enum class BeamTheory { euler_bernoulli, timoshenko };

struct RailProperties {
  double bending_stiffness = 0.0;  ///< EI, N m^2
  double mass_per_length = 0.0;    ///< kg/m
  BeamTheory theory = BeamTheory::euler_bernoulli;
  double shear_stiffness = 0.0;  ///< kappa G A, N (Timoshenko)
  double rotary_inertia = 0.0;   ///< rho I, kg m (Timoshenko)
};

/// The rail element's interpolation of w at xi in [0, 1]: Hermite for Euler-Bernoulli, the IIE
/// cubic for Timoshenko (n: w = n . d_e; dn: dw/dx; d2n: d2w/dx2, 1/m^2 on w DOFs).
[[nodiscard]] ShapeValues rail_shape(const RailProperties& rail, double xi, double h);

/// Timoshenko IIE: phi = 12 EI / (kGA h^2) (dimensionless; 0 for kGA = infinity).
[[nodiscard]] double shear_parameter(const RailProperties& rail, double h);
/// IIE stiffness (exact static stiffness of a Timoshenko element), formula in the file header.
[[nodiscard]] Matrix4 timoshenko_stiffness(double EI, double kGA, double h);
/// IIE consistent mass int (m N_w^T N_w + rhoI N_psi^T N_psi) dx; kg (w rows), kg m (psi rows).
[[nodiscard]] Matrix4 timoshenko_consistent_mass(double mass_per_length, double rotary_inertia, double EI,
                                                 double kGA, double h);
/// IIE rotation interpolation psi = n . d_e at xi in [0, 1] (dn: dpsi/dx).
[[nodiscard]] ShapeValues timoshenko_rotation_shape(double xi, double h, double phi);
/// The rail element's consistent matrices (by its theory).
[[nodiscard]] Matrix4 rail_element_stiffness(const RailProperties& rail, double h);
[[nodiscard]] Matrix4 rail_element_mass(const RailProperties& rail, double h);
/// int N_w^T N_w dx over one element (the consistent pattern of a foundation), m.
[[nodiscard]] Matrix4 rail_foundation_pattern(const RailProperties& rail, double h);

/// A non-reflecting end: over `length` m from the rail end inwards, a viscous foundation whose
/// damping grows from 0 to `damping` (N s/m^2) as (s / length)^power, s the distance from the
/// layer's inner edge. length = 0: no layer. The layer lies inside the rail [0, L] (the track keeps
/// its length); see add_absorbing_layers().
struct AbsorbingLayer {
  double length = 0.0;   ///< m
  double damping = 0.0;  ///< N s/m^2 at the rail end
  double power = 2.0;
};

[[nodiscard]] RailMatrices assemble_rail(const Mesh& mesh, const RailProperties& rail, EndCondition left,
                                         EndCondition right);

/// Adds a continuous Kelvin-Voigt (Winkler) foundation's consistent matrices:
/// K += k_f * (consistent pattern), C += c_f * (consistent pattern). k_f N/m^2, c_f N s/m^2.
void add_winkler_foundation(const Mesh& mesh, double k_f, double c_f, solver::SymmetricBandMatrix& stiffness,
                            solver::SymmetricBandMatrix& damping);

/// Same, with the rail element's own w interpolation (Hermite for Euler-Bernoulli: identical to
/// the overload above; the IIE w for Timoshenko).
void add_winkler_foundation(const Mesh& mesh, const RailProperties& rail, double k_f, double c_f,
                            solver::SymmetricBandMatrix& stiffness, solver::SymmetricBandMatrix& damping);

/// Weight of a zone [from, to] of the track at x (rail [0, length], m): 1 inside, 0 outside; with
/// taper > 0 it rises linearly from 0 at each zone edge to 1 at `taper` m inside it, except at an
/// edge on a rail end (where the zone starts at once). Zone values then blend as
/// value(x) = (1 - weight) outside value + weight zone value.
[[nodiscard]] double zone_weight(double from, double to, double taper, double length, double x);

/// A stretch of a continuous foundation with other values (zones apply in order: a later one wins).
struct FoundationZone {
  double from = 0.0, to = 0.0;  ///< m
  double stiffness = 0.0;       ///< N/m^2
  double damping = 0.0;         ///< N s/m^2
  double taper = 0.0;           ///< m (zone_weight)
};

/// k(x) and c(x) of a continuous foundation: the base values with the zones applied in order.
struct FoundationProfile {
  double stiffness = 0.0, damping = 0.0;  ///< base values, N/m^2 and N s/m^2
  std::vector<FoundationZone> zones;
  double length = 0.0;  ///< rail length, m
  void at(double x, double& k, double& c) const;
  /// Positions where k or c has a kink or a jump (zone edges, taper ends), m.
  [[nodiscard]] std::vector<double> breakpoints() const;
};

/// Adds a continuous foundation whose k, c vary along the track: per element the consistent
/// int k(x) N_w^T N_w dx (and c), integrated exactly for the piecewise-linear profile (6-point
/// Gauss on each piece between breakpoints). Without zones it is add_winkler_foundation() above.
void add_winkler_foundation(const Mesh& mesh, const RailProperties& rail, const FoundationProfile& profile,
                            solver::SymmetricBandMatrix& stiffness, solver::SymmetricBandMatrix& damping);

/// Damping coefficient of an absorbing layer at distance `from_end` (m) from its rail end:
/// c = damping * (s / length)^power with s = length - from_end in [0, length]; 0 outside. N s/m^2.
[[nodiscard]] double absorbing_damping(const AbsorbingLayer& layer, double from_end);

/// Adds the absorbing layers' viscous foundation (consistent, per element:
/// C_e += int c(x) N_w^T N_w dx, 6-point Gauss) to `damping`. `left` acts over [0, left.length],
/// `right` over [L - right.length, L]. A layer with length 0 or damping 0 adds nothing.
/// Throws std::invalid_argument for a negative length, damping or power, or layers longer than L.
void add_absorbing_layers(const Mesh& mesh, const RailProperties& rail, const AbsorbingLayer& left,
                          const AbsorbingLayer& right, solver::SymmetricBandMatrix& damping);

}  // namespace trackdyn::track
