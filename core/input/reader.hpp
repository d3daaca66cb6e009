// Validated reading of a TOML table with file:line:column errors, "did you mean" for unknown
// keys, bounds with units, and a record of every value used (defaults included) as JSON.
//
// A Reader may stack several tables (a [[variants]] entry over its base scenario): a key is
// taken from the first layer that has it, so a variant changes only what it names. Source
// positions are those of the original file.
#pragma once

#include "input/input_error.hpp"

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

class Reader {
 public:
  Reader(std::vector<const toml::table*> layers, std::string key_path, std::string file);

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
  void consume(std::string_view key) { used_.insert(std::string(key)); }

 private:
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  /// A required key is absent: if an unread key of this table is a likely misspelling of it,
  /// report that key at its position; otherwise report the missing key at the table.
  [[noreturn]] void missing(std::string_view key, const std::string& what, const std::string& label = "key",
                            const std::string& suffix = "") const;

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
