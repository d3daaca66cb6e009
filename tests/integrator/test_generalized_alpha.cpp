// The generalised-alpha family (Newmark, HHT-alpha, generalised-alpha) of core/integrator/schemes.hpp:
// parameters, the engine coefficients against the raw weighted equilibrium, measured order of
// accuracy against a closed form, the spectral radius at infinity, and the numerical damping and
// period measured from free vibration against the amplification matrix's eigenvalues.
#include "integrator/linear_stepper.hpp"
#include "integrator/schemes.hpp"
#include "integrator/stability.hpp"
#include "support/closed_forms.hpp"
#include "support/sdof_reference.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

using namespace trackdyn;
using integrator::SchemeChoice;

namespace {
// Schur-Cohn (Jury) test on the characteristic polynomial l^3 + c2 l^2 + c1 l + c0 of A (its
// coefficients are well conditioned; the eigenvalues near a triple root are not): every root in
// the closed unit disc, to `tol`.
bool jury_stable(const Eigen::Matrix3d& A, double tol) {
  const double c2 = -A.trace(), c1 = 0.5 * (A.trace() * A.trace() - (A * A).trace()), c0 = -A.determinant();
  return 1.0 + c2 + c1 + c0 >= -tol && 1.0 - c2 + c1 - c0 >= -tol && std::abs(c0) <= 1.0 + tol &&
         1.0 - c0 * c0 >= std::abs(c0 * c2 - c1) - tol;
}

// The members the accuracy and damping tests run, with a name for the messages.
std::vector<std::pair<std::string, SchemeChoice>> members() {
  return {{"newmark", integrator::newmark()},
          {"hht(-0.1)", integrator::hht(-0.1)},
          {"hht(-1/3)", integrator::hht(-1.0 / 3.0)},
          {"generalized_alpha(0.8)", integrator::generalized_alpha(0.8)},
          {"generalized_alpha(0.5)", integrator::generalized_alpha(0.5)},
          {"generalized_alpha(0)", integrator::generalized_alpha(0.0)}};
}

std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("integrator: scheme makers follow Hilber 1977 and Chung & Hulbert 1993 and validate their range") {
  // HHT: alpha_f = -alpha, alpha_m = 0, gamma = 1/2 - alpha, beta = (1 - alpha)^2 / 4.
  const SchemeChoice h = integrator::hht(-0.1);
  CHECK(h.kind == integrator::SchemeKind::hht);
  CHECK(h.alpha_f == doctest::Approx(0.1).epsilon(1e-15));
  CHECK(h.alpha_m == 0.0);
  CHECK(h.gamma == doctest::Approx(0.6).epsilon(1e-15));
  CHECK(h.beta == doctest::Approx(0.3025).epsilon(1e-15));
  // Generalised-alpha at rho_inf = 0.8: am = 0.6/1.8, af = 0.8/1.8, gamma = 1/2 - am + af, beta.
  const SchemeChoice g = integrator::generalized_alpha(0.8);
  CHECK(g.alpha_m == doctest::Approx(1.0 / 3.0).epsilon(1e-15));
  CHECK(g.alpha_f == doctest::Approx(4.0 / 9.0).epsilon(1e-15));
  CHECK(g.gamma == doctest::Approx(0.5 + 1.0 / 9.0).epsilon(1e-15));
  CHECK(g.beta == doctest::Approx(0.25 * (1.0 + 1.0 / 9.0) * (1.0 + 1.0 / 9.0)).epsilon(1e-15));
  // rho_inf = 1 is average acceleration in weighted form; HHT at alpha = -1/3 is rho_inf = 1/2.
  const SchemeChoice g1 = integrator::generalized_alpha(1.0);
  CHECK(g1.beta == doctest::Approx(0.25));
  CHECK(g1.gamma == doctest::Approx(0.5));
  const SchemeChoice h3 = integrator::hht(-1.0 / 3.0), g5 = integrator::generalized_alpha(0.5);
  CHECK(h3.alpha_f == doctest::Approx(g5.alpha_f).epsilon(1e-14));
  CHECK(g5.alpha_m == doctest::Approx(0.0).epsilon(1e-14));
  CHECK(h3.beta == doctest::Approx(g5.beta).epsilon(1e-14));
  // Out of range: a clear message with the allowed range.
  CHECK(thrown([] { (void)integrator::hht(-0.4); }).find("[-1/3, 0]") != std::string::npos);
  CHECK(thrown([] { (void)integrator::hht(0.1); }).find("[-1/3, 0]") != std::string::npos);
  CHECK(thrown([] { (void)integrator::generalized_alpha(1.2); }).find("[0, 1]") != std::string::npos);
  CHECK(thrown([] { (void)integrator::generalized_alpha(-0.1); }).find("[0, 1]") != std::string::npos);
  CHECK(thrown([] { (void)integrator::newmark(0.1, 0.5); }).find("conditionally stable") !=
        std::string::npos);
  CHECK(thrown([] { (void)integrator::newmark(0.25, 0.4); }).find("[0.5, 1.5]") != std::string::npos);
  CHECK(thrown([] { (void)integrator::newmark(0.0, 0.5); }).find("(0, 1]") != std::string::npos);
  CHECK(thrown([] { (void)integrator::newmark(std::nan(""), 0.5); }).find("(0, 1]") != std::string::npos);
}

TEST_CASE("integrator: with alpha_m = alpha_f = 0 the implicit coefficients are Newmark's") {
  // Newmark's method written out here from its defining updates (Bathe, Finite Element Procedures,
  // 9.2.4): u' = u + dt v + dt^2 ((1/2 - beta) a + beta a'), v' = v + dt ((1 - gamma) a + gamma a').
  const double dt = 1e-3, beta = 0.3025, gamma = 0.6;
  const integrator::ImplicitCoefficients c =
      integrator::implicit_coefficients(integrator::newmark(beta, gamma), dt);
  const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt);
  CHECK(c.mass == doctest::Approx(a0).epsilon(1e-14));
  CHECK(c.damping == doctest::Approx(a1).epsilon(1e-14));
  CHECK(c.c_f == 0.0);
  for (const auto& [u, v, a] :
       {std::array{1.0, 0.0, 0.0}, std::array{0.0, 1.0, 0.0}, std::array{0.0, 0.0, 1.0}}) {
    const double u_new = 0.3;
    // a' from the displacement update, then v' from the velocity update.
    const double a_new = (u_new - u - dt * v - dt * dt * (0.5 - beta) * a) / (beta * dt * dt);
    const double v_new = v + dt * ((1.0 - gamma) * a + gamma * a_new);
    CHECK(c.acceleration(u_new, u, v, a) == doctest::Approx(a_new).epsilon(1e-12));
    CHECK(c.trial_velocity(u_new, u, v, a) == doctest::Approx(v_new).epsilon(1e-12));
    // History: K_hat u' = r_hat with r_hat = M hm + C hc is M a' + C v' + K u' = 0 rearranged, so
    // hm = a0 u' - a' and hc = a1 u' - v' for any u' (differences of terms of size a0 u', a1 u':
    // rounding relative to those).
    CHECK(c.m_u * u + c.m_v * v + c.m_a * a ==
          doctest::Approx(a0 * u_new - a_new).epsilon(1e-14).scale(a0 * u_new));
    CHECK(c.c_u * u + c.c_v * v + c.c_a * a ==
          doctest::Approx(a1 * u_new - v_new).epsilon(1e-14).scale(a1 * u_new));
    CHECK(c.predict(u, v, a) == doctest::Approx(u + dt * v + 0.5 * dt * dt * a).epsilon(1e-14));
  }
}

