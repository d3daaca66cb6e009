#include "diagnose/temperature_analysis.hpp"

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

namespace trackdyn::diagnose {

namespace {

struct Curve {
  std::vector<double> x, y, delta;  // ln(2 pi f), ln|K*|, loss angle (rad); ascending x
};

// One curve per temperature level: points averaged per frequency (other conditions pooled).
std::vector<Curve> isotherm_curves(const lab::MeasuredTable& table, const VariableLevels& T) {
  std::vector<std::map<double, std::vector<std::size_t>>> by_f(T.values.size());
  for (std::size_t i = 0; i < table.points.size(); ++i)
    by_f[static_cast<std::size_t>(T.level[i])][table.points[i].frequency].push_back(i);
  std::vector<Curve> out(T.values.size());
  for (std::size_t l = 0; l < T.values.size(); ++l)
    for (const auto& [f, members] : by_f[l]) {
      const double w = 2 * M_PI * f;
      double y = 0.0, d = 0.0;
      for (std::size_t i : members) {
        const auto& p = table.points[i];
        const double kp = p.k_eq, kpp = w * p.c_eq;
        y += std::log(std::hypot(kp, kpp)) / static_cast<double>(members.size());
        d += std::atan2(kpp, kp) / static_cast<double>(members.size());
      }
      out[l].x.push_back(std::log(w));
      out[l].y.push_back(y);
      out[l].delta.push_back(d);
    }
  return out;
}

// Linear interpolation of (xs, ys) at x; false outside [xs.front(), xs.back()].
bool interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x, double& y) {
  if (xs.size() < 2 || x < xs.front() || x > xs.back()) return false;
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - xs.begin()), xs.size() - 1);
  const std::size_t j = k - 1;
  const double t = xs[k] > xs[j] ? (x - xs[j]) / (xs[k] - xs[j]) : 0.0;
  y = ys[j] + t * (ys[k] - ys[j]);
  return true;
}

// Mean squared mismatch of curve b shifted by D against curve a shifted by Da (both directions);
// HUGE_VAL with fewer than 2 overlapping points.
double mismatch(const Curve& a, double Da, const Curve& b, double D) {
  std::vector<double> xa(a.x.size()), xb(b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) xa[i] = a.x[i] + Da;
  for (std::size_t i = 0; i < b.x.size(); ++i) xb[i] = b.x[i] + D;
  double ss = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < xb.size(); ++i) {
    double y = 0.0;
    if (interpolate(xa, a.y, xb[i], y)) ss += (b.y[i] - y) * (b.y[i] - y), ++n;
  }
  for (std::size_t i = 0; i < xa.size(); ++i) {
    double y = 0.0;
    if (interpolate(xb, b.y, xa[i], y)) ss += (a.y[i] - y) * (a.y[i] - y), ++n;
  }
  return n >= 2 ? ss / n : HUGE_VAL;
}

}  // namespace

FreeShifts free_shifts(const lab::MeasuredTable& table, const VariableLevels& T) {
  FreeShifts out;
  const auto curves = isotherm_curves(table, T);
  std::vector<double> temps;
  for (const auto& p : table.points) temps.push_back(*p.temperature);
  std::nth_element(temps.begin(), temps.begin() + static_cast<std::ptrdiff_t>(temps.size() / 2), temps.end());
  const double med = temps[temps.size() / 2];
  std::size_t ref = 0;
  for (std::size_t l = 0; l < T.values.size(); ++l)
    if (std::abs(T.values[l] - med) < std::abs(T.values[ref] - med)) ref = l;
  out.reference = T.values[ref];
  std::vector<double> D(T.values.size(), 0.0);
  std::vector<bool> placed(T.values.size(), false);
  placed[ref] = true;
  const auto place = [&](std::size_t j, std::size_t i) {  // j onto its placed neighbour i
    double best = HUGE_VAL, arg = D[i];
    for (double d = D[i] - 30.0; d <= D[i] + 30.0; d += 0.05) {
      const double m = mismatch(curves[i], D[i], curves[j], d);
      if (m < best) best = m, arg = d;
    }
    if (!std::isfinite(best)) {
      D[j] = D[i];
      return false;
    }
    const auto r = boost::math::tools::brent_find_minima(
        [&](double d) { return mismatch(curves[i], D[i], curves[j], d); }, arg - 0.05, arg + 0.05, 40);
    D[j] = r.second <= best ? r.first : arg;
    return true;
  };
  std::vector<bool> ok(T.values.size(), true);
  for (std::size_t j = ref + 1; j < T.values.size(); ++j) ok[j] = place(j, j - 1);
  for (std::size_t j = ref; j-- > 0;) ok[j] = place(j, j + 1);
  for (std::size_t l = 0; l < T.values.size(); ++l)
    out.shifts.push_back({T.values[l], D[l] / std::log(10.0), static_cast<int>(curves[l].x.size()), ok[l]});
  return out;
}

