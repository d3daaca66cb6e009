#include "foundation/law_host.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace trackdyn::foundation {

LawHost::LawHost(std::shared_ptr<const plugin::LawInstance> law, std::vector<double> lengths)
    : law_(std::move(law)), lengths_(std::move(lengths)) {
  state_size_ = law_->state_size();
  if (state_size_ < 0) throw plugin::PluginError("law '" + law_->law().name() + "': negative state size");
  const std::size_t n = lengths_.size();
  committed_.assign(n * static_cast<std::size_t>(state_size_), 0.0);
  trial_ = committed_;
  u_.assign(n, 0.0);
  v_.assign(n, 0.0);
  force_.assign(n, 0.0);
  dfdu_.assign(n, 0.0);
  dfdv_.assign(n, 0.0);
  reset();
}

void LawHost::reset() {
  if (state_size_ > 0) {
    law_->init_state(lengths_, committed_);
    trial_ = committed_;
  }
  std::fill(su_committed_.begin(), su_committed_.end(), 0.0);
  std::fill(su_trial_.begin(), su_trial_.end(), 0.0);
  std::fill(lifted_.begin(), lifted_.end(), 0);
}

void LawHost::set_unilateral(bool on) {
  unilateral_ = on;
  const std::size_t n = on ? lengths_.size() : 0, ns = n * static_cast<std::size_t>(state_size_);
  su_committed_.assign(n, 0.0);
  su_trial_.assign(n, 0.0);
  lifted_.assign(n, 0);
  idx_.assign(n, 0);
  for (auto* v : {&sub_u_, &sub_v_, &sub_len_, &sub_f_, &sub_du_, &sub_dv_, &lo_, &hi_, &tol_})
    v->assign(n, 0.0);
  sub_committed_.assign(ns, 0.0);
  sub_trial_.assign(ns, 0.0);
  done_.assign(n, 0);
}

namespace {
// A batch over `count` points of contiguous arrays (state arrays: count * state_size doubles).
td_batch make_batch(std::size_t count, int state_size, const double* committed, double* trial,
                    const double* u, const double* v, const double* length, double dt, double* force,
                    double* dfdu, double* dfdv) {
  td_batch b{};
  b.count = static_cast<int64_t>(count);
  b.state_size = state_size;
  b.committed = committed;
  b.trial = trial;
  b.u = u;
  b.v = v;
  b.length = length;
  b.dt = dt;
  b.force = force;
  b.dfdu = dfdu;
  b.dfdv = dfdv;
  b.failed_index = -1;
  return b;
}
}  // namespace

void LawHost::set_temperature_shift(double a_t, double b_t) {
  if (!(a_t > 0.0) || !(b_t > 0.0) || !std::isfinite(a_t) || !std::isfinite(b_t))
    throw std::invalid_argument("temperature shift: a_T and b_T must be positive and finite");
  a_t_ = a_t;
  b_t_ = b_t;
  shifted_ = a_t != 1.0 || b_t != 1.0;
  shifted_v_.assign(shifted_ ? lengths_.size() : 0, 0.0);
}

int32_t LawHost::call_law(td_batch& b, td_message& m) {
  if (!shifted_) return law_->evaluate(b, m);
  // The law at reduced time t / a_T: time step dt / a_T, velocity a_T v; its force times b_T.
  const double* v = b.v;
  const auto n = static_cast<std::size_t>(b.count);
  for (std::size_t i = 0; i < n; ++i) shifted_v_[i] = a_t_ * v[i];
  b.v = shifted_v_.data();
  b.dt /= a_t_;
  const int32_t status = law_->evaluate(b, m);
  b.v = v;
  b.dt *= a_t_;
  const double bv = b_t_ * a_t_;
  for (std::size_t i = 0; i < n; ++i) {
    b.force[i] *= b_t_;
    b.dfdu[i] *= b_t_;
    b.dfdv[i] *= bv;
  }
  return status;
}

int32_t LawHost::evaluate(double dt) {
  td_batch b = make_batch(lengths_.size(), state_size_, committed_.data(), trial_.data(), u_.data(),
                          v_.data(), lengths_.data(), dt, force_.data(), dfdu_.data(), dfdv_.data());
  td_message m{};
  const int32_t status = call_law(b, m);
  if (status != TD_OK) [[unlikely]] {
    failed_index_ = b.failed_index;
    m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
    message_ = m.text;
    return status;
  }
  return unilateral_ ? lift_off(dt) : status;
}

