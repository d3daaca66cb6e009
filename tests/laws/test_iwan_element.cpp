// The Iwan element of the SDK (trackdyn/sdk/iwan_element.hpp): 16 parallel Jenkins elements
// (spring + Coulomb slider) with log-logistic slip displacements, used by zener_extended. Its
// exact update against the closed-form loops (virgin curve, Masing reversals, loop area), its
// describing function against the first harmonic of the update itself, the 16-element quadrature
// against the continuous distribution, and the softening curve it makes against Kraus' law (and
// what Berg's element makes of the same data).
//
// Units: u m (+ = compression), F N/m, k N/m^2 (per unit length), delta m; K = k' + i k'' N/m^2,
// e^{+i w t}.
#include <doctest/doctest.h>

#include <trackdyn/sdk/berg_friction.hpp>
#include <trackdyn/sdk/iwan_element.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace {

using trackdyn::sdk::BergFriction;
using trackdyn::sdk::IwanElement;
using cplx = std::complex<double>;
constexpr double pi = std::numbers::pi;

/// Drives an element through a path of deflections, committing every step.
struct Driver {
  const IwanElement& e;
  std::array<double, IwanElement::state_size> z{};
  double u = 0.0, force = 0.0, slope = 0.0;
  explicit Driver(const IwanElement& el) : e(el) {}
  void to(double u_new) {
    std::array<double, IwanElement::state_size> t{};
    const auto r = e.update(z.data(), u_new - u, t.data());
    z = t;
    u = u_new;
    force = r.force;
    slope = r.slope;
  }
};

/// First harmonic of the element's force over one cycle u = u0 + a sin(theta), sampled at n points
/// (the trapezoidal rule on a periodic integrand; the loop is piecewise smooth, so it converges
/// as n^-2 at the kinks). Runs `cycles` cycles first and measures the last.
cplx sampled_harmonic(Driver& d, double u0, double a, int n, int cycles) {
  cplx K{0.0, 0.0};
  for (int c = 0; c < cycles; ++c) {
    double s = 0.0, co = 0.0;
    for (int i = 1; i <= n; ++i) {
      const double th = 2.0 * pi * i / n;
      d.to(u0 + a * std::sin(th));
      s += d.force * std::sin(th);
      co += d.force * std::cos(th);
    }
    K = {2.0 * s / (n * a), 2.0 * co / (n * a)};
  }
  return K;
}

/// The continuous element's describing function over k (the log-logistic stiffness density of
/// shape 2m about delta_c = 1), by the midpoint rule in s = ln(delta) on [-S, S], M points.
cplx continuous(double a, double m, int M) {
  const double n = 2.0 * m, S = 40.0 / n, h = 2.0 * S / M;
  cplx K{0.0, 0.0};
  for (int i = 0; i < M; ++i) {
    const double s = -S + (i + 0.5) * h, e = std::exp(-n * std::abs(s));
    K += h * n * e / ((1.0 + e) * (1.0 + e)) * IwanElement::jenkins(a, std::exp(s));
  }
  return K;
}

}  // namespace

TEST_CASE("iwan: the 16 elements are the Gauss-Legendre quadrature of the log-logistic distribution") {
  // Expectation: k_j = k w_j/2 sum to k (the weights sum to 2 to rounding); delta_j ascending and
  // symmetric about delta_c in log (delta_j delta_{17-j} = delta_c^2, the nodes are symmetric);
  // each node's cumulative fraction q_j = 1/(1 + (delta_j/delta_c)^(-2m)) = (1 + x_j)/2.
  const double k = 3e7, dc = 2e-5;
  for (const double m : {0.2, 0.5, 1.0, 5.0}) {
    const IwanElement e(k, dc, m);
    double sum = 0.0;
    for (int j = 0; j < IwanElement::elements; ++j) {
      const auto J = static_cast<std::size_t>(j);
      sum += e.stiffness()[J];
      if (j > 0) CHECK(e.slip()[J] > e.slip()[J - 1]);
      CHECK(e.slip()[J] * e.slip()[15 - J] == doctest::Approx(dc * dc).epsilon(1e-13));
      const double q = 1.0 / (1.0 + std::pow(e.slip()[J] / dc, -2.0 * m));
      CHECK(q == doctest::Approx(0.5 * (1.0 + IwanElement::gauss_nodes[J])).epsilon(1e-12));
    }
    CHECK(sum == doctest::Approx(k).epsilon(1e-15));
    CHECK(e.describing_function(0.5 * e.slip()[0]) == cplx(sum, 0.0));  // all stick below the smallest slip
  }
}

