#include "track/beam.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace trackdyn::track {

Matrix4 beam_stiffness(double EI, double h) {
  const double c = EI / (h * h * h);
  const double h2 = h * h;
  return {{{12 * c, 6 * h * c, -12 * c, 6 * h * c},
           {6 * h * c, 4 * h2 * c, -6 * h * c, 2 * h2 * c},
           {-12 * c, -6 * h * c, 12 * c, -6 * h * c},
           {6 * h * c, 2 * h2 * c, -6 * h * c, 4 * h2 * c}}};
}

Matrix4 beam_consistent_mass(double mass_per_length, double h) {
  const double c = mass_per_length * h / 420.0;
  const double h2 = h * h;
  return {{{156 * c, 22 * h * c, 54 * c, -13 * h * c},
           {22 * h * c, 4 * h2 * c, 13 * h * c, -3 * h2 * c},
           {54 * c, 13 * h * c, 156 * c, -22 * h * c},
           {-13 * h * c, -3 * h2 * c, -22 * h * c, 4 * h2 * c}}};
}

ShapeValues hermite_shape(double xi, double h) {
  const double x2 = xi * xi, x3 = x2 * xi;
  ShapeValues s{};
  s.n = {1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)};
  s.dn = {(-6 * xi + 6 * x2) / h, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / h, 3 * x2 - 2 * xi};
  s.d2n = {(-6 + 12 * xi) / (h * h), (-4 + 6 * xi) / h, (6 - 12 * xi) / (h * h), (6 * xi - 2) / h};
  return s;
}

double Mesh::tributary_length(std::size_t i) const { return (i == 0 || i == elements) ? 0.5 * h : h; }

void Mesh::locate(double x, std::size_t& element, double& xi) const {
  const double s = std::clamp(x / h, 0.0, static_cast<double>(elements));
  auto e = static_cast<std::size_t>(std::floor(s));
  if (e >= elements) e = elements - 1;
  element = e;
  xi = std::clamp(s - static_cast<double>(e), 0.0, 1.0);
}

Mesh Mesh::uniform(double length, double h_target) {
  if (!(length > 0.0) || !(h_target > 0.0)) throw std::invalid_argument("mesh: non-positive size");
  Mesh m;
  m.length = length;
  m.elements = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(length / h_target)));
  m.h = length / static_cast<double>(m.elements);
  return m;
}

namespace {
void scatter(const Matrix4& ke, std::size_t e, double scale, solver::SymmetricBandMatrix& a) {
  const std::size_t base = 2 * e;
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c <= r; ++c) a.add(base + r, base + c, scale * ke[r][c]);
}
}  // namespace

RailMatrices assemble_rail(const Mesh& mesh, const RailProperties& rail, EndCondition left,
                           EndCondition right) {
  RailMatrices out{
      solver::SymmetricBandMatrix(mesh.dofs(), 3), solver::SymmetricBandMatrix(mesh.dofs(), 3), {}};
  const Matrix4 ke = rail_element_stiffness(rail, mesh.h);
  const Matrix4 me = rail_element_mass(rail, mesh.h);
  for (std::size_t e = 0; e < mesh.elements; ++e) {
    scatter(ke, e, 1.0, out.stiffness);
    scatter(me, e, 1.0, out.mass);
  }
  auto constrain = [&](EndCondition c, std::size_t node) {
    if (c == EndCondition::pinned || c == EndCondition::clamped) out.constrained.push_back(2 * node);
    if (c == EndCondition::clamped) out.constrained.push_back(2 * node + 1);
  };
  constrain(left, 0);
  constrain(right, mesh.elements);
  return out;
}

void add_winkler_foundation(const Mesh& mesh, double k_f, double c_f, solver::SymmetricBandMatrix& stiffness,
                            solver::SymmetricBandMatrix& damping) {
  const Matrix4 pattern = beam_consistent_mass(1.0, mesh.h);  // int N^T N dx
  for (std::size_t e = 0; e < mesh.elements; ++e) {
    if (k_f != 0.0) scatter(pattern, e, k_f, stiffness);
    if (c_f != 0.0) scatter(pattern, e, c_f, damping);
  }
}

