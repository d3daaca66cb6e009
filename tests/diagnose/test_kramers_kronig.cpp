// Kramers–Kronig consistency of storage and loss parts (diagnose/kramers_kronig.hpp), against closed
// forms: a Zener solid and a three-mode Prony series are causal linear responses, so with noise
// their two parts must come out consistent (deviation about the noise); a phase offset and a
// rate-independent hysteresis (constant storage and loss) are not, and must be flagged.
#include "diagnose/kramers_kronig.hpp"
#include "random/rng.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <vector>

using namespace trackdyn;
using cplx = std::complex<double>;

namespace kk_test {

// 11 angular frequencies 0.3 ... 30 rad/s (the NIST DMA window).
std::vector<double> window() {
  std::vector<double> w;
  for (int i = 0; i < 11; ++i) w.push_back(0.3 * std::pow(100.0, i / 10.0));
  return w;
}

struct Sweep {
  std::vector<double> omega, storage, loss;
};

// K*(w) e^{i phase} with independent relative (log-normal) noise on each part.
Sweep measure(const std::function<cplx(double)>& modulus, double noise, double phase_deg, unsigned seed) {
  Sweep s;
  s.omega = window();
  random::Rng rng(seed);
  for (double w : s.omega) {
    const cplx K = modulus(w) * std::polar(1.0, phase_deg * M_PI / 180.0);
    s.storage.push_back(K.real() * std::exp(rng.normal(0.0, noise)));
    s.loss.push_back(K.imag() * std::exp(rng.normal(0.0, noise)));
  }
  return s;
}

// Zener (standard linear solid): K* = k1 + k2 i w tau / (1 + i w tau).
cplx zener(double w, double tau) {
  const cplx iwt(0.0, w * tau);
  return 60e6 + 20e6 * iwt / (1.0 + iwt);
}

cplx prony3(double w) {
  cplx K = 10e6;
  for (double tau : {0.01, 0.2, 5.0}) {
    const cplx iwt(0.0, w * tau);
    K += 8e6 * iwt / (1.0 + iwt);
  }
  return K;
}

diagnose::ConsistencyCheck check(const Sweep& s, double noise, unsigned long long seed = 1) {
  return diagnose::storage_loss_consistency(s.omega, s.storage, s.loss, noise, noise, seed);
}

}  // namespace kk_test

TEST_CASE("Kramers-Kronig: a noise-free Zener is reproduced by the non-negative spectrum") {
  // Its loss peak (w tau = 1) inside the window: the joint fit reproduces both parts to the
  // grid's representation error (one relaxation time between two grid times 0.2 decades apart:
  // about 1 % of the loss, below the kMinDeviation floor that is there for it), and its spectrum's
  // parts are the closed form's between the measured points too.
  const kk_test::Sweep s = kk_test::measure([](double w) { return kk_test::zener(w, 0.3); }, 0.0, 0.0, 1);
  const auto c = kk_test::check(s, 1e-3);
  CHECK(c.consistent);
  CHECK(c.storage_rms < 2e-3);
  CHECK(c.loss_rms < diagnose::kMinDeviation);
  for (double w : {0.5, 2.0, 9.0}) {
    const cplx K = kk_test::zener(w, 0.3);
    CHECK(c.joint.storage(w) == doctest::Approx(K.real()).epsilon(3e-3));
    CHECK(c.joint.loss(w) == doctest::Approx(K.imag()).epsilon(2e-2));
  }
  for (double g : c.joint.weight) CHECK(g >= 0.0);  // non-negative, hence causal
}

