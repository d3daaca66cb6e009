#include "sweep/definition.hpp"

#include "input/reader.hpp"
#include "io/fnv1a.hpp"
#include "io/text.hpp"
#include "random/rng.hpp"
#include "scenario/scenario_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

namespace trackdyn::sweep {

namespace fs = std::filesystem;
using input::InputError;
using input::Reader;

namespace {

constexpr std::size_t max_cases = scenario::sweep_max_cases;

/// A value with the source position of another node of the parsed file (toml++ copies never
/// keep positions; a move does): errors about a generated value point at its range in the file.
template <class T>
class PositionedValue : public toml::value<T> {
 public:
  PositionedValue(T v, toml::node&& donor) : toml::value<T>(v) { toml::node::operator=(std::move(donor)); }
};

/// Where one axis value comes from: a node of the sweep file (`donor`, a toml path), either
/// itself (a listed value) or replaced by a generated number that keeps its position.
struct ValueSource {
  std::string donor;
  std::optional<double> real;
  std::optional<std::int64_t> integer;
  nlohmann::json json;
};

struct AxisValues {
  Axis axis;
  std::string key_node;   ///< toml path of the axis' `key` string (position of key errors)
  std::string where_key;  ///< "file:line:column: " of that string
  std::vector<ValueSource> values;
};

nlohmann::json to_json(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : *t) j[std::string(k.str())] = to_json(v);
    return j;
  }
  if (const auto* a = n.as_array()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : *a) j.push_back(to_json(v));
    return j;
  }
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* d = n.as_floating_point()) return d->get();
  if (const auto* b = n.as_boolean()) return b->get();
  std::ostringstream s;
  n.visit([&](auto&& v) { s << v; });
  return s.str();
}

std::vector<std::string> key_parts(const Reader& axis, const std::string& key) {
  static const std::regex part("[A-Za-z0-9_-]+");
  std::vector<std::string> parts = io::split(key, '.');
  for (const auto& p : parts)
    if (!std::regex_match(p, part))
      throw InputError(axis.where("key") + "key '" + axis.path("key") + "': \"" + key +
                       "\" is not a key path; write the scenario keys joined by '.', e.g. "
                       "\"vehicle.speed\" or \"foundation.parameters.x\"");
  return parts;
}

std::vector<ValueSource> listed_values(Reader& ar, const std::string& base) {
  const toml::node* n = ar.node("values");
  ar.consume("values");
  const toml::array* arr = n->as_array();
  if (arr == nullptr || arr->empty())
    throw InputError(ar.where("values") + "key '" + ar.path("values") +
                     "': expected a non-empty list of values, e.g. [20.0, 40.0]");
  std::vector<ValueSource> out;
  for (std::size_t j = 0; j < arr->size(); ++j) {
    ValueSource v;
    v.donor = base + ".values[" + std::to_string(j) + "]";
    v.json = to_json(*arr->get(j));
    out.push_back(std::move(v));
  }
  return out;
}

ValueSource generated(const std::string& donor, double value, bool integral) {
  ValueSource v;
  v.donor = donor;
  if (integral) {
    v.integer = static_cast<std::int64_t>(std::llround(value));
    v.json = *v.integer;
  } else {
    v.real = value;
    v.json = value;
  }
  return v;
}

std::vector<ValueSource> range_values(Reader& ar, const std::string& base) {
  const double from = ar.real("from");
  const double to = ar.real("to");
  const auto steps = static_cast<std::size_t>(ar.integer("steps"));
  const bool log = ar.word("scale") == "log";
  if (log && !(from > 0.0 && to > 0.0))
    throw InputError(ar.where("from") + "keys '" + ar.path("from") + "', '" + ar.path("to") +
                     "': scale = \"log\" needs from > 0 and to > 0, found " + io::number_text(from) +
                     " and " + io::number_text(to));
  const double span = static_cast<double>(steps - 1);
  const bool integral = !log && ar.node("from")->is_integer() && ar.node("to")->is_integer() &&
                        std::fmod(to - from, span) == 0.0;
  std::vector<ValueSource> out;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) / span;
    double v = log ? std::exp(std::log(from) + t * (std::log(to) - std::log(from))) : from + t * (to - from);
    if (k == 0) v = from;
    if (k + 1 == steps) v = to;
    out.push_back(generated(base + ".from", v, integral));
  }
  return out;
}

