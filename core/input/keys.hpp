// Input keys declared once: every key of an input file (scenario, lab protocol, ...) is one
// declaration, its name, type, SI unit, default, allowed range or words and a one-line doc. The
// declarations drive the Reader (input/reader.hpp: what it reads, the defaults, the range checks,
// the "allowed here" list of an unknown key), `trackdyn scenario-keys` and docs/keys.md.
//
// A table of a file is a Table: its keys in the order they are listed. A key may belong to some
// variants of its table only (`when`: the words of a discriminating key, e.g. the foundation's
// type "discrete"); the same name may be declared again for other variants with another doc,
// default or range. A Schema holds the Tables of one input kind, found by id; a key of type table
// or tables names the id of the Table of its contents.
//
// Defaults and bounds that depend on other values (the rail length, the sleeper spacing) are
// declared as text (`computed`, `lower_text`, `upper_text`) and given by the reader at run time
// (Reader::Use).
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace trackdyn::input {

enum class KeyType {
  real,        ///< a number in SI units
  reals,       ///< a non-empty list of numbers (a single number is taken as a list of one)
  integer,     ///< an integer
  word,        ///< one of `words`
  text,        ///< a free string (a file name, a description)
  identifier,  ///< a name of [A-Za-z0-9_.-]+
  flag,        ///< true or false
  table,       ///< a sub-table, its keys in the Table `contents`
  tables,      ///< an array of tables, each with the keys of the Table `contents`
  value,       ///< any value (a sweep's listed values, lists read by their own code)
};

/// The default of a key: none (required), a value, or a value the reader computes (`computed`
/// describes it for the documentation).
using KeyDefault = std::variant<std::monostate, double, long long, std::string, bool>;

struct Key {
  std::string name;
  KeyType type = KeyType::real;
  std::string unit;  ///< SI unit of a real/reals ("-": dimensionless); "" otherwise
  std::string doc;
  KeyDefault fallback;    ///< monostate: required, unless `computed` is set
  std::string computed;   ///< the default, in words, when the reader computes it ("spacing / 2")
  bool optional = false;  ///< no default and not required (read only when given; tables)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::string lower_text, upper_text;  ///< bounds the reader gives at run time ("from", "length")
  std::vector<std::string> words;      ///< allowed words of a word key
  std::string contents;                ///< Table id of a table/tables key ("" : declared elsewhere)
  std::vector<std::string> when;       ///< the variants the key belongs to (empty: every variant)

  // Builder modifiers (a declaration reads as one expression).
  Key&& only(std::vector<std::string> variants) && {
    when = std::move(variants);
    return std::move(*this);
  }
  Key&& bounds_text(std::string low, std::string high) && {
    lower_text = std::move(low);
    upper_text = std::move(high);
    return std::move(*this);
  }
  [[nodiscard]] bool required() const {
    return std::holds_alternative<std::monostate>(fallback) && computed.empty() && !optional;
  }
  [[nodiscard]] bool applies(const std::set<std::string>& variants) const;
  /// "name[variant,...]": the declaration's name in the KeyLedger.
  [[nodiscard]] std::string ledger_id() const;
  /// The default in words ("0.1", "\"pinned\"", "required", the computed text).
  [[nodiscard]] std::string default_text() const;
};

struct Table {
  std::string id;     ///< how keys name it ("track", "support_layer")
  std::string title;  ///< where it appears in a file ("[track]", "[foundation.pad], [foundation.ballast]")
  std::string doc;
  std::vector<Key> keys;
  /// A missing required key is matched ("did you mean") only against keys that are no valid
  /// name of any variant (true) or of the selected variants (false).
  bool expect_every_variant = false;

  /// Declarations of `name` (several for different variants).
  [[nodiscard]] const Key* find(std::string_view name, const std::set<std::string>& variants) const;
  [[nodiscard]] bool declares(std::string_view name) const;
  /// The first declaration of `name` (throws std::logic_error if there is none).
  [[nodiscard]] const Key& key(std::string_view name) const;
  /// The names that apply to `variants`, in declaration order, once each.
  [[nodiscard]] std::vector<std::string> names(const std::set<std::string>& variants) const;
  /// Every declared name, once each.
  [[nodiscard]] std::vector<std::string> all_names() const;
  /// The first variant (in declaration order of the keys) `name` belongs to, "" if it applies to all.
  [[nodiscard]] std::string variant_of(std::string_view name) const;
};

class Schema {
 public:
  Schema(std::string kind, std::string title, std::vector<Table> tables);
  [[nodiscard]] const std::string& kind() const { return kind_; }
  [[nodiscard]] const std::string& title() const { return title_; }
  [[nodiscard]] const Table& root() const { return tables_.front(); }
  /// The Table `id` (throws std::logic_error: a declaration names a table that is not declared).
  [[nodiscard]] const Table& table(std::string_view id) const;
  [[nodiscard]] const std::vector<Table>& tables() const { return tables_; }
  /// The declaration of a key path ("vehicle.speed", "foundation.zones.from"), if any (the first
  /// declaration of each part, whatever its variant); law parameters are not declared here.
  [[nodiscard]] const Key* find_path(std::string_view path) const;

 private:
  std::string kind_, title_;
  std::vector<Table> tables_;
};

namespace declare {
inline constexpr double inf = std::numeric_limits<double>::infinity();
/// A required key or a key read only when it is given.
struct Required {};
inline constexpr Required required{};
struct Optional {};
inline constexpr Optional optional{};
/// A default the reader computes, in words.
struct Computed {
  std::string text;
};
inline Computed computed(std::string text) { return {std::move(text)}; }

Key real(std::string name, std::string unit, std::string doc, double fallback, double lower, double upper);
Key real(std::string name, std::string unit, std::string doc, Required, double lower, double upper);
Key real(std::string name, std::string unit, std::string doc, Computed, double lower, double upper);
Key real(std::string name, std::string unit, std::string doc, Optional, double lower, double upper);
Key reals(std::string name, std::string unit, std::string doc, double lower, double upper);
Key integer(std::string name, std::string doc, long long fallback, long long lower, long long upper);
Key integer(std::string name, std::string doc, Required, long long lower, long long upper);
Key word(std::string name, std::string doc, std::vector<std::string> words, std::string fallback);
Key word(std::string name, std::string doc, std::vector<std::string> words, Required);
Key word(std::string name, std::string doc, std::vector<std::string> words, Computed);
Key text(std::string name, std::string doc, std::string fallback);
Key text(std::string name, std::string doc, Required);
Key text(std::string name, std::string doc, Computed);
Key identifier(std::string name, std::string doc, Required);
Key identifier(std::string name, std::string doc, Computed);
Key flag(std::string name, std::string doc, bool fallback);
Key table(std::string name, std::string doc, std::string contents, Required);
Key table(std::string name, std::string doc, std::string contents, Optional);
Key tables(std::string name, std::string doc, std::string contents);
Key value(std::string name, std::string doc, Optional);
}  // namespace declare

/// Which declared keys were read (consumed) in this process, by "kind:table:key": the test that
/// every declared key is read somewhere reads the example inputs and compares.
class KeyLedger {
 public:
  static void record(const std::string& kind, const std::string& table, const std::string& key);
  [[nodiscard]] static std::set<std::string> consumed();
};

/// The keys of `schema` as markdown (one section per table: key, type, unit, default, range, doc).
[[nodiscard]] std::string keys_markdown(const Schema& schema);
/// The keys of `schema` as plain text for a terminal.
[[nodiscard]] std::string keys_text(const Schema& schema);

}  // namespace trackdyn::input