TEST_CASE("integrator: the LinearStepper's steps satisfy the weighted equilibrium and Newmark's updates") {
  // 3-DOF damped, loaded chain; each step's (u, v, a) must satisfy (GA), (N1), (N2) of
  // schemes.hpp to rounding: the coefficient algebra an engine codes against, checked against
  // the defining equations.
  Eigen::MatrixXd M(3, 3), C(3, 3), K(3, 3);
  M << 2, 0.5, 0, 0.5, 3, 0.2, 0, 0.2, 1;
  K << 400, -200, 0, -200, 500, -300, 0, -300, 300;
  C = 0.01 * K + 0.3 * M;
  const auto load = [](double t, Eigen::VectorXd& F) {
    F << std::sin(3.0 * t), 0.0, 2.0 * std::cos(5.0 * t);
  };
  const double dt = 0.02;
  for (const SchemeChoice& s :
       {integrator::newmark(), integrator::hht(-0.2), integrator::generalized_alpha(0.3)}) {
    integrator::LinearStepper st(M, C, K, s, dt, load);
    Eigen::VectorXd u0(3), v0(3), F0(3), F1(3);
    u0 << 0.01, -0.02, 0.03;
    v0 << 0.1, 0.0, -0.1;
    st.start(u0, v0);
    double worst = 0.0;
    for (int n = 0; n < 50; ++n) {
      const Eigen::VectorXd un = st.u(), vn = st.v(), an = st.a();
      const double t = st.time();
      st.step();
      load(t, F0);
      load(t + dt, F1);
      const Eigen::VectorXd& u1 = st.u();
      const Eigen::VectorXd& v1 = st.v();
      const Eigen::VectorXd& a1 = st.a();
      const double am = s.alpha_m, af = s.alpha_f;
      const Eigen::VectorXd ga = (1 - am) * M * a1 + am * M * an + (1 - af) * (C * v1 + K * u1) +
                                 af * (C * vn + K * un) - (1 - af) * F1 - af * F0;
      const Eigen::VectorXd n1 = u1 - un - dt * vn - dt * dt * ((0.5 - s.beta) * an + s.beta * a1);
      const Eigen::VectorXd n2 = v1 - vn - dt * ((1 - s.gamma) * an + s.gamma * a1);
      worst = std::max({worst, ga.norm() / (K * u1).norm(), n1.norm() / u1.norm(), n2.norm() / v1.norm()});
    }
    CHECK(worst < 1e-11);
  }
}