TEST_CASE("iwan: virgin curve, Masing reversals and hold tangents of the exact update") {
  // Expectation: a monotonic load from the virgin state follows F_v(u) = sum k_j clamp(u, +-delta_j)
  // with slope sum over the sticking elements; from a reversal (u_r, F_r) the branch is
  // F_r - 2 F_v((u_r - u)/2) (Masing); the symmetric loop closes exactly (perfect memory: after
  // a smaller inner loop the outer branch continues where it left). At a hold (u = u_n) a sliding
  // element's tangent is k_j/2, the mean of its one-sided slopes 0 and k_j.
  const IwanElement e(3e7, 2e-5, 0.5);
  Driver d(e);
  const double ur = 1e-4;
  double worst = 0.0;
  for (int i = 1; i <= 400; ++i) {
    const double u = ur * i / 400.0;
    d.to(u);
    worst = std::max(worst, std::abs(d.force - e.virgin(u).force) / e.virgin(ur).force);
  }
  const double Fr = d.force;
  for (int i = 1; i <= 800; ++i) {  // unload to -ur
    const double u = ur - 2.0 * ur * i / 800.0;
    d.to(u);
    worst = std::max(worst, std::abs(d.force - (Fr - 2.0 * e.virgin(0.5 * (ur - u)).force)) / Fr);
  }
  CHECK(d.force == doctest::Approx(-Fr).epsilon(1e-12));  // the loop's lower tip: -F_v(ur)
  // an inner loop -ur -> -ur/2 -> -ur, then the outer loading branch from (-ur, -Fr)
  for (int i = 1; i <= 100; ++i) d.to(-ur + 0.5 * ur * i / 100.0);
  for (int i = 1; i <= 100; ++i) d.to(-0.5 * ur - 0.5 * ur * i / 100.0);
  for (int i = 1; i <= 800; ++i) {
    const double u = -ur + 2.0 * ur * i / 800.0;
    d.to(u);
    worst = std::max(worst, std::abs(d.force - (-Fr + 2.0 * e.virgin(0.5 * (u + ur)).force)) / Fr);
  }
  MESSAGE("Iwan element: worst deviation from the virgin curve and Masing's branches "
          << worst << " of the tip force");
  CHECK(worst <= 1e-13);
  CHECK(d.force == doctest::Approx(Fr).epsilon(1e-12));  // the loop closes at the upper tip
  // Hold at the tip: elements with delta_j < ur slide (tangent k_j/2), the others stick (k_j).
  const double loading_slope = d.slope;
  d.to(d.u);
  double expected = 0.0, sticking = 0.0;
  for (int j = 0; j < IwanElement::elements; ++j) {
    const auto J = static_cast<std::size_t>(j);
    expected += e.slip()[J] < ur ? 0.5 * e.stiffness()[J] : e.stiffness()[J];
    sticking += e.slip()[J] < ur ? 0.0 : e.stiffness()[J];
  }
  CHECK(d.slope == doctest::Approx(expected).epsilon(1e-14));
  CHECK(loading_slope == doctest::Approx(sticking).epsilon(1e-14));
}

