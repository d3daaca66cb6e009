// SPDX-License-Identifier: MIT
//
// Verification of the closed-form reference solutions in support/closed_forms.hpp
// against independent facts (equilibrium, governing equations by finite differences,
// classical characteristic values, independent numerical integration).
// No main() here: the shared doctest main of the test suite is used.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "support/closed_forms.hpp"

namespace {

namespace ref = trackdyn::reference;
constexpr double pi = std::numbers::pi;

// trackdyn seed case (UIC60 rail on a Winkler/Kelvin–Voigt support).
constexpr double kEI = 210e9 * 30.55e-6;  // N·m²
constexpr double kM = 60.21;              // kg/m
constexpr double kK = 80e6;               // N/m²
constexpr double kC = 1e3;                // N·s/m²
constexpr double kQ = 55e3;               // N
constexpr double kV = 200.0 / 3.6;        // m/s

using Fn = std::function<double(double)>;

// Composite Simpson rule on [a, b] with n (even) intervals.
double simpson(const Fn& f, double a, double b, int n) {
  const double h = (b - a) / static_cast<double>(n);
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + static_cast<double>(i) * h);
  return sum * h / 3.0;
}

// ∫_{-R}^{R} f, split at 0 (the load point, where w''' jumps).
double integrate_split(const Fn& f, double R, int n_per_side) {
  return simpson(f, -R, 0.0, n_per_side) + simpson(f, 0.0, R, n_per_side);
}

// Golden-section search for the maximum of a unimodal f on [a, b].
double argmax_golden(const Fn& f, double a, double b, double tol) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = f(x1), f2 = f(x2);
  while (b - a > tol) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    }
  }
  return 0.5 * (a + b);
}

// Central finite differences, O(h⁴).
double d1(const Fn& f, double x, double h) {
  return (f(x - 2 * h) - 8 * f(x - h) + 8 * f(x + h) - f(x + 2 * h)) / (12 * h);
}
double d2(const Fn& f, double x, double h) {
  return (-f(x - 2 * h) + 16 * f(x - h) - 30 * f(x) + 16 * f(x + h) - f(x + 2 * h)) / (12 * h * h);
}
double d3(const Fn& f, double x, double h) {  // 6-point, O(h⁴)
  return (f(x - 3 * h) - 8 * f(x - 2 * h) + 13 * f(x - h) - 13 * f(x + h) + 8 * f(x + 2 * h) - f(x + 3 * h)) /
         (8 * h * h * h);
}
double d4(const Fn& f, double x, double h) {  // 7-point, O(h⁴)
  return (-f(x - 3 * h) + 12 * f(x - 2 * h) - 39 * f(x - h) + 56 * f(x) - 39 * f(x + h) + 12 * f(x + 2 * h) -
          f(x + 3 * h)) /
         (6 * h * h * h * h);
}

// Jump of f''' across 0 estimated by finite differences only (no analytic derivative):
// D(a) = f'''(a) - f'''(-a) = J + c1 a + c2 a^2 + O(a^3) (c2 != 0 because f^(5) jumps too);
// two-level Richardson on a, 2a, 4a: J ~ (8 D(a) - 6 D(2a) + D(4a)) / 3.  Needs a > 3h.
double third_derivative_jump_fd(const Fn& f, double a, double h) {
  const auto D = [&](double aa) { return d3(f, aa, h) - d3(f, -aa, h); };
  return (8.0 * D(a) - 6.0 * D(2.0 * a) + D(4.0 * a)) / 3.0;
}

const double kBeta = ref::winkler_beta(kEI, kK);
const double kVcr = ref::moving_load_critical_speed(kEI, kM, kK);
const double kWstatic = kQ * kBeta / (2.0 * kK);

Fn moving(double Q, double EI, double m, double k, double c, double v) {
  const ref::MovingLoadSteadyState sol(Q, EI, m, k, c, v);  // roots computed once
  return [sol](double s) { return sol.deflection(s); };
}

// Largest |r| of the seed-track characteristic roots: sets the FD step (shortest wave).
double max_root_modulus(double c, double v) {
  double r = 0.0;
  for (const auto& z : ref::moving_load_characteristic_roots(kEI, kM, kK, c, v)) r = std::max(r, std::abs(z));
  return r;
}

}  // namespace