TEST_CASE(
    "integrator: Newmark avg. acc., HHT-alpha and generalised-alpha converge with order 2 (damped, forced "
    "SDOF)") {
  // Max error over 3 s against the closed form, halving dt (25 ... 400 steps per period): the
  // observed order log2(e(dt)/e(dt/2)) is 2 for every member with gamma = 1/2 - am + af.
  const test::ForcedSdof sdof;
  const auto schemes = members();
  for (const auto& [name, s] : schemes) {
    double previous = 0.0;
    for (int spp : {25, 50, 100, 200, 400}) {
      const double e = sdof.max_error(s, spp, 3.0);
      if (previous > 0.0) {
        const double order = std::log2(previous / e);
        MESSAGE(name << ": steps/period " << spp << " max error " << e << " order " << order);
        if (spp >= 100) CHECK(order == doctest::Approx(2.0).epsilon(0.05));
      }
      previous = e;
    }
  }
}

TEST_CASE("integrator: the amplification matrix of the Newmark members matches Newmark's closed form") {
  // tests/support/closed_forms.hpp: spectral radius and period ratio of Newmark(beta, gamma).
  for (const auto& [b, g] : {std::pair{0.25, 0.5}, std::pair{0.3025, 0.6}}) {
    for (double W : {0.1, 0.5, 1.0, 3.0}) {
      const integrator::SpectralProperties p = integrator::spectral_properties(integrator::newmark(b, g), W);
      CHECK(p.spectral_radius ==
            doctest::Approx(reference::newmark_spectral_radius(W, 1.0, b, g)).epsilon(1e-12));
      CHECK(p.period_ratio == doctest::Approx(reference::newmark_period_ratio(W, 1.0, b, g)).epsilon(1e-12));
    }
  }
}