TEST_CASE("iwan: the describing function is the first harmonic of the update about any offset") {
  // Expectation (Caughey 1960 per Jenkins element, summed): after one cycle about any offset u0 and
  // after a preload, the loop is the symmetric one of each element (shakedown in one cycle), so
  // the first harmonic of the update's force equals describing_function(a) -- to the sampling
  // error of the n-point rule at the loop's kinks, O(n^-2): measured with n = 20 000, the closed
  // form within 1e-7 of k. The loop area (trapezoidal rule on the loop) is sum 4 k_j delta_j (a - delta_j)
  // and Im K = W/(pi a^2) >= 0 (passive).
  const double k = 3e7;
  const IwanElement e(k, 2e-5, 0.5);
  double worst = 0.0, worst_w = 0.0;
  for (const double u0 : {0.0, 3e-4, -1e-4})
    for (const double a : {2e-7, 5e-6, 2e-5, 6e-5, 3e-4}) {
      Driver d(e);
      for (int i = 1; i <= 100; ++i) d.to(u0 * i / 100.0);  // the preload from the virgin state
      const cplx K = sampled_harmonic(d, u0, a, 20000, 2);
      const cplx H = e.describing_function(a);
      worst = std::max(worst, std::abs(K - H) / k);
      CHECK(H.imag() >= 0.0);
      // loop area of the last cycle by the trapezoidal rule on F du
      double W = 0.0, u_prev = d.u, f_prev = d.force;
      for (int i = 1; i <= 20000; ++i) {
        d.to(u0 + a * std::sin(2.0 * pi * i / 20000));
        W += 0.5 * (d.force + f_prev) * (d.u - u_prev);
        u_prev = d.u;
        f_prev = d.force;
      }
      const double W_exact = e.loop_energy(a);
      worst_w = std::max(worst_w, std::abs(W - W_exact) / (k * a * a));
      CHECK(W_exact == doctest::Approx(pi * a * a * H.imag()).epsilon(1e-12));
    }
  MESSAGE("Iwan element: |K_sampled - K_closed form| <= " << worst << " k, loop area within " << worst_w
                                                          << " k a^2");
  CHECK(worst <= 1e-7);
  CHECK(worst_w <= 1e-7);
  // One Jenkins element in closed form: at a = 2 delta, phi = pi/2, k' = k/2, k'' = k/pi.
  const cplx J2 = IwanElement::jenkins(2.0, 1.0);
  CHECK(J2.real() == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(J2.imag() == doctest::Approx(1.0 / pi).epsilon(1e-15));
  // large amplitude: k' -> (8/(3 pi)) (delta/a)^(3/2) (phi -> 2 sqrt(delta/a)), k'' -> 4 delta/(pi a)
  const cplx Jl = IwanElement::jenkins(1e6, 1.0);
  CHECK(Jl.real() == doctest::Approx(8.0 / (3.0 * pi) * 1e-9).epsilon(1e-5));
  CHECK(Jl.imag() == doctest::Approx(4.0 / pi * 1e-6).epsilon(1e-5));
}

TEST_CASE("iwan: 16 elements against the continuous log-logistic distribution") {
  // Expectation: the Gauss-Legendre quadrature in the cumulative fraction q converges to the
  // continuous Iwan element; its error, largest where the smallest or the largest element starts
  // to slip, is stated in iwan_element.hpp: over amplitudes 1e-4..1e4 delta_c, |k'_16 - k'| and
  // |k''_16 - k''| <= 0.7 % and 0.9 % of k at m = 0.2, <= 0.5 %, 0.6 % at m = 0.3, <= 0.3 %,
  // 0.4 % at m = 0.5, <= 0.2 % for m >= 1 (measured: 0.67/0.82, 0.44/0.56, 0.26/0.36, 0.16/0.13,
  // 0.08/0.07 and 0.03/0.03 % at m = 0.2, 0.3, 0.5, 1, 2, 5). The reference's own error (midpoint
  // rule across the Jenkins kernel's kink at delta = a, M = 4000 against 8000: <= 1.4e-5) is
  // checked to stay 25 x below the smallest error measured.
  struct Case {
    double m, bound_storage, bound_loss;
  };
  for (const Case c : {Case{0.2, 7e-3, 9e-3}, Case{0.3, 5e-3, 6e-3}, Case{0.5, 3e-3, 4e-3},
                       Case{1.0, 2e-3, 2e-3}, Case{2.0, 2e-3, 2e-3}, Case{5.0, 2e-3, 2e-3}}) {
    const IwanElement e(1.0, 1.0, c.m);
    double ws = 0.0, wl = 0.0, ref_err = 0.0;
    for (int i = -80; i <= 80; ++i) {
      const double a = std::pow(10.0, i / 20.0);
      const cplx K = continuous(a, c.m, 4000);
      if (i % 10 == 0) ref_err = std::max(ref_err, std::abs(K - continuous(a, c.m, 8000)));
      const cplx H = e.describing_function(a);
      ws = std::max(ws, std::abs(H.real() - K.real()));
      wl = std::max(wl, std::abs(H.imag() - K.imag()));
    }
    MESSAGE("m_iwan " << c.m << ": 16 elements vs continuous: max |dk'| " << ws << " k, max |dk''| " << wl
                      << " k (reference error " << ref_err << ")");
    CHECK(ref_err <= 4e-5 * std::max(ws, wl) / 2.5e-3);
    CHECK(ws <= c.bound_storage);
    CHECK(wl <= c.bound_loss);
  }
}

namespace {
/// The largest |k'(a)/k'(0) - kraus(a)| over a in [a_c/100, 100 a_c] (0.1 decade), kraus(a) =
/// 1/(1 + (a/a_c)^(2 m)), a_c = 1, for a storage curve `storage(a)` (relative).
template <class F>
double kraus_misfit(F storage, double m) {
  double w = 0.0;
  for (int i = -20; i <= 20; ++i) {
    const double a = std::pow(10.0, i / 10.0);
    w = std::max(w, std::abs(storage(a) - 1.0 / (1.0 + std::pow(a, 2.0 * m))));
  }
  return w;
}
}  // namespace

TEST_CASE("iwan: the element shapes Kraus softening curves that Berg's element cannot") {
  // Expectation: Kraus' storage curve 1/(1 + (a/a_c)^(2m)) (filled rubber: m ~ 0.3..0.7) is matched
  // by the Iwan element's k'(a)/k to about 1 % (over a_c/100..100 a_c) with m_iwan ~ m and
  // delta_c ~ a_c/2.3 (searched on a grid). Berg's element has one shape (1 - k'/k0 ~ a/x2 at small
  // amplitude, k' ~ (x2/a)^(3/2) at large: a Kraus curve of m ~ 0.5): it comes within ~2 % of
  // m = 0.5 but misses m = 0.3 and 0.7 by ~10 % for any x2.
  for (const double m : {0.3, 0.5, 0.7}) {
    double best_iwan = HUGE_VAL, best_m = 0.0, best_d = 0.0, best_berg = HUGE_VAL;
    for (int im = 0; im <= 30; ++im) {
      const double mi = 0.2 + 0.025 * im;
      for (int id = -10; id <= 10; ++id) {
        const double dc = std::pow(10.0, -0.37 + 0.02 * id);
        const IwanElement e(1.0, dc, mi);
        const double w = kraus_misfit([&](double a) { return e.describing_function(a).real(); }, m);
        if (w < best_iwan) best_iwan = w, best_m = mi, best_d = dc;
      }
    }
    for (int ix = -40; ix <= 40; ++ix) {
      const BergFriction b(1.0, std::pow(10.0, 0.025 * ix));
      best_berg = std::min(
          best_berg, kraus_misfit([&](double a) { return b.describing_function(a).real() / b.k0(); }, m));
    }
    MESSAGE("Kraus m " << m << ": Iwan misfit " << best_iwan << " (m_iwan " << best_m << ", delta_c "
                       << best_d << " a_c), Berg misfit " << best_berg);
    CHECK(best_iwan <= 0.0125);
    if (m == 0.5) {
      CHECK(best_berg <= 0.025);
    } else {
      CHECK(best_berg >= 5.0 * best_iwan);
    }
  }
}
