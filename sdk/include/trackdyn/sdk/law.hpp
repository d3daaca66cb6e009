// trackdyn C++ SDK: write a foundation law as a small C++ class, get the C ABI for free.
//
// A law class `L` provides (see plugins/kelvin_voigt for a 40-line example, sdk/README.md for the
// tutorial):
//
//   static constexpr const char* name;       // scenario name, e.g. "kelvin_voigt"
//   static constexpr const char* summary;    // one line
//   static constexpr const char* equations;  // plain-text equations, units, options
//   static constexpr std::array<td_param_spec, N> schema;  // parameters, SI units, bounds
//   explicit L(const trackdyn::sdk::Parameters<L>& p);  // reads p.get<"k">() (by name, checked
//                                           // against `schema` at compile time); may throw
//                                           // trackdyn::sdk::InvalidParameter
//   int state_size() const;                           // doubles of history per point
//   void init_state(double length, double* state) const;   // virgin state of one point
//   bool evaluate(trackdyn::sdk::Point& p) const;     // the pure per-point update: reads
//                                           // p.committed, p.u, p.v, p.length, p.dt and writes
//                                           // p.trial, p.force, p.dfdu, p.dfdv
//   // optional:
//   std::complex<double> complex_stiffness(double omega, double static_force, double length) const;
//   std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
//                                           double length) const;  // amplitude-dependent laws
//   static constexpr std::array<td_relation, N> relations;  // ABI 1.2: e.g. {"gamma <= beta", why}
//   static constexpr std::array<const char*, N> state_names; // ABI 1.2: names of the state doubles
//   const char* state_name(int index) const;  // ... or this, when the state size varies
//   static constexpr std::array<td_extension, N> extensions;  // ABI 1.2: parameter groups that
//                                           // add one effect each and switch off (abi.h), read
//                                           // by `trackdyn fit` and `trackdyn diagnose`
//   static constexpr std::array<td_nesting, N> nestings;      // ABI 1.2: laws this one contains
//   static void from_nested(int nesting, const double* nested_values, double* values);
//                                           // optional: this law's values reproducing nested law
//                                           // `nesting` (abi.h td_law::from_nested); may throw
//                                           // InvalidParameter. Without it the host copies by name.
//   static constexpr const char* fit_choices;   // ABI 1.2: "name=word,..." choices with the same K*
//                                           // that are cheaper to create, for fits through K*
//
// Parameters by name: Parameters<L>::get<"k">() is the REAL parameter "k", choice<"form">() the
// index of a CHOICE, is<"form", "total">() compares with a word; a name that `schema` does not
// declare (or of the other kind) fails the build with an error naming it
// (schema_does_not_declare_real_parameter<"k2">). get("k_3") / choice("...") look a computed name
// up at run time (an undeclared one fails create() with its name). The SDK records which
// parameters the constructor read, and trackdyn refuses a law that declares a parameter it never
// reads for any combination of its CHOICE values (ABI td_law::parameter_use), naming it. The
// positional constructor L(const Values& v) (v[0], v.choice(3)) still works, without these checks.
//
// Failures and their reasons: evaluate() returns false for a numerical failure (the SDK reports
// the point), or throws one of the exceptions below with its own message, which reaches the user:
// InvalidParameter -> TD_ERROR_INVALID_PARAMETER, NumericalError -> TD_ERROR_NUMERICAL,
// NotConverged -> TD_ERROR_NOT_CONVERGED, Unsupported -> TD_ERROR_UNSUPPORTED (e.g. no K* for
// these inputs), any other exception -> TD_ERROR_INTERNAL. The same mapping holds in every entry
// point (create, init_state, evaluate, complex_stiffness, harmonic_stiffness, from_nested).
// Non-finite outputs are turned into a failure by the SDK as well. sdk::log_message(level, name, ...)
// reports through trackdyn's logger (not in the hot path of evaluate).
//
// evaluate() is called from a loop the SDK generates (one C call per batch, no virtual call and
// no allocation per point). It must read only p.committed and write only p.trial and the outputs:
// the host may call it many times from the same committed state (Newton iterations). The law is
// not given the previous deflection u_n: keep it in the state if the update needs it.
//
// Thread safety (abi.h states the host's rules): a law object is immutable after construction;
// evaluate() and the other const members may run concurrently on disjoint batches.
#pragma once

