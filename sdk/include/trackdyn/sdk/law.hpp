// trackdyn C++ SDK: write a foundation law as a small C++ class, get the C ABI for free.
//
// A law class `L` provides (see plugins/kelvin_voigt for a 60-line example):
//
//   static constexpr const char* name;       // scenario name, e.g. "kelvin_voigt"
//   static constexpr const char* summary;    // one line
//   static constexpr const char* equations;  // plain-text equations, units, options
//   static constexpr std::array<td_param_spec, N> schema;  // parameters, SI units, bounds
//   explicit L(const trackdyn::sdk::Values& values);  // may throw trackdyn::sdk::InvalidParameter
//   int state_size() const;                           // doubles of history per point
//   void init_state(double length, double* state) const;   // virgin state of one point
//   bool evaluate(const trackdyn::sdk::Point& p) const;    // the pure per-point update
//   // optional:
//   std::complex<double> complex_stiffness(double omega, double static_force, double length) const;
//   std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
//                                           double length) const;  // amplitude-dependent laws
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
// evaluate() is called from a loop the SDK generates (one C call per batch, no virtual call and
// no allocation per point). It must read only p.committed and write only p.trial and the outputs:
// the host may call it many times from the same committed state (Newton iterations). It returns
// false on a numerical failure; the SDK reports it with the point index. Non-finite outputs are
// turned into a failure by the SDK as well.
//
// Thread safety: a law object is immutable after construction; evaluate() is const and may run
// concurrently on disjoint batches.
#pragma once

#include <trackdyn/abi.h>

#include <array>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace trackdyn::sdk {

/// Thrown by a law constructor when parameters are inconsistent; becomes TD_ERROR_INVALID_PARAMETER.
class InvalidParameter : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parameter values in schema order (CHOICE entries hold their index).
class Values {
 public:
  constexpr explicit Values(const double* values) : values_(values) {}
  [[nodiscard]] constexpr double operator[](std::size_t i) const { return values_[i]; }
  [[nodiscard]] constexpr int choice(std::size_t i) const { return static_cast<int>(values_[i]); }
  [[nodiscard]] constexpr const double* data() const { return values_; }

 private:
  const double* values_;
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
concept HasFitChoices = requires {
  { L::fit_choices } -> std::convertible_to<const char*>;
};

template <class L>
concept HasFromNested = requires(const double* in, double* out) {
  L::from_nested(0, in, out);
};

/// Optional batch hook for speed: `int64_t evaluate_batch(const td_batch&) const` updates every
/// point at once (e.g. with SIMD) and must give bit for bit what evaluate() gives point by point;
/// it returns the first point whose update failed, or -1. The SDK still checks the outputs.
template <class L>
concept HasBatch = requires(const L& law, const td_batch& b) {
  { law.evaluate_batch(b) } -> std::same_as<int64_t>;
};

template <class L>
struct Adapter {
  static int32_t create(const double* values, void** instance, td_message* message) noexcept {
    try {
      *instance = new L(Values(values));
      return TD_OK;
    } catch (const InvalidParameter& e) {
      write_message(message, e.what());
      return TD_ERROR_INVALID_PARAMETER;
    } catch (const std::exception& e) {
      write_message(message, e.what());
      return TD_ERROR_INTERNAL;
    } catch (...) {
      write_message(message, "unknown exception in law constructor");
      return TD_ERROR_INTERNAL;
    }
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
  static int32_t init_state(const void* instance, int64_t count, const double* length, double* state,
                            td_message* message) noexcept {
    try {
      const L& law = *static_cast<const L*>(instance);
      const int64_t s = law.state_size();
      for (int64_t i = 0; i < count; ++i) law.init_state(length[i], state + i * s);
      return TD_OK;
    } catch (const std::exception& e) {
      write_message(message, e.what());
      return TD_ERROR_INTERNAL;
    } catch (...) {
      write_message(message, "unknown exception in init_state");
      return TD_ERROR_INTERNAL;
    }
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
      // if something went wrong, by evaluating again (the update is pure).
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
      for (int64_t i = 0; i < b->count; ++i) {
        Point p{b->committed + i * s, b->trial + i * s, b->u[i], b->v[i], b->length[i], b->dt};
        const bool ok = law.evaluate(p);
        if (ok && std::isfinite(p.force) && std::isfinite(p.dfdu) && std::isfinite(p.dfdv)) continue;
        batch->failed_index = i;
        char text[TD_MESSAGE_CAPACITY];
        std::snprintf(text, sizeof text,
                      "%s: update failed at point %lld (u = %.6g m, v = %.6g m/s, length = "
                      "%.6g m): force = %.6g N, dF/du = %.6g N/m",
                      L::name, static_cast<long long>(i), p.u, p.v, p.length, p.force, p.dfdu);
        write_message(message, text);
        return TD_ERROR_NUMERICAL;
      }
      return TD_OK;
    } catch (const std::exception& e) {
      write_message(message, e.what());
      return TD_ERROR_INTERNAL;
    } catch (...) {
      write_message(message, "unknown exception in evaluate");
      return TD_ERROR_INTERNAL;
    }
  }
  // A complex result of the law's `call` (K* or the harmonic stiffness) through the C ABI:
  // InvalidParameter -> TD_ERROR_UNSUPPORTED (no value for these inputs), anything else INTERNAL.
  template <class Call>
  static int32_t complex_result(Call call, double* re, double* im, td_message* message) noexcept {
    try {
      const std::complex<double> k = call();
      *re = k.real();
      *im = k.imag();
      return TD_OK;
    } catch (const InvalidParameter& e) {
      write_message(message, e.what());
      return TD_ERROR_UNSUPPORTED;
    } catch (const std::exception& e) {
      write_message(message, e.what());
      return TD_ERROR_INTERNAL;
    } catch (...) {
      write_message(message, "unknown exception");
      return TD_ERROR_INTERNAL;
    }
  }
  static int32_t complex_stiffness(const void* instance, double omega, double static_force, double length,
                                   double* re, double* im, td_message* message) noexcept {
    const L& law = *static_cast<const L*>(instance);
    return complex_result([&] { return law.complex_stiffness(omega, static_force, length); }, re, im,
                          message);
  }
  static int32_t harmonic_stiffness(const void* instance, double omega, double static_force, double amplitude,
                                    double length, double* re, double* im, td_message* message) noexcept {
    const L& law = *static_cast<const L*>(instance);
    return complex_result([&] { return law.harmonic_stiffness(omega, static_force, amplitude, length); }, re,
                          im, message);
  }
  static int32_t from_nested(int32_t nesting, const double* nested_values, double* values,
                             td_message* message) noexcept {
    try {
      L::from_nested(static_cast<int>(nesting), nested_values, values);
      return TD_OK;
    } catch (const InvalidParameter& e) {
      write_message(message, e.what());
      return TD_ERROR_INVALID_PARAMETER;
    } catch (const std::exception& e) {
      write_message(message, e.what());
      return TD_ERROR_INTERNAL;
    } catch (...) {
      write_message(message, "unknown exception in from_nested");
      return TD_ERROR_INTERNAL;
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
