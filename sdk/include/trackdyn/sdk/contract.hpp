// trackdyn SDK: the law contract suite. One call checks that a foundation-law plugin keeps the
// promises of trackdyn/abi.h; a plugin author calls it from any test framework:
//
//     const trackdyn::sdk::ContractReport r = trackdyn::sdk::check_law(law, values);
//     for (const auto& f : r.failures) print(f);      // empty when r.ok()
//
// `law` is the td_law descriptor (from the plugin's entry point or the trackdyn registry) and
// `values` the parameter values in schema order (CHOICE entries as their index). Header-only;
// depends only on trackdyn/abi.h, trackdyn/sdk/schema_checks.hpp and the C++ standard library (no
// test framework inside). `trackdyn plugins check NAME` runs it from the command line.
//
// It holds for every kind of law: elastic, viscoelastic (fading memory, fractional), and
// rate-independent hysteretic (friction, Bouc-Wen), whose steady loops are reached from a
// preconditioned state (below) and compared with the law's own harmonic_stiffness.
//
// Units: u m (+ = compression), v m/s, F N, dF/du N/m, dF/dv N s/m, K* N/m (e^{+i w t}).
//
// What is checked (every failure is one line of ContractReport::failures, prefixed by the check
// letter, and names the parameter, state variable or output involved; ContractReport::notes says
// what was run and the worst errors measured):
//
// (f) schema: name, summary, equations non-null; param_count >= 0 and params non-null when > 0;
//     names non-empty and unique; units and docs non-null; kind is REAL or CHOICE. REAL:
//     lower <= upper (not NaN); a non-required default is finite and in [lower, upper]. CHOICE:
//     `choices` has >= 1 non-empty word; the default is an integer index into it. The given
//     `values` have param_count entries, each REAL in its bounds, each CHOICE a valid index.
//     struct_size >= sizeof(td_law). ABI 1.2: every relation (td_relation) parses as a linear
//     inequality of the schema's REAL parameters and holds for `values`; a by-name law
//     (parameter_use) reads every parameter it declares for some combination of its CHOICE values
//     (trackdyn/sdk/schema_checks.hpp), the REAL values as given.
// (a) life cycle: create(values) returns TD_OK and a non-null instance (twice: a second, independent
//     instance is used by (b)); state_size() >= 0 and the same on every call; init_state() returns
//     TD_OK for every ContractOptions::lengths entry and writes every state double (the buffer is
//     pre-filled with NaN) with finite values, the same on repeated calls; destroy() is called for
//     every instance (run under a sanitizer to check it frees).
// (v) virgin state: from init_state, at rest (u = 0, v = 0: a support far from the load on the
//     first step of a passage), at u = +-1e-12 u_scale and at a first small step (1e-3 u_scale), for
//     every time step and length: TD_OK, finite outputs, every trial state double written; at rest
//     dF/du and dF/dv match central differences (strictly, as at a hold, below; the floor is
//     1e-3 |F(u_scale)| / u_scale, F(u_scale) from the virgin state).
// (d) finite outputs: along the history below every evaluate() returns TD_OK, failed_index = -1,
//     finite force/dfdu/dfdv, and writes every trial state double (pre-filled with NaN) finitely.
// (b) purity: at every step of the history, (1) evaluating the batch twice from the same committed
//     state gives bit-identical trial state, force, dfdu and dfdv (memcmp); (2) the committed array
//     is left unchanged; (3) each point evaluated alone (count = 1) gives bit-identical results to
//     the batch (no coupling between points, stride = state_size); (4) a second instance driven
//     through the same history gives bit-identical results (no hidden shared mutable state).
// (c) consistent tangents: at every step of the history, for every point, from the committed state,
//         D_u = [F(u + h_u, v) - F(u - h_u, v)] / (2 h_u),   h_u = fd_step * max(|u|, u_scale)
//         D_v = [F(u, v + h_v) - F(u, v - h_v)] / (2 h_v),   h_v = fd_step * max(|v|, u_scale/dt)
//     and   |dfdu - D_u| <= tangent_tolerance * max(|dfdu|, |D_u|, 1e-3 F_s / u_scale)
//           |dfdv - D_v| <= tangent_tolerance * max(|dfdv|, |D_v|, 1e-3 F_s dt / u_scale)
//     with F_s = max(|F|, |dfdu| u_scale, |dfdv| u_scale/dt) (the floor only matters for a tangent
//     that is tiny against the law's natural scale). Defaults: tangent_tolerance = 1e-5,
//     fd_step = 1e-6 (rounding error ~ 1e-10, truncation ~ 1e-12 for a law smooth on the scale
//     u_scale). A miss is retried with steps 10 h and h/10 (best kept). Away from holds and
//     reversals, if the one-sided quotients differ from each other by more than 100x the tolerance
//     (a kink, e.g. contact or the onset of preload stiffening) and the tangent matches one of them
//     within 100x the tolerance, it is a note, not a failure.
// (h) holds and reversals: at a hold (u = u_n: v = 0 in the history) and at a reversal (the step
//     that moves against the previous motion) the tangent must match the central difference with
//     no kink allowance: at a hold a rate-independent law's two one-sided slopes differ, and the
//     rule (sdk/README.md) is their mean, which is what the central difference measures.
//     The history (one run per ContractOptions::time_steps entry, all `lengths` points in one batch,
//     each point its own deterministic pseudo-random path, seed `seed`): slow preload ramp 0 ->
//     u_scale, hold, unload into tension (-0.5 u_scale, sign change), reload to 2 u_scale, then
//     `history_segments` random segments: holds (v = 0), small reversals (0.5..3 % of u_scale) and
//     moves to targets in [-0.6, 2.5] u_scale; v = (u_{n+1} - u_n) / dt.
// (e) harmonic (only if complex_stiffness is provided and `harmonic` is set): for each harmonic
//     length l, static state (deflection u0 = static_deflections x u_scale, or a force P in
//     static_forces, N on the support), amplitude and frequency f (omega = 2 pi f):
//       static state: ramp 0 -> u0 (or 0 -> P under force control: a Newton iteration on u per
//         step, with the law's tangents) over ramp_time (200 steps);
//       preconditioning (precondition_cycles > 0): cycles u0 + A_k sin(2 pi k'), A_k falling
//         geometrically from max(a, precondition_amplitude u_scale) to the run's amplitude a over
//         precondition_cycles cycles of ramp_time (200 steps each), ending at u0 -- a lab's
//         preconditioning: a rate-independent law (friction, Bouc-Wen) shakes its loops down at the
//         large amplitudes and follows them down to the small one, so that its steady loop is
//         reached in a few cycles instead of the ~1e5 from a monotonic loading (Berg's element
//         approaches it by ~ (2a/x2)^2 per half cycle); a law with fading memory forgets it in the
//         relaxation that follows;
//       relaxation: hold u0 (or P, under force control) with v = 0 through sweeps of time steps
//         growing geometrically (x2) from 1e-6 s to relax_dt_max, repeated until the force (the
//         deflection) changes by < 1e-12 relative between sweeps; F0 = the force then.
//       harmonic: u = u0 + a sin(omega t), v = a omega cos(omega t), dt = T / steps_per_period
//         (T = 1/f), one-period blocks. Per block (exact on the sampled grid, integer number of
//         periods):
//             Fs = (2/N) sum F_n sin(omega t_n),  Fc = (2/N) sum F_n cos(omega t_n)
//             K*_meas = (Fs + i Fc) / a          (F1 = Re[K* U e^{iwt}], U = -i a)
//         Steady when the estimated remaining transient |K_k - K_{k-1}| rho / (1 - rho),
//         rho = |K_k - K_{k-1}| / |K_{k-1} - K_{k-2}|, is below 0.01 harmonic_tolerance |K_k| on two
//         consecutive blocks (or the change is at rounding level); not steady after max_cycles is a
//         failure.
//       The reference of a run: the law's harmonic_stiffness(omega, F0, a, l) when it has one (ABI
//         1.1; an amplitude-dependent law's K at small a differs from its K* by O(a): comparing
//         with K* would fail a correct law), else K*_law = complex_stiffness(omega, F0, l). Pass:
//         |K*_meas - ref| <= harmonic_tolerance |ref|, default 0.5 %.
//       The tolerance covers the integrator's frequency error ((omega dt)^2 / 12 = 8e-5 for a
//       trapezoidal internal update at 200 steps per period; a first-order internal update errs by
//       ~ omega dt / 2 and needs more steps_per_period) and, for a law without harmonic_stiffness,
//       amplitude effects (O(a^2) for a smooth law; O(a) at a kink such as the onset of preload
//       stiffening at u0 = 0). complex_stiffness returning TD_ERROR_UNSUPPORTED is a note.
//       harmonic_stiffness (only when the descriptor's struct_size includes it and it is non-null):
//       its vanishing-amplitude end must be K*: |K(w, F0, 1e-3 a) - K*_law| <= harmonic_tolerance
//       |K*_law|; the runs at the extra amplitudes ContractOptions::harmonic_amplitudes (in
//       u_scale; none by default, `trackdyn plugins check` runs 0.05, 0.3 and 1) are compared with
//       it too. TD_ERROR_UNSUPPORTED is a note.
// (p) passivity: on every steady cycle of (e), the energy dissipated W = sum (F_n + F_{n-1}) / 2
//     (u_n - u_{n-1}) (J) is >= -harmonic_tolerance pi a^2 |K*_meas| (a passive support never
//     returns more energy over a closed cycle than it received), and so is pi a^2 Im K*_meas.
//     Cost with the defaults: ~1e4 calls for (b)-(d) and, for a law with a 0.07 s memory, ~1e5
//     calls for (e); each call is a single-point batch. The note "law calls" gives the count.
#pragma once