// =====================================================================================
TEST_SUITE("reference.closed_forms.hetenyi") {
  TEST_CASE("characteristic values: max deflection Qβ/(2k), max moment Q/(4β), zeros") {
    const double beta = std::pow(kK / (4.0 * kEI), 0.25);
    CHECK(kBeta == doctest::Approx(beta).epsilon(1e-15));
    const double w0 = ref::hetenyi_deflection(0.0, kQ, kEI, kK);
    const double M0 = ref::hetenyi_moment(0.0, kQ, kEI, kK);
    CHECK(w0 == doctest::Approx(kQ * beta / (2.0 * kK)).epsilon(1e-14));
    CHECK(M0 == doctest::Approx(kQ / (4.0 * beta)).epsilon(1e-14));
    MESSAGE("seed: beta = " << beta << " 1/m, w_max = " << w0 * 1e3 << " mm, M_max = " << M0 * 1e-3
                            << " kN·m");

    // x = 0 is the global maximum of w and M; the shape is symmetric.
    for (int i = 1; i <= 400; ++i) {
      const double x = static_cast<double>(i) * 0.02 / beta;
      CHECK(ref::hetenyi_deflection(x, kQ, kEI, kK) < w0);
      CHECK(ref::hetenyi_moment(x, kQ, kEI, kK) < M0);
      CHECK(ref::hetenyi_deflection(-x, kQ, kEI, kK) == ref::hetenyi_deflection(x, kQ, kEI, kK));
      CHECK(ref::hetenyi_moment(-x, kQ, kEI, kK) == ref::hetenyi_moment(x, kQ, kEI, kK));
    }

    // Moment changes sign at βx = π/4, deflection at βx = 3π/4.
    const double x_m0 = pi / 4.0 / beta, x_w0 = 3.0 * pi / 4.0 / beta;
    CHECK(std::abs(ref::hetenyi_moment(x_m0, kQ, kEI, kK)) < 1e-14 * M0);
    CHECK(ref::hetenyi_moment(x_m0 * (1 - 1e-6), kQ, kEI, kK) > 0.0);
    CHECK(ref::hetenyi_moment(x_m0 * (1 + 1e-6), kQ, kEI, kK) < 0.0);
    CHECK(std::abs(ref::hetenyi_deflection(x_w0, kQ, kEI, kK)) < 1e-14 * w0);
    CHECK(ref::hetenyi_deflection(x_w0 * (1 + 1e-6), kQ, kEI, kK) < 0.0);  // uplift beyond
  }

  TEST_CASE("equilibrium: integral of k w over +-50/beta equals Q") {
    const Fn w = [](double x) { return ref::hetenyi_deflection(x, kQ, kEI, kK); };
    const double R = 50.0 / kBeta;
    const double F = kK * integrate_split(w, R, 20000);
    CHECK(std::abs(F - kQ) / kQ < 1e-6);
    MESSAGE("Hetenyi: |∫kw − Q|/Q = " << std::abs(F - kQ) / kQ);
  }

  TEST_CASE("governing equation EI w'''' + k w = 0, M = -EI w'' and shear jump, by FD") {
    const Fn w = [](double x) { return ref::hetenyi_deflection(x, kQ, kEI, kK); };
    const double h = 0.02 / kBeta;
    for (double bx : {-6.0, -3.1, -1.7, -0.4, 0.3, 0.9, 2.2, 4.5}) {
      const double x = bx / kBeta;
      const double residual = kEI * d4(w, x, h) + kK * w(x);
      CHECK(std::abs(residual) < 1e-6 * kK * kWstatic);
      const double M_fd = -kEI * d2(w, x, h);
      CHECK(std::abs(M_fd - ref::hetenyi_moment(x, kQ, kEI, kK)) < 1e-7 * kQ / (4 * kBeta));
    }
    // EI (w'''(0+) − w'''(0−)) = Q  (shear-force jump under the load).
    const double J = third_derivative_jump_fd(w, 0.01 / kBeta, 0.002 / kBeta);
    CHECK(kEI * J == doctest::Approx(kQ).epsilon(1e-5));
  }

  TEST_CASE("invalid input throws") {
    CHECK_THROWS_AS(ref::hetenyi_deflection(0.0, kQ, 0.0, kK), std::domain_error);
    CHECK_THROWS_AS(ref::hetenyi_deflection(0.0, kQ, kEI, -1.0), std::domain_error);
    CHECK_THROWS_AS(ref::hetenyi_moment(std::nan(""), kQ, kEI, kK), std::domain_error);
  }
}

