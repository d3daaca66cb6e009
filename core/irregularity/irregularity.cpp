#include "irregularity/irregularity.hpp"
#include "input/csv_reader.hpp"
#include "io/text.hpp"
#include "random/rng.hpp"

#include "input/input_error.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace trackdyn::irregularity {

namespace {
constexpr double two_pi = 2.0 * M_PI;

struct Named {
  const char* name;
  Spectrum::Form form;
  double A;
};
// FRA A_v from cm^2 rad/m to m^2 rad/m (x 1e-4); German A_v in m rad.
constexpr Named table[] = {
    {"fra_class_1", Spectrum::Form::fra, 1.2107e-4},  {"fra_class_2", Spectrum::Form::fra, 1.0181e-4},
    {"fra_class_3", Spectrum::Form::fra, 0.6816e-4},  {"fra_class_4", Spectrum::Form::fra, 0.5376e-4},
    {"fra_class_5", Spectrum::Form::fra, 0.2095e-4},  {"fra_class_6", Spectrum::Form::fra, 0.0339e-4},
    {"german_low", Spectrum::Form::german, 4.032e-7}, {"german_high", Spectrum::Form::german, 1.080e-6}};

/// Antiderivative of S in Omega (see band_variance).
double primitive(const Spectrum& s, double w) {
  if (s.form == Spectrum::Form::fra)  // kA Wc^2/(W^2 (W^2 + Wc^2)) = kA (1/W^2 - 1/(W^2 + Wc^2))
    return s.k * s.A * (-1.0 / w - std::atan(w / s.omega_c) / s.omega_c);
  // A Wc^2/((W^2+Wr^2)(W^2+Wc^2)) = A Wc^2/(Wc^2-Wr^2) (1/(W^2+Wr^2) - 1/(W^2+Wc^2))
  const double c = s.A * s.omega_c * s.omega_c / (s.omega_c * s.omega_c - s.omega_r * s.omega_r);
  return c * (std::atan(w / s.omega_r) / s.omega_r - std::atan(w / s.omega_c) / s.omega_c);
}

double raised_cosine(double depth, double length, double offset) {
  if (std::abs(offset) > 0.5 * length) return 0.0;
  return 0.5 * depth * (1.0 + std::cos(two_pi * offset / length));
}
}  // namespace

double Spectrum::operator()(double w) const {
  const double w2 = w * w, c2 = omega_c * omega_c;
  if (form == Form::fra) return k * A * c2 / (w2 * (w2 + c2));
  return A * c2 / ((w2 + omega_r * omega_r) * (w2 + c2));
}

double Spectrum::band_variance(double lmin, double lmax) const {
  return primitive(*this, two_pi / lmin) - primitive(*this, two_pi / lmax);
}

Spectrum spectrum(std::string_view name) {
  for (const auto& t : table) {
    if (name != t.name) continue;
    Spectrum s;
    s.name = t.name;
    s.form = t.form;
    s.A = t.A;
    if (t.form == Spectrum::Form::fra) {
      s.omega_c = 0.8245;
      s.k = 0.25;
      s.lambda_min = 1.5;
      s.lambda_max = 300.0;
    } else {
      s.omega_c = 0.8246;
      s.omega_r = 0.0206;
      s.lambda_min = 0.5;
      s.lambda_max = 80.0;
    }
    return s;
  }
  std::string all;
  for (const auto& n : spectrum_names()) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown irregularity spectrum '" + std::string(name) + "' (allowed: " + all +
                              ")");
}

std::vector<std::string> spectrum_names() {
  std::vector<std::string> out;
  for (const auto& t : table) out.emplace_back(t.name);
  return out;
}

double Profile::at(double x) const {
  if (r.empty()) return 0.0;
  const double u = (x - x0) / dx;
  if (!(u >= 0.0) || u > static_cast<double>(r.size() - 1)) return 0.0;
  const auto i = std::min(static_cast<std::size_t>(u), r.size() >= 2 ? r.size() - 2 : 0);
  if (r.size() == 1) return r[0];
  const double f = u - static_cast<double>(i);
  return r[i] + f * (r[i + 1] - r[i]);
}

