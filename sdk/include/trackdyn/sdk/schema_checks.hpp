// trackdyn SDK: checks of a law's declarations that both trackdyn (when it loads a plugin) and the
// contract suite (trackdyn/sdk/contract.hpp) run — written once, here. Header-only; depends only on
// trackdyn/abi.h and the C++ standard library.
//
// 1. Relations between parameters (abi.h td_relation): a linear inequality between REAL
//    parameters,
//        SUM OP SUM,   OP one of <=, <, >=, >,   SUM = [+|-] TERM {(+|-) TERM},
//        TERM = NUMBER | NAME | NUMBER * NAME,
//    e.g. "gamma <= beta", "-gamma <= beta", "k_series > k", "k1 + k2 <= 2.5e8". Parsed into
//    sum_i a_i v_i + b <= 0 (strict: < 0); a value that violates one is refused with the
//    relation's text and the values involved.
// 2. Parameter use (abi.h td_law::parameter_use): the law is made from the given values for every
//    combination of its CHOICE parameters (all combinations up to 64, else each CHOICE's words
//    one at a time with the others as given); a parameter no combination reads is reported by
//    name. A combination the law refuses gives no evidence (it is counted, not reported).
#pragma once

#include <trackdyn/abi.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace trackdyn::sdk {

/// True when a td_law of the plugin's struct_size has the member at `offset` of `size` bytes.
inline bool has_member(const td_law& law, std::size_t offset, std::size_t size) {
  return law.struct_size >= offset + size;
}

/// A parsed relation: sum_i coefficients[i] v_i + constant <= 0 (< 0 when strict).
struct Relation {
  std::string expression;  ///< as the law wrote it
  std::string doc;
  std::vector<double> coefficients;  ///< one per schema entry (0 for the parameters not involved)
  double constant = 0.0;
  bool strict = false;

  /// sum_i a_i v_i + b: <= 0 (< 0 strict) when the relation holds.
  [[nodiscard]] double value(std::span<const double> values) const {
    double s = constant;
    for (std::size_t i = 0; i < coefficients.size() && i < values.size(); ++i)
      if (coefficients[i] != 0.0) s += coefficients[i] * values[i];
    return s;
  }
  [[nodiscard]] bool holds(std::span<const double> values) const {
    const double s = value(values);
    return strict ? s < 0.0 : s <= 0.0;
  }
  /// "relation 'gamma <= beta' does not hold: gamma = 300, beta = 200 (why)".
  [[nodiscard]] std::string violation(std::span<const td_param_spec> schema,
                                      std::span<const double> values) const {
    std::string text = "relation '" + expression + "' does not hold:";
    const char* sep = " ";
    for (std::size_t i = 0; i < coefficients.size() && i < values.size(); ++i) {
      if (coefficients[i] == 0.0) continue;
      char number[64];
      std::snprintf(number, sizeof number, "%.9g", values[i]);
      text += sep + std::string(schema[i].name) + " = " + number;
      if (schema[i].unit != nullptr && std::strcmp(schema[i].unit, "-") != 0)
        text += std::string(" ") + schema[i].unit;
      sep = ", ";
    }
    if (!doc.empty()) text += " (" + doc + ")";
    return text;
  }
};

namespace schema_detail {

/// One side of a relation: coefficients per schema entry and a constant.
struct Side {
  std::vector<double> a;
  double b = 0.0;
};

class RelationParser {
 public:
  RelationParser(std::span<const td_param_spec> schema, const char* text) : schema_(schema), s_(text) {}

  std::optional<Relation> parse(std::string& error) {
    Relation r;
    r.expression = s_;
    Side left, right;
    if (!sum(left, error)) return std::nullopt;
    skip();
    int op = 0;  // 1 <=, 2 <, 3 >=, 4 >
    if (match("<=")) {
      op = 1;
    } else if (match(">=")) {
      op = 3;
    } else if (match("<")) {
      op = 2;
    } else if (match(">")) {
      op = 4;
    } else {
      return fail(error, "expected <=, <, >= or >");
    }
    if (!sum(right, error)) return std::nullopt;
    skip();
    if (pos_ != s_.size()) return fail(error, "unexpected text");
    // left OP right  ->  (left - right) <= 0 for <=, <; (right - left) <= 0 for >=, >.
    const double sign = op <= 2 ? 1.0 : -1.0;
    r.coefficients.assign(schema_.size(), 0.0);
    for (std::size_t i = 0; i < schema_.size(); ++i) r.coefficients[i] = sign * (left.a[i] - right.a[i]);
    r.constant = sign * (left.b - right.b);
    r.strict = op == 2 || op == 4;
    bool any = false;
    for (double c : r.coefficients) any = any || c != 0.0;
    if (!any) return fail(error, "names no parameter (or its terms cancel)");
    return r;
  }