// =====================================================================================
TEST_SUITE("reference.closed_forms.moving_load") {
  TEST_CASE("critical speed: closed forms agree and equal the minimum free-wave phase velocity") {
    CHECK(kVcr == doctest::Approx(std::pow(4.0 * kK * kEI, 0.25) / std::sqrt(kM)).epsilon(1e-14));
    // Free waves e^{i κ x}: phase velocity c_p(κ)² = (EI κ² + k/κ²)/m; v_cr = min c_p.
    const Fn neg_cp = [](double kappa) {
      return -std::sqrt((kEI * kappa * kappa + kK / (kappa * kappa)) / kM);
    };
    const double kappa_min = argmax_golden(neg_cp, 0.1 * kBeta, 10.0 * kBeta, 1e-10 * kBeta);
    CHECK(-neg_cp(kappa_min) == doctest::Approx(kVcr).epsilon(1e-12));
    CHECK(kappa_min == doctest::Approx(std::sqrt(2.0) * kBeta).epsilon(1e-6));
    MESSAGE("seed: v_cr = " << kVcr << " m/s = " << kVcr * 3.6 << " km/h; v/v_cr = " << kV / kVcr);
    CHECK(std::isinf(ref::moving_load_critical_speed(kEI, 0.0, kK)));
  }

  TEST_CASE("characteristic roots: residual, ordering, undamped analytic roots") {
    for (double c : {0.0, kC, 1e5, 2e6}) {
      const auto r = ref::moving_load_characteristic_roots(kEI, kM, kK, c, kV);
      CHECK(r[0].real() < 0.0);
      CHECK(r[1].real() < 0.0);
      CHECK(r[2].real() > 0.0);
      CHECK(r[3].real() > 0.0);
      for (const auto& z : r) {
        const std::complex<double> P = kEI * z * z * z * z + kM * kV * kV * z * z - c * kV * z + kK;
        const double scale =
            kEI * std::norm(z) * std::norm(z) + kM * kV * kV * std::norm(z) + c * kV * std::abs(z) + kK;
        CHECK(std::abs(P) < 1e-14 * scale);
      }
    }
    // c = 0: r = β(±√(1−α²) ± i√(1+α²)).
    const double a = kV / kVcr;
    const auto r = ref::moving_load_characteristic_roots(kEI, kM, kK, 0.0, kV);
    for (const auto& z : r) {
      CHECK(std::abs(z.real()) == doctest::Approx(kBeta * std::sqrt(1 - a * a)).epsilon(1e-13));
      CHECK(std::abs(z.imag()) == doctest::Approx(kBeta * std::sqrt(1 + a * a)).epsilon(1e-13));
    }
  }

  TEST_CASE("quasi-static limit v = 1e-3 v_cr recovers Hetenyi") {
    const double v = 1e-3 * kVcr;
    const auto max_err = [&](double c) {
      double e = 0.0;
      for (int i = -1000; i <= 1000; ++i) {
        const double s = static_cast<double>(i) * 0.01 / kBeta;
        e = std::max(e, std::abs(ref::moving_load_deflection(s, kQ, kEI, kM, kK, c, v) -
                                 ref::hetenyi_deflection(s, kQ, kEI, kK)));
      }
      return e / kWstatic;
    };
    // Undamped: the deviation is O(α²) (w(0) = w_static/√(1−α²) ≈ w_static (1 + α²/2)).
    const double e0 = max_err(0.0);
    CHECK(e0 < 1e-6);
    // With the seed damping the deviation is first order in δ = c v β / k (≈ 1.4e-5 here):
    // still tiny, but above 1e-6, and it scales linearly with c.
    const double delta = kC * v * kBeta / kK;
    const double e1 = max_err(kC), e_half = max_err(0.5 * kC);
    CHECK(e1 < delta);
    CHECK(e1 / e_half == doctest::Approx(2.0).epsilon(0.05));
    MESSAGE("v = 1e-3 v_cr: max |w − w_Hetenyi| / w_static = " << e0 << " (c = 0), " << e1
                                                               << " (c = 1e3, delta = " << delta << ")");
    // Sagging moment −EI w'' as well (same sign convention as hetenyi_moment).
    const ref::MovingLoadSteadyState slow(kQ, kEI, kM, kK, 0.0, v);
    for (double bs : {-2.0, -0.5, 0.0, 0.3, 1.0, 4.0}) {
      const double s = bs / kBeta;
      CHECK(slow.moment(s) ==
            doctest::Approx(ref::hetenyi_moment(s, kQ, kEI, kK)).epsilon(1e-6).scale(kQ / (4.0 * kBeta)));
      // The free functions and the class share the code; with FMA contraction and inlining the
      // two call paths may round differently, so compare to a few ulps.
      CHECK(ref::moving_load_moment(s, kQ, kEI, kM, kK, 0.0, v) ==
            doctest::Approx(slow.moment(s)).epsilon(1e-13));
      CHECK(ref::moving_load_deflection(s, kQ, kEI, kM, kK, 0.0, v) ==
            doctest::Approx(slow.deflection(s)).epsilon(1e-13));
    }
    // Exactly v = 0 (no mass or damping term) is Hetényi to rounding.
    for (double s : {-3.0, -0.2, 0.0, 0.7, 5.0}) {
      CHECK(ref::moving_load_deflection(s, kQ, kEI, kM, kK, kC, 0.0) ==
            doctest::Approx(ref::hetenyi_deflection(s, kQ, kEI, kK)).epsilon(1e-12).scale(kWstatic));
    }
  }

  TEST_CASE("undamped: symmetric shape and Kenney's w(0) = w_static / sqrt(1 - alpha^2)") {
    for (double v : {kV, 0.5 * kVcr, 0.9 * kVcr}) {
      const double a = v / kVcr;
      const double w0 = ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, 0.0, v);
      CHECK(w0 == doctest::Approx(kWstatic / std::sqrt(1.0 - a * a)).epsilon(1e-13));
      for (int i = 1; i <= 200; ++i) {
        const double s = static_cast<double>(i) * 0.05 / kBeta;
        CHECK(ref::moving_load_deflection(s, kQ, kEI, kM, kK, 0.0, v) ==
              doctest::Approx(ref::moving_load_deflection(-s, kQ, kEI, kM, kK, 0.0, v))
                  .epsilon(1e-12)
                  .scale(w0));
      }
      // Maximum exactly under the load.
      CHECK(std::abs(ref::moving_load_derivative(1, 0.0, kQ, kEI, kM, kK, 0.0, v)) < 1e-12 * kBeta * w0);
    }
  }

  TEST_CASE("damped: maximum lies behind the load (s < 0)") {
    for (double c : {kC, 1e5, 1e6}) {
      const Fn w = moving(kQ, kEI, kM, kK, c, kV);
      const double s_max = argmax_golden(w, -2.0 / kBeta, 2.0 / kBeta, 1e-9 / kBeta);
      CHECK(s_max < 0.0);
      // Independent of the line search: the slope under the load is negative.
      CHECK(ref::moving_load_derivative(1, 0.0, kQ, kEI, kM, kK, c, kV) < 0.0);
      CHECK(w(s_max) > w(0.0));
      MESSAGE("c = " << c << " N·s/m²: s_max = " << s_max * 1e3 << " mm, w_max = " << w(s_max) * 1e3
                     << " mm, w(0) = " << w(0.0) * 1e3 << " mm");
    }
    // Seed case numbers of interest.
    const Fn w = moving(kQ, kEI, kM, kK, kC, kV);
    const double s_max = argmax_golden(w, -2.0 / kBeta, 2.0 / kBeta, 1e-9 / kBeta);
    const double a = kV / kVcr;
    MESSAGE("seed (c = 1e3): w_max = " << w(s_max) * 1e3 << " mm at s = " << s_max * 1e3
                                       << " mm; Hetenyi w_max = " << kWstatic * 1e3 << " mm; undamped w(0) = "
                                       << kWstatic / std::sqrt(1 - a * a) * 1e3 << " mm");
    // Light damping barely changes the undamped peak.
    CHECK(w(s_max) == doctest::Approx(kWstatic / std::sqrt(1 - a * a)).epsilon(1e-5));
  }

  TEST_CASE("equilibrium: integral of k w over +-50/beta equals Q") {
    struct Case {
      double c, v;
    };
    for (const Case cs :
         {Case{kC, kV}, Case{0.0, kV}, Case{0.0, 0.9 * kVcr}, Case{1e5, 0.95 * kVcr}, Case{2e6, kV}}) {
      const Fn w = moving(kQ, kEI, kM, kK, cs.c, cs.v);
      const double F = kK * integrate_split(w, 50.0 / kBeta, 40000);
      CHECK(std::abs(F - kQ) / kQ < 1e-6);
    }
  }

  TEST_CASE("ODE residual by finite differences (s != 0) and with the analytic derivatives") {
    struct Case {
      double c, v;
    };
    for (const Case cs :
         {Case{kC, kV}, Case{0.0, 0.9 * kVcr}, Case{1e5, 0.7 * kVcr}, Case{2e6, kV}, Case{3e5, 1.5 * kVcr}}) {
      const Fn w = moving(kQ, kEI, kM, kK, cs.c, cs.v);
      const double h = 0.02 / max_root_modulus(cs.c, cs.v);  // resolve the shortest wave
      for (double bs : {-4.0, -2.5, -1.0, -0.3, 0.25, 0.8, 1.9, 3.7}) {
        const double s = bs / kBeta;
        // FD (independent of the analytic derivative code), relative to the size of the
        // individual terms of the equation.
        const double t4 = kEI * d4(w, s, h), t2 = kM * cs.v * cs.v * d2(w, s, h),
                     t1 = -cs.c * cs.v * d1(w, s, h), t0 = kK * w(s);
        const double term_scale = std::abs(t4) + std::abs(t2) + std::abs(t1) + std::abs(t0);
        CHECK(std::abs(t4 + t2 + t1 + t0) < 1e-6 * (term_scale + 1e-3 * kK * kWstatic));
        // Analytic derivatives.
        const auto D = [&](int n) { return ref::moving_load_derivative(n, s, kQ, kEI, kM, kK, cs.c, cs.v); };
        const double res = kEI * D(4) + kM * cs.v * cs.v * D(2) - cs.c * cs.v * D(1) + kK * D(0);
        CHECK(std::abs(res) < 1e-12 * (term_scale + kK * kWstatic));
        CHECK(D(1) == doctest::Approx(d1(w, s, h)).epsilon(1e-8).scale(kBeta * kWstatic));
      }
    }
  }

  TEST_CASE("matching at s = 0: w, w', w'' continuous and EI [w'''] = Q") {
    struct Case {
      double c, v;
    };
    for (const Case cs : {Case{kC, kV}, Case{0.0, kV}, Case{1e5, 0.7 * kVcr}, Case{2e6, kV}}) {
      const double eps = 1e-12 / kBeta;
      const auto D = [&](int n, double s) {
        return ref::moving_load_derivative(n, s, kQ, kEI, kM, kK, cs.c, cs.v);
      };
      for (int n = 0; n <= 2; ++n) {
        const double sc = kWstatic * std::pow(kBeta, n);
        CHECK(std::abs(D(n, eps) - D(n, -eps)) < 1e-10 * sc);
      }
      CHECK(kEI * (D(3, eps) - D(3, -eps)) == doctest::Approx(kQ).epsilon(1e-10));
      // Same jump from finite differences of the deflection only.
      const Fn w = moving(kQ, kEI, kM, kK, cs.c, cs.v);
      const double rmax = max_root_modulus(cs.c, cs.v);
      CHECK(kEI * third_derivative_jump_fd(w, 0.01 / rmax, 0.002 / rmax) ==
            doctest::Approx(kQ).epsilon(1e-5));
    }
  }

  TEST_CASE("double characteristic root (alpha = 1/2, c v beta / k = 3/2) stays accurate") {
    // p(ρ) = ρ⁴ + ρ² − 6ρ + 4 = (ρ − 1)² (ρ² + 2ρ + 4): double root ρ = 1 in the RHP.
    const double v = 0.5 * kVcr;
    const double c = 1.5 * kK / (v * kBeta);
    const Fn w = moving(kQ, kEI, kM, kK, c, v);
    const double F = kK * integrate_split(w, 50.0 / kBeta, 40000);
    CHECK(std::abs(F - kQ) / kQ < 1e-6);
    // Continuous in the parameters: a slightly perturbed (regular, two distinct roots) case.
    for (double bs : {-3.0, -1.0, -0.1, 0.0, 0.5, 2.0}) {
      const double s = bs / kBeta;
      const double w_near = ref::moving_load_deflection(s, kQ, kEI, kM, kK, c * (1 + 1e-7), v);
      CHECK(w(s) == doctest::Approx(w_near).epsilon(1e-6).scale(kWstatic));
      if (bs != 0.0) {
        const double h = 0.02 / max_root_modulus(c, v);
        const double res = kEI * d4(w, s, h) + kM * v * v * d2(w, s, h) - c * v * d1(w, s, h) + kK * w(s);
        CHECK(std::abs(res) < 1e-6 * kK * kWstatic);
      }
    }
    // Exact s < 0 branch for the double root ρ = 1 with the pair ρ = −1 ± i√3:
    // w = −(4Qβ/k) d/dρ[e^{ρt}/(ρ² + 2ρ + 4)] at ρ = 1 = −(4Qβ/k) e^{t} (t/7 − 4/49).
    for (double t : {-0.1, -1.0, -2.5}) {
      const double exact = -4.0 * kQ * kBeta / kK * std::exp(t) * (t / 7.0 - 4.0 / 49.0);
      CHECK(w(t / kBeta) == doctest::Approx(exact).epsilon(1e-12).scale(kWstatic));
    }
  }

  TEST_CASE("undamped at or above the critical speed throws, damped above is fine") {
    CHECK_THROWS_AS(ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, 0.0, kVcr), std::domain_error);
    CHECK_THROWS_AS(ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, 0.0, 1.2 * kVcr), std::domain_error);
    CHECK_THROWS_AS(ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, 0.0, -kVcr), std::domain_error);
    CHECK_THROWS_AS(ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, -1.0, kV), std::domain_error);
    CHECK_NOTHROW(ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, 0.0, 0.999 * kVcr));
    const double w = ref::moving_load_deflection(0.0, kQ, kEI, kM, kK, 3e5, 1.5 * kVcr);
    CHECK(std::isfinite(w));
    CHECK(w > 0.0);
  }
}