Profile random_profile(const Spectrum& s, const RandomOptions& o) {
  if (!(o.lambda_min > 0.0 && o.lambda_max > o.lambda_min))
    throw std::invalid_argument("random profile: need 0 < lambda_min < lambda_max");
  if (o.harmonics == 0) throw std::invalid_argument("random profile: need at least one harmonic");
  if (!(o.x_end > o.x_start)) throw std::invalid_argument("random profile: empty range");
  const double wmin = two_pi / o.lambda_max, wmax = two_pi / o.lambda_min;
  const double dw = (wmax - wmin) / static_cast<double>(o.harmonics);
  random::Rng gen = random::Rng::unmixed(o.seed);
  std::vector<double> w(o.harmonics), a(o.harmonics), phi(o.harmonics);
  for (std::size_t k = 0; k < o.harmonics; ++k) {
    w[k] = wmin + (static_cast<double>(k) + 0.5) * dw;
    // the cell's exact share of the variance, int S over [w_k - dw/2, w_k + dw/2] (closed form)
    const double cell = primitive(s, w[k] + 0.5 * dw) - primitive(s, w[k] - 0.5 * dw);
    a[k] = o.scale * std::sqrt(2.0 * std::max(0.0, cell));
    phi[k] = two_pi * gen.unit();
  }
  Profile p;
  p.x0 = o.x_start;
  const double span = o.x_end - o.x_start;
  const auto cells = static_cast<std::size_t>(std::ceil(span / (o.lambda_min / 32.0)));
  p.dx = span / static_cast<double>(cells);
  p.r.assign(cells + 1, 0.0);
  for (std::size_t i = 0; i <= cells; ++i) {
    const double x = p.x0 + p.dx * static_cast<double>(i);  // absolute: the phase origin is x = 0
    double sum = 0.0;
    for (std::size_t k = 0; k < o.harmonics; ++k) sum += a[k] * std::cos(w[k] * x + phi[k]);
    p.r[i] = sum;
  }
  return p;
}

Profile read_measured(const std::filesystem::path& file, double lambda_min, double lambda_max) {
  input::CsvReader csv(file, "cannot read measured irregularity: the file could not be opened");
  const std::string& f = csv.file();
  input::CsvLine line;
  if (!csv.header(line)) throw input::InputError(f + ": empty irregularity file (no header line)");
  if (line.cells != std::vector<std::string>{"x_m", "irregularity_m"})
    throw input::InputError(csv.at(line.number) + "header is '" + line.text +
                            "', expected 'x_m,irregularity_m'");
  std::vector<double> xs, rs;
  while (csv.next(line)) {
    const std::string at = csv.at(line.number);
    if (line.cells.size() != 2)
      throw input::InputError(at + "expected 2 values 'x_m,irregularity_m', found '" + line.text + "'");
    double v[2];
    const char* names[2] = {"x_m", "irregularity_m"};
    for (std::size_t c = 0; c < 2; ++c) {
      const auto n = input::parse_number(line.cells[c]);
      if (!n)
        throw input::InputError(at + "column '" + names[c] + "': '" + line.cells[c] + "' is not a number");
      if (!std::isfinite(*n))
        throw input::InputError(at + "column '" + names[c] + "': '" + line.cells[c] + "' is not finite");
      v[c] = *n;
    }
    if (!xs.empty() && !(v[0] > xs.back()))
      throw input::InputError(at + "column 'x_m': " + io::number_text(v[0], 6) +
                              " m does not increase (previous row " + io::number_text(xs.back(), 6) +
                              " m); positions must be strictly increasing");
    xs.push_back(v[0]);
    rs.push_back(v[1]);
  }
  if (xs.size() < 2)
    throw input::InputError(f + ": the irregularity file needs at least 2 data rows, found " +
                            std::to_string(xs.size()));
  Profile p;
  p.x0 = xs.front();
  const std::size_t n = xs.size();
  p.dx = (xs.back() - xs.front()) / static_cast<double>(n - 1);
  p.r.resize(n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = i + 1 == n ? xs.back() : p.x0 + p.dx * static_cast<double>(i);
    while (j + 2 < n && xs[j + 1] < x) ++j;
    const double t = std::clamp((x - xs[j]) / (xs[j + 1] - xs[j]), 0.0, 1.0);
    p.r[i] = rs[j] + t * (rs[j + 1] - rs[j]);
  }
  if (lambda_max > lambda_min && lambda_min > 0.0) {
    double mean = 0.0;
    for (double r : p.r) mean += r;
    mean /= static_cast<double>(n);
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = p.r[i] - mean;
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> X;
    fft.fwd(X, x);
    const double L = p.dx * static_cast<double>(n);
    for (std::size_t k = 0; k < X.size(); ++k) {
      const std::size_t m = std::min(k, n - k);  // |frequency index|
      const double lambda = m == 0 ? INFINITY : L / static_cast<double>(m);
      if (lambda < lambda_min || lambda > lambda_max) X[k] = 0.0;
    }
    fft.inv(x, X);
    p.r = x;
  }
  return p;
}