TEST_CASE("integrator: spectral radius tends to rho_inf (generalised-alpha) and (1+alpha)/(1-alpha) (HHT)") {
  // Chung & Hulbert place a triple root -rho_inf at omega dt -> infinity: the characteristic
  // polynomial of A(Omega) tends to (l + rho_inf)^3 (its coefficients are well conditioned, unlike
  // the triple root itself). The radius itself approaches slowly: an O(1/Omega^2) change of the
  // coefficients moves a triple root by O(Omega^(-2/3)), about 2e-3 at Omega = 1e4.
  for (double r : {0.0, 0.3, 0.5, 0.8, 1.0}) {
    const SchemeChoice s = integrator::generalized_alpha(r);
    const Eigen::Matrix3d A = integrator::amplification_matrix(s, 1e7);
    const double c2 = -A.trace();
    const double c1 = 0.5 * (A.trace() * A.trace() - (A * A).trace());
    const double c0 = -A.determinant();
    CHECK(c2 == doctest::Approx(3.0 * r).epsilon(1e-6));
    CHECK(c1 == doctest::Approx(3.0 * r * r).epsilon(1e-6));
    CHECK(c0 == doctest::Approx(r * r * r).epsilon(1e-6));
    const double rho = integrator::spectral_properties(s, 1e4).spectral_radius;
    MESSAGE("generalized_alpha(" << r << "): spectral radius at Omega = 1e4: " << rho);
    CHECK(std::abs(rho - r) < 3e-3);
    // Unconditionally stable: every root in the unit disc over the whole range.
    for (double W = 0.01; W < 1e6; W *= 1.2)
      CHECK(jury_stable(integrator::amplification_matrix(s, W), 1e-10));
  }
  for (double alpha : {-0.05, -0.1, -0.2, -1.0 / 3.0}) {
    const double rho = integrator::spectral_properties(integrator::hht(alpha), 1e4).spectral_radius;
    MESSAGE("hht(" << alpha << "): spectral radius at Omega = 1e4: " << rho << " vs "
                   << (1 + alpha) / (1 - alpha));
    // Simple roots except at alpha = -1/3 (= generalised-alpha with rho_inf = 1/2: a triple root).
    CHECK(std::abs(rho - (1.0 + alpha) / (1.0 - alpha)) < (alpha < -0.3 ? 3e-3 : 1e-6));
    for (double W = 0.01; W < 1e6; W *= 1.2)
      CHECK(jury_stable(integrator::amplification_matrix(integrator::hht(alpha), W), 1e-10));
  }
}

TEST_CASE("integrator: numerical damping and period measured in free vibration equal the eigenvalue values") {
  // Undamped free vibration; the principal pair is measured from the displacement history by a
  // least-squares two-term recurrence after the spurious root has decayed, and compared with the
  // eigenvalues of the amplification matrix (built from the raw equations, not the stepper).
  const auto schemes = members();
  for (const auto& [name, s] : schemes) {
    for (double W : {0.1, 0.5, 1.0, 3.0}) {
      const integrator::SpectralProperties p = integrator::spectral_properties(s, W);
      REQUIRE(p.oscillatory);
      const std::vector<double> u = test::free_vibration(s, W, 400);
      const std::complex<double> ln = test::measured_principal_log(u, 100, 399);
      const double xi = -ln.real() / std::abs(ln), period = W / ln.imag();
      MESSAGE(name << " Omega " << W << ": xi_bar " << xi << " (eig " << p.damping_ratio << "), T/T0 "
                   << period << " (eig " << p.period_ratio << "), rho " << p.spectral_radius);
      CHECK(std::abs(xi - p.damping_ratio) <= 1e-6 * std::abs(p.damping_ratio) + 1e-11);
      CHECK(period == doctest::Approx(p.period_ratio).epsilon(1e-9));
    }
  }
}

TEST_CASE(
    "integrator: Newmark average acceleration has no numerical damping (energy kept over 1000 periods)") {
  // rho = 1 exactly: the discrete energy (u^2 + (v/omega)^2)/2 of a free undamped oscillator is
  // conserved by the trapezoidal rule, to rounding, over 1000 periods at 20 steps per period;
  // the same run with generalised-alpha (rho_inf = 0.8) loses a measurable fraction.
  const double W = 2.0 * M_PI / 20.0;
  const std::vector<double> nm = test::free_vibration(integrator::newmark(), W, 20000);
  const std::vector<double> ga = test::free_vibration(integrator::generalized_alpha(0.8), W, 20000);
  double nm_peak = 0.0, ga_peak = 0.0;
  for (std::size_t i = nm.size() - 40; i < nm.size(); ++i) {
    nm_peak = std::max(nm_peak, std::abs(nm[i]));
    ga_peak = std::max(ga_peak, std::abs(ga[i]));
  }
  CHECK(nm_peak <= 1.0 + 1e-9);
  CHECK(nm_peak > 1.0 - 0.5 * W * W);  // crest sampling only
  const double xi = integrator::spectral_properties(integrator::generalized_alpha(0.8), W).damping_ratio;
  CHECK(ga_peak < std::exp(-xi * W * 19000.0));
  CHECK(xi > 1e-6);
}
