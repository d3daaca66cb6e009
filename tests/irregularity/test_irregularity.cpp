// Irregularities: spectra and the random profile generator (PSD per band, RMS, seeds), defect
// shapes, measured files, and their samples at the contacts.
#include "input/input_error.hpp"
#include "irregularity/irregularity.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

using namespace trackdyn;
namespace irr = trackdyn::irregularity;

namespace {
constexpr double two_pi = 2.0 * M_PI;

/// Samples of p on [0, length) at spacing dx.
std::vector<double> samples(const irr::Profile& p, double length, double dx) {
  std::vector<double> x(static_cast<std::size_t>(std::llround(length / dx)));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = p.at(dx * static_cast<double>(i));
  return x;
}

/// One-sided periodogram in rad/m (Hann window): S_m = 2 |X_m|^2 dx / (2 pi sum w^2) at
/// Omega_m = 2 pi m / (n dx); white noise of variance s^2 reads s^2 dx / pi.
std::vector<double> periodogram(const std::vector<double>& r, double dx) {
  const std::size_t n = r.size();
  std::vector<double> xw(n);
  double w2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (1.0 - std::cos(two_pi * static_cast<double>(i) / static_cast<double>(n)));
    xw[i] = w * r[i];
    w2 += w * w;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> X;
  fft.fwd(X, xw);
  std::vector<double> S(n / 2);
  for (std::size_t m = 0; m < n / 2; ++m) S[m] = 2.0 * std::norm(X[m]) * dx / (two_pi * w2);
  return S;
}

irr::RandomOptions band(double lambda_min, double lambda_max, std::size_t harmonics, std::uint64_t seed,
                        double x_end) {
  irr::RandomOptions o;
  o.lambda_min = lambda_min;
  o.lambda_max = lambda_max;
  o.harmonics = harmonics;
  o.seed = seed;
  o.x_start = 0.0;
  o.x_end = x_end;
  return o;
}

irr::Defect rail_defect(irr::Defect::Type type, double depth, double length, double position) {
  irr::Defect d;
  d.type = type;
  d.depth = depth;
  d.length = length;
  d.position = position;
  return d;
}

void write_file(const std::filesystem::path& f, const std::string& text) { std::ofstream(f) << text; }
}  // namespace

TEST_CASE("irregularity: the published spectrum constants and their closed-form band integrals") {
  // FRA class 4: S = 0.25 * 0.5376e-4 * 0.8245^2 / (W^2 (W^2 + 0.8245^2)) m^2/(rad/m) (A_v given
  // in cm^2 rad/m); German low: 4.032e-7 * 0.8246^2 / ((W^2 + 0.0206^2)(W^2 + 0.8246^2)).
  const auto fra = irr::spectrum("fra_class_4");
  const double w = 0.5;
  CHECK(fra(w) == doctest::Approx(0.25 * 0.5376e-4 * 0.8245 * 0.8245 / (w * w * (w * w + 0.8245 * 0.8245)))
                      .scale(0.0)
                      .epsilon(1e-14));
  const auto low = irr::spectrum("german_low"), high = irr::spectrum("german_high");
  CHECK(low(w) ==
        doctest::Approx(4.032e-7 * 0.8246 * 0.8246 / ((w * w + 0.0206 * 0.0206) * (w * w + 0.8246 * 0.8246)))
            .scale(0.0)
            .epsilon(1e-14));
  CHECK(high(w) / low(w) == doctest::Approx(1.080e-6 / 4.032e-7).epsilon(1e-14).scale(0.0));
  // FRA class 1 is the roughest, class 6 the smoothest.
  for (int c = 1; c < 6; ++c)
    CHECK(irr::spectrum("fra_class_" + std::to_string(c))(w) >
          irr::spectrum("fra_class_" + std::to_string(c + 1))(w));
  // Band integral against a fine composite Simpson rule in log(Omega) (independent of the closed form).
  for (const auto& s : {fra, low}) {
    const double a = std::log(two_pi / s.lambda_max), b = std::log(two_pi / s.lambda_min);
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double u = a + (b - a) * i / n, W = std::exp(u);
      sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * s(W) * W;
    }
    sum *= (b - a) / (3.0 * n);
    CHECK(s.band_variance(s.lambda_min, s.lambda_max) == doctest::Approx(sum).epsilon(1e-9).scale(0.0));
  }
  CHECK_THROWS_AS((void)irr::spectrum("fra_class_7"), std::invalid_argument);
}