#include <trackdyn/abi.h>

#include <array>
#include <atomic>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace trackdyn::sdk {

/// Thrown when parameters are inconsistent (constructor, from_nested) or an input is invalid;
/// becomes TD_ERROR_INVALID_PARAMETER with what() as the message.
class InvalidParameter : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// The update failed numerically (NaN, blow-up, a value out of the law's domain);
/// TD_ERROR_NUMERICAL.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// An iteration inside the law did not converge; TD_ERROR_NOT_CONVERGED (ABI 1.2).
class NotConverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// An optional capability has no value for these inputs (e.g. no K* beyond a softening law's
/// range); TD_ERROR_UNSUPPORTED.
class Unsupported : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// A parameter looked up by a computed name that the schema does not declare: a bug of the law,
/// TD_ERROR_INTERNAL naming it.
class UndeclaredParameter : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Parameter values in schema order (CHOICE entries hold their index): the positional API, kept
/// for laws written before Parameters<L>. Nothing checks that v[i] is the parameter meant.
class Values {
 public:
  constexpr explicit Values(const double* values) : values_(values) {}
  [[nodiscard]] constexpr double operator[](std::size_t i) const { return values_[i]; }
  [[nodiscard]] constexpr int choice(std::size_t i) const { return static_cast<int>(values_[i]); }
  [[nodiscard]] constexpr const double* data() const { return values_; }

 private:
  const double* values_;
};

/// A parameter name as a template argument: get<"k">().
template <std::size_t N>
struct Name {
  char text[N]{};
  consteval Name(const char (&s)[N]) {  // NOLINT: implicit, so that "k" converts
    for (std::size_t i = 0; i < N; ++i) text[i] = s[i];
  }
  [[nodiscard]] constexpr std::string_view view() const { return {text, N - 1}; }
};

/// Incomplete on purpose: using one names the parameter in the compiler's error.
template <Name N>
struct schema_does_not_declare_real_parameter;
template <Name N>
struct schema_does_not_declare_choice_parameter;
template <Name N, Name Word>
struct choice_parameter_has_no_such_word;

namespace detail {
constexpr bool same(const char* a, std::string_view b) {
  if (a == nullptr) return false;
  std::size_t i = 0;
  for (; i < b.size(); ++i)
    if (a[i] != b[i]) return false;
  return a[i] == '\0';
}
/// Index of `word` in a '|'-separated list, or -1.
constexpr int word_index(const char* list, std::string_view word) {
  if (list == nullptr) return -1;
  int index = 0;
  std::size_t start = 0, i = 0;
  for (;; ++i) {
    if (list[i] == '|' || list[i] == '\0') {
      if (i - start == word.size()) {
        bool equal = true;
        for (std::size_t k = 0; k < word.size(); ++k) equal = equal && list[start + k] == word[k];
        if (equal) return index;
      }
      if (list[i] == '\0') return -1;
      ++index;
      start = i + 1;
    }
  }
}
}  // namespace detail

/// The parameter values of law L, by name. Made by the SDK for the law's constructor; it refers
/// to values that live only during the constructor call (do not keep it). Every read is recorded
/// (td_law::parameter_use).
template <class L>
class Parameters {
 public:
  Parameters(const double* values, std::uint8_t* read) : values_(values), read_(read) {}