#include <trackdyn/abi.h>
#include <trackdyn/sdk/schema_checks.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace trackdyn::sdk {

/// What check_law runs and how strictly. The defaults suit a railway support (deflections of a
/// few mm, tributary lengths 0.15..1.5 m, frequencies 1..100 Hz).
struct ContractOptions {
  // --- the history of checks (b), (c), (d), (h) ---
  double u_scale = 1e-3;                        ///< m: typical deflection of the law
  std::vector<double> lengths{0.15, 0.6, 1.5};  ///< m: support lengths (one batch point each)
  std::vector<double> time_steps{1e-4, 2e-3};   ///< s: one history per time step
  int history_segments = 16;                    ///< random segments after the fixed ones
  std::uint64_t seed = 0x7dc0ffeeULL;           ///< history seed (deterministic)
  // --- (c) tangents ---
  double tangent_tolerance = 1e-5;  ///< relative
  double fd_step = 1e-6;            ///< relative finite-difference step
  // --- (e) steady harmonic ---
  bool harmonic = true;                                   ///< run (e) when complex_stiffness exists
  std::vector<double> frequencies{1.0, 10.0, 100.0};      ///< Hz
  std::vector<double> static_deflections{0.0, 1.0, 2.5};  ///< u0 in units of u_scale
  std::vector<double> static_forces{};                    ///< N on the support: preloads (force control)
  std::vector<double> harmonic_lengths{0.6, 1.5};         ///< m
  double amplitude = 1e-3;                                ///< harmonic amplitude in units of u_scale
  /// Further amplitudes (in u_scale) run only for a law with harmonic_stiffness and compared with
  /// it (an amplitude-dependent law's large loops); none by default.
  std::vector<double> harmonic_amplitudes{};
  int steps_per_period = 200;
  int max_cycles = 400;                 ///< per run; not steady by then is a failure
  int precondition_cycles = 40;         ///< decaying cycles before each run (0: none)
  double precondition_amplitude = 0.3;  ///< largest preconditioning amplitude, in u_scale
  double harmonic_tolerance = 5e-3;     ///< relative to |K*_law|
  double ramp_time = 1.0;               ///< s: static loading ramp (and one preconditioning cycle)
  double relax_dt_max = 10.0;           ///< s: largest time step of the relaxation sweeps
  // --- reporting ---
  std::size_t max_reported = 8;  ///< failures listed per check; the rest counted
};

struct ContractReport {
  std::vector<std::string> failures;  ///< one line per failed check (empty: the law passes)
  std::vector<std::string> notes;     ///< what ran, worst errors measured, kinks met
  [[nodiscard]] bool ok() const { return failures.empty(); }
};

namespace contract_detail {

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string
format(const char* fmt, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

inline bool all_finite(const std::vector<double>& a) {
  return std::all_of(a.begin(), a.end(), [](double x) { return std::isfinite(x); });
}

/// Deterministic pseudo-random numbers (splitmix64).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(uniform() * static_cast<double>(hi - lo + 1));
  }

 private:
  std::uint64_t state_;
};

/// Collects failures, at most `limit` listed per check kind.
class Failures {
 public:
  Failures(ContractReport& report, std::size_t limit) : report_(report), limit_(limit) {}
  void add(const std::string& kind, const std::string& text) {
    std::size_t& n = count_[kind];
    if (n++ < limit_) report_.failures.push_back(kind + ": " + text);
  }
  void finish() {
    for (const auto& [kind, n] : count_)
      if (n > limit_)
        report_.failures.push_back(format("%s: %zu more failures not listed", kind.c_str(), n - limit_));
  }
  [[nodiscard]] std::size_t count(const std::string& kind) const {
    const auto it = count_.find(kind);
    return it == count_.end() ? 0 : it->second;
  }

 private:
  ContractReport& report_;
  std::size_t limit_;
  std::map<std::string, std::size_t> count_;
};

/// A law instance, destroyed with the law's own destroy().
class Instance {
 public:
  Instance(const td_law& law, const double* values) : law_(law) {
    td_message m{};
    status = law.create(values, &handle, &m);
    m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
    message = m.text;
    if (status != TD_OK) handle = nullptr;
  }
  ~Instance() {
    if (handle != nullptr) law_.destroy(handle);
  }
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  void* handle = nullptr;
  int32_t status = TD_ERROR_INTERNAL;
  std::string message;