void write_measured(const std::filesystem::path& file, const Profile& p, int digits) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(file.string() + ": cannot write irregularity file");
  out << "x_m,irregularity_m\n";
  char b[80];
  for (std::size_t i = 0; i < p.r.size(); ++i) {
    std::snprintf(b, sizeof b, "%.*g,%.*g\n", digits, p.x0 + p.dx * static_cast<double>(i), digits, p.r[i]);
    out << b;
  }
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

double Defect::at(double x) const {
  switch (type) {
    case Type::cosine_dip:
      return raised_cosine(depth, length, x - position);
    case Type::dipped_joint: {
      const double e = std::abs(x - position);
      return e <= length ? depth * (1.0 - e / length) : 0.0;
    }
    case Type::wheel_flat: {
      const double circumference = two_pi * wheel_radius;
      const double s = x - position;      // wheel travel since the first flat contact
      if (s < -0.5 * length) return 0.0;  // before the flat first reaches the rail
      return raised_cosine(depth, length, s - std::round(s / circumference) * circumference);
    }
  }
  return 0.0;
}

Defect wheel_flat(double flat_length, double wheel_radius, double first_contact, std::size_t wheel) {
  Defect d;
  d.type = Defect::Type::wheel_flat;
  d.length = flat_length;
  d.wheel_radius = wheel_radius;
  d.depth = flat_length * flat_length / (16.0 * wheel_radius);
  d.position = first_contact;
  d.wheel = wheel;
  return d;
}

double Model::at(std::size_t wheel, double x, double travelled) const {
  double r = profile.at(x);
  if (taper_length > 0.0 && x < taper_start + taper_length)
    r *= x <= taper_start ? 0.0 : 0.5 * (1.0 - std::cos(M_PI * (x - taper_start) / taper_length));
  for (const auto& d : defects) {
    if (d.type == Defect::Type::wheel_flat) {
      if (d.wheel == wheel) r += d.at(travelled);
    } else {
      r += d.at(x);
    }
  }
  return r;
}

std::vector<std::vector<double>> sample_contacts(const Model& m, const vehicle::Vehicle& v, double dt,
                                                 std::size_t steps) {
  std::vector<std::vector<double>> out;
  if (m.empty()) return out;
  const auto points = v.contact_points();
  const double speed = v.speed();
  out.assign(points.size(), std::vector<double>(steps + 1, 0.0));
  for (std::size_t j = 0; j < points.size(); ++j)
    for (std::size_t n = 0; n <= steps; ++n) {
      const double travelled = speed * static_cast<double>(n) * dt;
      out[j][n] = m.at(j, points[j].start_position + travelled, travelled);
    }
  return out;
}

}  // namespace trackdyn::irregularity