namespace {

// Gauss-Legendre points and weights on [-1, 1].
constexpr std::array<double, 4> gauss4_x{-0.86113631159405258, -0.33998104358485626, 0.33998104358485626,
                                         0.86113631159405258};
constexpr std::array<double, 4> gauss4_w{0.34785484513745386, 0.65214515486254614, 0.65214515486254614,
                                         0.34785484513745386};
constexpr std::array<double, 6> gauss6_x{-0.93246951420315203, -0.66120938646626451, -0.23861918608319691,
                                         0.23861918608319691,  0.66120938646626451,  0.93246951420315203};
constexpr std::array<double, 6> gauss6_w{0.17132449237917035, 0.36076157304813861, 0.46791393457269105,
                                         0.46791393457269105, 0.36076157304813861, 0.17132449237917035};

ShapeValues iie_shape(double xi, double h, double phi) {
  const double x2 = xi * xi, x3 = x2 * xi, r = 1.0 / (1.0 + phi), hp = 0.5 * phi;
  ShapeValues s{};
  s.n = {r * ((1 + phi) - phi * xi - 3 * x2 + 2 * x3), r * h * ((1 + hp) * xi - (2 + hp) * x2 + x3),
         r * (phi * xi + 3 * x2 - 2 * x3), r * h * (-hp * xi - (1 - hp) * x2 + x3)};
  s.dn = {r * (-phi - 6 * xi + 6 * x2) / h, r * ((1 + hp) - (4 + phi) * xi + 3 * x2),
          r * (phi + 6 * xi - 6 * x2) / h, r * (-hp - (2 - phi) * xi + 3 * x2)};
  s.d2n = {r * (-6 + 12 * xi) / (h * h), r * (-(4 + phi) + 6 * xi) / h, r * (6 - 12 * xi) / (h * h),
           r * (-(2 - phi) + 6 * xi) / h};
  return s;
}

bool is_timoshenko(const RailProperties& rail) { return rail.theory == BeamTheory::timoshenko; }

void check_timoshenko(const RailProperties& rail) {
  if (!(rail.shear_stiffness > 0.0) || !std::isfinite(rail.shear_stiffness))
    throw std::invalid_argument("timoshenko rail: shear stiffness kappa G A must be positive and finite");
  if (!(rail.rotary_inertia >= 0.0)) throw std::invalid_argument("timoshenko rail: negative rotary inertia");
}

// int_{a}^{b} f(x) (N_w^T N_w) dx over part [a, b] of element [0, h] (local x), 6-point Gauss.
template <class F>
Matrix4 weighted_w_pattern(const RailProperties& rail, double h, double a, double b, F&& f) {
  Matrix4 out{};
  const double phi = shear_parameter(rail, h);
  for (std::size_t g = 0; g < gauss6_x.size(); ++g) {
    const double x = a + 0.5 * (b - a) * (gauss6_x[g] + 1.0);
    const double wt = 0.5 * (b - a) * gauss6_w[g] * f(x);
    const auto s = is_timoshenko(rail) ? iie_shape(x / h, h, phi) : hermite_shape(x / h, h);
    for (std::size_t r = 0; r < 4; ++r)
      for (std::size_t c = 0; c < 4; ++c) out[r][c] += wt * s.n[r] * s.n[c];
  }
  return out;
}

}  // namespace

double shear_parameter(const RailProperties& rail, double h) {
  if (!is_timoshenko(rail)) return 0.0;
  return 12.0 * rail.bending_stiffness / (rail.shear_stiffness * h * h);
}

Matrix4 timoshenko_stiffness(double EI, double kGA, double h) {
  const double phi = 12.0 * EI / (kGA * h * h);
  const double c = EI / ((1.0 + phi) * h * h * h);
  const double h2 = h * h;
  const double a = (4 + phi) * h2 * c, b = (2 - phi) * h2 * c;
  return {{{12 * c, 6 * h * c, -12 * c, 6 * h * c},
           {6 * h * c, a, -6 * h * c, b},
           {-12 * c, -6 * h * c, 12 * c, -6 * h * c},
           {6 * h * c, b, -6 * h * c, a}}};
}