TEST_CASE("irregularity: generated profile's PSD matches the spectrum in every band (10 seeds)") {
  // Expectation: the seed-averaged Hann periodogram, integrated over each half-decade of the band
  // [1, 50] m, holds the spectrum's variance in that half-decade within 10 %.
  const auto s = irr::spectrum("german_high");
  auto o = band(1.0, 50.0, 512, 100, 1000.0);
  const double dx = 0.1, length = 1000.0;
  const std::size_t n = static_cast<std::size_t>(std::llround(length / dx));
  std::vector<double> mean(n / 2, 0.0);
  const int seeds = 10;
  for (int k = 0; k < seeds; ++k) {
    o.seed = 100 + static_cast<std::uint64_t>(k);
    const auto S = periodogram(samples(irr::random_profile(s, o), length, dx), dx);
    for (std::size_t m = 0; m < S.size(); ++m) mean[m] += S[m] / seeds;
  }
  const double dW = two_pi / (static_cast<double>(n) * dx);
  const double wlo = two_pi / o.lambda_max, whi = two_pi / o.lambda_min;
  std::vector<double> edges{wlo};
  while (edges.back() * std::sqrt(10.0) < whi) edges.push_back(edges.back() * std::sqrt(10.0));
  edges.push_back(whi);
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    // Outer edges: take in the Hann main lobe (3 bins) that leaks out of the band.
    const double lo = b == 0 ? edges[b] - 3 * dW : edges[b];
    const double hi = b + 2 == edges.size() ? edges[b + 1] + 3 * dW : edges[b + 1];
    double est = 0.0;
    for (std::size_t m = 1; m < mean.size(); ++m) {
      const double W = dW * static_cast<double>(m);
      if (W >= lo && W < hi) est += mean[m] * dW;
    }
    const double target = s.band_variance(two_pi / edges[b + 1], two_pi / edges[b]);
    MESSAGE("band " << edges[b] << " ... " << edges[b + 1] << " rad/m: estimate " << est << " target "
                    << target << " m^2 (ratio " << est / target << ")");
    CHECK(est / target == doctest::Approx(1.0).epsilon(0.10).scale(0.0));
  }
}

TEST_CASE("irregularity: profile RMS equals the square root of the PSD integral over the band") {
  // Expectation: over one period P = 2 pi / dOmega the harmonics are orthogonal, so the sample
  // variance is int S dOmega over the band (closed form): to 1 % for German low; to 3 % for FRA,
  // whose variance sits in the few longest waves (S ~ Omega^-4), whose sum-frequency terms leave
  // ~1/(2 Omega_0 P) ~ 3 % over one period. Mean within 5 % of the rms.
  for (const auto& [name, tol] :
       {std::pair<std::string, double>{"german_low", 0.01}, {"fra_class_4", 0.03}}) {
    const auto s = irr::spectrum(name);
    auto o = band(std::max(1.0, s.lambda_min), s.lambda_max, 512, 7, 0.0);
    const double dw = (two_pi / o.lambda_min - two_pi / o.lambda_max) / static_cast<double>(o.harmonics);
    const double period = two_pi / dw;
    o.x_end = period;
    const auto p = irr::random_profile(s, o);
    const double dx = o.lambda_min / 16.0;
    const auto r = samples(p, period, dx);
    double m = 0.0, v = 0.0;
    for (double x : r) m += x / static_cast<double>(r.size());
    for (double x : r) v += (x - m) * (x - m) / static_cast<double>(r.size());
    const double target = s.band_variance(o.lambda_min, o.lambda_max);
    MESSAGE(name << ": rms " << std::sqrt(v) << " m, sqrt(int S) " << std::sqrt(target) << " m, mean " << m);
    CHECK(std::sqrt(v) == doctest::Approx(std::sqrt(target)).epsilon(tol).scale(0.0));
    CHECK(std::abs(m) < 0.05 * std::sqrt(target));
  }
}

TEST_CASE("irregularity: the same seed gives the same profile, another seed a different one") {
  const auto s = irr::spectrum("fra_class_5");
  auto o = band(1.5, 300.0, 256, 42, 200.0);
  const auto a = irr::random_profile(s, o), b = irr::random_profile(s, o);
  o.seed = 43;
  const auto c = irr::random_profile(s, o);
  REQUIRE(a.r.size() == b.r.size());
  CHECK(a.r == b.r);  // bit for bit
  double diff = 0.0, rms = 0.0;
  for (std::size_t i = 0; i < a.r.size(); ++i) {
    diff = std::max(diff, std::abs(a.r[i] - c.r[i]));
    rms += a.r[i] * a.r[i] / static_cast<double>(a.r.size());
  }
  CHECK(diff > 0.5 * std::sqrt(rms));
}