std::vector<ValueSource> random_values(Reader& ar, const std::string& base, const std::string& key,
                                       std::size_t draws, std::int64_t seed) {
  random::Rng g =
      random::Rng::unmixed(static_cast<std::uint64_t>(seed) ^
                           std::stoull(io::fnv1a64_hex(key), nullptr, 16));  // own stream per axis
  std::vector<ValueSource> out;
  if (ar.has("values")) {
    const std::vector<ValueSource> list = listed_values(ar, base);
    for (std::size_t d = 0; d < draws; ++d)
      out.push_back(list[std::min(list.size() - 1,
                                  static_cast<std::size_t>(g.unit() * static_cast<double>(list.size())))]);
    return out;
  }
  const double lower = ar.real("lower");
  const double upper = ar.real("upper");
  const bool log = ar.word("scale") == "log";
  if (!(upper > lower) || (log && !(lower > 0.0)))
    throw InputError(ar.where("upper") + "keys '" + ar.path("lower") + "', '" + ar.path("upper") +
                     "': need lower < upper" + (log ? " and lower > 0 (scale = \"log\")" : "") + ", found " +
                     io::number_text(lower) + " and " + io::number_text(upper));
  for (std::size_t d = 0; d < draws; ++d) {
    const double u = g.unit();
    const double v = log ? std::exp(std::log(lower) + u * (std::log(upper) - std::log(lower)))
                         : lower + u * (upper - lower);
    out.push_back(generated(base + ".lower", v, false));
  }
  return out;
}

AxisValues read_axis(Reader& ar, std::size_t i, Mode mode, std::size_t draws, std::int64_t seed,
                     const std::vector<std::string>& variants) {
  AxisValues a;
  const std::string base = "sweep.axes[" + std::to_string(i) + "]";
  a.key_node = base + ".key";
  a.axis.key = ar.text("key");
  key_parts(ar, a.axis.key);
  a.where_key = ar.where("key");
  if (ar.has("variants")) {
    ar.consume("variants");
    const toml::array* arr = ar.node("variants")->as_array();
    if (arr == nullptr || arr->empty())
      throw InputError(ar.where("variants") + "key '" + ar.path("variants") +
                       "': expected a non-empty list of variant names");
    for (const auto& item : *arr) {
      const std::string name = item.is_string() ? item.as_string()->get() : "";
      if (std::find(variants.begin(), variants.end(), name) == variants.end()) {
        std::string list;
        for (const auto& v : variants) list += (list.empty() ? "\"" : ", \"") + v + "\"";
        const std::string guess = input::closest(name, variants);
        throw InputError(input::where(item, ar.file()) + "key '" + ar.path("variants") +
                         "': " + (item.is_string() ? "\"" + name + "\"" : input::type_name(item)) +
                         " is not a variant of this file" +
                         (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") +
                         (variants.empty() ? "; the file has no [[variants]]" : "; its variants: " + list));
      }
      a.axis.variants.push_back(name);
    }
  }
  ar.select(mode == Mode::random ? "random" : "grid");
  if (mode == Mode::random) {
    if (ar.has("from") || ar.has("steps"))
      throw InputError(ar.where(ar.has("from") ? "from" : "steps") + "key '" + ar.path("from") +
                       "': mode = \"random\" draws values: give lower and upper (or a list of values)");
    a.values = random_values(ar, base, a.axis.key, draws, seed);
    ar.finish();
  } else {
    if (ar.has("lower") || ar.has("upper"))
      throw InputError(ar.where(ar.has("lower") ? "lower" : "upper") + "key '" +
                       ar.path(ar.has("lower") ? "lower" : "upper") +
                       "': lower/upper are for mode = \"random\"; give values = [...] or from, to, steps");
    if (ar.has("values")) {
      if (ar.has("from") || ar.has("to") || ar.has("steps"))
        throw InputError(ar.where("values") + "key '" + ar.path("values") +
                         "': give either values = [...] or a range (from, to, steps), not both");
      a.values = listed_values(ar, base);
    } else if (ar.has("from") || ar.has("to") || ar.has("steps")) {
      a.values = range_values(ar, base);
    } else {
      throw InputError(ar.where_table() + "axis '" + a.axis.key + "' (" + ar.path("key") +
                       "): give its values: values = [...] or from, to, steps");
    }
    ar.finish();
  }
  return a;
}

/// The override layer of one case: {a: {b: {c: value}}} built from a fresh parse of the file
/// (the value nodes are moved out of it, with their positions; keys get the position of `key`).
toml::table override_layer(toml::table& fresh, const std::vector<const AxisValues*>& axes,
                           const std::vector<std::size_t>& picks) {
  toml::table layer;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const AxisValues& ax = *axes[a];
    const ValueSource& src = ax.values[picks[a]];
    const toml::source_region region = fresh.at_path(ax.key_node).node()->source();
    const std::vector<std::string> parts = io::split(ax.axis.key, '.');
    toml::table* t = &layer;
    for (std::size_t p = 0; p + 1 < parts.size(); ++p) {
      if (t->get(parts[p]) == nullptr) t->insert(toml::key(parts[p], region), toml::table{});
      t = t->get(parts[p])->as_table();
    }
    toml::node& donor = *fresh.at_path(src.donor).node();
    const toml::key leaf(parts.back(), region);
    if (src.real) {
      PositionedValue<double> v(*src.real, std::move(donor));
      t->insert(leaf, std::move(static_cast<toml::value<double>&>(v)));
    } else if (src.integer) {
      PositionedValue<std::int64_t> v(*src.integer, std::move(donor));
      t->insert(leaf, std::move(static_cast<toml::value<std::int64_t>&>(v)));
    } else {
      t->insert(leaf, std::move(donor));
    }
  }
  return layer;
}