int32_t LawHost::lift_off(double dt) {
  const std::size_t n = lengths_.size(), ss = static_cast<std::size_t>(state_size_);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    lifted_[i] = force_[i] < 0.0 ? 1 : 0;
    if (lifted_[i]) {
      idx_[m++] = i;
    } else {
      su_trial_[i] = u_[i];
    }
  }
  if (m == 0) return TD_OK;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = idx_[j];
    std::copy_n(committed_.begin() + static_cast<std::ptrdiff_t>(i * ss), ss,
                sub_committed_.begin() + static_cast<std::ptrdiff_t>(j * ss));
    sub_len_[j] = lengths_[i];
    lo_[j] = u_[i];     // F(lo) < 0
    hi_[j] = HUGE_VAL;  // no point with F >= 0 known yet
    // Zero force to rounding of the law's own terms (k u, c v scale), or 1e-10 of the tension.
    const double scale = std::abs(dfdu_[i]) * std::max(std::abs(u_[i]), std::abs(su_committed_[i])) +
                         std::abs(dfdv_[i]) * std::abs(v_[i]) + std::abs(force_[i]);
    tol_[j] = 1e-12 * scale + 1e-10 * std::abs(force_[i]) + 1e-300;
    // First probe: the committed deformation, or the rail's deflection itself (where the support
    // may already carry no tension with its own rate (u - u_s,n)/dt: it then rests on the rail).
    sub_u_[j] = std::max(u_[i], su_committed_[i]);
    done_[j] = 0;
  }
  td_batch b = make_batch(m, state_size_, sub_committed_.data(), sub_trial_.data(), sub_u_.data(),
                          sub_v_.data(), sub_len_.data(), dt, sub_f_.data(), sub_du_.data(), sub_dv_.data());
  td_message msg{};
  bool all_done = false;
  for (int it = 0; it < 100 && !all_done; ++it) {
    for (std::size_t j = 0; j < m; ++j) sub_v_[j] = (sub_u_[j] - su_committed_[idx_[j]]) / dt;
    b.failed_index = -1;
    if (const int32_t st = call_law(b, msg); st != TD_OK) {
      failed_index_ =
          b.failed_index >= 0 ? static_cast<long long>(idx_[static_cast<std::size_t>(b.failed_index)]) : -1;
      msg.text[TD_MESSAGE_CAPACITY - 1] = '\0';
      message_ = std::string("lifted-off support: ") + msg.text;
      return st;
    }
    all_done = true;
    for (std::size_t j = 0; j < m; ++j) {
      if (done_[j]) continue;
      const double x = sub_u_[j], f = sub_f_[j];
      const bool pinned = std::isfinite(hi_[j]) && hi_[j] - lo_[j] <= 8.0 * DBL_EPSILON * std::abs(x);
      // Zero to rounding of the law's terms at this point too (k x, c v_x): far from the load
      // the deformations are tiny (1e-80 m) and the first probe, 1e-9 m above, sets the scale.
      const double at_x =
          1e-12 * (std::abs(sub_du_[j]) * std::abs(x) + std::abs(sub_dv_[j]) * std::abs(sub_v_[j]));
      if (std::abs(f) <= tol_[j] + at_x || pinned || (f >= 0.0 && x == lo_[j])) {
        done_[j] = 1;  // (f >= 0 at x = u: the zero-force point lies at the rail; the support follows it)
        continue;
      }
      all_done = false;
      (f < 0.0 ? lo_[j] : hi_[j]) = x;
      const double slope = sub_du_[j] + sub_dv_[j] / dt;
      double next = slope > 0.0 ? x - f / slope : HUGE_VAL;
      if (!(next > lo_[j] && next < hi_[j])) {
        // Outside the bracket: bisect, or expand upwards until a non-negative force is found.
        next = std::isfinite(hi_[j]) ? 0.5 * (lo_[j] + hi_[j]) : x + 2.0 * (x - lo_[j]) + 1e-9;
      }
      sub_u_[j] = next;
    }
  }
  if (!all_done) {
    failed_index_ = static_cast<long long>(idx_[0]);
    message_ = "lifted-off support: no deformation with zero force found in 100 iterations";
    return TD_ERROR_NUMERICAL;
  }
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = idx_[j];
    std::copy_n(sub_trial_.begin() + static_cast<std::ptrdiff_t>(j * ss), ss,
                trial_.begin() + static_cast<std::ptrdiff_t>(i * ss));
    su_trial_[i] = sub_u_[j];
    force_[i] = 0.0;
    dfdu_[i] = 0.0;
    dfdv_[i] = 0.0;
  }
  return TD_OK;
}

}  // namespace trackdyn::foundation