temperature::Shift starting_shift(const FreeShifts& free, temperature::Horizontal horizontal,
                                  temperature::Vertical vertical) {
  temperature::Shift s;
  s.horizontal = horizontal;
  s.vertical = vertical;
  s.reference = free.reference;
  s.beta = 0.0;
  if (horizontal == temperature::Horizontal::wlf) {
    // y = d / log10 a = -C2/C1 - d/C1: least squares line y = b + m d.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const auto& f : free.shifts) {
      const double d = f.temperature - free.reference;
      if (!f.placed || std::abs(d) < 1e-9 || std::abs(f.log10_a) < 1e-6) continue;
      const double y = d / f.log10_a;
      sx += d, sy += y, sxx += d * d, sxy += d * y, ++n;
    }
    const double den = n * sxx - sx * sx;
    if (n >= 2 && den != 0.0) {
      const double m = (n * sxy - sx * sy) / den, b = (sy - m * sx) / n;
      const double c1 = -1.0 / m, c2 = -b * c1;
      if (c1 > 0.0 && c2 > 0.0 && std::isfinite(c1) && std::isfinite(c2)) s.c1 = c1, s.c2 = c2;
    }
    // The WLF constants must keep every isotherm above the divergence T_ref - C2.
    double lowest = free.reference;
    for (const auto& f : free.shifts) lowest = std::min(lowest, f.temperature);
    if (!(free.reference - s.c2 < lowest - 1.0)) s.c2 = free.reference - lowest + 20.0;
  } else if (horizontal == temperature::Horizontal::arrhenius) {
    double sxx = 0, sxy = 0;
    for (const auto& f : free.shifts) {
      if (!f.placed) continue;
      const double x = 1.0 / (f.temperature + temperature::kKelvinOffset) -
                       1.0 / (free.reference + temperature::kKelvinOffset);
      sxx += x * x;
      sxy += x * f.log10_a;
    }
    const double ea = sxx > 0 ? temperature::kGasConstant * std::log(10.0) * sxy / sxx : 0.0;
    s.activation_energy = ea > 0.0 && std::isfinite(ea) ? ea : 100e3;
  }
  return s;
}

SimplicityCheck van_gurp_palmen(const lab::MeasuredTable& table, const VariableLevels& T,
                                const NoiseEstimate& noise) {
  SimplicityCheck c;
  const auto curves = isotherm_curves(table, T);
  double ss = 0.0, sn = 0.0;
  const double rel = std::hypot(noise.sigma_k, noise.sigma_c);
  for (std::size_t l = 0; l + 1 < curves.size(); ++l) {
    // delta against ln|K*| of the neighbour, sorted by ln|K*|.
    const auto& a = curves[l];
    const auto& b = curves[l + 1];
    std::vector<std::size_t> ob(b.y.size());
    std::iota(ob.begin(), ob.end(), 0);
    std::sort(ob.begin(), ob.end(), [&](std::size_t i, std::size_t j) { return b.y[i] < b.y[j]; });
    std::vector<double> by, bd;
    for (std::size_t i : ob) by.push_back(b.y[i]), bd.push_back(b.delta[i]);
    for (std::size_t i = 0; i < a.y.size(); ++i) {
      double d = 0.0;
      if (!interpolate(by, bd, a.y[i], d)) continue;
      ss += (a.delta[i] - d) * (a.delta[i] - d);
      const double sd = std::sin(a.delta[i]) * std::cos(a.delta[i]) * rel * std::sqrt(2.0);
      sn += sd * sd;
      ++c.compared;
    }
  }
  char text[400];
  if (c.compared < 3) {
    std::snprintf(
        text, sizeof text,
        "not checked: the isotherms' |K*| ranges overlap at only %d points (measure each isotherm over a "
        "wider frequency range or at closer temperatures)",
        c.compared);
    c.verdict = text;
    return c;
  }
  c.checked = true;
  c.rms_deg = std::sqrt(ss / c.compared) * 180.0 / M_PI;
  c.noise_deg = std::sqrt(sn / c.compared) * 180.0 / M_PI;
  c.simple = c.rms_deg <= 3.0 * c.noise_deg || c.rms_deg <= 0.5;
  std::snprintf(
      text, sizeof text,
      "%s: at %d points where neighbouring isotherms overlap in |K*|, their loss angles differ by %.3g deg "
      "RMS (noise alone: %.3g deg)%s",
      c.simple ? "the isotherms superpose" : "the isotherms do NOT superpose", c.compared, c.rms_deg,
      c.noise_deg,
      c.simple ? ""
               : "; a time-temperature shift is only an approximation here (thermorheologically complex)");
  c.verdict = text;
  return c;
}

}  // namespace trackdyn::diagnose
