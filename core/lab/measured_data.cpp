#include "lab/measured_data.hpp"

#include "io/text.hpp"
#include "lab/measured_histories.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace trackdyn::lab {

namespace fs = std::filesystem;
using input::InputError;

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

double index_quantity(input::Reader& r, std::string_view key, Dimension dimension, int power,
                      std::string_view doc, std::optional<double> fallback, double lower, double upper) {
  const std::string si = std::string(si_unit(dimension)) + (power == 2 ? "^2" : "");
  const toml::node* n = r.node(key);
  if (n == nullptr || !n->is_string()) return r.real(key, si, doc, fallback, lower, upper);
  r.consume(key);
  const std::string text = io::trim(n->as_string()->get());
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit_text = io::trim(std::string(end));
  auto fail = [&](const std::string& what) {
    throw InputError(r.where(key) + "key '" + r.path(key) + "': \"" + text + "\" " + what);
  };
  if (end == text.c_str() || !std::isfinite(v))
    fail("is not a value with a unit: write a number in " + si + " or a string such as \"10 mm\" (" +
         std::string(doc) + ")");
  std::string unit_key = normalise_unit(unit_text);
  if (power == 2) {
    if (unit_key.size() < 2 || unit_key.back() != '2')
      fail("is not an area: give the unit squared, e.g. \"2500 mm^2\" (or a number in m^2)");
    unit_key.pop_back();
  }
  if (unit_text.empty()) fail("names no unit: write a number in " + si + " or \"value unit\"");
  const Dimension dims[] = {dimension};
  std::string why;
  const auto unit = find_unit(unit_key, dims, &why);
  if (!unit) fail("has a unit that is not " + std::string(dimension_name(dimension)) + ": " + why);
  const double value = std::pow(unit->factor, power) * v + unit->offset;
  if (value < lower || value > upper)
    fail("is " + io::number_text(value) + " " + si + ", outside the allowed range [" +
         io::number_text(lower) + ", " + io::number_text(upper) + "] " + si + " (" + std::string(doc) + ")");
  r.resolved[std::string(key)] = value;
  return value;
}

