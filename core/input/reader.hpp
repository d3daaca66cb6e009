// Validated reading of a TOML table with file:line:column errors, "did you mean" for unknown
// keys, bounds with units, and a record of every value used (defaults included) as JSON.
//
// A Reader may stack several tables (a [[variants]] entry over its base scenario): a key is
// taken from the first layer that has it, so a variant changes only what it names. Source
// positions are those of the original file.
//
// A declared Reader (constructed with a Schema and its Table, input/keys.hpp) reads every key by
// its declaration: `real("length")` takes the unit, doc, default and bounds from it (Use gives the
// values only known at run time), `finish()` lists the declared keys of the selected variants, and
// a read of an undeclared key throws std::logic_error at once. An undeclared Reader (the input
// kinds not yet declared: lab, frf, fit, diagnose, campaign, measured data) names them in each read.
#pragma once

#include "input/input_error.hpp"
#include "input/keys.hpp"

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn::input {

/// Run-time values a declaration leaves to the reader (input/keys.hpp: computed defaults,
/// bounds that depend on other values, a doc that depends on the context).
struct Use {
  std::optional<double> fallback;      ///< a computed default of a real or integer key
  std::optional<std::string> word;     ///< a computed default of a word or text key
  bool required = false;               ///< the computed default does not exist here
  std::optional<double> lower, upper;  ///< run-time bounds
  std::string doc;                     ///< a doc for this use ("" : the declared one)

  Use& or_else(double x) {
    fallback = x;
    return *this;
  }
  Use& or_word(std::string w) {
    word = std::move(w);
    return *this;
  }
  Use& needed() {
    required = true;
    return *this;
  }
  Use& at_least(double x) {
    lower = x;
    return *this;
  }
  Use& at_most(double x) {
    upper = x;
    return *this;
  }
  Use& described(std::string d) {
    doc = std::move(d);
    return *this;
  }
};

class Reader {
 public:
  /// An undeclared reader: every read names its unit, doc, default and bounds.
  Reader(std::vector<const toml::table*> layers, std::string key_path, std::string file);
  /// A reader of the declared table `decl` of `schema`: it reads declared keys only (a read of an
  /// undeclared key throws std::logic_error, a programming error), its sub-tables are declared
  /// too, and the keys it allows are those its declaration lists for the selected variants.
  Reader(std::vector<const toml::table*> layers, std::string key_path, std::string file, const Schema& schema,
         const Table& decl);

  // Reads by declaration.
  double real(std::string_view key, const Use& use = {});
  std::vector<double> reals(std::string_view key, const Use& use = {});
  long long integer(std::string_view key, const Use& use = {});
  std::string word(std::string_view key, const Use& use = {});
  std::string text(std::string_view key, const Use& use = {});
  bool flag(std::string_view key, const Use& use = {});
  /// Sub-table `key` (nullopt if absent and not required by its declaration or by `use`).
  std::optional<Reader> table(std::string_view key, const Use& use = {});
  // Reads by a declaration object: a key shared by several input kinds (a law, a temperature) read
  // from a declared table (which must declare it) or from an undeclared one (with this declaration).
  double real(const Key& key, const Use& use = {});
  std::string word(const Key& key, const Use& use = {});
  std::string text(const Key& key, const Use& use = {});
  std::optional<Reader> table(const Key& key, const Use& use = {});
  /// Sub-table `key`, or an empty table of the same declaration when it is absent (its defaults).
  Reader table_or_empty(std::string_view key);
  /// Select a variant of the table (the value of its discriminating key): keys declared for it
  /// become readable and allowed. Several may be selected (independent choices).
  void select(const std::string& variant);
  /// The keys declared for `variant` only (not for every variant), in declaration order.
  [[nodiscard]] std::vector<std::string> keys_of(const std::string& variant) const;
  /// A present key that belongs to another variant than the selected ones, among `variants` (in
  /// their order; keys in `shared` never count): {variant, key}, or nullopt.
  [[nodiscard]] std::optional<std::pair<std::string, std::string>> foreign_key(
      const std::vector<std::string>& variants, const std::vector<std::string>& shared = {}) const;
  [[nodiscard]] const Table* declaration() const { return decl_; }

  // Undeclared reads (a reader without a declaration only).

  /// A real value in SI units within [lower, upper]; `fallback` empty means required.
  double real(std::string_view key, std::string_view unit, std::string_view doc,
              std::optional<double> fallback, double lower, double upper);
  /// A non-empty array of real values, each within [lower, upper] (required).
  std::vector<double> reals(std::string_view key, std::string_view unit, std::string_view doc, double lower,
                            double upper);
  /// A positive integer in [lower, upper].
  long long integer(std::string_view key, std::string_view doc, std::optional<long long> fallback,
                    long long lower, long long upper);
  /// One word of `allowed`.
  std::string word(std::string_view key, std::string_view doc, const std::vector<std::string>& allowed,
                   std::optional<std::string> fallback);
  /// A free string (names); must match [A-Za-z0-9_.-]+ when `identifier`.
  std::string text(std::string_view key, std::string_view doc, std::optional<std::string> fallback,
                   bool identifier);
  bool flag(std::string_view key, std::string_view doc, bool fallback);
  [[nodiscard]] bool has(std::string_view key) const;
  /// Sub-table `key` (nullopt if absent and not required).
  std::optional<Reader> table(std::string_view key, bool required, std::string_view doc);
  /// Array of tables `key` from the first layer that has it.
  std::vector<Reader> tables(std::string_view key);
  /// Keys of this table in file order (first layer first).
  [[nodiscard]] std::vector<std::string> keys() const;
  /// The node of `key` (first layer), or nullptr.
  [[nodiscard]] const toml::node* node(std::string_view key) const;
  /// Report keys that were never read, with a "did you mean" from `known` (or the keys read).
  void finish(const std::vector<std::string>& known = {});

  /// file:line:column of key (or of the table when the key is absent).
  [[nodiscard]] std::string where(std::string_view key) const;
  [[nodiscard]] std::string where_table() const;
  [[nodiscard]] std::string path(std::string_view key) const;
  [[nodiscard]] const std::string& file() const { return file_; }
  /// Everything read so far, defaults included (sub-tables as nested objects).
  nlohmann::json resolved;
  /// Unit of every real value read so far through this Reader or its sub-tables, by key path
  /// ("vehicle.speed" -> "m/s"); shared by a Reader and the sub-table Readers it made.
  [[nodiscard]] const std::map<std::string, std::string>& units() const { return *units_; }
  /// Mark a key as consumed without reading it through this Reader.
  void consume(std::string_view key);

 private:
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  /// A required key is absent: if an unread key of this table is a likely misspelling of it,
  /// report that key at its position; otherwise report the missing key at the table.
  [[noreturn]] void missing(std::string_view key, const std::string& what, const std::string& label = "key",
                            const std::string& suffix = "") const;
  /// The declaration of `key` for a read as `type` (throws std::logic_error if there is none);
  /// records the read in the KeyLedger.
  const Key& declared(std::string_view key, KeyType type) const;
  double real_of(const Key& k, const Use& use);
  std::string word_of(const Key& k, const Use& use);
  std::string text_of(const Key& k, const Use& use);
  std::optional<Reader> table_of(const Key& k, const Use& use);
  /// Throws std::logic_error when this reader is declared (undeclared reads are refused).
  void undeclared(std::string_view key) const;
  [[nodiscard]] bool expected(const std::string& name) const;
  double read_real(std::string_view key, std::string_view unit, std::string_view doc,
                   std::optional<double> fallback, double lower, double upper);
  std::vector<double> read_reals(std::string_view key, std::string_view unit, std::string_view doc,
                                 double lower, double upper);
  long long read_integer(std::string_view key, std::string_view doc, std::optional<long long> fallback,
                         long long lower, long long upper);
  std::string read_word(std::string_view key, std::string_view doc, const std::vector<std::string>& allowed,
                        std::optional<std::string> fallback);
  std::string read_text(std::string_view key, std::string_view doc, std::optional<std::string> fallback,
                        bool identifier);
  bool read_flag(std::string_view key, std::string_view doc, bool fallback);
  std::optional<Reader> read_table(std::string_view key, bool required, std::string_view doc);

 public:
  /// Declare every key this table may hold (before reading): a missing required key is then
  /// matched only against keys that are not valid names themselves.
  void expect(std::vector<std::string> keys) { expected_ = std::move(keys); }
  /// Report a required key as missing (public for callers with their own wording).
  [[noreturn]] void report_missing(std::string_view key, const std::string& what, const std::string& label,
                                   const std::string& suffix) const {
    missing(key, what, label, suffix);
  }

 private:
  std::vector<std::string> expected_;
  const Schema* schema_ = nullptr;
  const Table* decl_ = nullptr;
  std::set<std::string> variants_;
  std::vector<const toml::table*> layers_;
  std::string key_path_;
  std::string file_;
  std::set<std::string> used_;
  std::vector<Reader*> children_;
  std::shared_ptr<std::map<std::string, std::string>> units_;
};

/// Parse a TOML file; `what` names it in messages ("scenario", "lab protocol", ...). Throws
/// InputError: "FILE: cannot read WHAT: the file could not be opened (no such file)" or
/// "FILE:LINE:COLUMN: TOML syntax error: ...".
[[nodiscard]] toml::table parse_toml_file(const std::filesystem::path& file, std::string_view what);

/// Location of a toml node ("file:line:column: ").
[[nodiscard]] std::string where(const toml::node& node, const std::string& fallback_file);
[[nodiscard]] std::string type_name(const toml::node& node);

}  // namespace trackdyn::input
