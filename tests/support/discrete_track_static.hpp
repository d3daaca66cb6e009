// The static deflection of a discretely supported three-layer track (Zhai's model: rail on pads,
// sleepers on ballast blocks, blocks on the subgrade, shear springs between neighbouring blocks)
// under a point load, solved independently of the engine's finite elements by the flexibility
// method: the rail is a simply supported Euler–Bernoulli beam of span L whose deflection under
// point forces is the closed-form influence line (e.g. S. Timoshenko & J.M. Gere, "Mechanics of
// Materials"; the beam on discrete elastic supports as in M. Hetényi, "Beams on Elastic
// Foundation", 1946, ch. on discrete supports), and the supports' chains are solved with it:
//   w(x_i) = G(x_i, a) P - sum_j G(x_i, x_j) R_j,     R_i = k_p (w_i - s_i)        (pad)
//   R_i = k_b (s_i - b_i)                                                    (ballast, static)
//   k_b (s_i - b_i) = k_f b_i + k_w (2 b_i - b_{i-1} - b_{i+1})  (block; one neighbour at the ends)
// G(x, a) = a' x (L^2 - a'^2 - x^2) / (6 EI L) for x <= a (a' = L - a), mirrored for x > a.
// Units: m, N, N/m, N m^2; deflections positive downward, forces positive in compression.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace trackdyn::reference {

struct DiscreteTrackStatic {
  double L = 0.0, EI = 0.0;       ///< rail span (pinned ends) and bending stiffness
  std::vector<double> sleeper_x;  ///< m
  double k_pad = 0.0, k_ballast = 0.0, k_subgrade = 0.0, k_shear = 0.0;  ///< N/m
  double P = 0.0, a = 0.0;                                               ///< load N at x = a
};

struct DiscreteTrackStaticSolution {
  std::vector<double> rail_w, sleeper_w, block_w, pad_force;  ///< per sleeper
  double w_load = 0.0;                                        ///< rail deflection under the load, m
};

/// Influence line of the simply supported beam: deflection at x under a unit force at a.
inline double simple_beam_influence(double L, double EI, double x, double a) {
  if (x > a) return simple_beam_influence(L, EI, L - x, L - a);
  const double b = L - a;
  return b * x * (L * L - b * b - x * x) / (6.0 * EI * L);
}

inline DiscreteTrackStaticSolution discrete_track_static(const DiscreteTrackStatic& p) {
  const auto n = static_cast<Eigen::Index>(p.sleeper_x.size());
  // Unknowns in force units, so that every equation is of order one (unscaled, the pad rows'
  // flexibilities ~1e-8 m/N and the block rows' stiffnesses ~1e8 N/m make the matrix so badly
  // scaled that LU loses every digit): pad forces R, S = k_b s, B = k_b b (s, b: sleeper and block
  // displacements). Rows: the pad equation times k_p, the ballast equation, the block equation
  // divided by k_b.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 * n);
  auto x = [&](Eigen::Index i) { return p.sleeper_x[static_cast<std::size_t>(i)]; };
  const double kp = p.k_pad, kb = p.k_ballast;
  for (Eigen::Index i = 0; i < n; ++i) {
    // pad: R_i / k_p = w_i - s_i = G_iP P - sum_j G_ij R_j - s_i
    A(i, i) += 1.0;
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) += kp * simple_beam_influence(p.L, p.EI, x(i), x(j));
    A(i, n + i) += kp / kb;
    rhs[i] = kp * simple_beam_influence(p.L, p.EI, x(i), p.a) * p.P;
    // ballast: R_i - k_b (s_i - b_i) = 0
    A(n + i, i) = 1.0;
    A(n + i, n + i) = -1.0;
    A(n + i, 2 * n + i) = 1.0;
    // block: k_b (s_i - b_i) - k_f b_i - k_w (sum over neighbours (b_i - b_j)) = 0, over k_b
    A(2 * n + i, n + i) = 1.0;
    A(2 * n + i, 2 * n + i) = -1.0 - p.k_subgrade / kb;
    for (const Eigen::Index j : {i - 1, i + 1}) {
      if (j < 0 || j >= n) continue;
      A(2 * n + i, 2 * n + i) -= p.k_shear / kb;
      A(2 * n + i, 2 * n + j) += p.k_shear / kb;
    }
  }
  const Eigen::VectorXd sol = A.fullPivLu().solve(rhs);
  DiscreteTrackStaticSolution out;
  for (Eigen::Index i = 0; i < n; ++i) {
    double w = simple_beam_influence(p.L, p.EI, x(i), p.a) * p.P;
    for (Eigen::Index j = 0; j < n; ++j) w -= simple_beam_influence(p.L, p.EI, x(i), x(j)) * sol[j];
    out.rail_w.push_back(w);
    out.pad_force.push_back(sol[i]);
    out.sleeper_w.push_back(sol[n + i] / kb);
    out.block_w.push_back(sol[2 * n + i] / kb);
  }
  out.w_load = simple_beam_influence(p.L, p.EI, p.a, p.a) * p.P;
  for (Eigen::Index j = 0; j < n; ++j) out.w_load -= simple_beam_influence(p.L, p.EI, p.a, x(j)) * sol[j];
  return out;
}

}  // namespace trackdyn::reference