TEST_CASE("irregularity: cosine dip and dipped joint have the stated depth, length and slope") {
  // Cosine dip: r = d/2 (1 + cos(2 pi (x - xc)/L)) on |x - xc| <= L/2: d at the centre, d/2 at
  // L/4 off it, 0 at and beyond the ends. Dipped joint: d (1 - |x - xc|/l): slope d/l each side.
  const auto dip = rail_defect(irr::Defect::Type::cosine_dip, 2e-3, 4.0, 10.0);
  CHECK(dip.at(10.0) == doctest::Approx(2e-3).epsilon(1e-14).scale(0.0));
  CHECK(dip.at(11.0) == doctest::Approx(1e-3).epsilon(1e-12).scale(0.0));
  CHECK(dip.at(9.0) == doctest::Approx(1e-3).epsilon(1e-12).scale(0.0));
  CHECK(std::abs(dip.at(12.0)) < 1e-18);
  CHECK(dip.at(12.01) == 0.0);
  CHECK(dip.at(7.5) == 0.0);
  const auto joint = rail_defect(irr::Defect::Type::dipped_joint, 1e-3, 0.5, 3.0);
  CHECK(joint.at(3.0) == doctest::Approx(1e-3).epsilon(1e-14).scale(0.0));
  CHECK((joint.at(3.1) - joint.at(3.2)) / 0.1 == doctest::Approx(1e-3 / 0.5).epsilon(1e-9).scale(0.0));
  CHECK((joint.at(2.9) - joint.at(2.8)) / 0.1 == doctest::Approx(1e-3 / 0.5).epsilon(1e-9).scale(0.0));
  CHECK(joint.at(3.5) == 0.0);
  CHECK(joint.at(2.4) == 0.0);
}

TEST_CASE("irregularity: a wheel flat has depth L^2/(16R), repeats every 2 pi R of wheel travel") {
  // A 50 mm flat on a 0.46 m wheel: d = 0.05^2/(16 * 0.46) = 0.33967 mm, met at travel
  // s0 + k 2 pi R (k = 0, 1, ...), nowhere before s0 - L/2. It moves with the wheel: two wheelsets
  // starting at different rail positions see it at the same travelled distances.
  const double L = 0.05, R = 0.46, s0 = 1.0;
  const auto flat = irr::wheel_flat(L, R, s0, 0);
  CHECK(flat.depth == doctest::Approx(L * L / (16.0 * R)).epsilon(1e-14).scale(0.0));
  CHECK(flat.depth == doctest::Approx(3.3967e-4).epsilon(1e-4).scale(0.0));
  for (int k = 0; k < 4; ++k) {
    const double sk = s0 + k * two_pi * R;
    CHECK(flat.at(sk) == doctest::Approx(flat.depth).epsilon(1e-12).scale(0.0));
    CHECK(flat.at(sk + 0.5 * L + 1e-6) == 0.0);
    CHECK(flat.at(sk + 0.25 * L) == doctest::Approx(0.5 * flat.depth).epsilon(1e-9).scale(0.0));
  }
  CHECK(flat.at(s0 - two_pi * R) == 0.0);  // before the first contact
  CHECK(flat.at(0.5 * (s0 + s0 + two_pi * R)) == 0.0);

  irr::Model m;
  m.defects.push_back(flat);
  const double v = 20.0, dt = 1e-4;
  const std::size_t steps = 4000;  // 8 m of travel
  const vehicle::Wheelset a(750.0, 55e3, v, 0.0), b(750.0, 55e3, v, 7.0);
  const auto ra = irr::sample_contacts(m, a, dt, steps), rb = irr::sample_contacts(m, b, dt, steps);
  REQUIRE(ra.size() == 1);
  REQUIRE(ra[0].size() == steps + 1);
  CHECK(ra[0] == rb[0]);
  // The samples peak at the travel s0 + k 2 pi R: find the local maxima.
  std::vector<double> peaks;
  for (std::size_t n = 1; n < steps; ++n)
    if (ra[0][n] > 0.99 * flat.depth && ra[0][n] >= ra[0][n - 1] && ra[0][n] >= ra[0][n + 1])
      peaks.push_back(v * dt * static_cast<double>(n));
  REQUIRE(peaks.size() == 3);  // 1.0, 3.89, 6.78 m
  for (std::size_t k = 0; k < peaks.size(); ++k)
    CHECK(peaks[k] == doctest::Approx(s0 + static_cast<double>(k) * two_pi * R).epsilon(v * dt).scale(0.0));
}