 private:
  std::optional<Relation> fail(std::string& error, const std::string& what) {
    error = "relation '" + s_ + "': " + what + " at column " + std::to_string(pos_ + 1);
    return std::nullopt;
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool match(const char* token) {
    skip();
    const std::size_t n = std::strlen(token);
    if (s_.compare(pos_, n, token) != 0) return false;
    pos_ += n;
    return true;
  }
  bool number(double& out) {
    skip();
    if (pos_ >= s_.size() || !(std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.'))
      return false;
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    out = std::strtod(begin, &end);
    if (end == begin) return false;
    pos_ += static_cast<std::size_t>(end - begin);
    return true;
  }
  bool name(std::string& out) {
    skip();
    if (pos_ >= s_.size() || !(std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
      return false;
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
      ++pos_;
    out = s_.substr(start, pos_ - start);
    return true;
  }
  bool term(Side& side, double sign, std::string& error) {
    double c = 1.0;
    const bool has_number = number(c);
    if (has_number && !match("*")) {
      side.b += sign * c;
      return true;
    }
    std::string n;
    if (!name(n)) {
      fail(error,
           has_number ? "expected a parameter name after '*'" : "expected a number or a parameter name");
      return false;
    }
    for (std::size_t i = 0; i < schema_.size(); ++i) {
      if (schema_[i].name == nullptr || n != schema_[i].name) continue;
      if (schema_[i].kind != TD_PARAM_REAL) {
        fail(error, "parameter '" + n + "' is a choice (a relation holds between real parameters)");
        return false;
      }
      side.a[i] += sign * c;
      return true;
    }
    fail(error, "parameter '" + n + "' is not in the schema");
    return false;
  }
  bool sum(Side& side, std::string& error) {
    side.a.assign(schema_.size(), 0.0);
    double sign = 1.0;
    if (match("-")) {
      sign = -1.0;
    } else {
      (void)match("+");
    }
    if (!term(side, sign, error)) return false;
    while (true) {
      if (match("+")) {
        sign = 1.0;
      } else if (match("-")) {
        sign = -1.0;
      } else {
        return true;
      }
      if (!term(side, sign, error)) return false;
    }
  }

  std::span<const td_param_spec> schema_;
  std::string s_;
  std::size_t pos_ = 0;
};

}  // namespace schema_detail

/// Parse one relation against a schema; nullopt with `error` set (naming the relation, the
/// parameter and the column) when it is not a valid linear inequality of the schema's REAL
/// parameters.
inline std::optional<Relation> parse_relation(std::span<const td_param_spec> schema,
                                              const td_relation& relation, std::string& error) {
  if (relation.expression == nullptr || relation.doc == nullptr) {
    error = "a relation has a NULL expression or doc";
    return std::nullopt;
  }
  auto r = schema_detail::RelationParser(schema, relation.expression).parse(error);
  if (r) r->doc = relation.doc;
  return r;
}

/// Every relation a law declares (none for a plugin older than ABI 1.2); nullopt and `error` for
/// the first one that does not parse.
inline std::optional<std::vector<Relation>> law_relations(const td_law& law, std::string& error) {
  std::vector<Relation> out;
  if (!has_member(law, offsetof(td_law, relations), sizeof(void*)) || law.relation_count == 0) return out;
  if (law.relation_count < 0 || law.relations == nullptr) {
    error = "relation_count " + std::to_string(law.relation_count) + " with no table";
    return std::nullopt;
  }
  const std::span<const td_param_spec> schema(law.params, static_cast<std::size_t>(law.param_count));
  for (int32_t i = 0; i < law.relation_count; ++i) {
    auto r = parse_relation(schema, law.relations[i], error);
    if (!r) return std::nullopt;
    out.push_back(std::move(*r));
  }
  return out;
}

/// Words of a CHOICE entry.
inline std::size_t choice_count(const td_param_spec& p) {
  if (p.choices == nullptr || p.choices[0] == '\0') return 0;
  std::size_t n = 1;
  for (const char* c = p.choices; *c != '\0'; ++c) n += *c == '|';
  return n;
}

/// Values to make a law from when only its schema is known: the defaults, and for a required REAL
/// parameter 1 clamped into its bounds (then moved up to the lower bound when 1 is below it).
inline std::vector<double> placeholder_values(std::span<const td_param_spec> schema) {
  std::vector<double> v;
  for (const td_param_spec& p : schema) {
    if (p.kind != TD_PARAM_REAL || !p.required) {
      v.push_back(p.default_value);
      continue;
    }
    double x = 1.0;
    if (x < p.lower) x = std::isfinite(p.lower) ? p.lower : x;
    if (x > p.upper) x = std::isfinite(p.upper) ? p.upper : x;
    v.push_back(x);
  }
  return v;
}

/// What parameter_use found.
struct ParameterUse {
  bool available = false;               ///< the law has parameter_use (ABI 1.2, a by-name law)
  std::size_t combinations = 0;         ///< CHOICE combinations tried
  std::size_t made = 0;                 ///< of which the law accepted
  std::vector<std::size_t> never_read;  ///< schema entries no accepted combination read
  std::string refusal;                  ///< the law's message for the last refused combination

  /// Evidence that every declared parameter is read: some combination was made.
  [[nodiscard]] bool decided() const { return available && made > 0; }
  /// "declares parameter 'c' but never reads it (for any value of form, preload_measure)".
  [[nodiscard]] std::string message(const td_law& law) const {
    std::string names, choices;
    for (std::size_t i : never_read)
      names += (names.empty() ? "'" : ", '") + std::string(law.params[i].name) + "'";
    for (int32_t i = 0; i < law.param_count; ++i)
      if (law.params[i].kind == TD_PARAM_CHOICE)
        choices += (choices.empty() ? "" : ", ") + std::string(law.params[i].name);
    return std::string("law '") + law.name + "' declares parameter" + (never_read.size() > 1 ? "s " : " ") +
           names + " but never reads " + (never_read.size() > 1 ? "them" : "it") +
           (choices.empty() ? std::string() : " (for any value of " + choices + ")") +
           ": remove it from the schema or read it in the constructor";
  }
};

/// Make the law from `values` for its CHOICE combinations (see the header) and collect which
/// parameters it reads.
inline ParameterUse parameter_use(const td_law& law, std::span<const double> values) {
  ParameterUse out;
  if (!has_member(law, offsetof(td_law, parameter_use), sizeof(void*)) || law.parameter_use == nullptr ||
      law.param_count <= 0 || values.size() != static_cast<std::size_t>(law.param_count))
    return out;
  out.available = true;
  const std::size_t n = values.size();
  std::vector<std::size_t> choices;
  std::size_t product = 1;
  for (std::size_t i = 0; i < n; ++i)
    if (law.params[i].kind == TD_PARAM_CHOICE) {
      choices.push_back(i);
      product *= std::max<std::size_t>(choice_count(law.params[i]), 1);
      if (product > 64) product = 65;
    }
  std::vector<std::vector<double>> combos;
  if (product <= 64) {
    std::vector<double> v(values.begin(), values.end());
    for (std::size_t c = 0; c < product; ++c) {
      std::size_t rest = c;
      for (std::size_t i : choices) {
        const std::size_t words = std::max<std::size_t>(choice_count(law.params[i]), 1);
        v[i] = static_cast<double>(rest % words);
        rest /= words;
      }
      combos.push_back(v);
    }
  } else {
    for (std::size_t i : choices)
      for (std::size_t w = 0; w < choice_count(law.params[i]); ++w) {
        std::vector<double> v(values.begin(), values.end());
        v[i] = static_cast<double>(w);
        combos.push_back(v);
      }
  }
  std::vector<std::uint8_t> any(n, 0), read(n, 0);
  for (const auto& v : combos) {
    ++out.combinations;
    td_message m{};
    const int32_t status = law.parameter_use(v.data(), read.data(), &m);
    m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
    if (status != TD_OK) {
      out.refusal = m.text;
      continue;
    }
    ++out.made;
    for (std::size_t i = 0; i < n; ++i) any[i] = any[i] | read[i];
  }
  if (out.made > 0)
    for (std::size_t i = 0; i < n; ++i)
      if (!any[i]) out.never_read.push_back(i);
  return out;
}

}  // namespace trackdyn::sdk
