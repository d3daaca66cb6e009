#include "input/keys.hpp"

#include "io/text.hpp"

#include <algorithm>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace trackdyn::input {

namespace {

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : separator) + i;
  return out;
}

std::string quoted_words(const std::vector<std::string>& words) {
  std::vector<std::string> q;
  for (const auto& w : words) q.push_back("\"" + w + "\"");
  return joined(q, " | ");
}

std::string bound_text(double x, const std::string& text) {
  if (!text.empty()) return text;
  if (x == std::numeric_limits<double>::infinity()) return "inf";
  if (x == -std::numeric_limits<double>::infinity()) return "-inf";
  return io::number_text(x);
}

std::string type_text(const Key& k) {
  switch (k.type) {
    case KeyType::real:
      return "number";
    case KeyType::reals:
      return "list of numbers";
    case KeyType::integer:
      return "integer";
    case KeyType::word:
      return "word";
    case KeyType::text:
      return "string";
    case KeyType::identifier:
      return "name";
    case KeyType::flag:
      return "true | false";
    case KeyType::table:
      return "table";
    case KeyType::tables:
      return "array of tables";
    case KeyType::value:
      return "value";
  }
  return "";
}

/// The allowed values in words: a range, the words, or nothing.
std::string range_text(const Key& k) {
  switch (k.type) {
    case KeyType::real:
    case KeyType::reals:
    case KeyType::integer:
      return "[" + bound_text(k.lower, k.lower_text) + ", " + bound_text(k.upper, k.upper_text) + "]";
    case KeyType::word:
      return quoted_words(k.words);
    case KeyType::identifier:
      return "[A-Za-z0-9_.-]+";
    default:
      return "";
  }
}

/// Markdown table cells may not hold '|'.
std::string cell(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

bool Key::applies(const std::set<std::string>& variants) const {
  if (when.empty()) return true;
  return std::any_of(when.begin(), when.end(), [&](const std::string& w) { return variants.count(w) > 0; });
}

std::string Key::ledger_id() const { return name + "[" + joined(when, ",") + "]"; }

std::string Key::default_text() const {
  if (!computed.empty()) return computed;
  if (const auto* d = std::get_if<double>(&fallback)) return io::number_text(*d);
  if (const auto* i = std::get_if<long long>(&fallback)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&fallback))
    return type == KeyType::word ? "\"" + *s + "\"" : (s->empty() ? "\"\"" : "\"" + *s + "\"");
  if (const auto* b = std::get_if<bool>(&fallback)) return *b ? "true" : "false";
  return optional ? "optional" : "required";
}

const Key* Table::find(std::string_view name, const std::set<std::string>& variants) const {
  for (const auto& k : keys)
    if (k.name == name && k.applies(variants)) return &k;
  return nullptr;
}

bool Table::declares(std::string_view name) const {
  return std::any_of(keys.begin(), keys.end(), [&](const Key& k) { return k.name == name; });
}

const Key& Table::key(std::string_view name) const {
  for (const auto& k : keys)
    if (k.name == name) return k;
  throw std::logic_error("trackdyn: table '" + id + "' declares no key '" + std::string(name) + "'");
}

std::vector<std::string> Table::names(const std::set<std::string>& variants) const {
  std::vector<std::string> out;
  for (const auto& k : keys)
    if (k.applies(variants) && std::find(out.begin(), out.end(), k.name) == out.end()) out.push_back(k.name);
  return out;
}

std::vector<std::string> Table::all_names() const {
  std::vector<std::string> out;
  for (const auto& k : keys)
    if (std::find(out.begin(), out.end(), k.name) == out.end()) out.push_back(k.name);
  return out;
}

std::string Table::variant_of(std::string_view name) const {
  for (const auto& k : keys)
    if (k.name == name) return k.when.empty() ? "" : k.when.front();
  return "";
}

