// A moving force on a simply supported Euler–Bernoulli beam on a foundation whose stiffness varies
// along the track (a stiffness jump or taper), solved independently of the engine's finite
// elements: the Rayleigh–Ritz (Galerkin) method in the beam's sine modes (S.P. Timoshenko &
// D.H. Young, "Vibration Problems in Engineering"; L. Frýba, "Vibration of Solids and Structures
// under Moving Loads", 3rd ed. 1999, ch. 1 for the moving-force projection).
//
//   EI w_xxxx + m w_tt + c w_t + k(x) w = P delta(x - x0 - v t),   w = w_xx = 0 at 0 and L,
//   w = sum_i a_i(t) sin(i pi x / L),  i = 1 .. N:
//   (m L/2) a'' + (c L/2) a' + K a = P s(x_P(t)),
//   K_ij = EI (i pi / L)^4 (L/2) delta_ij + int_0^L k(x) sin_i sin_j dx,   s_i(x) = sin(i pi x / L).
// The uniform damping c is mass-proportional here, so the eigenvectors Phi of K / (m L/2)
// decouple the system; every mode is integrated exactly for a force linear between the output
// samples (the transition matrix of the damped oscillator). The integral of k sin_i sin_j is
// taken by 8-point Gauss on pieces of at most L / (4 N) between the profile's breakpoints (exact
// to rounding for a piecewise-linear k). Deflections positive downward.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace trackdyn::reference {

struct VaryingFoundationCase {
  double L = 0.0, EI = 0.0, m = 0.0, c = 0.0;  ///< span m, N m^2, kg/m, N s/m^2 (uniform)
  std::function<double(double)> k;             ///< N/m^2 at x
  std::vector<double> breakpoints;             ///< where k has a kink or a jump, m
  double P = 0.0, x0 = 0.0, v = 0.0;           ///< force N at x0 + v t (acting while on the span)
};

struct VaryingFoundationTrace {
  std::vector<double> t, w_probe, w_load;  ///< deflection at the probe and under the force, m
};

/// `modes` sine modes; output at t = n dt, n = 0 .. steps.
inline VaryingFoundationTrace varying_foundation_moving_force(const VaryingFoundationCase& p, int modes,
                                                              double probe, double dt, std::size_t steps) {
  const auto N = static_cast<Eigen::Index>(modes);
  const double pi = std::numbers::pi, L = p.L;
  // Quadrature points and weights over [0, L], pieces split at the breakpoints.
  static constexpr double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                   -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                   0.7966664774136267,  0.9602898564975363};
  static constexpr double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                   0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                   0.2223810344533745, 0.1012285362903763};
  std::vector<double> cuts{0.0, L};
  for (double b : p.breakpoints)
    if (b > 0.0 && b < L) cuts.push_back(b);
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> xs, ws;
  const double piece_max = L / (4.0 * static_cast<double>(modes));
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double a = cuts[c], b = cuts[c + 1];
    if (!(b > a)) continue;
    const auto pieces = static_cast<int>(std::ceil((b - a) / piece_max));
    const double h = (b - a) / pieces;
    for (int q = 0; q < pieces; ++q)
      for (int g = 0; g < 8; ++g) {
        xs.push_back(a + h * (q + 0.5 * (gx[g] + 1.0)));
        ws.push_back(0.5 * h * gw[g]);
      }
  }
  const auto G = static_cast<Eigen::Index>(xs.size());
  Eigen::MatrixXd S(N, G), SW(N, G);
  for (Eigen::Index g = 0; g < G; ++g) {
    const double kx = p.k(xs[static_cast<std::size_t>(g)]);
    for (Eigen::Index i = 0; i < N; ++i) {
      S(i, g) = std::sin(static_cast<double>(i + 1) * pi * xs[static_cast<std::size_t>(g)] / L);
      SW(i, g) = S(i, g) * kx * ws[static_cast<std::size_t>(g)];
    }
  }
  Eigen::MatrixXd K = SW * S.transpose();
  const double mm = 0.5 * p.m * L;  // modal mass of every sine
  for (Eigen::Index i = 0; i < N; ++i)
    K(i, i) += p.EI * std::pow(static_cast<double>(i + 1) * pi / L, 4) * 0.5 * L;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K / mm);
  const Eigen::MatrixXd& Phi = eig.eigenvectors();
  const Eigen::VectorXd lambda = eig.eigenvalues();
  // Per mode r: eta'' + (c/m) eta' + lambda_r eta = f_r / mm, f_r = P Phi_r . s(x_P).
  struct Mode {
    double p11, p12, p21, p22, K, c;
  };
  std::vector<Mode> mode(static_cast<std::size_t>(N));
  for (Eigen::Index r = 0; r < N; ++r) {
    const double omega = std::sqrt(lambda[r]), zeta = p.c / (2.0 * p.m * omega);
    if (!(zeta < 1.0)) throw std::domain_error("varying_foundation_moving_force: an overdamped mode");
    const double wd = omega * std::sqrt(1.0 - zeta * zeta), e = std::exp(-zeta * omega * dt);
    const double cs = std::cos(wd * dt), sn = std::sin(wd * dt);
    mode[static_cast<std::size_t>(r)] = {
        e * (cs + zeta * omega / wd * sn), e * sn / wd, -e * omega * omega / wd * sn,
        e * (cs - zeta * omega / wd * sn), lambda[r],   p.c / p.m};
  }
  auto shapes = [&](double x, Eigen::VectorXd& s) {  // s_i(x), zero off the span
    const bool on = x >= 0.0 && x <= L;
    const double th = pi * x / L, c2 = 2.0 * std::cos(th);
    double prev = 0.0, cur = std::sin(th);
    for (Eigen::Index i = 0; i < N; ++i) {
      s[i] = on ? cur : 0.0;
      const double next = c2 * cur - prev;
      prev = cur;
      cur = next;
    }
  };
  Eigen::VectorXd s(N), f0(N), f1(N), eta = Eigen::VectorXd::Zero(N), etad = Eigen::VectorXd::Zero(N);
  Eigen::VectorXd sp(N);
  shapes(probe, sp);
  const Eigen::VectorXd psi_probe = Phi.transpose() * sp;  // w(probe) = psi . eta
  VaryingFoundationTrace out;
  auto record = [&](double t) {
    shapes(p.x0 + p.v * t, s);
    out.t.push_back(t);
    out.w_probe.push_back(psi_probe.dot(eta));
    out.w_load.push_back((Phi.transpose() * s).dot(eta));
  };
  shapes(p.x0, s);
  f0 = p.P / mm * (Phi.transpose() * s);
  record(0.0);
  for (std::size_t n = 1; n <= steps; ++n) {
    const double t = static_cast<double>(n) * dt;
    shapes(p.x0 + p.v * t, s);
    f1.noalias() = p.P / mm * (Phi.transpose() * s);
    for (Eigen::Index r = 0; r < N; ++r) {
      const auto& md = mode[static_cast<std::size_t>(r)];
      const double slope = (f1[r] - f0[r]) / dt, b = slope / md.K, a = (f0[r] - md.c * b) / md.K;
      const double h0 = eta[r] - a, h1 = etad[r] - b;
      eta[r] = md.p11 * h0 + md.p12 * h1 + a + b * dt;
      etad[r] = md.p21 * h0 + md.p22 * h1 + b;
    }
    f0 = f1;
    record(t);
  }
  return out;
}

}  // namespace trackdyn::reference