void check_overlaps(const std::vector<AxisValues>& axes) {
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const std::string& a = axes[i].axis.key;
      const std::string& b = axes[j].axis.key;
      const bool overlap = a == b || a.rfind(b + ".", 0) == 0 || b.rfind(a + ".", 0) == 0;
      if (overlap)
        throw InputError(axes[i].where_key + "key 'sweep.axes[" + std::to_string(i) + "].key': \"" + a +
                         "\" overlaps the axis \"" + b + "\" of sweep.axes[" + std::to_string(j) +
                         "]: both would set the same value; give each key path one axis");
    }
}

double estimated_cost(const scenario::Scenario& s) {
  const double elements = std::max(1.0, std::round(s.length / s.element_size));
  const double law = s.foundation == scenario::FoundationType::nodal ? 1.5 : 1.0;  // measured: 1-2x linear
  return static_cast<double>(s.steps) * elements * law;
}

}  // namespace

bool Axis::applies_to(const std::string& variant) const {
  return variants.empty() || std::find(variants.begin(), variants.end(), variant) != variants.end();
}

std::string case_id(const scenario::Scenario& s) {
  nlohmann::json content = s.resolved;
  content.erase("description");
  content.erase("variant");
  return io::fnv1a64_hex(content.dump());
}

std::string unit_suffix(const std::string& unit) {
  if (unit.empty() || unit == "-") return "";
  std::string out;
  for (const char c : unit) {
    if (c == '/')
      out += "_per_";
    else if (c == ' ')
      out += '_';
    else if (c != '^')
      out += c;
  }
  return out;
}