Schema::Schema(std::string kind, std::string title, std::vector<Table> tables)
    : kind_(std::move(kind)), title_(std::move(title)), tables_(std::move(tables)) {
  for (const auto& t : tables_)
    for (const auto& k : t.keys)
      if ((k.type == KeyType::table || k.type == KeyType::tables) && !k.contents.empty())
        (void)table(k.contents);  // every named table is declared
}

const Table& Schema::table(std::string_view id) const {
  for (const auto& t : tables_)
    if (t.id == id) return t;
  throw std::logic_error("trackdyn: the " + kind_ + " keys name table '" + std::string(id) +
                         "', which is not declared");
}

const Key* Schema::find_path(std::string_view path) const {
  const Table* t = &root();
  const Key* k = nullptr;
  for (const auto& part : io::split(std::string(path), '.')) {
    if (t == nullptr) return nullptr;
    k = nullptr;
    for (const auto& c : t->keys)
      if (c.name == part) {
        k = &c;
        break;
      }
    if (k == nullptr) return nullptr;
    t = (k->type == KeyType::table || k->type == KeyType::tables) && !k->contents.empty()
            ? &table(k->contents)
            : nullptr;
  }
  return k;
}

namespace declare {
namespace {
Key make(std::string name, KeyType type, std::string unit, std::string doc) {
  Key k;
  k.name = std::move(name);
  k.type = type;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  return k;
}
Key ranged(Key k, double lower, double upper) {
  k.lower = lower;
  k.upper = upper;
  return k;
}
}  // namespace

Key real(std::string name, std::string unit, std::string doc, double fallback, double lower, double upper) {
  Key k = ranged(make(std::move(name), KeyType::real, std::move(unit), std::move(doc)), lower, upper);
  k.fallback = fallback;
  return k;
}
Key real(std::string name, std::string unit, std::string doc, Required, double lower, double upper) {
  return ranged(make(std::move(name), KeyType::real, std::move(unit), std::move(doc)), lower, upper);
}
Key real(std::string name, std::string unit, std::string doc, Computed c, double lower, double upper) {
  Key k = ranged(make(std::move(name), KeyType::real, std::move(unit), std::move(doc)), lower, upper);
  k.computed = std::move(c.text);
  return k;
}
Key real(std::string name, std::string unit, std::string doc, Optional, double lower, double upper) {
  Key k = ranged(make(std::move(name), KeyType::real, std::move(unit), std::move(doc)), lower, upper);
  k.optional = true;
  return k;
}
Key reals(std::string name, std::string unit, std::string doc, double lower, double upper) {
  return ranged(make(std::move(name), KeyType::reals, std::move(unit), std::move(doc)), lower, upper);
}
Key integer(std::string name, std::string doc, long long fallback, long long lower, long long upper) {
  Key k = ranged(make(std::move(name), KeyType::integer, "", std::move(doc)), static_cast<double>(lower),
                 static_cast<double>(upper));
  k.fallback = fallback;
  return k;
}
Key integer(std::string name, std::string doc, Required, long long lower, long long upper) {
  return ranged(make(std::move(name), KeyType::integer, "", std::move(doc)), static_cast<double>(lower),
                static_cast<double>(upper));
}
Key word(std::string name, std::string doc, std::vector<std::string> words, std::string fallback) {
  Key k = make(std::move(name), KeyType::word, "", std::move(doc));
  k.words = std::move(words);
  k.fallback = std::move(fallback);
  return k;
}
Key word(std::string name, std::string doc, std::vector<std::string> words, Required) {
  Key k = make(std::move(name), KeyType::word, "", std::move(doc));
  k.words = std::move(words);
  return k;
}
Key word(std::string name, std::string doc, std::vector<std::string> words, Computed c) {
  Key k = make(std::move(name), KeyType::word, "", std::move(doc));
  k.words = std::move(words);
  k.computed = std::move(c.text);
  return k;
}
Key text(std::string name, std::string doc, std::string fallback) {
  Key k = make(std::move(name), KeyType::text, "", std::move(doc));
  k.fallback = std::move(fallback);
  return k;
}
Key text(std::string name, std::string doc, Required) {
  return make(std::move(name), KeyType::text, "", std::move(doc));
}
Key text(std::string name, std::string doc, Computed c) {
  Key k = make(std::move(name), KeyType::text, "", std::move(doc));
  k.computed = std::move(c.text);
  return k;
}
Key identifier(std::string name, std::string doc, Required) {
  return make(std::move(name), KeyType::identifier, "", std::move(doc));
}
Key identifier(std::string name, std::string doc, Computed c) {
  Key k = make(std::move(name), KeyType::identifier, "", std::move(doc));
  k.computed = std::move(c.text);
  return k;
}
Key flag(std::string name, std::string doc, bool fallback) {
  Key k = make(std::move(name), KeyType::flag, "", std::move(doc));
  k.fallback = fallback;
  return k;
}
Key table(std::string name, std::string doc, std::string contents, Required) {
  Key k = make(std::move(name), KeyType::table, "", std::move(doc));
  k.contents = std::move(contents);
  return k;
}
Key table(std::string name, std::string doc, std::string contents, Optional) {
  Key k = make(std::move(name), KeyType::table, "", std::move(doc));
  k.contents = std::move(contents);
  k.optional = true;
  return k;
}
Key tables(std::string name, std::string doc, std::string contents) {
  Key k = make(std::move(name), KeyType::tables, "", std::move(doc));
  k.contents = std::move(contents);
  k.optional = true;
  return k;
}
Key value(std::string name, std::string doc, Optional) {
  Key k = make(std::move(name), KeyType::value, "", std::move(doc));
  k.optional = true;
  return k;
}
}  // namespace declare