// =====================================================================================
namespace {

// One Newmark step for ẍ + ω²x = 0 (independent of the header's algebra).
Eigen::Vector2d newmark_step(const Eigen::Vector2d& xv, double omega, double h, double beta, double gamma) {
  const double x0 = xv(0), v0 = xv(1), a0 = -omega * omega * x0;
  // Solve for a1: a1 = −ω² [x0 + h v0 + h²((½−β) a0 + β a1)].
  const double a1 =
      -omega * omega * (x0 + h * v0 + h * h * (0.5 - beta) * a0) / (1.0 + beta * omega * omega * h * h);
  const double x1 = x0 + h * v0 + h * h * ((0.5 - beta) * a0 + beta * a1);
  const double v1 = v0 + h * ((1.0 - gamma) * a0 + gamma * a1);
  return {x1, v1};
}

Eigen::Vector2cd amplification_eigenvalues(double omega, double h, double beta, double gamma) {
  Eigen::Matrix2d A;
  A.col(0) = newmark_step(Eigen::Vector2d(1.0, 0.0), omega, h, beta, gamma);
  A.col(1) = newmark_step(Eigen::Vector2d(0.0, 1.0), omega, h, beta, gamma);
  return Eigen::EigenSolver<Eigen::Matrix2d>(A, false).eigenvalues();
}

}  // namespace