Definition load_definition(const fs::path& file, const plugin::Registry& registry) {
  const std::string f = file.string();
  toml::table doc = input::parse_toml_file(file, "scenario");
  Definition d;
  d.file = file;
  d.file_hash = io::fnv1a64_file_hex(file);
  d.variants = scenario::variant_names(doc, file);
  const toml::node* sn = doc.get("sweep");
  if (sn == nullptr)
    throw InputError(f +
                     ": no [sweep] table: a sweep file is a scenario plus [sweep] with [[sweep.axes]] "
                     "(see `trackdyn scenario-keys`); run a plain scenario with `trackdyn run`");
  if (!sn->is_table()) throw InputError(input::where(*sn, f) + "key 'sweep': expected a table ([sweep])");
  const input::Schema& keys = scenario::scenario_keys();
  Reader sw({sn->as_table()}, "sweep", f, keys, keys.table("sweep"));
  const std::string mode = sw.word("mode");
  sw.select(mode);
  d.mode = mode == "zip" ? Mode::zip : mode == "random" ? Mode::random : Mode::grid;
  std::size_t draws = 0;
  std::int64_t seed = 1;
  if (d.mode == Mode::random) {
    draws = static_cast<std::size_t>(sw.integer("draws"));
    seed = sw.integer("seed");
  }
  std::vector<Reader> axis_readers = sw.tables("axes");
  if (axis_readers.empty())
    throw InputError(sw.where_table() +
                     "missing [[sweep.axes]]: give at least one axis (key = \"vehicle.speed\", "
                     "values = [...])");
  std::vector<AxisValues> axes;
  for (std::size_t i = 0; i < axis_readers.size(); ++i)
    axes.push_back(read_axis(axis_readers[i], i, d.mode, draws, seed, d.variants));
  check_overlaps(axes);
  if (d.mode == Mode::zip)
    for (const auto& a : axes)
      if (a.values.size() != axes.front().values.size())
        throw InputError(sw.where("mode") +
                         "key 'sweep.mode': \"zip\" takes the i-th value of every axis, so "
                         "all axes need the same number of values: '" +
                         axes.front().axis.key + "' has " + std::to_string(axes.front().values.size()) +
                         ", '" + a.axis.key + "' has " + std::to_string(a.values.size()));

  // history = ["FILE:COLUMN", ...]
  d.history = {{"wheelset_0.csv", "contact_force_N"}};
  if (sw.has("history")) {
    sw.consume("history");
    const toml::array* arr = sw.node("history")->as_array();
    if (arr == nullptr)
      throw InputError(sw.where("history") +
                       "key 'sweep.history': expected a list of \"FILE:COLUMN\" strings");
    d.history.clear();
    static const std::regex spec("([A-Za-z0-9_.-]+\\.csv):([A-Za-z0-9_]+)");
    for (const auto& item : *arr) {
      std::smatch m;
      const std::string text = item.is_string() ? item.as_string()->get() : "";
      if (!std::regex_match(text, m, spec))
        throw InputError(input::where(item, f) +
                         "key 'sweep.history': expected \"FILE:COLUMN\" of a case's CSV, e.g. "
                         "\"probe_midspan.csv:deflection_m\" or \"wheelset_0.csv:contact_force_N\"");
      d.history.push_back({m[1], m[2]});
    }
  }
  std::vector<const toml::node*> history_case_nodes;
  if (sw.has("history_cases")) {
    sw.consume("history_cases");
    const toml::array* arr = sw.node("history_cases")->as_array();
    if (arr == nullptr || arr->empty())
      throw InputError(sw.where("history_cases") +
                       "key 'sweep.history_cases': expected a list of case numbers");
    for (const auto& item : *arr) history_case_nodes.push_back(&item);
  }
  sw.finish();

  // The cases: every variant crossed with the axes that apply to it.
  std::vector<std::string> variants = d.variants.empty() ? std::vector<std::string>{""} : d.variants;
  std::map<std::string, std::size_t> seen;
  for (const auto& a : axes) d.axes.push_back(a.axis);
  for (const auto& variant : variants) {
    std::vector<const AxisValues*> applied;
    for (const auto& a : axes)
      if (a.axis.applies_to(variant)) applied.push_back(&a);
    std::size_t count = 1;
    if (d.mode == Mode::grid) {
      for (const auto* a : applied) {
        count *= a->values.size();
        if (count > max_cases)
          throw InputError(sw.where("axes") + "[sweep]: the grid has more than " + std::to_string(max_cases) +
                           " cases; use fewer values, mode = \"zip\" or mode = \"random\"");
      }
    } else {
      count = applied.empty() ? 1 : applied.front()->values.size();
    }
    std::optional<std::string> first_error;  // of this variant
    bool loaded = false;
    for (std::size_t c = 0; c < count; ++c) {
      std::vector<std::size_t> picks(applied.size());
      std::size_t rest = c;
      for (std::size_t k = applied.size(); k-- > 0;) {  // grid: the last axis varies fastest
        const std::size_t n = applied[k]->values.size();
        picks[k] = d.mode == Mode::grid ? rest % n : c;
        rest = d.mode == Mode::grid ? rest / n : rest;
      }
      Case cs;
      cs.variant = variant;
      cs.axes = nlohmann::json::object();
      for (std::size_t k = 0; k < applied.size(); ++k)
        cs.axes[applied[k]->axis.key] = applied[k]->values[picks[k]].json;
      toml::table fresh = input::parse_toml_file(file, "scenario");
      const toml::table layer = override_layer(fresh, applied, picks);
      try {
        cs.scenario = scenario::load_case(fresh, file, variant, layer, registry);
        cs.id = case_id(*cs.scenario);
        cs.cost = estimated_cost(*cs.scenario);
        loaded = true;
      } catch (const InputError& e) {
        cs.error = e.what();
        cs.id = "input-" + io::fnv1a64_hex(variant + "\n" + cs.axes.dump());  // axes sorted by key
        if (!first_error) first_error = cs.error;
      }
      if (seen.count(cs.id)) {
        ++d.duplicates;
        continue;
      }
      seen[cs.id] = d.cases.size();
      cs.number = d.cases.size() + 1;
      d.cases.push_back(std::move(cs));
    }
    // No case of a variant loads: the axes themselves are wrong (a key path, a single value).
    if (!loaded) throw InputError(*first_error);
  }

  // Units and CSV columns of the axes: the declared unit, else (a law parameter, declared by its
  // plugin) the unit the first case that reads it reports.
  for (auto& axis : d.axes) {
    if (const input::Key* k = keys.find_path(axis.key); k != nullptr && !k->unit.empty()) axis.unit = k->unit;
    for (const auto& c : d.cases)
      if (axis.unit.empty() && c.scenario && c.scenario->units.count(axis.key)) {
        axis.unit = c.scenario->units.at(axis.key);
        break;
      }
    const std::string suffix = unit_suffix(axis.unit);
    axis.column = suffix.empty() ? axis.key : axis.key + "_" + suffix;
  }

  for (const toml::node* n : history_case_nodes) {
    const auto v = n->value<std::int64_t>();
    if (!n->is_integer() || *v < 1 || static_cast<std::size_t>(*v) > d.cases.size())
      throw InputError(input::where(*n, f) + "key 'sweep.history_cases': expected a case number in [1, " +
                       std::to_string(d.cases.size()) + "] (a row of summary.csv)");
    d.history_cases.push_back(static_cast<std::size_t>(*v));
  }
  if (d.history_cases.empty()) {
    const std::size_t n = d.cases.size(), shown = std::min<std::size_t>(6, n);
    for (std::size_t k = 0; k < shown; ++k)
      d.history_cases.push_back(1 + (shown == 1 ? 0 : k * (n - 1) / (shown - 1)));
  }
  return d;
}

nlohmann::json to_json(const Definition& d) {
  nlohmann::json j;
  j["scenario_file"] = fs::absolute(d.file).string();
  j["scenario_file_hash"] = d.file_hash;
  j["mode"] = d.mode == Mode::grid ? "grid" : d.mode == Mode::zip ? "zip" : "random";
  j["variants"] = d.variants;
  j["axes"] = nlohmann::json::array();
  for (const auto& a : d.axes)
    j["axes"].push_back({{"key", a.key}, {"unit", a.unit}, {"column", a.column}, {"variants", a.variants}});
  j["cases"] = nlohmann::json::array();
  for (const auto& c : d.cases) {
    nlohmann::json cj = {{"number", c.number}, {"id", c.id}, {"variant", c.variant}, {"axes", c.axes}};
    if (!c.error.empty()) cj["input_error"] = c.error;
    j["cases"].push_back(cj);
  }
  j["history"] = nlohmann::json::array();
  for (const auto& h : d.history) j["history"].push_back({{"file", h.file}, {"column", h.column}});
  j["history_cases"] = d.history_cases;
  j["duplicates_dropped"] = d.duplicates;
  return j;
}

}  // namespace trackdyn::sweep