TEST_CASE("Kramers-Kronig: Zener and Prony data with noise are consistent, deviation about the noise") {
  // A causal linear response: a positive spectrum fits both parts to their noise, so the loss
  // deviation is ~ the noise (RMS of 11 N(0, sigma) draws, minus what the fit absorbs) and z ~ 1.
  for (double noise : {0.01, 0.03})
    for (unsigned seed : {11u, 12u, 13u}) {
      for (double tau : {0.03, 0.3, 3.0}) {
        const auto c = kk_test::check(
            kk_test::measure([tau](double w) { return kk_test::zener(w, tau); }, noise, 0.0, seed), noise,
            seed);
        INFO("Zener tau " << tau << " noise " << noise << " seed " << seed << ": z " << c.z);
        CHECK(c.consistent);
        CHECK(c.loss_rms < 2.0 * noise);
        CHECK(c.z < diagnose::kMaxZ);
      }
      const auto c = kk_test::check(kk_test::measure(kk_test::prony3, noise, 0.0, seed), noise, seed);
      INFO("Prony noise " << noise << " seed " << seed << ": z " << c.z);
      CHECK(c.consistent);
      CHECK(c.loss_rms < 2.0 * noise);
    }
}

TEST_CASE("Kramers-Kronig: a phase offset of 5 degrees is flagged") {
  // E*_measured = E* e^{i phi}: the loss gains phi E' (nearly constant), the storage loses phi E'';
  // no positive spectrum gives a constant extra loss without a storage rising with log frequency
  // ((2/pi) dK''/d ln w), so both parts miss by several noise units (z > kMaxZ at 1 % noise).
  for (unsigned seed : {21u, 22u}) {
    const auto z = kk_test::check(
        kk_test::measure([](double w) { return kk_test::zener(w, 0.3); }, 0.01, 5.0, seed), 0.01);
    CHECK_FALSE(z.consistent);
    const auto p = kk_test::check(kk_test::measure(kk_test::prony3, 0.01, 5.0, seed), 0.01);
    CHECK_FALSE(p.consistent);
    // The classic transform (loss from the storage alone) misses by far more than its spread.
    CHECK(p.predicted_rms > 2.0 * p.predicted_spread);
  }
}

TEST_CASE("Kramers-Kronig: rate-independent hysteresis (constant storage and loss) is flagged") {
  // K* = K (1 + 0.2 i) at every frequency: a constant loss needs a storage rising by
  // (2/pi) 0.2 K per e-fold of frequency (9 % per decade), which the flat storage denies.
  const kk_test::Sweep s = kk_test::measure([](double) { return cplx(60e6, 12e6); }, 0.01, 0.0, 31);
  const auto c = kk_test::check(s, 0.01);
  CHECK_FALSE(c.consistent);
  CHECK(c.z > diagnose::kMaxZ);
}

TEST_CASE("Kramers-Kronig: the check of a diagnosed table flags only the corrupted isotherm") {
  // Two isotherms of the same Zener: at 20 deg C as measured, at 40 deg C with a 6 degree phase
  // offset. The series are formed per temperature level; only the second is flagged, and the
  // baseline's own K* deviation is reported per series.
  lab::MeasuredTable t;
  for (double T : {20.0, 40.0}) {
    const kk_test::Sweep s = kk_test::measure([](double w) { return kk_test::zener(w, 0.3); }, 0.01,
                                              T > 30.0 ? 6.0 : 0.0, T > 30.0 ? 41u : 42u);
    for (std::size_t i = 0; i < s.omega.size(); ++i) {
      lab::MeasuredPoint p;
      p.frequency = s.omega[i] / (2.0 * M_PI);
      p.temperature = T;
      p.k_eq = s.storage[i];
      p.c_eq = s.loss[i] / s.omega[i];
      t.points.push_back(p);
    }
  }
  diagnose::Diagnosis d;
  d.variables = diagnose::variables_of(t);
  d.noise.sigma_k = d.noise.sigma_c = 0.01;
  d.baseline.rk.assign(t.points.size(), 0.0);
  d.baseline.rc.assign(t.points.size(), 0.0);
  const auto k = diagnose::kramers_kronig_check(t, d);
  REQUIRE(k.applicable);
  REQUIRE(k.series.size() == 2);
  CHECK(k.series[0].label == "temperature 20 deg C");
  CHECK(k.series[0].check.consistent);
  CHECK_FALSE(k.series[1].check.consistent);
  CHECK(k.flagged() == 1);
  CHECK(k.series[0].baseline_loss_rms == doctest::Approx(0.0));  // residuals 0: the model is the data
}