TEST_SUITE("reference.closed_forms.newmark") {
  TEST_CASE("average acceleration: period ratio vs 1 + Omega^2/12 and 2 atan(Omega/2)") {
    const double omega = 2.0 * pi * 10.0;
    for (double W : {1e-3, 0.01, 0.1, 0.5, 1.0, 3.0, 10.0}) {
      const double h = W / omega;
      const double ratio = ref::newmark_period_ratio(omega, h, 0.25, 0.5);
      CHECK(ratio == doctest::Approx(W / (2.0 * std::atan(W / 2.0))).epsilon(1e-14));
    }
    const double W = 0.1;
    const double ratio = ref::newmark_period_ratio(omega, W / omega, 0.25, 0.5);
    CHECK(std::abs(ratio - (1.0 + W * W / 12.0)) < W * W * W * W / 100.0);
    CHECK(ratio - (1.0 + W * W / 12.0) == doctest::Approx(-std::pow(W, 4) / 180.0).epsilon(1e-2));
    MESSAGE("Omega = 0.1: T_num/T = " << ratio << " (1 + Omega^2/12 = " << 1.0 + W * W / 12.0 << ")");
  }

  TEST_CASE("spectral radius: 1 for average acceleration, < 1 for gamma > 1/2") {
    const double omega = 50.0;
    for (double W : {1e-3, 0.1, 1.0, 10.0, 1e3}) {
      CHECK(ref::newmark_spectral_radius(omega, W / omega, 0.25, 0.5) == doctest::Approx(1.0).epsilon(1e-15));
    }
    for (double gamma : {0.55, 0.6, 0.75, 1.0}) {
      const double beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
      double prev = 1.0;
      for (double W : {0.01, 0.1, 1.0, 10.0, 100.0}) {
        const double rho = ref::newmark_spectral_radius(omega, W / omega, beta, gamma);
        CHECK(rho < 1.0);
        CHECK(rho < prev);  // dissipation grows with Omega
        prev = rho;
      }
      const double W = 0.1;  // small-step asymptotics ρ ≈ 1 − (γ − ½) Ω²/2
      const double rho = ref::newmark_spectral_radius(omega, W / omega, beta, gamma);
      CHECK(std::abs(rho - (1.0 - 0.5 * (gamma - 0.5) * W * W)) < 0.1 * W * W * W);
    }
  }

  TEST_CASE("agrees with the eigenvalues of an amplification matrix built by stepping") {
    const double omega = 7.0;
    struct Scheme {
      double beta, gamma;
    };
    for (const Scheme sc : {Scheme{0.25, 0.5}, Scheme{1.0 / 6.0, 0.5}, Scheme{0.0, 0.5},
                            Scheme{1.0 / 12.0, 0.5}, Scheme{0.3025, 0.6}, Scheme{0.4, 0.7}}) {
      for (double W : {0.05, 0.3, 1.0, 1.9}) {
        const double h = W / omega;
        const Eigen::Vector2cd lam = amplification_eigenvalues(omega, h, sc.beta, sc.gamma);
        const double rho = std::max(std::abs(lam(0)), std::abs(lam(1)));
        CHECK(ref::newmark_spectral_radius(omega, h, sc.beta, sc.gamma) ==
              doctest::Approx(rho).epsilon(1e-12));
        const double phi = std::abs(std::arg(lam(0)));
        CHECK(ref::newmark_period_ratio(omega, h, sc.beta, sc.gamma) ==
              doctest::Approx(W / phi).epsilon(1e-12));
      }
    }
  }

  TEST_CASE("free-vibration simulation: period from zero crossings, constant amplitude") {
    const double omega = 2.0 * pi;  // T = 1 s
    const double W = 0.3, h = W / omega;
    Eigen::Vector2d y(1.0, 0.0);
    std::vector<double> crossings;
    double max_energy_err = 0.0;
    for (int n = 0; n < 20000 && crossings.size() < 41; ++n) {
      const Eigen::Vector2d y1 = newmark_step(y, omega, h, 0.25, 0.5);
      if (y(0) > 0.0 && y1(0) <= 0.0) {
        crossings.push_back((static_cast<double>(n) + y(0) / (y(0) - y1(0))) * h);
      }
      // Average acceleration conserves x² + (ẋ/ω)² only approximately per step; the
      // amplitude stays bounded by 1 + O(Ω²).
      max_energy_err =
          std::max(max_energy_err, std::abs(y1(0) * y1(0) + y1(1) * y1(1) / (omega * omega) - 1.0));
      y = y1;
    }
    REQUIRE(crossings.size() == 41);
    const double T_num = (crossings.back() - crossings.front()) / 40.0;
    // Linear interpolation of the crossing time has an O(Ω²) bias that cancels over periods.
    CHECK(T_num == doctest::Approx(ref::newmark_period_ratio(omega, h, 0.25, 0.5)).epsilon(1e-3));
    CHECK(max_energy_err < W * W);
  }

  TEST_CASE("classical special cases and limits") {
    const double omega = 3.0;
    // Central difference: φ = 2 asin(Ω/2), stable up to Ω = 2.
    for (double W : {0.1, 1.0, 1.9}) {
      CHECK(ref::newmark_period_ratio(omega, W / omega, 0.0, 0.5) ==
            doctest::Approx(W / (2.0 * std::asin(W / 2.0))).epsilon(1e-13));
      CHECK(ref::newmark_spectral_radius(omega, W / omega, 0.0, 0.5) == doctest::Approx(1.0));
    }
    CHECK(ref::newmark_spectral_radius(omega, 2.1 / omega, 0.0, 0.5) > 1.0);
    CHECK_THROWS_AS(ref::newmark_period_ratio(omega, 2.1 / omega, 0.0, 0.5), std::domain_error);
    // Linear acceleration: oscillatory/stable limit Ω = √12.
    CHECK_NOTHROW(ref::newmark_period_ratio(omega, 3.46 / omega, 1.0 / 6.0, 0.5));
    CHECK(ref::newmark_spectral_radius(omega, 3.47 / omega, 1.0 / 6.0, 0.5) > 1.0);
    // Fox–Goodwin (β = 1/12): fourth-order period accuracy.
    CHECK(std::abs(ref::newmark_period_ratio(omega, 0.1 / omega, 1.0 / 12.0, 0.5) - 1.0) < 1e-5);
    CHECK_THROWS_AS(ref::newmark_period_ratio(-1.0, 0.1, 0.25, 0.5), std::domain_error);
    CHECK_THROWS_AS(ref::newmark_spectral_radius(1.0, 0.0, 0.25, 0.5), std::domain_error);
  }
}