ShapeValues timoshenko_rotation_shape(double xi, double h, double phi) {
  const double r = 1.0 / (1.0 + phi);
  ShapeValues s{};
  s.n = {r * 6 * (xi * xi - xi) / h, r * ((1 + phi) - (4 + phi) * xi + 3 * xi * xi),
         -r * 6 * (xi * xi - xi) / h, r * (3 * xi * xi - (2 - phi) * xi)};
  s.dn = {r * 6 * (2 * xi - 1) / (h * h), r * (-(4 + phi) + 6 * xi) / h, -r * 6 * (2 * xi - 1) / (h * h),
          r * (6 * xi - (2 - phi)) / h};
  s.d2n = {r * 12 / (h * h * h), r * 6 / (h * h), -r * 12 / (h * h * h), r * 6 / (h * h)};
  return s;
}

Matrix4 timoshenko_consistent_mass(double mass_per_length, double rotary_inertia, double EI, double kGA,
                                   double h) {
  const double phi = 12.0 * EI / (kGA * h * h);
  Matrix4 out{};
  for (std::size_t g = 0; g < gauss4_x.size(); ++g) {
    const double xi = 0.5 * (gauss4_x[g] + 1.0), wt = 0.5 * h * gauss4_w[g];
    const auto w = iie_shape(xi, h, phi);
    const auto p = timoshenko_rotation_shape(xi, h, phi);
    for (std::size_t r = 0; r < 4; ++r)
      for (std::size_t c = 0; c < 4; ++c)
        out[r][c] += wt * (mass_per_length * w.n[r] * w.n[c] + rotary_inertia * p.n[r] * p.n[c]);
  }
  return out;
}

Matrix4 rail_element_stiffness(const RailProperties& rail, double h) {
  if (!is_timoshenko(rail)) return beam_stiffness(rail.bending_stiffness, h);
  check_timoshenko(rail);
  return timoshenko_stiffness(rail.bending_stiffness, rail.shear_stiffness, h);
}

Matrix4 rail_element_mass(const RailProperties& rail, double h) {
  if (!is_timoshenko(rail)) return beam_consistent_mass(rail.mass_per_length, h);
  check_timoshenko(rail);
  return timoshenko_consistent_mass(rail.mass_per_length, rail.rotary_inertia, rail.bending_stiffness,
                                    rail.shear_stiffness, h);
}

Matrix4 rail_foundation_pattern(const RailProperties& rail, double h) {
  if (!is_timoshenko(rail)) return beam_consistent_mass(1.0, h);
  check_timoshenko(rail);
  return weighted_w_pattern(rail, h, 0.0, h, [](double) { return 1.0; });
}

ShapeValues rail_shape(const RailProperties& rail, double xi, double h) {
  if (!is_timoshenko(rail)) return hermite_shape(xi, h);
  return iie_shape(xi, h, shear_parameter(rail, h));
}

void add_winkler_foundation(const Mesh& mesh, const RailProperties& rail, double k_f, double c_f,
                            solver::SymmetricBandMatrix& stiffness, solver::SymmetricBandMatrix& damping) {
  if (!is_timoshenko(rail)) {
    add_winkler_foundation(mesh, k_f, c_f, stiffness, damping);
    return;
  }
  const Matrix4 pattern = rail_foundation_pattern(rail, mesh.h);
  for (std::size_t e = 0; e < mesh.elements; ++e) {
    if (k_f != 0.0) scatter(pattern, e, k_f, stiffness);
    if (c_f != 0.0) scatter(pattern, e, c_f, damping);
  }
}

double zone_weight(double from, double to, double taper, double length, double x) {
  const double eps = 1e-9 * std::max(1.0, length);
  if (x < from - eps || x > to + eps) return 0.0;
  if (!(taper > 0.0)) return 1.0;
  double d = HUGE_VAL;  // distance to the nearer edge that is not a rail end
  if (from > eps) d = std::min(d, x - from);
  if (to < length - eps) d = std::min(d, to - x);
  return std::clamp(d / taper, 0.0, 1.0);
}