  /// REAL parameter `N` (SI units of its schema entry).
  template <Name N>
  [[nodiscard]] double get() const {
    constexpr std::size_t i = index<N>(TD_PARAM_REAL);
    if constexpr (i == count()) {
      return schema_does_not_declare_real_parameter<N>::value;
    } else {
      mark(i);
      return values_[i];
    }
  }
  /// Index of the word of CHOICE parameter `N`.
  template <Name N>
  [[nodiscard]] int choice() const {
    constexpr std::size_t i = index<N>(TD_PARAM_CHOICE);
    if constexpr (i == count()) {
      return schema_does_not_declare_choice_parameter<N>::value;
    } else {
      mark(i);
      return static_cast<int>(values_[i]);
    }
  }
  /// True when CHOICE parameter `N` is `Word`.
  template <Name N, Name Word>
  [[nodiscard]] bool is() const {
    constexpr std::size_t i = index<N>(TD_PARAM_CHOICE);
    if constexpr (i == count()) {
      return schema_does_not_declare_choice_parameter<N>::value;
    } else {
      constexpr int w = detail::word_index(L::schema[i].choices, Word.view());
      if constexpr (w < 0) {
        return choice_parameter_has_no_such_word<N, Word>::value;
      } else {
        mark(i);
        return static_cast<int>(values_[i]) == w;
      }
    }
  }
  /// REAL parameter by a name computed at run time (e.g. "k_" + std::to_string(i)); throws
  /// UndeclaredParameter naming it when the schema lacks it.
  [[nodiscard]] double get(std::string_view name) const { return values_[lookup(name, TD_PARAM_REAL)]; }
  /// CHOICE parameter by a name computed at run time.
  [[nodiscard]] int choice(std::string_view name) const {
    return static_cast<int>(values_[lookup(name, TD_PARAM_CHOICE)]);
  }

 private:
  static constexpr std::size_t count() { return L::schema.size(); }
  template <Name N>
  static consteval std::size_t index(int kind) {
    for (std::size_t i = 0; i < count(); ++i)
      if (detail::same(L::schema[i].name, N.view())) return L::schema[i].kind == kind ? i : count();
    return count();
  }
  std::size_t lookup(std::string_view name, int kind) const {
    for (std::size_t i = 0; i < count(); ++i)
      if (detail::same(L::schema[i].name, name) && L::schema[i].kind == kind) {
        mark(i);
        return i;
      }
    throw UndeclaredParameter(std::string(L::name) + " reads " + (kind == TD_PARAM_REAL ? "real" : "choice") +
                              " parameter '" + std::string(name) + "', which its schema does not declare");
  }
  void mark(std::size_t i) const {
    if (read_ != nullptr) read_[i] = 1;
  }
  const double* values_;
  std::uint8_t* read_;
};

/// One support point during an update. Units: m, m/s, s, N, N/m, N s/m (see abi.h conventions).
struct Point {
  const double* committed;  ///< state at t_n (state_size doubles), read only
  double* trial;            ///< state at t_n+1, to be written
  double u;                 ///< trial deflection, m (positive = compression)
  double v;                 ///< trial velocity, m/s
  double length;            ///< support length, m
  double dt;                ///< time step, s
  double force = 0.0;       ///< out: N
  double dfdu = 0.0;        ///< out: consistent tangent of the discrete update, N/m
  double dfdv = 0.0;        ///< out: N s/m
};

/// Schema helpers (constexpr, so a law's schema is a compile-time table).
constexpr td_param_spec real_param(const char* name, const char* unit, const char* doc, double default_value,
                                   double lower, double upper) {
  return td_param_spec{name, unit, doc, TD_PARAM_REAL, 0, default_value, lower, upper, nullptr};
}
constexpr td_param_spec required_real(const char* name, const char* unit, const char* doc, double lower,
                                      double upper) {
  return td_param_spec{name, unit, doc, TD_PARAM_REAL, 1, 0.0, lower, upper, nullptr};
}
constexpr td_param_spec choice_param(const char* name, const char* doc, const char* choices,
                                     int default_index) {
  return td_param_spec{name, "-", doc,    TD_PARAM_CHOICE, 0, static_cast<double>(default_index),
                       0.0,  0.0, choices};
}
inline constexpr double unbounded = HUGE_VAL;