TEST_CASE("irregularity: a rail dip is sampled at the wheel's rail position, not its travel") {
  irr::Model m;
  m.defects.push_back(rail_defect(irr::Defect::Type::cosine_dip, 1e-3, 2.0, 5.0));
  const double v = 10.0, dt = 1e-3;
  const vehicle::Wheelset a(750.0, 55e3, v, 0.0), b(750.0, 55e3, v, 2.0);
  const auto ra = irr::sample_contacts(m, a, dt, 1000), rb = irr::sample_contacts(m, b, dt, 1000);
  CHECK(ra[0][500] == doctest::Approx(1e-3).scale(0.0));  // x = 5 m at t = 0.5 s
  CHECK(rb[0][300] == doctest::Approx(1e-3).scale(0.0));  // x = 2 + 3 m at t = 0.3 s
  CHECK(irr::sample_contacts(irr::Model{}, a, dt, 10).empty());
}

TEST_CASE("irregularity: a measured file round-trips and is band-pass filtered") {
  // Round trip: write then read gives the same samples to 1e-15 (%.17g). Band-pass [5, 100] m of
  // 1 mm at 40 m + 0.5 mm at 2 m (whole periods in the record) keeps only the 40 m wave.
  testing::TempDir dir;
  irr::Profile p;
  p.x0 = 2.0;
  p.dx = 0.05;
  for (int i = 0; i < 3201; ++i) {
    const double x = p.dx * i;
    p.r.push_back(1e-3 * std::sin(two_pi * x / 40.0) + 0.5e-3 * std::cos(two_pi * x / 2.0));
  }
  const auto f = dir.path() / "m.csv";
  irr::write_measured(f, p);
  const auto q = irr::read_measured(f);
  REQUIRE(q.r.size() == p.r.size());
  CHECK(q.x0 == p.x0);
  CHECK(q.dx == doctest::Approx(p.dx).epsilon(1e-12).scale(0.0));
  for (std::size_t i = 0; i < p.r.size(); i += 97)
    CHECK(q.r[i] == doctest::Approx(p.r[i]).epsilon(1e-13).scale(0.0));
  // 3200 intervals = 160 m = 4 x 40 m: drop the duplicated end sample for whole periods.
  irr::Profile whole = p;
  whole.r.pop_back();
  irr::write_measured(f, whole);
  const auto g = irr::read_measured(f, 5.0, 100.0);
  double err = 0.0;
  for (std::size_t i = 0; i < g.r.size(); ++i)
    err = std::max(err, std::abs(g.r[i] - 1e-3 * std::sin(two_pi * p.dx * static_cast<double>(i) / 40.0)));
  CHECK(err < 1e-12);
}

TEST_CASE("irregularity: a bad measured file gives one message with file and row") {
  testing::TempDir dir;
  const auto f = dir.path() / "bad.csv";
  auto message = [&](const std::string& text) {
    write_file(f, text);
    try {
      (void)irr::read_measured(f);
    } catch (const input::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string name = f.string();
  CHECK(message("x,r\n0,0\n1,0\n") == name + ":1: header is 'x,r', expected 'x_m,irregularity_m'");
  CHECK(message("x_m,irregularity_m\n0,0\n1,1e-3\n1,2e-3\n")
            .find(name + ":4: column 'x_m': 1 m does not increase") == 0);
  CHECK(message("x_m,irregularity_m\n0,0\n1,nan\n") ==
        name + ":3: column 'irregularity_m': 'nan' is not finite");
  CHECK(message("x_m,irregularity_m\n0,0\n1,2 mm\n") ==
        name + ":3: column 'irregularity_m': '2 mm' is not a number");
  CHECK(message("x_m,irregularity_m\n0,0,1\n").find(name + ":2: expected 2 values") == 0);
  CHECK(message("x_m,irregularity_m\n0,0\n") ==
        name + ": the irregularity file needs at least 2 data rows, found 1");
}