 private:
  const td_law& law_;
};

/// One batch of points with its buffers; evaluate() pre-fills trial with NaN.
struct Batch {
  std::size_t n = 0, s = 0;
  std::vector<double> committed, trial, u, v, length, force, dfdu, dfdv;
  int64_t failed_index = -1;
  int32_t status = TD_OK;
  std::string message;

  Batch(std::size_t points, std::size_t state_size)
      : n(points),
        s(state_size),
        committed(points * state_size, 0.0),
        trial(points * state_size, 0.0),
        u(points, 0.0),
        v(points, 0.0),
        length(points, 1.0),
        force(points, 0.0),
        dfdu(points, 0.0),
        dfdv(points, 0.0) {}

  int32_t evaluate(const td_law& law, const void* instance, double dt, std::size_t& calls) {
    std::fill(trial.begin(), trial.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(force.begin(), force.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(dfdu.begin(), dfdu.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(dfdv.begin(), dfdv.end(), std::numeric_limits<double>::quiet_NaN());
    td_batch b{};
    b.count = static_cast<int64_t>(n);
    b.state_size = static_cast<int32_t>(s);
    b.reserved = 0;
    b.committed = committed.data();
    b.trial = trial.data();
    b.u = u.data();
    b.v = v.data();
    b.length = length.data();
    b.dt = dt;
    b.force = force.data();
    b.dfdu = dfdu.data();
    b.dfdv = dfdv.data();
    b.failed_index = 123456789;  // must become -1 on success
    td_message m{};
    ++calls;
    status = law.evaluate(instance, &b, &m);
    m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
    message = m.text;
    failed_index = b.failed_index;
    return status;
  }
  /// Outputs finite and trial fully written (state and outputs).
  [[nodiscard]] bool finite() const {
    return all_finite(trial) && all_finite(force) && all_finite(dfdu) && all_finite(dfdv);
  }
  void commit() { committed.swap(trial); }
};

inline double rel_err(double a, double b, double floor) {
  const double den = std::max({std::abs(a), std::abs(b), floor});
  if (den == 0.0) return 0.0;
  return std::abs(a - b) / den;
}

/// One point's (u, v) path: the history of check (c).
struct Path {
  std::vector<double> u;  // u after each step (u before step 0 is 0, the virgin state)
};

/// Step counts per segment are shared by all points; targets differ per point.
inline std::vector<int> segment_steps(std::uint64_t seed, int segments) {
  Random r(seed ^ 0x5eed5eedULL);
  std::vector<int> steps{30, 5, 20, 25};  // preload ramp, hold, unload to tension, reload
  for (int k = 0; k < segments; ++k) steps.push_back(r.integer(2, 24));
  return steps;
}

inline Path make_path(std::uint64_t seed, const std::vector<int>& steps, double us) {
  Random r(seed);
  Path p;
  double cur = 0.0, dir = 1.0;
  const auto go = [&](double target, int n) {
    const double start = cur;
    for (int i = 1; i <= n; ++i) p.u.push_back(start + (target - start) * i / n);
    if (target != start) dir = target > start ? 1.0 : -1.0;
    cur = target;
  };
  go(us, steps[0]);         // slow preload
  go(us, steps[1]);         // hold (v = 0)
  go(-0.5 * us, steps[2]);  // unload through zero into tension
  go(2.0 * us, steps[3]);   // reload beyond the preload
  for (std::size_t k = 4; k < steps.size(); ++k) {
    const double t = r.uniform();
    if (t < 0.15) {
      go(cur, steps[k]);  // hold
    } else if (t < 0.35) {
      go(cur - dir * us * r.uniform(0.005, 0.03), std::min(steps[k], 5));  // small reversal
      for (int i = std::min(steps[k], 5); i < steps[k]; ++i) p.u.push_back(cur);
    } else {
      go(us * r.uniform(-0.6, 2.5), steps[k]);
    }
  }
  return p;
}

/// Names of a law's state doubles for failure messages (ABI 1.2 state_name, else the index).
class StateNames {
 public:
  StateNames(const td_law& law, const void* instance) : law_(law), instance_(instance) {}
  [[nodiscard]] std::string operator()(std::size_t index) const {
    const char* n = nullptr;
    if (has_member(law_, offsetof(td_law, state_name), sizeof(void*)) && law_.state_name != nullptr)
      n = law_.state_name(instance_, static_cast<int32_t>(index));
    return n != nullptr && *n != '\0' ? format("state variable '%s' (state double %zu)", n, index)
                                      : format("state double %zu", index);
  }

 private:
  const td_law& law_;
  const void* instance_;
};

/// The first entry of `a` that is not finite: "state variable 'z' (state double 1) of point 2" for
/// the trial state, or "force"/"dF/du"/"dF/dv" of point i; "" when all are finite.
inline std::string first_non_finite(const Batch& b, const StateNames& names) {
  for (std::size_t i = 0; i < b.n; ++i) {
    for (std::size_t k = 0; k < b.s; ++k)
      if (!std::isfinite(b.trial[i * b.s + k]))
        return names(k) + format(" of point %zu is %s", i,
                                 std::isnan(b.trial[i * b.s + k]) ? "NaN (unwritten?)" : "infinite");
    if (!std::isfinite(b.force[i])) return format("the force of point %zu is %g", i, b.force[i]);
    if (!std::isfinite(b.dfdu[i])) return format("dF/du of point %zu is %g", i, b.dfdu[i]);
    if (!std::isfinite(b.dfdv[i])) return format("dF/dv of point %zu is %g", i, b.dfdv[i]);
  }
  return "";
}

/// The first difference between two batches' results: which output or state variable, which point.
inline std::string first_difference(const Batch& a, const Batch& b, const StateNames& names) {
  for (std::size_t i = 0; i < a.n && i < b.n; ++i) {
    for (std::size_t k = 0; k < a.s; ++k)
      if (std::memcmp(&a.trial[i * a.s + k], &b.trial[i * b.s + k], sizeof(double)) != 0)
        return names(k) +
               format(" of point %zu (%.17g vs %.17g)", i, a.trial[i * a.s + k], b.trial[i * b.s + k]);
    if (std::memcmp(&a.force[i], &b.force[i], sizeof(double)) != 0)
      return format("the force of point %zu (%.17g vs %.17g N)", i, a.force[i], b.force[i]);
    if (std::memcmp(&a.dfdu[i], &b.dfdu[i], sizeof(double)) != 0)
      return format("dF/du of point %zu (%.17g vs %.17g N/m)", i, a.dfdu[i], b.dfdu[i]);
    if (std::memcmp(&a.dfdv[i], &b.dfdv[i], sizeof(double)) != 0)
      return format("dF/dv of point %zu (%.17g vs %.17g N s/m)", i, a.dfdv[i], b.dfdv[i]);
  }
  return "the batch sizes";
}

}  // namespace contract_detail

/// Run the contract checks (f), (a), (v), (d), (b), (c), (h), (e), (p) on the law instance made from
/// `values`.
inline ContractReport check_law(const td_law& law, std::span<const double> values,
                                const ContractOptions& opt = {}) {
  using namespace contract_detail;
  ContractReport report;
  Failures fail(report, opt.max_reported);
  std::size_t calls = 0;
  const char* law_name = law.name != nullptr ? law.name : "(null)";

  // ---------------------------------------------------------------- (f) schema
  if (law.struct_size < sizeof(td_law))
    fail.add("(f) schema", format("struct_size %u < sizeof(td_law) %zu", law.struct_size, sizeof(td_law)));
  if (law.name == nullptr || law.name[0] == '\0') fail.add("(f) schema", "name is null or empty");
  if (law.summary == nullptr) fail.add("(f) schema", "summary is null");
  if (law.equations == nullptr) fail.add("(f) schema", "equations is null");
  if (law.param_count < 0 || (law.param_count > 0 && law.params == nullptr)) {
    fail.add("(f) schema", format("param_count %d with params %s", law.param_count,
                                  law.params == nullptr ? "null" : "non-null"));
    fail.finish();
    return report;
  }
  const std::size_t np = static_cast<std::size_t>(law.param_count);
  if (values.size() != np) {
    fail.add("(f) schema", format("%zu values given, schema has %zu parameters", values.size(), np));
    fail.finish();
    return report;
  }
  for (std::size_t i = 0; i < np; ++i) {
    const td_param_spec& p = law.params[i];
    const std::string pname = p.name != nullptr ? p.name : format("#%zu", i);
    if (p.name == nullptr || p.name[0] == '\0')
      fail.add("(f) schema", format("parameter %zu has no name", i));
    for (std::size_t j = 0; j < i && p.name != nullptr; ++j)
      if (law.params[j].name != nullptr && std::strcmp(law.params[j].name, p.name) == 0)
        fail.add("(f) schema", "duplicate parameter name '" + pname + "'");
    if (p.unit == nullptr) fail.add("(f) schema", "'" + pname + "': unit is null");
    if (p.doc == nullptr) fail.add("(f) schema", "'" + pname + "': doc is null");
    if (p.kind == TD_PARAM_REAL) {
      if (!(p.lower <= p.upper))
        fail.add("(f) schema", format("'%s': bounds [%g, %g] empty or NaN", pname.c_str(), p.lower, p.upper));
      if (!p.required &&
          !(std::isfinite(p.default_value) && p.default_value >= p.lower && p.default_value <= p.upper))
        fail.add("(f) schema", format("'%s': default %g not finite or outside [%g, %g]", pname.c_str(),
                                      p.default_value, p.lower, p.upper));
      if (!(values[i] >= p.lower && values[i] <= p.upper))
        fail.add("(f) schema",
                 format("'%s': given value %g outside [%g, %g]", pname.c_str(), values[i], p.lower, p.upper));
    } else if (p.kind == TD_PARAM_CHOICE) {
      int words = 0;
      bool empty_word = false;
      if (p.choices == nullptr || p.choices[0] == '\0') {
        fail.add("(f) schema", "'" + pname + "': CHOICE without choices");
      } else {
        const std::string c = p.choices;
        std::size_t start = 0;
        while (true) {
          const std::size_t bar = c.find('|', start);
          const std::size_t end = bar == std::string::npos ? c.size() : bar;
          if (end == start) empty_word = true;
          ++words;
          if (bar == std::string::npos) break;
          start = bar + 1;
        }
        if (empty_word) fail.add("(f) schema", "'" + pname + "': empty word in choices '" + c + "'");
      }
      const auto valid_index = [&](double d) {
        return std::isfinite(d) && d == std::floor(d) && d >= 0.0 && d < static_cast<double>(words);
      };
      if (!p.required && !valid_index(p.default_value))
        fail.add("(f) schema",
                 format("'%s': default index %g not in [0, %d)", pname.c_str(), p.default_value, words));
      if (!valid_index(values[i]))
        fail.add("(f) schema",
                 format("'%s': given index %g not in [0, %d)", pname.c_str(), values[i], words));
    } else {
      fail.add("(f) schema", format("'%s': unknown kind %d", pname.c_str(), p.kind));
    }
  }
  if (fail.count("(f) schema") > 0) {  // the checks below trust the schema
    fail.finish();
    return report;
  }
  {
    std::string error;
    const auto relations = law_relations(law, error);
    if (!relations) {
      fail.add("(f) schema", error);
    } else {
      for (const auto& r : *relations)
        if (!r.holds(values))
          fail.add("(f) schema",
                   "the given values violate a relation: " + r.violation({law.params, np}, values));
      if (!relations->empty())
        report.notes.push_back(
            format("(f) %zu relation(s) between parameters hold for the given values", relations->size()));
    }
    if (fail.count("(f) schema") > 0) {
      fail.finish();
      return report;
    }
    const ParameterUse use = parameter_use(law, values);
    if (use.decided() && !use.never_read.empty()) fail.add("(f) schema", use.message(law));
    if (use.available)
      report.notes.push_back(
          format("(f) parameter use: %zu of %zu CHOICE combination(s) made, every declared "
                 "parameter read%s",
                 use.made, use.combinations, use.never_read.empty() ? "" : " except those reported"));
    else
      report.notes.push_back("(f) parameter use not checked: the law reads its parameters by position");
  }
  if (law.create == nullptr || law.destroy == nullptr || law.state_size == nullptr ||
      law.init_state == nullptr || law.evaluate == nullptr) {
    fail.add("(a) life cycle", "a mandatory function pointer is null");
    fail.finish();
    return report;
  }

  // ---------------------------------------------------------------- (a) life cycle
  Instance inst(law, values.data()), inst2(law, values.data());
  for (const Instance* in : {&inst, &inst2})
    if (in->status != TD_OK || in->handle == nullptr) {
      fail.add("(a) life cycle", format("create returned status %d (%s), instance %s", in->status,
                                        in->message.c_str(), in->handle ? "non-null" : "null"));
      fail.finish();
      return report;
    }
  const StateNames names(law, inst.handle);
  const int32_t ss = law.state_size(inst.handle);
  if (ss < 0 || ss != law.state_size(inst.handle) || ss != law.state_size(inst2.handle)) {
    fail.add("(a) life cycle", format("state_size %d negative or not constant", ss));
    fail.finish();
    return report;
  }
  const std::size_t s = static_cast<std::size_t>(ss);
  const std::size_t npts = opt.lengths.size();
  if (npts == 0 || opt.u_scale <= 0.0) {
    fail.add("(a) life cycle", "ContractOptions: lengths empty or u_scale <= 0");
    fail.finish();
    return report;
  }
  const auto init = [&](const Instance& in, std::span<const double> lengths,
                        std::vector<double>& state) -> bool {
    state.assign(lengths.size() * s, std::numeric_limits<double>::quiet_NaN());
    td_message m{};
    const int32_t st =
        law.init_state(in.handle, static_cast<int64_t>(lengths.size()), lengths.data(), state.data(), &m);
    m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
    if (st != TD_OK) {
      fail.add("(a) life cycle", format("init_state returned %d: %s", st, m.text));
      return false;
    }
    for (std::size_t k = 0; k < state.size(); ++k)
      if (!std::isfinite(state[k])) {
        fail.add("(a) life cycle", "init_state left " + names(k % s) +
                                       format(" of point %zu %s", k / s,
                                              std::isnan(state[k]) ? "unwritten (NaN)" : "infinite"));
        return false;
      }
    return true;
  };
  {
    std::vector<double> s1, s2, s3;
    if (!init(inst, opt.lengths, s1) || !init(inst, opt.lengths, s2) || !init(inst2, opt.lengths, s3)) {
      fail.finish();
      return report;
    }
    if (!same_bits(s1, s2) || !same_bits(s1, s3))
      fail.add("(a) life cycle", "init_state is not deterministic (repeated calls or instances differ)");
  }
  const bool harmonic_member = law.struct_size >= offsetof(td_law, harmonic_stiffness) + sizeof(void*);
  report.notes.push_back(format(
      "%s: %zu parameters, state_size %d, complex_stiffness %s, harmonic_stiffness %s", law_name, np, ss,
      law.complex_stiffness ? "yes" : "no", harmonic_member && law.harmonic_stiffness ? "yes" : "no"));

  // A single-point batch from `committed` at (u, v): false (and a failure of `kind`) on an error.
  const auto single = [&](Batch& one, const double* committed, double uu, double vv, double length, double dt,
                          const std::string& kind, const std::string& where) -> bool {
    std::copy_n(committed, s, one.committed.begin());
    one.u[0] = uu;
    one.v[0] = vv;
    one.length[0] = length;
    if (one.evaluate(law, inst.handle, dt, calls) != TD_OK) {
      fail.add(kind, format("evaluate at u %.9g m, v %.9g m/s returned %d (%s); ", uu, vv, one.status,
                            one.message.c_str()) +
                         where);
      return false;
    }
    if (!one.finite()) {
      fail.add(kind, first_non_finite(one, names) + format(" at u %.9g m, v %.9g m/s; ", uu, vv) + where);
      return false;
    }
    return true;
  };

  // ---------------------------------------------------------------- (v) virgin state
  std::size_t virgin_checks = 0;
  double worst_virgin = 0.0;
  for (const double dt : opt.time_steps) {
    std::vector<double> state;
    if (!init(inst, opt.lengths, state)) break;
    Batch one(1, s);
    bool good = true;
    for (std::size_t i = 0; i < npts && good; ++i) {
      const double l = opt.lengths[i];
      const double* c = state.data() + i * s;
      const std::string where = format("from the virgin state (init_state), dt %g s, length %g m", dt, l);
      const double us = opt.u_scale;
      for (const auto& [uu, vv] : {std::pair{0.0, 0.0}, std::pair{1e-12 * us, 0.0},
                                   std::pair{-1e-12 * us, 0.0}, std::pair{1e-3 * us, 1e-3 * us / dt}})
        good = good && single(one, c, uu, vv, l, dt, "(v) virgin state", where);
      if (!good) break;
      if (!single(one, c, us, 0.0, l, dt, "(v) virgin state", where)) break;
      const double F_ref = std::abs(one.force[0]);
      if (!single(one, c, 0.0, 0.0, l, dt, "(v) virgin state", where)) break;
      const double Tu = one.dfdu[0], Tv = one.dfdv[0];
      for (const bool wrt_u : {true, false}) {
        const double h = opt.fd_step * (wrt_u ? us : us / dt);
        double fp = 0.0, fm = 0.0;
        if (!single(one, c, wrt_u ? h : 0.0, wrt_u ? 0.0 : h, l, dt, "(v) virgin state", where)) break;
        fp = one.force[0];
        if (!single(one, c, wrt_u ? -h : 0.0, wrt_u ? 0.0 : -h, l, dt, "(v) virgin state", where)) break;
        fm = one.force[0];
        const double d = (fp - fm) / (2.0 * h);
        const double T = wrt_u ? Tu : Tv;
        const double floor = 1e-3 * F_ref / (wrt_u ? us : us / dt);
        const double e = rel_err(T, d, floor);
        ++virgin_checks;
        worst_virgin = std::max(worst_virgin, std::min(e, 1.0));
        if (e > opt.tangent_tolerance)
          fail.add(
              "(v) virgin state",
              format("at rest (u = 0, v = 0) dF/d%s = %.9g, central difference %.9g (h = %.3g), relative "
                     "error %.3g > %.3g ",
                     wrt_u ? "u" : "v", T, d, h, e, opt.tangent_tolerance) +
                  where);
      }
    }
  }
  report.notes.push_back(format("(v) virgin state: %zu tangent checks at rest, worst relative error %.3g",
                                virgin_checks, worst_virgin));

  // ---------------------------------------------------------------- (b), (c), (d), (h) history
  const std::vector<int> steps = segment_steps(opt.seed, opt.history_segments);
  std::vector<Path> paths;
  for (std::size_t i = 0; i < npts; ++i)
    paths.push_back(make_path(opt.seed + 977 * (i + 1), steps, opt.u_scale));
  const std::size_t nsteps = paths[0].u.size();

  double worst_u = 0.0, worst_v = 0.0;
  std::size_t tangent_checks = 0, kinks = 0, holds = 0, reversals = 0;
  for (const double dt : opt.time_steps) {
    Batch a(npts, s), b(npts, s), c(npts, s), one(1, s);
    a.length = opt.lengths;
    b.length = opt.lengths;
    c.length = opt.lengths;
    if (!init(inst, a.length, a.committed) || !init(inst2, c.length, c.committed)) break;
    std::vector<double> u_prev(npts, 0.0), last_move(npts, 0.0);
    bool aborted = false;
    for (std::size_t n = 0; n < nsteps && !aborted; ++n) {
      for (std::size_t i = 0; i < npts; ++i) {
        a.u[i] = paths[i].u[n];
        a.v[i] = (a.u[i] - u_prev[i]) / dt;
      }
      b.u = a.u;
      b.v = a.v;
      b.committed = a.committed;
      c.u = a.u;
      c.v = a.v;
      const std::vector<double> committed_copy = a.committed;
      const auto where = [&](std::size_t i) {
        return format("dt %g s, step %zu, point %zu (length %g m, u %.9g m, v %.9g m/s)", dt, n, i,
                      a.length[i], a.u[i], a.v[i]);
      };
      // (d) status, failed_index, finiteness
      if (a.evaluate(law, inst.handle, dt, calls) != TD_OK) {
        const std::size_t i = a.failed_index >= 0 && static_cast<std::size_t>(a.failed_index) < npts
                                  ? static_cast<std::size_t>(a.failed_index)
                                  : 0;
        fail.add("(d) finite outputs",
                 format("evaluate returned %d (failed_index %lld: %s) at %s", a.status,
                        static_cast<long long>(a.failed_index), a.message.c_str(), where(i).c_str()));
        break;
      }
      if (a.failed_index != -1)
        fail.add("(d) finite outputs", format("failed_index %lld (expected -1 on TD_OK) at %s",
                                              static_cast<long long>(a.failed_index), where(0).c_str()));
      if (!a.finite()) {
        fail.add("(d) finite outputs", first_non_finite(a, names) + " at " + where(0));
        break;
      }
      // (b) purity
      for (std::size_t k = 0; k < a.committed.size(); ++k)
        if (std::memcmp(&a.committed[k], &committed_copy[k], sizeof(double)) != 0) {
          fail.add("(b) purity", "evaluate modified the committed state: " + names(k % s) +
                                     format(" of point %zu, at ", k / s) + where(k / s));
          break;
        }
      if (b.evaluate(law, inst.handle, dt, calls) != TD_OK || !same_bits(a.trial, b.trial) ||
          !same_bits(a.force, b.force) || !same_bits(a.dfdu, b.dfdu) || !same_bits(a.dfdv, b.dfdv))
        fail.add("(b) purity", "second evaluation from the same committed state differs in " +
                                   first_difference(a, b, names) + " at " + where(0));
      if (c.evaluate(law, inst2.handle, dt, calls) != TD_OK || !same_bits(a.trial, c.trial) ||
          !same_bits(a.force, c.force) || !same_bits(a.dfdu, c.dfdu) || !same_bits(a.dfdv, c.dfdv) ||
          !same_bits(a.committed, c.committed))
        fail.add("(b) purity", "a second instance with the same values and history differs in " +
                                   first_difference(a, c, names) + " at " + where(0));
      for (std::size_t i = 0; i < npts; ++i) {
        const double* ci = a.committed.data() + i * s;
        const double du = a.u[i] - u_prev[i];
        const bool hold = du == 0.0;
        const bool reversal = !hold && last_move[i] != 0.0 && (du > 0.0) != (last_move[i] > 0.0);
        holds += hold;
        reversals += reversal;
        // one point alone from its committed state
        if (!single(one, ci, a.u[i], a.v[i], a.length[i], dt, "(d) finite outputs", where(i))) {
          aborted = true;
          break;
        }
        if (one.force[0] != a.force[i] || one.dfdu[0] != a.dfdu[i] || one.dfdv[0] != a.dfdv[i] ||
            !std::equal(one.trial.begin(), one.trial.end(),
                        a.trial.begin() + static_cast<std::ptrdiff_t>(i * s))) {
          Batch ai(1, s);
          std::copy_n(a.trial.begin() + static_cast<std::ptrdiff_t>(i * s), s, ai.trial.begin());
          ai.force[0] = a.force[i];
          ai.dfdu[0] = a.dfdu[i];
          ai.dfdv[0] = a.dfdv[i];
          fail.add("(b) purity", "the point evaluated alone differs from the batch in " +
                                     first_difference(ai, one, names) + " at " + where(i));
        }
        // (c) tangents
        const double F = a.force[i], Tu = a.dfdu[i], Tv = a.dfdv[i];
        const double v_ref = opt.u_scale / dt;
        const double Fs = std::max({std::abs(F), std::abs(Tu) * opt.u_scale, std::abs(Tv) * v_ref});
        const double floor_u = 1e-3 * Fs / opt.u_scale, floor_v = 1e-3 * Fs / v_ref;
        for (const bool wrt_u : {true, false}) {
          const double x0 = wrt_u ? a.u[i] : a.v[i];
          const double T = wrt_u ? Tu : Tv;
          const double floor = wrt_u ? floor_u : floor_v;
          const double h0 = opt.fd_step * std::max(std::abs(x0), wrt_u ? opt.u_scale : v_ref);
          const auto f_at = [&](double x, double& out) -> bool {
            if (!(wrt_u ? single(one, ci, x, a.v[i], a.length[i], dt, "(d) finite outputs", where(i))
                        : single(one, ci, a.u[i], x, a.length[i], dt, "(d) finite outputs", where(i))))
              return false;
            out = one.force[0];
            return true;
          };
          double best = std::numeric_limits<double>::infinity(), best_h = h0, best_d = 0.0;
          bool broken = false;
          for (const double h : {h0, 10.0 * h0, 0.1 * h0}) {
            double fp = 0.0, fm = 0.0;
            if (!f_at(x0 + h, fp) || !f_at(x0 - h, fm)) {
              broken = true;
              break;
            }
            const double d = (fp - fm) / (2.0 * h);
            const double e = rel_err(T, d, floor);
            if (e < best) {
              best = e;
              best_h = h;
              best_d = d;
            }
            if (best <= opt.tangent_tolerance) break;
          }
          if (broken) {
            aborted = true;
            break;
          }
          ++tangent_checks;
          if (best > opt.tangent_tolerance) {
            if (hold || reversal) {
              fail.add("(h) holds and reversals",
                       format("at a %s dF/d%s = %.9g, central difference (the mean of the one-sided slopes) "
                              "%.9g (h = %.3g), relative error %.3g > %.3g at ",
                              hold ? "hold (u = u_n)" : "reversal", wrt_u ? "u" : "v", T, best_d, best_h,
                              best, opt.tangent_tolerance) +
                           where(i));
              continue;
            }
            double fp = 0.0, fm = 0.0;
            if (!f_at(x0 + best_h, fp) || !f_at(x0 - best_h, fm)) {
              aborted = true;
              break;
            }
            const double dp = (fp - F) / best_h, dm = (F - fm) / best_h;
            const double loose = 100.0 * opt.tangent_tolerance;
            if (rel_err(dp, dm, floor) > loose &&
                (rel_err(T, dp, floor) <= loose || rel_err(T, dm, floor) <= loose)) {
              if (kinks++ < opt.max_reported)
                report.notes.push_back(format("(c) kink: dF/d%s = %.9g matches a one-sided quotient "
                                              "(%.9g | %.9g) at ",
                                              wrt_u ? "u" : "v", T, dm, dp) +
                                       where(i));
              continue;
            }
            fail.add("(c) tangents",
                     format("dF/d%s = %.9g, central difference %.9g (h = %.3g), relative "
                            "error %.3g > %.3g at ",
                            wrt_u ? "u" : "v", T, best_d, best_h, best, opt.tangent_tolerance) +
                         where(i));
          }
          (wrt_u ? worst_u : worst_v) = std::max(wrt_u ? worst_u : worst_v, std::min(best, 1.0));
        }
        if (aborted) break;
        if (!hold) last_move[i] = du;
      }
      a.commit();
      c.commit();
      u_prev = a.u;
    }
  }
  report.notes.push_back(
      format("(c) %zu tangent checks over %zu steps x %zu points x %zu time steps: "
             "worst relative error dF/du %.3g, dF/dv %.3g (tolerance %.3g); %zu kinks; (h) %zu holds and %zu "
             "reversals checked strictly",
             tangent_checks, nsteps, npts, opt.time_steps.size(), worst_u, worst_v, opt.tangent_tolerance,
             kinks, holds, reversals));

  // ---------------------------------------------------------------- (e) harmonic, (p) passivity
  if (law.complex_stiffness != nullptr && opt.harmonic) {
    const double pi = std::numbers::pi;
    const int N = std::max(opt.steps_per_period, 8);
    double worst = 0.0, worst_h = 0.0, worst_h0 = 0.0, worst_w = std::numeric_limits<double>::infinity();
    std::size_t runs = 0, total_cycles = 0;
    // harmonic_stiffness is an ABI 1.1 member: read it only from a descriptor that has it.
    const bool has_harmonic = harmonic_member && law.harmonic_stiffness != nullptr;
    std::vector<double> amplitudes{opt.amplitude};  // in u_scale
    if (has_harmonic)
      amplitudes.insert(amplitudes.end(), opt.harmonic_amplitudes.begin(), opt.harmonic_amplitudes.end());
    struct StaticState {
      bool force_control;
      double target;  // m (deflection) or N (force)
    };
    std::vector<StaticState> states;
    for (const double u0r : opt.static_deflections) states.push_back({false, u0r * opt.u_scale});
    for (const double P : opt.static_forces) states.push_back({true, P});
    for (const double L : opt.harmonic_lengths) {
      for (const StaticState& state : states) {
        for (std::size_t ia = 0; ia < amplitudes.size(); ++ia) {
          const double a = amplitudes[ia] * opt.u_scale;
          const std::string state_text =
              state.force_control ? format("preload %g N", state.target) : format("u0 %g m", state.target);
          Batch st(1, s);
          st.length[0] = L;
          const std::vector<double> Lv{L};
          if (!init(inst, Lv, st.committed)) break;
          const auto step = [&](Batch& bb, double uu, double vv, double dt) -> bool {
            bb.u[0] = uu;
            bb.v[0] = vv;
            if (bb.evaluate(law, inst.handle, dt, calls) != TD_OK || !bb.finite()) {
              fail.add("(e) harmonic",
                       format("evaluate returned %d (%s) at u %.9g m, v %.9g m/s, dt %g s, length %g m",
                              bb.status, bb.message.c_str(), uu, vv, dt, L) +
                           (bb.status == TD_OK ? ": " + first_non_finite(bb, names) : std::string()));
              return false;
            }
            bb.commit();
            return true;
          };
          // Force control: the u that gives force P from the committed state (Newton with the law's
          // tangents, v = (u - u_n)/dt), committed.
          double u_now = 0.0;
          const auto step_force = [&](double P, double dt) -> bool {
            double uu = u_now;
            for (int it = 0; it < 60; ++it) {
              st.u[0] = uu;
              st.v[0] = (uu - u_now) / dt;
              if (st.evaluate(law, inst.handle, dt, calls) != TD_OK || !st.finite()) {
                fail.add("(e) harmonic",
                         format("evaluate returned %d (%s) holding %s at u %.9g m, dt %g s, length %g m",
                                st.status, st.message.c_str(), state_text.c_str(), uu, dt, L));
                return false;
              }
              const double r = st.force[0] - P, k = st.dfdu[0] + st.dfdv[0] / dt;
              const double scale = std::max(std::abs(P), std::abs(k) * opt.u_scale * 1e-3);
              if (std::abs(r) <= 1e-12 * scale) {
                st.commit();
                u_now = uu;
                return true;
              }
              if (!(k > 0.0)) break;
              uu -= r / k;
            }
            fail.add("(e) harmonic", format("could not hold %s (Newton on u with the law's tangent did not "
                                            "converge) at u %.9g m, dt %g s, length %g m",
                                            state_text.c_str(), uu, dt, L));
            return false;
          };
          // static state: ramp
          bool good = true;
          const int nr = 200;
          const double dtr = opt.ramp_time / nr;
          for (int k = 1; k <= nr && good; ++k) {
            if (state.force_control) {
              good = step_force(state.target * k / nr, dtr);
            } else {
              u_now = state.target * k / nr;
              good = step(st, u_now, state.target / opt.ramp_time, dtr);
            }
          }
          // preconditioning: decaying cycles about the static deflection, ending at it
          const double u0_pc = u_now;
          const double A0 = std::max(a, opt.precondition_amplitude * opt.u_scale);
          for (int cyc = 0; cyc < opt.precondition_cycles && good; ++cyc) {
            const double A = A0 * std::pow(a / A0, static_cast<double>(cyc + 1) / opt.precondition_cycles);
            const double w_pc = 2.0 * pi / opt.ramp_time;
            for (int n = 1; n <= nr && good; ++n) {
              const double ph = 2.0 * pi * static_cast<double>(n % nr) / nr;
              good = step(st, u0_pc + A * std::sin(ph), A * w_pc * std::cos(ph), dtr);
            }
          }
          if (!good) continue;
          // relaxation sweeps (deflection or force held)
          double previous = std::numeric_limits<double>::quiet_NaN();
          bool relaxed = false;
          for (int sweep = 0; sweep < 30 && good && !relaxed; ++sweep) {
            for (double dt = 1e-6; dt <= opt.relax_dt_max && good; dt *= 2.0)
              good = state.force_control ? step_force(state.target, dt) : step(st, u0_pc, 0.0, dt);
            if (!good) break;
            const double measure = state.force_control ? u_now : st.force[0];  // creep or relaxation
            relaxed = std::abs(measure - previous) <= 1e-12 * std::max(std::abs(measure), 1e-300) ||
                      measure == previous;
            previous = measure;
          }
          if (!good) continue;
          if (!relaxed)
            report.notes.push_back(format("(e) static state at %s, length %g m not relaxed after 30 sweeps",
                                          state_text.c_str(), L));
          const double u0 = state.force_control ? u_now : u0_pc;
          const double F0 = st.force[0];
          for (const double f : opt.frequencies) {
            const double w = 2.0 * pi * f;
            double re = 0.0, im = 0.0;
            td_message m{};
            const int32_t cs = law.complex_stiffness(inst.handle, w, F0, L, &re, &im, &m);
            m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
            if (cs == TD_ERROR_UNSUPPORTED) {
              report.notes.push_back(
                  format("(e) complex_stiffness unsupported at f %g Hz, F0 %g N, length %g m: %s", f, F0, L,
                         m.text));
              continue;
            }
            if (cs != TD_OK || !std::isfinite(re) || !std::isfinite(im)) {
              fail.add("(e) harmonic",
                       format("complex_stiffness(%g rad/s, %g N, %g m) returned %d (%s), %g%+gi", w, F0, L,
                              cs, m.text, re, im));
              continue;
            }
            const std::complex<double> K_law(re, im);
            // harmonic_stiffness(w, F0, a, l), or false with a note / failure.
            const auto harmonic_law = [&](double aa, std::complex<double>& H) -> bool {
              double hr = 0.0, hi = 0.0;
              td_message hm{};
              const int32_t hs = law.harmonic_stiffness(inst.handle, w, F0, aa, L, &hr, &hi, &hm);
              hm.text[TD_MESSAGE_CAPACITY - 1] = '\0';
              if (hs == TD_ERROR_UNSUPPORTED) {
                report.notes.push_back(
                    format("(e) harmonic_stiffness unsupported at f %g Hz, F0 %g N, a %g m, "
                           "length %g m: %s",
                           f, F0, aa, L, hm.text));
                return false;
              }
              if (hs != TD_OK || !std::isfinite(hr) || !std::isfinite(hi)) {
                fail.add("(e) harmonic",
                         format("harmonic_stiffness(%g rad/s, %g N, %g m, %g m) returned %d (%s), "
                                "%g%+gi",
                                w, F0, aa, L, hs, hm.text, hr, hi));
                return false;
              }
              H = {hr, hi};
              return true;
            };
            if (has_harmonic && ia == 0) {
              // The vanishing-amplitude end of the describing function is the linearisation K*.
              const double a0 = 1e-3 * a;
              std::complex<double> H0;
              if (harmonic_law(a0, H0)) {
                const double err = std::abs(H0 - K_law) / std::abs(K_law);
                worst_h0 = std::max(worst_h0, err);
                if (!(err <= opt.harmonic_tolerance))
                  fail.add(
                      "(e) harmonic",
                      format("harmonic_stiffness at a = %.3g m is %.6g%+.6gi N/m, complex_stiffness "
                             "%.6g%+.6gi N/m: they must agree as a -> 0 (relative difference %.3g > %.3g) at "
                             "f %g Hz, F0 %.6g N, length %g m",
                             a0, H0.real(), H0.imag(), K_law.real(), K_law.imag(), err,
                             opt.harmonic_tolerance, f, F0, L));
              }
            }
            Batch hb(1, s);
            hb.length[0] = L;
            hb.committed = st.committed;
            const double dt = 1.0 / (f * N);
            std::vector<std::complex<double>> K;
            bool steady = false;
            int calm = 0;
            double remaining = std::numeric_limits<double>::infinity(), W = 0.0;
            for (int cyc = 0; cyc < opt.max_cycles && good && !steady; ++cyc) {
              double Fs = 0.0, Fc = 0.0;
              W = 0.0;
              double F_prev = hb.force[0], u_prev_h = u0;
              if (cyc == 0) {
                // the force at the start of the first cycle is the relaxed one
                F_prev = F0;
              }
              for (int n = 1; n <= N && good; ++n) {
                const double ph = 2.0 * pi * static_cast<double>(n % N) / N;
                const double uu = u0 + a * std::sin(ph);
                good = step(hb, uu, a * w * std::cos(ph), dt);
                Fs += hb.force[0] * std::sin(ph);
                Fc += hb.force[0] * std::cos(ph);
                W += 0.5 * (hb.force[0] + F_prev) * (uu - u_prev_h);
                F_prev = hb.force[0];
                u_prev_h = uu;
              }
              K.emplace_back(2.0 * Fs / (N * a), 2.0 * Fc / (N * a));
              const std::size_t k = K.size();
              if (k >= 3) {
                const double d1 = std::abs(K[k - 1] - K[k - 2]), d0 = std::abs(K[k - 2] - K[k - 3]);
                const double mag = std::abs(K[k - 1]);
                if (d1 <= 1e-12 * mag) {
                  remaining = d1;
                } else {
                  const double rho = d0 > 0.0 ? d1 / d0 : 1.0;
                  remaining = rho < 1.0 ? d1 * rho / (1.0 - rho) : std::numeric_limits<double>::infinity();
                }
                calm = remaining <= 0.01 * opt.harmonic_tolerance * mag ? calm + 1 : 0;
                steady = calm >= 2;
              }
            }
            if (!good) break;
            ++runs;
            total_cycles += K.size();
            const std::string run = format("f %g Hz, %s (u0 %g m), a %g m, F0 %.6g N, length %g m", f,
                                           state_text.c_str(), u0, a, F0, L);
            if (!steady) {
              fail.add("(e) harmonic",
                       format("not steady after %d cycles (remaining transient ~ %.3g N/m) at ",
                              opt.max_cycles, remaining) +
                           run);
              continue;
            }
            const std::complex<double> Km = K.back();
            // (p) passivity on the steady cycle
            const double W_scale = opt.harmonic_tolerance * pi * a * a * std::abs(Km);
            worst_w = std::min(worst_w, W / (pi * a * a * std::abs(Km)));
            if (!(W >= -W_scale))
              fail.add(
                  "(p) passivity",
                  format("the steady cycle returns energy: W = %.6g J per cycle < 0 (tolerance %.3g J) at ",
                         W, W_scale) +
                      run);
            if (!(Km.imag() >= -opt.harmonic_tolerance * std::abs(Km)))
              fail.add(
                  "(p) passivity",
                  format("Im K*_meas = %.6g N/m < 0: the support generates energy at ", Km.imag()) + run);
            // The steady run against its reference.
            const auto compare = [&](const char* label, std::complex<double> K_ref, double& worst_err) {
              const double err = std::abs(Km - K_ref) / std::abs(K_ref);
              worst_err = std::max(worst_err, err);
              report.notes.push_back(format(
                  "(e) %s: K*_meas %.8g%+.8gi N/m, %s %.8g%+.8gi N/m, error %.2e, W %.4g J "
                  "(%zu cycles)",
                  run.c_str(), Km.real(), Km.imag(), label, K_ref.real(), K_ref.imag(), err, W, K.size()));
              if (!(err <= opt.harmonic_tolerance))
                fail.add("(e) harmonic", format("|K*_meas - %s| / |%s| = %.3g > %.3g: K*_meas %.6g%+.6gi, %s "
                                                "%.6g%+.6gi N/m at ",
                                                label, label, err, opt.harmonic_tolerance, Km.real(),
                                                Km.imag(), label, K_ref.real(), K_ref.imag()) +
                                             run);
            };
            std::complex<double> H;
            if (has_harmonic) {
              if (harmonic_law(a, H)) compare("harmonic_stiffness", H, worst_h);
            } else {
              compare("K*_law", K_law, worst);
            }
          }
          if (!good) break;
        }
      }
    }
    report.notes.push_back(
        format("(e) %zu steady runs, %zu cycles in all (after %d preconditioning cycles each)", runs,
               total_cycles, opt.precondition_cycles));
    if (!has_harmonic)
      report.notes.push_back(format("(e) worst |K*_meas - K*_law| / |K*_law| = %.3g (tolerance %.3g)", worst,
                                    opt.harmonic_tolerance));
    if (has_harmonic)
      report.notes.push_back(
          format("(e) harmonic_stiffness: worst |K_meas - K(a)| / |K(a)| = %.3g over %zu "
                 "amplitude(s), worst |K(a -> 0) - K*| / |K*| = %.3g (tolerance %.3g)",
                 worst_h, amplitudes.size(), worst_h0, opt.harmonic_tolerance));
    report.notes.push_back(format("(p) smallest steady-cycle energy W / (pi a^2 |K*|) = %.3g (>= -%.3g)",
                                  worst_w, opt.harmonic_tolerance));
  } else if (law.complex_stiffness == nullptr) {
    report.notes.push_back("(e) skipped: the law has no complex_stiffness");
  }
  report.notes.push_back(format("law calls: %zu", calls));
  fail.finish();
  return report;
}

}  // namespace trackdyn::sdk