MeasuredTable read_tables_index(const fs::path& file) {
  const std::string f = file.string();
  toml::table doc = input::parse_toml_file(file, "tables index");
  constexpr double inf = std::numeric_limits<double>::infinity();
  input::Reader root({&doc}, "", f);
  const std::vector<std::string> root_keys{"description", "measured", "table"};
  root.expect(root_keys);
  root.text("description", "free text", "", false);
  TableDeclarations decl;
  if (auto m = root.table("measured", false, "declarations about the tables")) {
    const std::vector<std::string> keys{"modulus_unit", "units", "sample_length", "specimen"};
    m->expect(keys);
    if (m->has("modulus_unit")) {
      decl.modulus_unit =
          m->text("modulus_unit", "unit of the moduli columns whose header names none", std::nullopt, false);
      decl.modulus_unit_at = m->where("modulus_unit");
      const Dimension stress[] = {Dimension::stress};
      std::string why;
      if (!find_unit(*decl.modulus_unit, stress, &why))
        throw InputError(decl.modulus_unit_at + "key 'measured.modulus_unit': " + why);
    }
    if (const toml::node* u = m->node("units")) {
      m->consume("units");
      const toml::table* t = u->as_table();
      if (!t)
        throw InputError(m->where("units") +
                         "key 'measured.units': expected a table { \"column header\" = \"unit\" }, found " +
                         input::type_name(*u));
      nlohmann::json resolved = nlohmann::json::object();
      for (const auto& [k, v] : *t) {
        const std::string header(k.str());
        const std::string at = input::where(v, f);
        if (!v.is_string())
          throw InputError(at + "key 'measured.units.\"" + header +
                           "\"': expected a unit (a string such as "
                           "\"MPa\"), found " +
                           input::type_name(v));
        decl.units[header] = v.as_string()->get();
        decl.units_at[header] = at;
        resolved[header] = v.as_string()->get();
      }
      m->resolved["units"] = resolved;
    }
    if (m->has("sample_length")) {
      decl.sample_length = index_quantity(*m, "sample_length", Dimension::length, 1,
                                          "sample length: per unit length = per sample / sample_length",
                                          std::nullopt, 1e-6, 1e3);
      decl.sample_length_at = m->where("sample_length");
    }
    if (auto s = m->table("specimen", false, "how moduli become a sample stiffness")) {
      const std::vector<std::string> skeys{"mode",   "area",         "thickness",
                                           "length", "shape_factor", "shape_factor_k"};
      s->expect(skeys);
      Specimen sp;
      decl.specimen_at = s->where_table();
      sp.mode =
          s->word("mode", "how the specimen is loaded", {"shear", "compression", "tension"}, std::nullopt);
      sp.area = index_quantity(*s, "area", Dimension::length, 2, "loaded area A", std::nullopt, 1e-10, 100.0);
      const bool shear = sp.mode == "shear";
      const std::string need = shear ? "thickness" : "length", other = shear ? "length" : "thickness";
      if (s->has(other))
        throw InputError(s->where(other) + "key 'measured.specimen." + other + "': a " + sp.mode +
                         " specimen has a " + need + " (" + (shear ? "K = G A / h" : "K = E A / l") +
                         "), not a " + other);
      sp.thickness = index_quantity(*s, need, Dimension::length, 1,
                                    shear ? "shear thickness h" : "specimen length l in the load direction",
                                    std::nullopt, 1e-7, 10.0);
      if (s->has("shape_factor") || s->has("shape_factor_k")) {
        if (sp.mode != "compression")
          throw InputError(s->where(s->has("shape_factor") ? "shape_factor" : "shape_factor_k") +
                           "key 'measured.specimen.shape_factor': the shape-factor correction 1 + 2 k S^2 is "
                           "for compression, not " +
                           sp.mode);
        sp.shape_factor = s->real("shape_factor", "1", "shape factor S = loaded area / free area",
                                  std::nullopt, 1e-3, 100.0);
        sp.shape_factor_k =
            s->real("shape_factor_k", "1", "material constant k of 1 + 2 k S^2 (Gent and Lindley)",
                    std::nullopt, 1e-3, 10.0);
      }
      s->finish(skeys);
      m->resolved["specimen"] = s->resolved;
      decl.specimen = sp;
    }
    m->finish(keys);
    root.resolved["measured"] = m->resolved;
  }

  const std::vector<std::string> table_keys{"file", "temperature", "preload"};
  auto entries = root.tables("table");
  if (entries.empty())
    throw InputError(root.where_table() +
                     "no [[table]] entries: add one [[table]] (file = \"...\", temperature = ...) per file");
  root.finish(root_keys);
  MeasuredTable out;
  out.file = file;
  std::map<std::string, std::size_t> files_seen;
  std::optional<std::size_t> first_temperature, first_preload;
  std::map<std::tuple<double, double, double, double, double, double>, std::pair<std::size_t, std::size_t>>
      rows;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    input::Reader& r = entries[i];
    r.expect(table_keys);
    const std::string entry =
        r.text("file", "a measured table (.csv/.tsv/.txt), relative to the index", std::nullopt, false);
    const std::string where = r.where("file");
    if (entry.empty()) throw InputError(where + "key '" + r.path("file") + "': the file name is empty");
    const fs::path p(entry);
    const fs::path path = (p.is_absolute() ? p : file.parent_path() / p).lexically_normal();
    if (const auto [it, fresh] = files_seen.emplace(path.string(), i + 1); !fresh)
      throw InputError(where + "key '" + r.path("file") + "': '" + entry + "' is already [[table]] " +
                       std::to_string(it->second));
    TableDeclarations d = decl;
    // A declaration for every table or for none.
    auto condition = [&](const char* key, std::optional<std::size_t>& first, const std::string& what) {
      const bool given = r.has(key);
      if (i == 0) {
        if (given) first = 1;
      } else if (given != first.has_value()) {
        throw InputError((given ? r.where(key) : r.where_table()) + "[[table]] " + std::to_string(i + 1) +
                         (given ? " gives the " + what + " '" + key + "' but [[table]] 1 does not"
                                : " lacks the " + what + " '" + key + "' but [[table]] 1 gives it") +
                         ": give it for every table or for none");
      }
      return given;
    };
    if (condition("temperature", first_temperature, "temperature")) {
      d.temperature =
          index_quantity(r, "temperature", Dimension::temperature, 1,
                         "test temperature of every row of the file", std::nullopt, -100.0, 200.0);
      d.temperature_at = r.where("temperature");
    }
    if (condition("preload", first_preload, "preload")) {
      d.preload = index_quantity(r, "preload", Dimension::force, 1, "static force on the sample in every row",
                                 std::nullopt, 0.0, inf);
      d.preload_at = r.where("preload");
    }
    r.finish(table_keys);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      throw InputError(where + "key '" + r.path("file") + "': cannot read '" + entry + "' (" + path.string() +
                       "): no such file; table paths are relative to the index file");
    MeasuredTable t = read_measured_table(path, d);
    const std::string name = "'" + entry + "'";
    if (i == 0) {
      out.sample_length = t.sample_length;
      out.quantity = t.quantity;
      out.geometry = t.geometry;
    } else {
      const MeasuredPoint &a = out.points.front(), &b = t.points.front();
      std::string differs;
      if (t.quantity != out.quantity)
        differs = "holds " + t.quantity + " columns, the first table " + out.quantity;
      if (t.sample_length != out.sample_length) differs = "has another sample length";
      if (a.preload.has_value() != b.preload.has_value())
        differs = "gives a preload where the first does not (or the reverse)";
      if (a.amplitude.has_value() != b.amplitude.has_value() ||
          (a.amplitude && a.force_amplitude != b.force_amplitude))
        differs = "gives another amplitude (or none) than the first";
      if (a.temperature.has_value() != b.temperature.has_value())
        differs = "gives a temperature where the first does not (or the reverse)";
      if (!differs.empty())
        throw InputError(where + "[[table]] " + std::to_string(i + 1) + " " + name + " " + differs +
                         ": every table of an index gives the same kind of columns and conditions");
      if (t.geometry != out.geometry) add_unique(out.warnings, name + ": " + t.geometry);
    }
    out.sources.push_back(path);
    for (const auto& c : t.conversions) add_unique(out.conversions, c);
    for (const auto& w : t.warnings) add_unique(out.warnings, w);
    for (MeasuredPoint pt : t.points) {
      pt.source = i;
      const auto key = std::make_tuple(pt.frequency, pt.preload.value_or(-1.0), pt.amplitude.value_or(-1.0),
                                       pt.temperature.value_or(-1e9), pt.k_eq, pt.c_eq);
      if (const auto [it, fresh] = rows.emplace(key, std::make_pair(i, pt.row)); !fresh)
        throw InputError(path.string() + ":" + std::to_string(pt.row) + ": duplicate row: identical to row " +
                         std::to_string(it->second.second) + " of '" +
                         out.sources[it->second.first].filename().string() +
                         "' (conditions and measured values): a copied file or row?");
      out.points.push_back(pt);
    }
  }
  return out;
}

bool is_histories_index(const fs::path& file) {
  if (lower(file.extension().string()) != ".toml") return false;
  return input::parse_toml_file(file, "measured-data index").contains("test");
}

MeasuredTable read_measured_data(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".csv" || ext == ".tsv" || ext == ".txt") return read_measured_table(file);
  if (ext == ".toml") {
    const toml::table doc = input::parse_toml_file(file, "measured-data index");
    const bool tests = doc.contains("test"), tables = doc.contains("table");
    if (tests && tables)
      throw InputError(file.string() +
                       ": an index holds [[test]] entries (time histories) or [[table]] entries (measured "
                       "tables), not both");
    if (tests) return extract_histories(file).table;
    if (tables) return read_tables_index(file);
    throw InputError(
        file.string() +
        ": an index needs [[test]] entries (time histories: trackdyn extract) or [[table]] entries "
        "(measured tables, e.g. one per isotherm); found neither");
  }
  throw InputError(
      file.string() +
      ": measured data must be a measured table (.csv, .tsv, .txt) or an index (.toml: a histories "
      "index or a tables index), not '" +
      file.extension().string() + "'");
}

}  // namespace trackdyn::lab