/// Concatenate schema tables at compile time (e.g. a law's own entries + a shared block).
template <std::size_t A, std::size_t B>
constexpr std::array<td_param_spec, A + B> concat(const std::array<td_param_spec, A>& a,
                                                  const std::array<td_param_spec, B>& b) {
  std::array<td_param_spec, A + B> out{};
  for (std::size_t i = 0; i < A; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < B; ++i) out[A + i] = b[i];
  return out;
}

namespace detail {

inline void write_message(td_message* message, const char* text) {
  if (message == nullptr) return;
  std::snprintf(message->text, TD_MESSAGE_CAPACITY, "%s", text);
}

/// The host's log callback, given once by set_log (abi.h); one per plugin (hidden symbols).
inline std::atomic<td_log_fn> log_function{nullptr};
inline std::atomic<void*> log_context{nullptr};
inline void set_log(td_log_fn fn, void* context) noexcept {
  log_context.store(context, std::memory_order_relaxed);
  log_function.store(fn, std::memory_order_release);
}

/// The status of the exception being handled, its what() written into `message` ("unknown
/// exception in <where>" for one that is not a std::exception). Call inside a catch block.
inline int32_t current_exception_status(td_message* message, const char* where) noexcept {
  try {
    throw;
  } catch (const InvalidParameter& e) {
    write_message(message, e.what());
    return TD_ERROR_INVALID_PARAMETER;
  } catch (const NumericalError& e) {
    write_message(message, e.what());
    return TD_ERROR_NUMERICAL;
  } catch (const NotConverged& e) {
    write_message(message, e.what());
    return TD_ERROR_NOT_CONVERGED;
  } catch (const Unsupported& e) {
    write_message(message, e.what());
    return TD_ERROR_UNSUPPORTED;
  } catch (const std::exception& e) {
    write_message(message, e.what());
    return TD_ERROR_INTERNAL;
  } catch (...) {
    char text[TD_MESSAGE_CAPACITY];
    std::snprintf(text, sizeof text, "unknown exception in %s", where);
    write_message(message, text);
    return TD_ERROR_INTERNAL;
  }
}

}  // namespace detail

/// Report one line through trackdyn's logger (abi.h td_log_fn): level TD_LOG_DEBUG, TD_LOG_INFO,
/// TD_LOG_WARNING or TD_LOG_ERROR, `law` the law's name, printf-style text (at most 511
/// characters). Nothing happens before the host set its callback. Thread safe; not for every step.
#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 3, 4)))
#endif
inline void
log_message(int32_t level, const char* law, const char* format, ...) {
  const td_log_fn fn = detail::log_function.load(std::memory_order_acquire);
  if (fn == nullptr) return;
  char text[TD_MESSAGE_CAPACITY];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  fn(detail::log_context.load(std::memory_order_relaxed), level, law, text);
}