// =====================================================================================
namespace {

constexpr double kSpan = 5.0;  // m — simply supported span for the Frýba checks

// RK4 integration of q̈ + ω² q = F sin(Ω t) from rest (independent check of one mode).
double rk4_mode(double omega, double Omega, double F, double t_end, int steps) {
  const double h = t_end / static_cast<double>(steps);
  double q = 0.0, p = 0.0, t = 0.0;
  const auto acc = [&](double tt, double qq) { return F * std::sin(Omega * tt) - omega * omega * qq; };
  for (int i = 0; i < steps; ++i) {
    const double k1q = p, k1p = acc(t, q);
    const double k2q = p + 0.5 * h * k1p, k2p = acc(t + 0.5 * h, q + 0.5 * h * k1q);
    const double k3q = p + 0.5 * h * k2p, k3p = acc(t + 0.5 * h, q + 0.5 * h * k2q);
    const double k4q = p + h * k3p, k4p = acc(t + h, q + h * k3q);
    q += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
    p += h / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
    t += h;
  }
  return q;
}

}  // namespace

TEST_SUITE("reference.closed_forms.fryba") {
  TEST_CASE("static limit: mid-span deflection -> Q L^3 / (48 EI)") {
    const double L = kSpan, v = 1e-4;  // m/s: quasi-static
    const double t = 0.5 * L / v;
    const double w_static = kQ * L * L * L / (48.0 * kEI);
    const double w5 = ref::fryba_simply_supported_deflection(0.5 * L, t, kQ, kEI, kM, L, v, 5);
    const double w1 = ref::fryba_simply_supported_deflection(0.5 * L, t, kQ, kEI, kM, L, v, 1);
    const double w99 = ref::fryba_simply_supported_deflection(0.5 * L, t, kQ, kEI, kM, L, v, 99);
    CHECK(std::abs(w5 - w_static) / w_static < 1e-3);  // "enough modes" = 5 for 0.1 %
    CHECK(std::abs(w1 - w_static) / w_static > 1e-2);  // one mode: 96/π⁴ − 1 = −1.45 %
    CHECK(w1 / w_static == doctest::Approx(96.0 / std::pow(pi, 4)).epsilon(1e-6));
    CHECK(std::abs(w99 - w_static) / w_static < 1e-6);
    MESSAGE("L = " << L << " m: QL^3/(48EI) = " << w_static * 1e3 << " mm, 5 modes: " << w5 * 1e3 << " mm");
  }

  TEST_CASE("quasi-static shape for an off-centre load equals the static beam formula") {
    const double L = kSpan, v = 1e-4, a = 0.3 * L, b = L - a;
    const double t = a / v;
    for (double x : {0.1 * L, 0.3 * L, 0.55 * L, 0.9 * L}) {
      const double w_exact = (x <= a)
                                 ? kQ * b * x * (L * L - b * b - x * x) / (6.0 * L * kEI)
                                 : kQ * a * (L - x) * (L * L - a * a - (L - x) * (L - x)) / (6.0 * L * kEI);
      const double w = ref::fryba_simply_supported_deflection(x, t, kQ, kEI, kM, L, v, 200);
      CHECK(w == doctest::Approx(w_exact).epsilon(1e-6));
    }
  }

  TEST_CASE("boundary and initial conditions") {
    const double L = kSpan;
    CHECK(ref::fryba_simply_supported_deflection(0.4 * L, 0.0, kQ, kEI, kM, L, kV, 50) == 0.0);
    for (double frac : {0.05, 0.5, 0.95}) {
      const double t = frac * L / kV;
      CHECK(std::abs(ref::fryba_simply_supported_deflection(0.0, t, kQ, kEI, kM, L, kV, 50)) < 1e-18);
      CHECK(std::abs(ref::fryba_simply_supported_deflection(L, t, kQ, kEI, kM, L, kV, 50)) < 1e-15);
    }
    CHECK_THROWS_AS(ref::fryba_simply_supported_deflection(0.5 * L, 1.01 * L / kV, kQ, kEI, kM, L, kV, 5),
                    std::domain_error);
    CHECK_THROWS_AS(ref::fryba_simply_supported_deflection(0.5 * L, 0.1, kQ, kEI, kM, L, kV, 0),
                    std::domain_error);
    CHECK_THROWS_AS(ref::fryba_simply_supported_deflection(1.1 * L, 0.1, kQ, kEI, kM, L, kV, 5),
                    std::domain_error);
  }

  TEST_CASE("modal series converges (seed speed, load at mid-span)") {
    const double L = kSpan, t = 0.5 * L / kV;
    const auto w = [&](int n) {
      return ref::fryba_simply_supported_deflection(0.5 * L, t, kQ, kEI, kM, L, kV, n);
    };
    const double w_ref = w(4001);
    double prev_err = std::abs(w(1) - w_ref);
    for (int n : {3, 7, 15, 31, 63, 127}) {
      const double err = std::abs(w(n) - w_ref);
      CHECK(err < prev_err);
      if (n >= 15) CHECK(prev_err / err == doctest::Approx(8.0).epsilon(0.15));  // ~ n^{-3}
      prev_err = err;
    }
    CHECK(prev_err < 1e-6 * std::abs(w_ref));
    MESSAGE("L = " << L << " m, v = " << kV << " m/s, load at mid-span: w(L/2) = " << w_ref * 1e3
                   << " mm (static " << kQ * L * L * L / (48 * kEI) * 1e3 << " mm)");
  }

  TEST_CASE("single mode agrees with RK4 integration of the modal equation, incl. resonance") {
    const double L = kSpan;
    const double omega1 = (pi / L) * (pi / L) * std::sqrt(kEI / kM);
    const double v_res = omega1 * L / pi;  // Ω₁ = ω₁
    for (double v : {kV, v_res, v_res * (1 + 1e-9), 0.3 * v_res, 3.0 * v_res}) {
      const double Omega = pi * v / L;
      for (double frac : {0.25, 0.5, 1.0}) {
        const double t = frac * L / v;
        const double q = rk4_mode(omega1, Omega, 2.0 * kQ / (kM * L), t, 20000);
        const double w = ref::fryba_simply_supported_deflection(0.5 * L, t, kQ, kEI, kM, L, v, 1);
        CHECK(w == doctest::Approx(q).epsilon(1e-9).scale(kQ * L * L * L / (48 * kEI)));
      }
    }
    MESSAGE("L = " << L << " m: first resonance speed v = " << v_res << " m/s");
  }
}