namespace {
std::mutex ledger_mutex;
std::set<std::string>& ledger() {
  static std::set<std::string> consumed;
  return consumed;
}
}  // namespace

void KeyLedger::record(const std::string& kind, const std::string& table, const std::string& key) {
  const std::lock_guard<std::mutex> lock(ledger_mutex);
  ledger().insert(kind + ":" + table + ":" + key);
}

std::set<std::string> KeyLedger::consumed() {
  const std::lock_guard<std::mutex> lock(ledger_mutex);
  return ledger();
}

std::string keys_markdown(const Schema& schema) {
  std::ostringstream o;
  o << "## " << schema.title() << "\n";
  for (const auto& t : schema.tables()) {
    o << "\n### " << t.title << "\n\n" << t.doc << "\n\n";
    o << "| key | type | unit | default | allowed | only for | meaning |\n";
    o << "|---|---|---|---|---|---|---|\n";
    for (const auto& k : t.keys) {
      std::string doc = k.doc;
      if (!k.contents.empty()) doc += " (keys: " + schema.table(k.contents).title + ")";
      o << "| `" << k.name << "` | " << type_text(k) << " | " << cell(k.unit.empty() ? "" : k.unit) << " | "
        << cell(k.default_text()) << " | " << cell(range_text(k)) << " | " << cell(joined(k.when, ", "))
        << " | " << cell(doc) << " |\n";
    }
  }
  return o.str();
}

std::string keys_text(const Schema& schema) {
  std::ostringstream o;
  o << schema.title() << " (SI units; a key without a default is required)\n";
  for (const auto& t : schema.tables()) {
    o << "\n" << t.title << "  " << t.doc << "\n";
    for (const auto& k : t.keys) {
      o << "  " << k.name;
      if (!k.when.empty()) o << " [" << joined(k.when, ", ") << "]";
      o << " (" << type_text(k);
      if (!k.unit.empty()) o << ", " << k.unit;
      o << ", " << k.default_text();
      const std::string range = range_text(k);
      if (!range.empty()) o << ", " << range;
      o << "): " << k.doc;
      if (!k.contents.empty()) o << " (keys: " << schema.table(k.contents).title << ")";
      o << "\n";
    }
  }
  return o.str();
}

}  // namespace trackdyn::input
