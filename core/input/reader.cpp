#include "input/reader.hpp"
#include "io/text.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace trackdyn::input {

std::string where(const toml::node& node, const std::string& fallback_file) {
  const auto& src = node.source();
  const std::string file = src.path ? *src.path : fallback_file;
  return location(file, static_cast<long>(src.begin.line), static_cast<long>(src.begin.column));
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

namespace {
std::string render(const toml::node& n) {
  std::ostringstream s;
  if (auto* str = n.as_string())
    s << '"' << str->get() << '"';
  else if (n.is_table())
    s << "{...}";
  else if (n.is_array())
    s << "[...]";
  else
    n.visit([&](auto&& v) { s << v; });
  return s.str();
}
}  // namespace

Reader::Reader(std::vector<const toml::table*> layers, std::string key_path, std::string file)
    : resolved(nlohmann::json::object()),
      layers_(std::move(layers)),
      key_path_(std::move(key_path)),
      file_(std::move(file)),
      units_(std::make_shared<std::map<std::string, std::string>>()) {}

Reader::Reader(std::vector<const toml::table*> layers, std::string key_path, std::string file,
               const Schema& schema, const Table& decl)
    : Reader(std::move(layers), std::move(key_path), std::move(file)) {
  schema_ = &schema;
  decl_ = &decl;
}

void Reader::undeclared(std::string_view key) const {
  if (decl_ != nullptr)
    throw std::logic_error("trackdyn: key '" + path(key) + "' of the declared table '" + decl_->id +
                           "' is read without its declaration (read it by name only)");
}

const Key& Reader::declared(std::string_view key, KeyType type) const {
  const Key* k = decl_ == nullptr ? nullptr : decl_->find(key, variants_);
  if (k == nullptr)
    throw std::logic_error("trackdyn: key '" + path(key) + "' is read but not declared" +
                           (decl_ == nullptr ? std::string(" (the reader has no declaration)")
                                             : " in table '" + decl_->id + "' of the " + schema_->kind() +
                                                   " keys (for the selected variants)"));
  if (k->type != type)
    throw std::logic_error("trackdyn: key '" + path(key) + "' is read as another type than declared");
  KeyLedger::record(schema_->kind(), decl_->id, k->ledger_id());
  return *k;
}

bool Reader::expected(const std::string& name) const {
  if (decl_ == nullptr) return std::find(expected_.begin(), expected_.end(), name) != expected_.end();
  const auto names = decl_->expect_every_variant ? decl_->all_names() : decl_->names(variants_);
  return std::find(names.begin(), names.end(), name) != names.end();
}

void Reader::select(const std::string& variant) { variants_.insert(variant); }

std::vector<std::string> Reader::keys_of(const std::string& variant) const {
  std::vector<std::string> out;
  if (decl_ == nullptr) return out;
  for (const auto& k : decl_->keys)
    if (std::find(k.when.begin(), k.when.end(), variant) != k.when.end() &&
        std::find(out.begin(), out.end(), k.name) == out.end())
      out.push_back(k.name);
  return out;
}

std::optional<std::pair<std::string, std::string>> Reader::foreign_key(
    const std::vector<std::string>& variants, const std::vector<std::string>& shared) const {
  if (decl_ == nullptr) return std::nullopt;
  for (const auto& v : variants) {
    if (variants_.count(v)) continue;
    for (const auto& name : keys_of(v))
      if (std::find(shared.begin(), shared.end(), name) == shared.end() && has(name) &&
          decl_->find(name, variants_) == nullptr)
        return std::pair(v, name);
  }
  return std::nullopt;
}

namespace {
/// The default of a declared key with the run-time values of `use`.
template <class T>
std::optional<T> fallback_of(const Key& k, const Use& use) {
  if (use.required) return std::nullopt;
  if constexpr (std::is_same_v<T, std::string>) {
    if (use.word) return use.word;
  } else if constexpr (std::is_same_v<T, long long>) {
    if (use.fallback) return static_cast<long long>(*use.fallback);
  } else {
    if (use.fallback) return static_cast<T>(*use.fallback);
  }
  if (const T* v = std::get_if<T>(&k.fallback)) return *v;
  if (!k.computed.empty())
    throw std::logic_error("trackdyn: key '" + k.name + "' has a computed default (" + k.computed +
                           ") that the reader did not give");
  return std::nullopt;
}
std::string doc_of(const Key& k, const Use& use) { return use.doc.empty() ? k.doc : use.doc; }
}  // namespace

double Reader::real_of(const Key& k, const Use& use) {
  return read_real(k.name, k.unit, doc_of(k, use), fallback_of<double>(k, use), use.lower.value_or(k.lower),
                   use.upper.value_or(k.upper));
}

std::string Reader::word_of(const Key& k, const Use& use) {
  return read_word(k.name, doc_of(k, use), k.words, fallback_of<std::string>(k, use));
}

std::string Reader::text_of(const Key& k, const Use& use) {
  return read_text(k.name, doc_of(k, use), fallback_of<std::string>(k, use), k.type == KeyType::identifier);
}

std::optional<Reader> Reader::table_of(const Key& k, const Use& use) {
  auto child = read_table(k.name, k.required() || use.required, doc_of(k, use));
  if (child && decl_ != nullptr && !k.contents.empty()) {
    child->schema_ = schema_;
    child->decl_ = &schema_->table(k.contents);
  }
  return child;
}

double Reader::real(std::string_view key, const Use& use) {
  return real_of(declared(key, KeyType::real), use);
}

std::vector<double> Reader::reals(std::string_view key, const Use& use) {
  const Key& k = declared(key, KeyType::reals);
  return read_reals(key, k.unit, doc_of(k, use), use.lower.value_or(k.lower), use.upper.value_or(k.upper));
}

long long Reader::integer(std::string_view key, const Use& use) {
  const Key& k = declared(key, KeyType::integer);
  return read_integer(key, doc_of(k, use), fallback_of<long long>(k, use),
                      static_cast<long long>(use.lower.value_or(k.lower)),
                      static_cast<long long>(use.upper.value_or(k.upper)));
}

std::string Reader::word(std::string_view key, const Use& use) {
  return word_of(declared(key, KeyType::word), use);
}

std::string Reader::text(std::string_view key, const Use& use) {
  const Key* k = decl_ == nullptr ? nullptr : decl_->find(key, variants_);
  const bool identifier = k != nullptr && k->type == KeyType::identifier;
  return text_of(declared(key, identifier ? KeyType::identifier : KeyType::text), use);
}

bool Reader::flag(std::string_view key, const Use& use) {
  const Key& k = declared(key, KeyType::flag);
  return read_flag(key, doc_of(k, use), std::get<bool>(k.fallback));
}

std::optional<Reader> Reader::table(std::string_view key, const Use& use) {
  return table_of(declared(key, KeyType::table), use);
}

Reader Reader::table_or_empty(std::string_view key) {
  if (auto t = table(key)) return *t;
  static const toml::table empty;
  const Key& k = declared(key, KeyType::table);
  Reader out({&empty}, path(key), file_);
  out.units_ = units_;
  if (!k.contents.empty()) {
    out.schema_ = schema_;
    out.decl_ = &schema_->table(k.contents);
  }
  return out;
}

double Reader::real(const Key& key, const Use& use) {
  return real_of(decl_ != nullptr ? declared(key.name, key.type) : key, use);
}
std::string Reader::word(const Key& key, const Use& use) {
  return word_of(decl_ != nullptr ? declared(key.name, key.type) : key, use);
}
std::string Reader::text(const Key& key, const Use& use) {
  return text_of(decl_ != nullptr ? declared(key.name, key.type) : key, use);
}
std::optional<Reader> Reader::table(const Key& key, const Use& use) {
  return table_of(decl_ != nullptr ? declared(key.name, key.type) : key, use);
}

void Reader::consume(std::string_view key) {
  if (decl_ != nullptr) {
    const Key* k = decl_->find(key, variants_);
    if (k == nullptr) (void)declared(key, KeyType::value);  // throws: not declared
    KeyLedger::record(schema_->kind(), decl_->id, k->ledger_id());
  }
  used_.insert(std::string(key));
}

std::string Reader::path(std::string_view key) const {
  return key_path_.empty() ? std::string(key) : key_path_ + "." + std::string(key);
}

const toml::node* Reader::node(std::string_view key) const {
  for (const auto* t : layers_)
    if (const toml::node* n = t->get(key)) return n;
  return nullptr;
}

bool Reader::has(std::string_view key) const {
  if (decl_ != nullptr && !decl_->declares(key))
    throw std::logic_error("trackdyn: key '" + path(key) + "' is asked for but not declared in table '" +
                           decl_->id + "'");
  return node(key) != nullptr;
}

std::string Reader::where_table() const {
  for (const auto* t : layers_)
    if (t->source().begin.line > 0) return input::where(*t, file_);
  return location(file_, 0, 0);
}

std::string Reader::where(std::string_view key) const {
  if (const toml::node* n = node(key)) return input::where(*n, file_);
  return where_table();
}

void Reader::fail(std::string_view key, const std::string& what) const {
  throw InputError(where(key) + "key '" + path(key) + "': " + what);
}

void Reader::missing(std::string_view key, const std::string& what, const std::string& label,
                     const std::string& suffix) const {
  for (const auto* t : layers_)
    for (const auto& [k, v] : *t) {
      const std::string name(k.str());
      if (used_.count(name) || name == key) continue;
      if (expected(name)) continue;
      if (!closest(name, {std::string(key)}).empty()) {
        const auto& ks = k.source();
        const std::string at = ks.begin.line > 0
                                   ? location(ks.path ? *ks.path : file_, static_cast<long>(ks.begin.line),
                                              static_cast<long>(ks.begin.column))
                                   : input::where(v, file_);
        throw InputError(at + "unknown key '" + path(name) + "' (did you mean '" + std::string(key) +
                         "'?); " + label + " '" + path(key) + "'" + suffix + " is required: " + what);
      }
    }
  throw InputError(where_table() + "missing required " + label + " '" + path(key) + "'" + suffix + " (" +
                   what + ")");
}

double Reader::read_real(std::string_view key, std::string_view unit, std::string_view doc,
                         std::optional<double> fallback, double lower, double upper) {
  used_.insert(std::string(key));
  const toml::node* n = node(key);
  double value;
  const std::string range =
      "[" + io::number_text(lower) + ", " + io::number_text(upper) + "] " + std::string(unit);
  if (n == nullptr) {
    if (!fallback) missing(key, std::string(doc) + ", " + std::string(unit) + ", allowed " + range);
    value = *fallback;
  } else {
    if (!n->is_number())
      fail(key, "expected a number in " + std::string(unit) + " (" + std::string(doc) + "), found " +
                    type_name(*n) + " " + render(*n));
    value = n->value<double>().value_or(0.0);
    if (!std::isfinite(value)) fail(key, "value " + render(*n) + " is not finite; allowed " + range);
    if (value < lower || value > upper)
      fail(key, "value " + io::number_text(value) + " " + std::string(unit) +
                    " is outside the allowed range " + range + " (" + std::string(doc) + ")");
  }
  resolved[std::string(key)] = value;
  (*units_)[path(key)] = std::string(unit);
  return value;
}

std::vector<double> Reader::read_reals(std::string_view key, std::string_view unit, std::string_view doc,
                                       double lower, double upper) {
  used_.insert(std::string(key));
  const toml::node* n = node(key);
  const std::string range =
      "[" + io::number_text(lower) + ", " + io::number_text(upper) + "] " + std::string(unit);
  if (n == nullptr) missing(key, std::string(doc) + ", a list in " + std::string(unit));
  const toml::array* arr = n->as_array();
  if (arr == nullptr && n->is_number()) {
    const double v = n->value<double>().value_or(0.0);
    if (!(v >= lower && v <= upper))
      fail(key, "value " + io::number_text(v) + " is outside the allowed range " + range);
    resolved[std::string(key)] = nlohmann::json::array({v});
    return {v};
  }
  if (arr == nullptr || arr->empty())
    fail(key, "expected a non-empty list of numbers in " + std::string(unit) + " (" + std::string(doc) + ")");
  std::vector<double> out;
  for (const auto& item : *arr) {
    if (!item.is_number())
      throw InputError(input::where(item, file_) + "key '" + path(key) + "': expected a number, found " +
                       type_name(item) + " " + render(item));
    const double v = item.value<double>().value_or(0.0);
    if (!std::isfinite(v) || v < lower || v > upper)
      throw InputError(input::where(item, file_) + "key '" + path(key) + "': value " + io::number_text(v) +
                       " " + std::string(unit) + " is outside the allowed range " + range);
    out.push_back(v);
  }
  resolved[std::string(key)] = out;
  (*units_)[path(key)] = std::string(unit);
  return out;
}

long long Reader::read_integer(std::string_view key, std::string_view doc, std::optional<long long> fallback,
                               long long lower, long long upper) {
  used_.insert(std::string(key));
  const toml::node* n = node(key);
  long long value;
  if (n == nullptr) {
    if (!fallback) missing(key, std::string(doc));
    value = *fallback;
  } else {
    if (!n->is_integer())
      fail(key, "expected an integer (" + std::string(doc) + "), found " + type_name(*n) + " " + render(*n));
    value = n->value<long long>().value_or(0);
    if (value < lower || value > upper)
      fail(key, "value " + std::to_string(value) + " is outside the allowed range [" + std::to_string(lower) +
                    ", " + std::to_string(upper) + "]");
  }
  resolved[std::string(key)] = value;
  return value;
}

std::string Reader::read_word(std::string_view key, std::string_view doc,
                              const std::vector<std::string>& allowed, std::optional<std::string> fallback) {
  used_.insert(std::string(key));
  const toml::node* n = node(key);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  std::string value;
  if (n == nullptr) {
    if (!fallback) missing(key, std::string(doc) + "; one of " + list);
    value = *fallback;
  } else {
    if (!n->is_string())
      fail(key, "expected a string, one of " + list + ", found " + type_name(*n) + " " + render(*n));
    value = n->as_string()->get();
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      const std::string guess = closest(value, allowed);
      fail(key, "\"" + value + "\" is not allowed; use one of " + list +
                    (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)"));
    }
  }
  resolved[std::string(key)] = value;
  return value;
}

std::string Reader::read_text(std::string_view key, std::string_view doc, std::optional<std::string> fallback,
                              bool identifier) {
  used_.insert(std::string(key));
  const toml::node* n = node(key);
  std::string value;
  if (n == nullptr) {
    if (!fallback) missing(key, std::string(doc));
    value = *fallback;
  } else {
    if (!n->is_string()) fail(key, "expected a string (" + std::string(doc) + "), found " + type_name(*n));
    value = n->as_string()->get();
    static const std::regex id("[A-Za-z0-9_.-]+");
    if (identifier && !std::regex_match(value, id))
      fail(key, "\"" + value + "\" is not a valid name: use letters, digits, '_', '-' and '.'");
  }
  resolved[std::string(key)] = value;
  return value;
}

bool Reader::read_flag(std::string_view key, std::string_view doc, bool fallback) {
  used_.insert(std::string(key));
  const toml::node* n = node(key);
  bool value = fallback;
  if (n != nullptr) {
    if (!n->is_boolean())
      fail(key,
           "expected true or false (" + std::string(doc) + "), found " + type_name(*n) + " " + render(*n));
    value = n->as_boolean()->get();
  }
  resolved[std::string(key)] = value;
  return value;
}

std::optional<Reader> Reader::read_table(std::string_view key, bool required, std::string_view doc) {
  used_.insert(std::string(key));
  std::vector<const toml::table*> sub;
  for (const auto* t : layers_) {
    if (const toml::node* n = t->get(key)) {
      if (!n->is_table()) {
        if (sub.empty()) fail(key, "expected a table (" + std::string(doc) + "), found " + type_name(*n));
        break;  // a value in a lower layer is hidden by the table above
      }
      sub.push_back(n->as_table());
    }
  }
  if (sub.empty()) {
    if (required)
      throw InputError(where_table() + "missing required table [" + path(key) + "] (" + std::string(doc) +
                       ")");
    return std::nullopt;
  }
  Reader child(sub, path(key), file_);
  child.units_ = units_;
  return child;
}

double Reader::real(std::string_view key, std::string_view unit, std::string_view doc,
                    std::optional<double> fallback, double lower, double upper) {
  undeclared(key);
  return read_real(key, unit, doc, fallback, lower, upper);
}

std::vector<double> Reader::reals(std::string_view key, std::string_view unit, std::string_view doc,
                                  double lower, double upper) {
  undeclared(key);
  return read_reals(key, unit, doc, lower, upper);
}

long long Reader::integer(std::string_view key, std::string_view doc, std::optional<long long> fallback,
                          long long lower, long long upper) {
  undeclared(key);
  return read_integer(key, doc, fallback, lower, upper);
}

std::string Reader::word(std::string_view key, std::string_view doc, const std::vector<std::string>& allowed,
                         std::optional<std::string> fallback) {
  undeclared(key);
  return read_word(key, doc, allowed, std::move(fallback));
}

std::string Reader::text(std::string_view key, std::string_view doc, std::optional<std::string> fallback,
                         bool identifier) {
  undeclared(key);
  return read_text(key, doc, std::move(fallback), identifier);
}

bool Reader::flag(std::string_view key, std::string_view doc, bool fallback) {
  undeclared(key);
  return read_flag(key, doc, fallback);
}

std::optional<Reader> Reader::table(std::string_view key, bool required, std::string_view doc) {
  undeclared(key);
  return read_table(key, required, doc);
}

std::vector<Reader> Reader::tables(std::string_view key) {
  const Table* contents = nullptr;
  if (decl_ != nullptr) {
    const Key& k = declared(key, KeyType::tables);
    if (!k.contents.empty()) contents = &schema_->table(k.contents);
  }
  used_.insert(std::string(key));
  std::vector<Reader> out;
  const toml::node* n = node(key);
  if (n == nullptr) return out;
  const toml::array* arr = n->as_array();
  if (arr == nullptr) fail(key, "expected an array of tables, found " + type_name(*n));
  std::size_t i = 0;
  for (const auto& item : *arr) {
    if (!item.is_table())
      throw InputError(input::where(item, file_) + "key '" + path(key) + "[" + std::to_string(i) +
                       "]': expected a table, found " + type_name(item));
    out.emplace_back(std::vector<const toml::table*>{item.as_table()},
                     path(key) + "[" + std::to_string(i) + "]", file_);
    out.back().units_ = units_;
    if (contents != nullptr) {
      out.back().schema_ = schema_;
      out.back().decl_ = contents;
    }
    ++i;
  }
  return out;
}

std::vector<std::string> Reader::keys() const {
  std::vector<std::string> out;
  for (const auto* t : layers_)
    for (const auto& [k, v] : *t)
      if (std::find(out.begin(), out.end(), std::string(k.str())) == out.end()) out.emplace_back(k.str());
  return out;
}

void Reader::finish(const std::vector<std::string>& known) {
  if (decl_ != nullptr && !known.empty())
    throw std::logic_error("trackdyn: the declared table '" + decl_->id + "' lists its own keys");
  const std::vector<std::string> candidates = decl_ != nullptr ? decl_->names(variants_)
                                              : known.empty()
                                                  ? std::vector<std::string>(used_.begin(), used_.end())
                                                  : known;
  for (const auto* t : layers_) {
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      if (used_.count(key)) continue;
      const std::string guess = closest(key, candidates);
      std::string allowed;
      for (const auto& c : candidates) allowed += (allowed.empty() ? "" : ", ") + c;
      const auto& ks = k.source();
      const std::string at = ks.begin.line > 0
                                 ? location(ks.path ? *ks.path : file_, static_cast<long>(ks.begin.line),
                                            static_cast<long>(ks.begin.column))
                                 : input::where(v, file_);
      throw InputError(at + "unknown key '" + path(key) + "'" +
                       (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                       "; allowed here: " + allowed);
    }
  }
}

toml::table parse_toml_file(const std::filesystem::path& file, std::string_view what) {
  const std::string f = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(f + ": cannot read " + std::string(what) + ": the file could not be opened (" +
                     (std::filesystem::exists(file, ec) ? "not a regular file" : "no such file") + ")");
  try {
    return toml::parse_file(f);
  } catch (const toml::parse_error& e) {
    throw InputError(
        location(f, static_cast<long>(e.source().begin.line), static_cast<long>(e.source().begin.column)) +
        "TOML syntax error: " + std::string(e.description()));
  } catch (const std::exception& e) {
    throw InputError(f + ": cannot read " + std::string(what) + ": " + e.what());
  }
}

}  // namespace trackdyn::input