void FoundationProfile::at(double x, double& k, double& c) const {
  k = stiffness;
  c = damping;
  for (const auto& z : zones) {
    const double s = zone_weight(z.from, z.to, z.taper, length, x);
    if (s == 0.0) continue;
    k = (1.0 - s) * k + s * z.stiffness;
    c = (1.0 - s) * c + s * z.damping;
  }
}

std::vector<double> FoundationProfile::breakpoints() const {
  std::vector<double> b;
  for (const auto& z : zones)
    for (const double x : {z.from, z.to, z.from + z.taper, z.to - z.taper}) b.push_back(x);
  std::sort(b.begin(), b.end());
  return b;
}

void add_winkler_foundation(const Mesh& mesh, const RailProperties& rail, const FoundationProfile& profile,
                            solver::SymmetricBandMatrix& stiffness, solver::SymmetricBandMatrix& damping) {
  if (profile.zones.empty()) {
    add_winkler_foundation(mesh, rail, profile.stiffness, profile.damping, stiffness, damping);
    return;
  }
  const auto breaks = profile.breakpoints();
  const double h = mesh.h;
  for (std::size_t e = 0; e < mesh.elements; ++e) {
    const double x0 = mesh.node_position(e);
    // The element's pieces between breakpoints; on each piece k and c are linear, so 6-point
    // Gauss integrates k N^T N (degree 7) exactly. A jump at a breakpoint is split from both sides.
    std::vector<double> cuts{0.0};
    for (const double b : breaks)
      if (b > x0 + 1e-12 * h && b < x0 + h - 1e-12 * h) cuts.push_back(b - x0);
    cuts.push_back(h);
    Matrix4 ke{}, ce{};
    for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
      const double a = cuts[p], b = cuts[p + 1];
      // (the Gauss points lie inside the piece, never on a jump)
      const auto piece = [&](bool stiff) {
        return weighted_w_pattern(rail, h, a, b, [&](double x) {
          double k = 0.0, c = 0.0;
          profile.at(x0 + x, k, c);
          return stiff ? k : c;
        });
      };
      const Matrix4 pk = piece(true), pc = piece(false);
      for (std::size_t r = 0; r < 4; ++r)
        for (std::size_t c = 0; c < 4; ++c) {
          ke[r][c] += pk[r][c];
          ce[r][c] += pc[r][c];
        }
    }
    scatter(ke, e, 1.0, stiffness);
    scatter(ce, e, 1.0, damping);
  }
}

double absorbing_damping(const AbsorbingLayer& layer, double from_end) {
  if (!(layer.length > 0.0) || from_end < 0.0 || from_end > layer.length) return 0.0;
  return layer.damping * std::pow((layer.length - from_end) / layer.length, layer.power);
}

void add_absorbing_layers(const Mesh& mesh, const RailProperties& rail, const AbsorbingLayer& left,
                          const AbsorbingLayer& right, solver::SymmetricBandMatrix& damping) {
  for (const auto* l : {&left, &right})
    if (!(l->length >= 0.0) || !(l->damping >= 0.0) || !(l->power >= 0.0))
      throw std::invalid_argument("absorbing layer: negative length, damping or power");
  if (left.length + right.length > mesh.length)
    throw std::invalid_argument("absorbing layers: longer together than the rail");
  const double L = mesh.length, h = mesh.h;
  for (std::size_t e = 0; e < mesh.elements; ++e) {
    const double x0 = mesh.node_position(e), x1 = x0 + h;
    if (left.length > 0.0 && left.damping > 0.0 && x0 < left.length) {
      const double b = std::min(x1, left.length) - x0;  // the element's part inside the layer
      scatter(weighted_w_pattern(rail, h, 0.0, b, [&](double x) { return absorbing_damping(left, x0 + x); }),
              e, 1.0, damping);
    }
    if (right.length > 0.0 && right.damping > 0.0 && x1 > L - right.length) {
      const double a = std::max(x0, L - right.length) - x0;
      scatter(
          weighted_w_pattern(rail, h, a, h, [&](double x) { return absorbing_damping(right, L - (x0 + x)); }),
          e, 1.0, damping);
    }
  }
}

}  // namespace trackdyn::track