namespace detail {

template <class L>
concept HasComplexStiffness = requires(const L& law) {
  { law.complex_stiffness(1.0, 0.0, 1.0) } -> std::convertible_to<std::complex<double>>;
};

template <class L>
concept HasHarmonicStiffness = requires(const L& law) {
  { law.harmonic_stiffness(1.0, 0.0, 1e-4, 1.0) } -> std::convertible_to<std::complex<double>>;
};

template <class L>
concept HasExtensions = requires {
  { L::extensions.size() } -> std::convertible_to<std::size_t>;
  { L::extensions.data() } -> std::convertible_to<const td_extension*>;
};

template <class L>
concept HasNestings = requires {
  { L::nestings.size() } -> std::convertible_to<std::size_t>;
  { L::nestings.data() } -> std::convertible_to<const td_nesting*>;
};

template <class L>
concept HasRelations = requires {
  { L::relations.size() } -> std::convertible_to<std::size_t>;
  { L::relations.data() } -> std::convertible_to<const td_relation*>;
};

template <class L>
concept HasStateNames = requires {
  { L::state_names.size() } -> std::convertible_to<std::size_t>;
  { L::state_names[0] } -> std::convertible_to<const char*>;
};

template <class L>
concept HasStateName = requires(const L& law) {
  { law.state_name(0) } -> std::convertible_to<const char*>;
};

template <class L>
concept HasFitChoices = requires {
  { L::fit_choices } -> std::convertible_to<const char*>;
};

template <class L>
concept HasFromNested = requires(const double* in, double* out) {
  L::from_nested(0, in, out);
};

/// A law whose constructor takes its parameters by name.
template <class L>
concept ByName = std::is_constructible_v < L,
        const Parameters<L>
& > ;

/// Optional batch hook for speed: `int64_t evaluate_batch(const td_batch&) const` updates every
/// point at once (e.g. with SIMD) and must give bit for bit what evaluate() gives point by point;
/// it returns the first point whose update failed, or -1. The SDK still checks the outputs.
template <class L>
concept HasBatch = requires(const L& law, const td_batch& b) {
  { law.evaluate_batch(b) } -> std::same_as<int64_t>;
};

template <class L>
L* make_law(const double* values, std::uint8_t* read) {
  if constexpr (ByName<L>) {
    return new L(Parameters<L>(values, read));
  } else {
    (void)read;
    return new L(Values(values));
  }
}

template <class L>
struct Adapter {
  static int32_t create(const double* values, void** instance, td_message* message) noexcept {
    try {
      *instance = make_law<L>(values, nullptr);
      return TD_OK;
    } catch (...) {
      return current_exception_status(message, "law constructor");
    }
  }
  static int32_t parameter_use(const double* values, std::uint8_t* read, td_message* message) noexcept {
    for (std::size_t i = 0; i < L::schema.size(); ++i) read[i] = 0;
    L* law = nullptr;
    int32_t status = TD_OK;
    try {
      law = make_law<L>(values, read);
    } catch (...) {
      status = current_exception_status(message, "law constructor");
    }
    destroy(law);
    return status;
  }
  // destroy() has no status to report with: an exception from the law's destructor is dropped
  // here (it must not reach the host, where it would terminate the process).
  static void destroy(void* instance) noexcept {
    try {
      delete static_cast<L*>(instance);
    } catch (...) {
    }
  }
  // A negative size is the failure status of state_size (the host reports it naming the law).
  static int32_t state_size(const void* instance) noexcept {
    try {
      return static_cast<int32_t>(static_cast<const L*>(instance)->state_size());
    } catch (...) {
      return -1;
    }
  }
  static const char* state_name(const void* instance, int32_t index) noexcept {
    try {
      if constexpr (HasStateName<L>) {
        return static_cast<const L*>(instance)->state_name(static_cast<int>(index));
      } else {
        return index >= 0 && static_cast<std::size_t>(index) < L::state_names.size()
                   ? L::state_names[static_cast<std::size_t>(index)]
                   : nullptr;
      }
    } catch (...) {
      return nullptr;
    }
  }
  static int32_t init_state(const void* instance, int64_t count, const double* length, double* state,
                            td_message* message) noexcept {
    try {
      const L& law = *static_cast<const L*>(instance);
      const int64_t s = law.state_size();
      for (int64_t i = 0; i < count; ++i) law.init_state(length[i], state + i * s);
      return TD_OK;
    } catch (...) {
      return current_exception_status(message, "init_state");
    }
  }
  // The failure report of point i: the law's own message (an exception) or the SDK's (false or
  // a non-finite output), with the point.
  static int32_t point_failure(td_batch* batch, int64_t i, const Point& p, int32_t status, const char* reason,
                               td_message* message) noexcept {
    batch->failed_index = i;
    char text[TD_MESSAGE_CAPACITY];
    if (reason != nullptr)
      std::snprintf(text, sizeof text, "%.380s (point %lld: u = %.6g m, v = %.6g m/s, length = %.6g m)",
                    reason, static_cast<long long>(i), p.u, p.v, p.length);
    else
      std::snprintf(text, sizeof text,
                    "%s: update failed at point %lld (u = %.6g m, v = %.6g m/s, length = "
                    "%.6g m): force = %.6g N, dF/du = %.6g N/m",
                    L::name, static_cast<long long>(i), p.u, p.v, p.length, p.force, p.dfdu);
    write_message(message, text);
    return status;
  }
  static int32_t evaluate(const void* instance, td_batch* batch, td_message* message) noexcept {
    // Local copies (of a small law and of the batch header) tell the compiler that the output
    // stores cannot change them, so per-batch constants are hoisted out of the loop.
    using LawCopy =
        std::conditional_t<std::is_trivially_copyable_v<L> && sizeof(L) <= 512, const L, const L&>;
    LawCopy law = *static_cast<const L*>(instance);
    const td_batch bb = *batch;
    const td_batch* b = &bb;
    const int64_t s = b->state_size;
    batch->failed_index = -1;
    try {
      // Hot loop without branches on the outcome: failures and non-finite outputs are
      // accumulated (poison is NaN as soon as one output is NaN or infinite) and located only
      // if something went wrong, by evaluating again (the update is pure). An exception leaves
      // the loop and is located the same way.
      bool all_ok = true;
      double poison = 0.0;
      if constexpr (HasBatch<L>) {
        all_ok = law.evaluate_batch(bb) < 0;
        // Four independent sums: one accumulator would be a serial chain of additions (their
        // latency, not their count, would set the cost of this pass).
        double p4[4] = {0.0, 0.0, 0.0, 0.0};
        int64_t i = 0;
        for (; i + 4 <= b->count; i += 4)
          for (int64_t k = 0; k < 4; ++k) p4[k] += (b->force[i + k] + b->dfdu[i + k] + b->dfdv[i + k]) * 0.0;
        for (; i < b->count; ++i) p4[0] += (b->force[i] + b->dfdu[i] + b->dfdv[i]) * 0.0;
        poison = (p4[0] + p4[1]) + (p4[2] + p4[3]);
      } else {
        for (int64_t i = 0; i < b->count; ++i) {
          Point p{b->committed + i * s, b->trial + i * s, b->u[i], b->v[i], b->length[i], b->dt};
          all_ok &= law.evaluate(p);
          poison += (p.force + p.dfdu + p.dfdv) * 0.0;
          b->force[i] = p.force;
          b->dfdu[i] = p.dfdu;
          b->dfdv[i] = p.dfdv;
        }
      }
      if (all_ok && poison == 0.0) [[likely]]
        return TD_OK;
    } catch (...) {
    }
    // Locate the first failing point, point by point (the update is pure).
    for (int64_t i = 0; i < b->count; ++i) {
      Point p{b->committed + i * s, b->trial + i * s, b->u[i], b->v[i], b->length[i], b->dt};
      bool ok = false;
      try {
        ok = law.evaluate(p);
      } catch (...) {
        td_message reason{};
        const int32_t status = current_exception_status(&reason, "evaluate");
        reason.text[TD_MESSAGE_CAPACITY - 1] = '\0';
        return point_failure(batch, i, p, status, reason.text, message);
      }
      b->force[i] = p.force;
      b->dfdu[i] = p.dfdu;
      b->dfdv[i] = p.dfdv;
      if (ok && std::isfinite(p.force) && std::isfinite(p.dfdu) && std::isfinite(p.dfdv)) continue;
      return point_failure(batch, i, p, TD_ERROR_NUMERICAL, nullptr, message);
    }
    return TD_OK;
  }
  // A complex result of the law's `call` (K* or the harmonic stiffness) through the C ABI, each
  // exception mapped to its own status (Unsupported: no value for these inputs).
  template <class Call>
  static int32_t complex_result(Call call, double* re, double* im, td_message* message,
                                const char* where) noexcept {
    try {
      const std::complex<double> k = call();
      *re = k.real();
      *im = k.imag();
      return TD_OK;
    } catch (...) {
      return current_exception_status(message, where);
    }
  }
  static int32_t complex_stiffness(const void* instance, double omega, double static_force, double length,
                                   double* re, double* im, td_message* message) noexcept {
    const L& law = *static_cast<const L*>(instance);
    return complex_result([&] { return law.complex_stiffness(omega, static_force, length); }, re, im, message,
                          "complex_stiffness");
  }
  static int32_t harmonic_stiffness(const void* instance, double omega, double static_force, double amplitude,
                                    double length, double* re, double* im, td_message* message) noexcept {
    const L& law = *static_cast<const L*>(instance);
    return complex_result([&] { return law.harmonic_stiffness(omega, static_force, amplitude, length); }, re,
                          im, message, "harmonic_stiffness");
  }
  static int32_t from_nested(int32_t nesting, const double* nested_values, double* values,
                             td_message* message) noexcept {
    try {
      L::from_nested(static_cast<int>(nesting), nested_values, values);
      return TD_OK;
    } catch (...) {
      return current_exception_status(message, "from_nested");
    }
  }
};

}  // namespace detail

/// The C descriptor of law class L.
template <class L>
constexpr td_law describe_law() {
  td_law law{};
  law.struct_size = sizeof(td_law);
  law.name = L::name;
  law.summary = L::summary;
  law.equations = L::equations;
  law.param_count = static_cast<int32_t>(L::schema.size());
  law.params = L::schema.data();
  law.create = &detail::Adapter<L>::create;
  law.destroy = &detail::Adapter<L>::destroy;
  law.state_size = &detail::Adapter<L>::state_size;
  law.init_state = &detail::Adapter<L>::init_state;
  law.evaluate = &detail::Adapter<L>::evaluate;
  if constexpr (detail::HasComplexStiffness<L>) {
    law.complex_stiffness = &detail::Adapter<L>::complex_stiffness;
  } else {
    law.complex_stiffness = nullptr;
  }
  if constexpr (detail::HasHarmonicStiffness<L>) {
    law.harmonic_stiffness = &detail::Adapter<L>::harmonic_stiffness;
  } else {
    law.harmonic_stiffness = nullptr;
  }
  if constexpr (detail::HasExtensions<L>) {
    law.extension_count = static_cast<int32_t>(L::extensions.size());
    law.extensions = L::extensions.data();
  }
  if constexpr (detail::HasNestings<L>) {
    law.nesting_count = static_cast<int32_t>(L::nestings.size());
    law.nestings = L::nestings.data();
  }
  if constexpr (detail::HasFromNested<L>) law.from_nested = &detail::Adapter<L>::from_nested;
  if constexpr (detail::HasFitChoices<L>) law.fit_choices = L::fit_choices;
  if constexpr (detail::HasRelations<L>) {
    law.relation_count = static_cast<int32_t>(L::relations.size());
    law.relations = L::relations.data();
  }
  if constexpr (detail::ByName<L>) law.parameter_use = &detail::Adapter<L>::parameter_use;
  if constexpr (detail::HasStateNames<L> || detail::HasStateName<L>)
    law.state_name = &detail::Adapter<L>::state_name;
  law.set_log = &detail::set_log;
  return law;
}

template <class... Laws>
struct LawTable {
  static constexpr std::array<td_law, sizeof...(Laws)> laws{describe_law<Laws>()...};
};

}  // namespace trackdyn::sdk

/// Export a plugin made of one or more law classes:
///   TRACKDYN_PLUGIN("my.lab.my_law", "1.0.0", "What it is", MyLaw)
#define TRACKDYN_PLUGIN(PLUGIN_ID, PLUGIN_VERSION, DESCRIPTION, ...)                                         \
  extern "C" __attribute__((visibility("default"))) const td_plugin* trackdyn_plugin_abi1(void) {            \
    using table = ::trackdyn::sdk::LawTable<__VA_ARGS__>;                                                    \
    static const td_plugin plugin{                                                                           \
        TRACKDYN_ABI_MAJOR, TRACKDYN_ABI_MINOR, sizeof(td_plugin), sizeof(td_law),                           \
        PLUGIN_ID,          PLUGIN_VERSION,     DESCRIPTION,       static_cast<int32_t>(table::laws.size()), \
        table::laws.data()};                                                                                 \
    return &plugin;                                                                                          \
  }
