#include "scenario/scenario.hpp"
#include "scenario/scenario_keys.hpp"

#include "input/numeric_csv.hpp"
#include "input/reader.hpp"
#include "integrator/schemes.hpp"
#include "io/fnv1a.hpp"
#include "io/text.hpp"
#include "vehicle/half_car.hpp"
#include "vehicle/static_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace trackdyn::scenario {

using input::closest;
using input::InputError;
using input::parse_toml_file;
using input::where;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

track::EndCondition end_condition(const std::string& w) {
  if (w == "clamped") return track::EndCondition::clamped;
  if (w == "free") return track::EndCondition::free;
  return track::EndCondition::pinned;
}

/// [track] beam, shear_stiffness, rotary_inertia (the latter two only for "timoshenko").
void read_rail_theory(Reader& t, Scenario& s) {
  const std::string beam = t.word("beam");
  t.select(beam);
  if (beam != "timoshenko") {
    for (const char* key : {"shear_stiffness", "rotary_inertia"})
      if (t.has(key))
        throw InputError(t.where(key) + "key 'track." + key +
                         "' applies to a Timoshenko rail only (beam is \"" + beam +
                         "\"); set beam = \"timoshenko\" or remove it");
    return;
  }
  s.beam = track::BeamTheory::timoshenko;
  s.shear_stiffness = t.real("shear_stiffness");
  s.rotary_inertia = t.real("rotary_inertia");
}

/// [track.absorbing]: viscous layers c(s) = damping (s / length)^power at the rail ends.
void read_absorbing(Reader& t, Scenario& s) {
  auto a = t.table("absorbing");
  if (!a) return;
  track::AbsorbingLayer layer;
  layer.length = a->real("length");
  layer.damping = a->real("damping");
  layer.power = a->real("power");
  const std::string ends = a->word("ends");
  if (ends != "right") s.absorb_left = layer;
  if (ends != "left") s.absorb_right = layer;
  const double total = (ends == "both" ? 2.0 : 1.0) * layer.length;
  if (total > s.length)
    throw InputError(
        a->where("length") + "key 'track.absorbing.length': " + io::number_text(layer.length, 4) + " m at " +
        (ends == "both" ? "both ends (" + io::number_text(total, 4) + " m)" : std::string("one end")) +
        " is longer than the rail (" + io::number_text(s.length, 4) +
        " m); allowed: a total of at most the rail length");
  a->finish();
  t.resolved["absorbing"] = a->resolved;
}

void read_track(Reader& root, Scenario& s) {
  auto t = root.table("track");
  s.length = t->real("length");
  s.element_size = t->real("element_size");
  s.bending_stiffness = t->real("bending_stiffness");
  s.mass_per_length = t->real("mass_per_length");
  s.rayleigh_alpha = t->real("rayleigh_alpha");
  s.rayleigh_beta = t->real("rayleigh_beta");
  const std::string both = t->word("boundary");
  s.left = end_condition(t->word("boundary_left", input::Use().or_word(both)));
  s.right = end_condition(t->word("boundary_right", input::Use().or_word(both)));
  if (s.element_size > s.length)
    throw InputError(t->where("element_size") +
                     "key 'track.element_size': " + io::number_text(s.element_size, 4) +
                     " m is longer than the rail (" + io::number_text(s.length, 4) + " m)");
  read_rail_theory(*t, s);
  read_absorbing(*t, s);
  t->finish();
  root.resolved["track"] = t->resolved;
}

}  // namespace

LawChoice read_law(Reader& table, const plugin::Registry& registry, bool with_temperature,
                   const LawChoice* inherit) {
  LawChoice out;
  input::Use name_use;
  if (inherit) name_use.word = inherit->name;
  out.name = table.text(law_key(), name_use);
  const bool same = inherit && inherit->name == out.name;
  out.where = table.where("law") + "key '" + table.path("law") + "': ";
  const plugin::Law* law = nullptr;
  try {
    law = &registry.find(out.name);
  } catch (const plugin::PluginError& e) {
    std::vector<std::string> names;
    for (const auto& l : registry.laws()) names.push_back(l.name());
    const std::string guess = closest(out.name, names);
    std::string msg = e.what();
    const std::string head = "unknown foundation law '" + out.name + "'";
    if (!guess.empty() && msg.rfind(head, 0) == 0)
      msg.insert(head.size(), " (did you mean '" + guess + "'?)");
    throw InputError(table.where("law") + "key '" + table.path("law") + "': " + msg);
  }
  const auto schema = law->schema();
  auto p = table.table(parameters_key());
  static const toml::table empty;
  Reader params = p ? *p : Reader({&empty}, table.path("parameters"), table.file());
  std::vector<std::string> names;
  for (const auto& spec : schema) names.emplace_back(spec.name);
  params.expect(names);
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const auto& spec = schema[i];
    if (spec.kind == TD_PARAM_CHOICE) {
      const auto words = io::split(spec.choices ? spec.choices : "", '|');
      const double index = same ? inherit->values[i] : spec.default_value;
      const std::string w = params.word(spec.name, spec.doc, words, words[static_cast<std::size_t>(index)]);
      out.values.push_back(static_cast<double>(std::find(words.begin(), words.end(), w) - words.begin()));
    } else {
      const std::optional<double> def = same            ? std::optional<double>(inherit->values[i])
                                        : spec.required ? std::nullopt
                                                        : std::optional<double>(spec.default_value);
      if (!def && !params.has(spec.name))
        params.report_missing(spec.name, std::string(spec.doc) + ", " + spec.unit, "law parameter",
                              " of law '" + out.name + "'");
      out.values.push_back(params.real(spec.name, spec.unit, spec.doc, def, spec.lower, spec.upper));
    }
  }
  params.finish(names);
  try {
    out.instance = law->create(out.values);
  } catch (const plugin::PluginError& e) {
    throw InputError(table.where("parameters") + "key '" + table.path("parameters") + "': " + e.what());
  }
  table.resolved["parameters"] = params.resolved;
  if (with_temperature) out.temperature = temperature::read_setting(table);
  table.resolved["plugin"] = {
      {"id", law->plugin().id}, {"version", law->plugin().version}, {"file_hash", law->plugin().file_hash}};
  return out;
}

namespace {

SupportLayerChoice read_support_layer(Reader& t, const plugin::Registry& registry, bool with_gap) {
  SupportLayerChoice out;
  if (with_gap) t.select("ballast");
  LawChoice law = read_law(t, registry, true);
  out.name = law.name;
  out.where = law.where;
  out.values = law.values;
  out.instance = law.instance;
  out.temperature = law.temperature;
  out.unilateral = t.flag("unilateral");
  out.length = t.real("length");
  if (with_gap) {
    out.gap = t.real("gap");
    if (out.gap > 0.0 && !out.unilateral)
      throw InputError(t.where("gap") + "key '" + t.path("gap") +
                       "': a gap needs unilateral = true (an element with free play cannot pull)");
  }
  t.finish();
  return out;
}

/// A zone's temperature: its own where it gives one; else the foundation's where the zone keeps
/// the foundation's law (the same material); a zone of another law under a foundation at a
/// temperature must give its own, since the shift constants belong to a material.
std::optional<temperature::Setting> zone_temperature(const Reader& zone, const std::string& zone_law,
                                                     const std::optional<temperature::Setting>& own,
                                                     const std::string& base_law,
                                                     const std::optional<temperature::Setting>& base,
                                                     const std::string& base_path) {
  if (own || !base) return own;
  if (zone_law == base_law) return base;
  throw InputError(zone.where("law") + "key '" + zone.path("law") + "': law '" + zone_law +
                   "' in a zone of a foundation at a temperature ('" + base_path + "', law '" + base_law +
                   "'): the shift constants belong to the material, so give the zone its own '" +
                   zone.path("temperature") +
                   "' (value, shift, reference and its constants; shift = \"none\" runs it at its "
                   "parameters' temperature)");
}

/// [foundation] type = "discrete": sleepers at first_sleeper + k spacing, which must be mesh nodes.
void read_discrete(Reader& f, Scenario& s, const plugin::Registry& registry) {
  auto d = std::make_shared<Scenario::DiscreteTrack>();
  d->spacing = f.real("sleeper_spacing");
  d->first_sleeper = f.real("first_sleeper", input::Use().or_else(0.5 * d->spacing).at_most(s.length));
  d->sleeper_mass = f.real("sleeper_mass");
  d->ballast_mass = f.real("ballast_mass");
  d->shear_stiffness = f.real("ballast_shear_stiffness");
  d->shear_damping = f.real("ballast_shear_damping");
  const double h = element_length(s);
  auto multiple = [&](const char* key, double x) {
    const double r = x / h;
    if (std::abs(r - std::round(r)) > 1e-6 * std::max(1.0, r))
      throw InputError(f.where(key) + "key '" + f.path(key) + "': " + io::number_text(x, 4) +
                       " m is not a multiple of the element length h = " + io::number_text(h, 4) +
                       " m (length / round(length / element_size)); sleepers must sit on mesh nodes: choose "
                       "element_size = sleeper_spacing / k and first_sleeper = j h");
  };
  multiple("sleeper_spacing", d->spacing);
  multiple("first_sleeper", d->first_sleeper);
  if (d->sleepers(s.length) < 2)
    throw InputError(f.where("sleeper_spacing") + "key '" + f.path("sleeper_spacing") +
                     "': fewer than 2 sleepers fit on the rail");
  auto pad = f.table("pad");
  d->pad = read_support_layer(*pad, registry, false);
  f.resolved["pad"] = pad->resolved;
  auto ballast = f.table("ballast");
  d->ballast = read_support_layer(*ballast, registry, true);
  f.resolved["ballast"] = ballast->resolved;
  if (d->ballast_mass > 0.0) {
    auto sub = f.table("subgrade", input::Use().needed());
    d->subgrade = read_support_layer(*sub, registry, false);
    f.resolved["subgrade"] = sub->resolved;
  } else if (f.has("subgrade")) {
    throw InputError(f.where("subgrade") + "key '" + f.path("subgrade") +
                     "': a subgrade layer needs ballast blocks (ballast_mass > 0)");
  }
  nlohmann::json zones = nlohmann::json::array();
  for (auto& z : f.tables("zones")) {
    SupportZone zone;
    zone.from = z.real("from", input::Use().at_most(s.length));
    zone.to = z.real("to", input::Use().at_least(zone.from).at_most(s.length));
    if (z.has("sleeper_mass")) zone.sleeper_mass = z.real("sleeper_mass");
    if (z.has("ballast_mass")) {
      if (!(d->ballast_mass > 0.0))
        throw InputError(z.where("ballast_mass") + "key '" + z.path("ballast_mass") +
                         "': the track has no ballast blocks (set [foundation] ballast_mass > 0)");
      zone.ballast_mass = z.real("ballast_mass");
    }
    // A zone's layer at the foundation's temperature unless it gives its own (zone_temperature).
    const auto layer_temperature = [&](const Reader& t, SupportLayerChoice& layer,
                                       const SupportLayerChoice& base, const char* name) {
      layer.temperature = zone_temperature(t, layer.name, layer.temperature, base.name, base.temperature,
                                           f.path(name) + ".temperature");
    };
    if (auto t = z.table("pad")) {
      zone.pad = read_support_layer(*t, registry, false);
      layer_temperature(*t, *zone.pad, d->pad, "pad");
      z.resolved["pad"] = t->resolved;
    }
    if (auto t = z.table("ballast")) {
      zone.ballast = read_support_layer(*t, registry, true);
      layer_temperature(*t, *zone.ballast, d->ballast, "ballast");
      z.resolved["ballast"] = t->resolved;
    }
    if (auto t = z.table("subgrade")) {
      if (!(d->ballast_mass > 0.0))
        throw InputError(z.where("subgrade") + "key '" + z.path("subgrade") +
                         "': the track has no ballast blocks (set [foundation] ballast_mass > 0)");
      zone.subgrade = read_support_layer(*t, registry, false);
      layer_temperature(*t, *zone.subgrade, *d->subgrade, "subgrade");
      z.resolved["subgrade"] = t->resolved;
    }
    z.finish();
    zones.push_back(z.resolved);
    d->zones.push_back(std::move(zone));
  }
  if (!zones.empty()) f.resolved["zones"] = zones;
  s.discrete = d;
}

/// from, to and taper of a zone of a continuous or nodal foundation (the taper fits in the zone).
void read_zone_extent(Reader& z, const Scenario& s, double& from, double& to, double& taper) {
  from = z.real("from", input::Use().at_most(s.length));
  to = z.real("to", input::Use().at_least(from).at_most(s.length));
  if (!(to > from))
    throw InputError(z.where("to") + "key '" + z.path("to") + "': the zone [" + io::number_text(from, 4) +
                     ", " + io::number_text(to, 4) + "] m is empty; allowed: to > from");
  taper = z.real("taper", input::Use().at_most(s.length));
  const bool both = from > 0.0 && to < s.length;
  if (taper * (both ? 2.0 : 1.0) > to - from + 1e-9 * s.length)
    throw InputError(z.where("taper") + "key '" + z.path("taper") + "': " + io::number_text(taper, 4) +
                     " m does not fit in the zone [" + io::number_text(from, 4) + ", " +
                     io::number_text(to, 4) + "] m; allowed: at most " +
                     io::number_text((to - from) / (both ? 2.0 : 1.0), 4) +
                     " m (the taper lies inside the zone, at each edge that is not a rail end)");
}

/// [[foundation.zones]] of a continuous foundation: other stiffness and damping in [from, to].
void read_continuous_zones(Reader& f, Scenario& s) {
  nlohmann::json zones = nlohmann::json::array();
  for (auto& z : f.tables("zones")) {
    track::FoundationZone zone;
    read_zone_extent(z, s, zone.from, zone.to, zone.taper);
    zone.stiffness = z.real("stiffness", input::Use().or_else(s.winkler_stiffness));
    zone.damping = z.real("damping", input::Use().or_else(s.winkler_damping));
    z.finish();
    zones.push_back(z.resolved);
    s.winkler_zones.push_back(zone);
  }
  if (!zones.empty()) f.resolved["zones"] = zones;
}

/// [[foundation.zones]] of a nodal foundation: another law or other parameters in [from, to] (a
/// zone naming the foundation's law inherits the parameters it does not give); a taper blends
/// the parameters linearly node by node, so it needs the same law on both sides.
void read_nodal_zones(Reader& f, Scenario& s, const plugin::Registry& registry, const LawChoice& base) {
  const auto shift_of = [](const std::optional<temperature::Setting>& t) {
    return t ? std::pair(t->a(), t->b()) : std::pair(1.0, 1.0);
  };
  struct Zone {
    double from, to, taper;
    LawChoice law;
    std::string where;
  };
  std::vector<Zone> zones;
  nlohmann::json resolved = nlohmann::json::array();
  for (auto& z : f.tables("zones")) {
    Zone zone;
    read_zone_extent(z, s, zone.from, zone.to, zone.taper);
    zone.law = read_law(z, registry, true, &base);
    zone.law.temperature = zone_temperature(z, zone.law.name, zone.law.temperature, base.name,
                                            base.temperature, f.path("temperature"));
    zone.where = zone.law.where;
    z.finish();
    resolved.push_back(z.resolved);
    zones.push_back(std::move(zone));
  }
  if (zones.empty()) return;
  f.resolved["zones"] = resolved;
  const auto mesh = track::Mesh::uniform(s.length, s.element_size);
  // Every node's law and values: the base, then each zone in order blended by its weight.
  struct NodeLaw {
    const LawChoice* law;
    std::vector<double> values;
    std::size_t zone;  // 0: the base, z + 1: zone z (what names the law in errors)
  };
  std::vector<NodeLaw> at(mesh.nodes(), NodeLaw{&base, base.values, 0});
  for (std::size_t zi = 0; zi < zones.size(); ++zi) {
    const auto& z = zones[zi];
    std::size_t covered = 0;
    for (std::size_t i = 0; i < mesh.nodes(); ++i) {
      const double w = track::zone_weight(z.from, z.to, z.taper, s.length, mesh.node_position(i));
      if (w == 0.0) continue;
      ++covered;
      auto& node = at[i];
      if (w == 1.0) {
        node = {&z.law, z.law.values, zi + 1};
        continue;
      }
      const auto schema = z.law.instance->law().schema();
      if (shift_of(node.law->temperature) != shift_of(z.law.temperature))
        throw InputError(z.where + "the taper at x = " + io::number_text(mesh.node_position(i), 4) +
                         " m blends supports at different temperatures or shifts (a_T, b_T " +
                         io::number_text(shift_of(node.law->temperature).first, 4) + ", " +
                         io::number_text(shift_of(node.law->temperature).second, 4) + " into " +
                         io::number_text(shift_of(z.law.temperature).first, 4) + ", " +
                         io::number_text(shift_of(z.law.temperature).second, 4) +
                         "): a taper interpolates the parameters at one temperature; use taper = 0");
      bool blendable = node.law->name == z.law.name;
      for (std::size_t k = 0; blendable && k < schema.size(); ++k)
        if (schema[k].kind == TD_PARAM_CHOICE && node.values[k] != z.law.values[k]) blendable = false;
      if (!blendable)
        throw InputError(z.where + "the taper at x = " + io::number_text(mesh.node_position(i), 4) +
                         " m blends law '" + node.law->name + "' into law '" + z.law.name +
                         "': a taper interpolates the parameters of one law (with the same choices); use the "
                         "same law on both sides or taper = 0");
      for (std::size_t k = 0; k < schema.size(); ++k)
        if (schema[k].kind != TD_PARAM_CHOICE)
          node.values[k] = (1.0 - w) * node.values[k] + w * z.law.values[k];
      node.zone = zi + 1;
      node.law = &z.law;
    }
    if (covered == 0)
      throw InputError(z.where + "the zone [" + io::number_text(z.from, 4) + ", " + io::number_text(z.to, 4) +
                       "] m holds no mesh node (element length " + io::number_text(mesh.h, 4) +
                       " m); widen it");
  }
  // Stretches of equal law and values; the base's own instance where nothing changed.
  for (std::size_t i = 0; i < mesh.nodes();) {
    std::size_t j = i + 1;
    while (j < mesh.nodes() && at[j].law->name == at[i].law->name && at[j].values == at[i].values &&
           shift_of(at[j].law->temperature) == shift_of(at[i].law->temperature))
      ++j;
    NodalStretch st;
    st.first = i;
    st.count = j - i;
    const auto& node = at[i];
    st.temperature = node.law->temperature;
    st.where = node.zone == 0 ? base.where : zones[node.zone - 1].where;
    if (node.law->values == node.values) {
      st.law = node.law->instance;
    } else {
      try {
        st.law = node.law->instance->law().create(node.values);
      } catch (const plugin::PluginError& e) {
        throw InputError(st.where + "the taper's parameters at x = " +
                         io::number_text(mesh.node_position(i), 4) + " m: " + e.what());
      }
    }
    s.nodal_stretches.push_back(std::move(st));
    i = j;
  }
}

void read_foundation(Reader& root, Scenario& s, const plugin::Registry& registry) {
  auto f = root.table("foundation");
  const std::string type = f->word("type");
  f->select(type);
  if (type == "discrete") {
    s.foundation = FoundationType::discrete;
    read_discrete(*f, s, registry);
    f->finish();
  } else if (type == "continuous") {
    s.foundation = FoundationType::continuous;
    s.winkler_stiffness = f->real("stiffness");
    s.winkler_damping = f->real("damping");
    read_continuous_zones(*f, s);
    f->finish();
  } else {
    s.foundation = FoundationType::nodal;
    LawChoice choice = read_law(*f, registry, true);
    s.law = choice.name;
    s.law_values = choice.values;
    s.law_instance = choice.instance;
    s.law_where = choice.where;
    s.law_temperature = choice.temperature;
    s.unilateral = f->flag("unilateral");
    read_nodal_zones(*f, s, registry, choice);
    f->finish();
  }
  root.resolved["foundation"] = f->resolved;
}

/// The wheelset's position at t = 0 must be on the rail.
void check_start_position(Reader& v, const Scenario& s) {
  if (s.start_position < 0.0 || s.start_position > s.length)
    throw InputError(v.where("start_position") +
                     "key 'vehicle.start_position': " + io::number_text(s.start_position, 4) +
                     " m is not on the rail [0, " + io::number_text(s.length, 4) + "] m");
}

/// Every wheel of a vehicle starts on the rail: the last one runs `length` behind the first.
void check_vehicle_fits(Reader& v, const Scenario& s, double length) {
  if (s.start_position - length < 0.0)
    throw InputError(v.where("start_position") +
                     "key 'vehicle.start_position': " + io::number_text(s.start_position, 4) +
                     " m puts the last wheel " + io::number_text(length, 4) +
                     " m behind the first at x = " + io::number_text(s.start_position - length, 4) +
                     " m, off the rail; every wheel must start on the rail: use start_position >= " +
                     io::number_text(length, 4) + " m");
}

/// A per-wheel value: `key` for every wheel, or `list_key` with one value per wheel (not both).
std::vector<double> per_wheel(Reader& v, const std::string& key, const std::string& list_key,
                              const input::Use& use, std::size_t wheels) {
  if (v.has(key) && v.has(list_key))
    throw InputError(v.where(list_key) + "keys 'vehicle." + key + "', 'vehicle." + list_key +
                     "': give either one value for every wheel or one list, not both");
  if (!v.has(list_key)) {
    const double x = v.real(key, use);
    return std::vector<double>(wheels, x);
  }
  input::Use list_use;
  if (!use.doc.empty()) list_use.doc = use.doc + ", one per wheel";
  std::vector<double> xs = v.reals(list_key, list_use);
  if (xs.size() != wheels)
    throw InputError(v.where(list_key) + "key 'vehicle." + list_key + "': " + std::to_string(xs.size()) +
                     " values for " + std::to_string(wheels) +
                     " wheels (wheel 0 and one per entry of vehicle.spacings)");
  return xs;
}

void read_wheelsets(Reader& v, Scenario& s) {
  std::vector<double> spacings = v.reals("spacings");
  for (std::size_t i = 1; i < spacings.size(); ++i)
    if (!(spacings[i] > spacings[i - 1]))
      throw InputError(v.where("spacings") + "key 'vehicle.spacings': " + io::number_text(spacings[i], 4) +
                       " m after " + io::number_text(spacings[i - 1], 4) +
                       " m; the distances behind the first wheel must increase strictly");
  const std::size_t n = spacings.size() + 1;
  s.wheel_offsets = {0.0};
  s.wheel_offsets.insert(s.wheel_offsets.end(), spacings.begin(), spacings.end());
  s.wheel_masses = per_wheel(v, "mass", "masses", {}, n);
  const bool gravity = v.flag("gravity");
  input::Use load;
  if (gravity) {
    load.fallback = 0.0;
    load.doc = "load carried besides the wheelset's own weight m g (downward)";
  } else {
    load.required = true;
  }
  s.wheel_loads = per_wheel(v, "static_load", "static_loads", load, n);
  if (gravity)
    for (std::size_t i = 0; i < n; ++i) s.wheel_loads[i] += s.wheel_masses[i] * vehicle::gravity;
  check_vehicle_fits(v, s, s.wheel_offsets.back());
  s.vehicle_mass = *std::min_element(s.wheel_masses.begin(), s.wheel_masses.end());
  s.static_load = *std::max_element(s.wheel_loads.begin(), s.wheel_loads.end());
}

void read_half_car(Reader& v, Scenario& s) {
  vehicle::HalfCarParameters& p = s.half_car;
  p.body_mass = v.real("body_mass");
  p.body_pitch_inertia = v.real("body_pitch_inertia");
  p.bogie_mass = v.real("bogie_mass");
  p.bogie_pitch_inertia = v.real("bogie_pitch_inertia");
  p.wheelset_mass = v.real("wheelset_mass");
  p.primary_stiffness = v.real("primary_stiffness");
  p.primary_damping = v.real("primary_damping");
  p.secondary_stiffness = v.real("secondary_stiffness");
  p.secondary_damping = v.real("secondary_damping");
  p.half_bogie_spacing = v.real("half_bogie_spacing");
  p.half_wheelbase = v.real("half_wheelbase");
  p.body_cg_offset = v.real("body_cg_offset");
  if (!(std::abs(p.body_cg_offset) < p.half_bogie_spacing))
    throw InputError(v.where("body_cg_offset") +
                     "key 'vehicle.body_cg_offset': " + io::number_text(p.body_cg_offset, 4) +
                     " m puts the body's centre of gravity outside its bogies; allowed: |offset| < "
                     "half_bogie_spacing = " +
                     io::number_text(p.half_bogie_spacing, 4) + " m");
  if (!(p.half_wheelbase < p.half_bogie_spacing))
    throw InputError(
        v.where("half_wheelbase") + "key 'vehicle.half_wheelbase': " + io::number_text(p.half_wheelbase, 4) +
        " m is not shorter than half_bogie_spacing = " + io::number_text(p.half_bogie_spacing, 4) +
        " m; the two bogies would overlap");
  const vehicle::HalfCar car(p, s.speed, s.start_position);
  check_vehicle_fits(v, s, car.wheel_offset(3));
  s.vehicle_mass = p.wheelset_mass;
  const auto loads = vehicle::static_wheel_loads(car);
  s.static_load = *std::max_element(loads.begin(), loads.end());
}

void read_sprung_mass(Reader& v, Scenario& s) {
  vehicle::SprungMassParameters& p = s.sprung_mass;
  p.mass = v.real("mass");
  p.stiffness = v.real("stiffness");
  p.damping = v.real("damping");
  p.wheel_mass = v.real("wheel_mass", input::Use().or_else(p.mass / 100.0));
  s.vehicle_mass = p.wheel_mass;
  s.static_load = (p.mass + p.wheel_mass) * vehicle::gravity;
}

/// [vehicle] ramp (s): only read (and recorded) when given, so scenarios without it keep their hash.
void read_ramp(Reader& v, Scenario& s) {
  if (v.has("ramp")) s.ramp = v.real("ramp", input::Use().or_else(0.0));
}

/// [[vehicle.forces]] of a moving_force vehicle, each with its time function (vehicle/force_signal.hpp).
void read_forces(Reader& v, Scenario& s) {
  nlohmann::json resolved = nlohmann::json::array();
  for (auto& f : v.tables("forces")) {
    ForceChoice c;
    c.offset = f.real("offset");
    const std::string kind = f.word("signal");
    f.select(kind);
    auto& sig = c.signal;
    // A key of another signal (magnitude is every signal's but the file's: the finish refuses it).
    auto refuse_others = [&]() {
      if (const auto other = f.foreign_key({"harmonic", "step", "half_sine", "file"}, {"magnitude"}))
        throw InputError(f.where(other->second) + "key '" + f.path(other->second) +
                         "' belongs to signal = \"" + other->first + "\", not to signal = \"" + kind +
                         "\"; remove it or change the signal");
    };
    if (kind == "file") {
      refuse_others();
      sig.kind = vehicle::ForceSignal::Kind::samples;
      const std::string name = f.text("file");
      const auto path = s.file.parent_path() / name;
      if (!std::filesystem::is_regular_file(path))
        throw InputError(f.where("file") + "key '" + f.path("file") + "': cannot read '" + path.string() +
                         "' (no such file; the path is relative to the scenario file)");
      auto cols = input::read_numeric_csv(path, {"time_s", "force_N"}, {}, "force signal");
      sig.time = cols["time_s"];
      sig.force = cols["force_N"];
      sig.scale = f.real("scale");
      f.resolved["file_hash"] = io::fnv1a64_file_hex(path);
    } else {
      sig.magnitude = f.real("magnitude");
      if (kind == "constant") {
        refuse_others();
        sig.kind = vehicle::ForceSignal::Kind::constant;
      } else if (kind == "harmonic") {
        refuse_others();
        sig.kind = vehicle::ForceSignal::Kind::harmonic;
        sig.amplitude = f.real("amplitude");
        sig.frequency = f.real("frequency");
        sig.phase = f.real("phase");
      } else if (kind == "step") {
        refuse_others();
        sig.kind = vehicle::ForceSignal::Kind::step;
        sig.start = f.real("start");
      } else {
        refuse_others();
        sig.kind = vehicle::ForceSignal::Kind::half_sine;
        sig.start = f.real("start");
        sig.duration = f.real("duration");
      }
    }
    f.finish();
    resolved.push_back(f.resolved);
    s.forces.push_back(std::move(c));
  }
  if (s.forces.empty())
    throw InputError(
        v.where_table() +
        "key 'vehicle.forces': a moving_force vehicle needs at least one [[vehicle.forces]] table "
        "(magnitude, and offset, signal as needed)");
  v.resolved["forces"] = resolved;
}

void read_vehicle(Reader& root, Scenario& s) {
  if (!root.has("vehicle")) {
    s.vehicle_type = vehicle::VehicleType::none;  // a free vibration ([initial] must give the state)
    return;
  }
  auto v = root.table("vehicle", input::Use().needed());
  const std::string type = v->word("type");
  v->select(type);
  if (type == "wheelset") {
    // The seed's wheelset: keys and their order unchanged (the resolved scenario and its hash too).
    s.vehicle_type = vehicle::VehicleType::wheelset;
    s.vehicle_mass = v->real("mass");
    s.static_load = v->real("static_load");
    s.speed = v->real("speed");
    s.start_position = v->real("start_position");
    check_start_position(*v, s);
    read_ramp(*v, s);
    v->finish();
    root.resolved["vehicle"] = v->resolved;
    return;
  }
  if (type == "moving_force") {
    s.vehicle_type = vehicle::VehicleType::moving_force;
    s.speed = v->real("speed");
    s.start_position = v->real("start_position");
    read_ramp(*v, s);
    read_forces(*v, s);
    v->finish();
    root.resolved["vehicle"] = v->resolved;
    return;
  }
  s.vehicle_type = type == "wheelsets"  ? vehicle::VehicleType::wheelsets
                   : type == "half_car" ? vehicle::VehicleType::half_car
                                        : vehicle::VehicleType::sprung_mass;
  s.speed = v->real("speed");
  s.start_position = v->real("start_position");
  check_start_position(*v, s);
  read_ramp(*v, s);
  if (s.vehicle_type == vehicle::VehicleType::wheelsets)
    read_wheelsets(*v, s);
  else if (s.vehicle_type == vehicle::VehicleType::half_car)
    read_half_car(*v, s);
  else
    read_sprung_mass(*v, s);
  v->finish();
  root.resolved["vehicle"] = v->resolved;
}

void read_contact(Reader& root, Scenario& s) {
  Reader r = root.table_or_empty("contact");
  const std::string law = r.word("law");
  r.select(law);
  if (law == "linear") {
    s.contact.kind = contact::ContactKind::linear;
    s.contact.coefficient = r.real("stiffness");
  } else {
    s.contact.kind = contact::ContactKind::hertz;
    s.contact.coefficient = r.real("coefficient");
  }
  r.finish();
  root.resolved["contact"] = r.resolved;
}

// [integrator] scheme and its own parameters; a parameter of another scheme is refused.
void read_scheme(Reader& r, Scenario& s) {
  const std::string scheme = r.word("scheme");
  r.select(scheme);
  if (const auto other = r.foreign_key({"newmark", "hht", "generalized_alpha", "zhai"})) {
    const auto& [name, k] = *other;
    throw InputError(r.where(k) + "key 'integrator." + k + "' belongs to scheme = \"" + name +
                     "\", not to the chosen scheme = \"" + scheme + "\"; remove it or set scheme = \"" +
                     name + "\"");
  }
  if (scheme == "newmark") {
    s.beta = r.real("beta");
    s.gamma = r.real("gamma");
    if (!(s.gamma >= 0.5 && 2.0 * s.beta >= s.gamma))
      throw InputError(
          r.where("beta") + "keys 'integrator.beta', 'integrator.gamma': beta = " +
          io::number_text(s.beta, 4) + ", gamma = " + io::number_text(s.gamma, 4) +
          " is only conditionally stable; trackdyn needs 2 beta >= gamma >= 1/2 (e.g. 0.25, 0.5)");
    s.scheme = integrator::newmark(s.beta, s.gamma);
  } else if (scheme == "hht") {
    s.scheme = integrator::hht(r.real("alpha"));
  } else if (scheme == "generalized_alpha") {
    s.scheme = integrator::generalized_alpha(r.real("rho_inf"));
  } else {
    const double psi = r.real("zhai_psi");
    const double phi = r.real("zhai_phi");
    try {
      s.scheme = integrator::zhai(psi, phi);
    } catch (const std::invalid_argument&) {
      throw InputError(
          r.where(r.has("zhai_psi") ? "zhai_psi" : "zhai_phi") +
          "keys 'integrator.zhai_psi', 'integrator.zhai_phi': psi = " + io::number_text(psi, 4) +
          ", phi = " + io::number_text(phi, 4) +
          " is unstable for every time step (with phi = 0.5 it needs psi >= 0.5; usual: 0.5, 0.5)");
    }
  }
  // beta, gamma stay Newmark's (the fast engine's); the other schemes carry theirs in s.scheme.
}

void read_integrator(Reader& root, Scenario& s, double cut_on) {
  Reader r = root.table_or_empty("integrator");
  read_scheme(r, s);
  s.dt = r.real("time_step");
  s.time_step_where = r.where("time_step") + "key 'integrator.time_step': ";
  // Wheels stay on the rail (the run ends when the leading one reaches the end); point forces may
  // leave it. Standing loads and free vibrations have no travel time: their duration is required.
  const bool wheels = has_wheels(s);
  const bool travels = s.speed > 0.0 && s.start_position < s.length;
  const double travel = travels ? (s.length - s.start_position) / s.speed : inf;
  input::Use duration;
  if (travels)
    duration.fallback = travel;
  else
    duration =
        input::Use().needed().described("simulated time (required: the loads do not travel to the rail end)");
  s.duration = r.real("duration", duration);
  s.rtol = r.real("tolerance");
  s.max_iterations = static_cast<int>(r.integer("max_iterations"));
  s.full_newton = r.word("newton") == "full";
  s.sparse_solver = r.word("linear_solver") == "sparse";
  // Full Newton (the tangent refactorised every iteration) exists on the fast engine only; the
  // general engine (a discrete track, or a scheme other than Newmark) iterates with its fixed
  // matrix, so the key would do nothing there.
  const bool general =
      s.foundation == FoundationType::discrete || s.scheme.kind != integrator::SchemeKind::newmark;
  if (s.full_newton && general)
    throw InputError(
        r.where("newton") +
        "key 'integrator.newton' = \"full\": full Newton runs only for Newmark on a "
        "continuous or nodal foundation; " +
        (s.foundation == FoundationType::discrete ? std::string("a discrete track")
                                                  : std::string("this scheme")) +
        " runs on the general engine, which iterates with a fixed matrix (modified Newton): remove "
        "the key or set \"modified\"");
  s.max_deflection = r.real("max_deflection");
  r.finish();
  if (wheels && s.duration > travel * (1.0 + 1e-9))
    throw InputError(r.where("duration") + "key 'integrator.duration': " + io::number_text(s.duration, 4) +
                     " s would run the wheel past the rail end (it arrives at " + io::number_text(travel, 4) +
                     " s)");
  // Accuracy limits the integrator can state (see time_step_limits in scenario.hpp).
  const std::vector<TimeStepLimit> limits = time_step_limits(s, cut_on);
  const auto tightest = std::min_element(limits.begin(), limits.end(),
                                         [](const auto& a, const auto& b) { return a.dt_max < b.dt_max; });
  if (tightest != limits.end() && s.dt > tightest->dt_max)
    throw InputError(r.where("time_step") + "key 'integrator.time_step': " + io::number_text(s.dt, 4) +
                     " s is larger than the accuracy limit " + io::number_text(tightest->dt_max, 4) + " s (" +
                     tightest->reason + "); use time_step <= " + io::number_text(tightest->dt_max, 4));
  const double steps = std::round(s.duration / s.dt);
  s.steps = static_cast<std::size_t>(steps);
  root.resolved["integrator"] = r.resolved;
}

/// [output] format and sample_rate (recorder/table_output.hpp, recorder/anti_alias.hpp), read only
/// when given: a scenario without them keeps its resolved form and hash.
void read_output_rate_and_format(Reader& r, Scenario& s) {
  s.output_format = recorder::FileFormat::csv;
  if (r.has("format"))
    s.output_format = r.word("format") == "npy" ? recorder::FileFormat::npy : recorder::FileFormat::csv;
  s.sample_rate = 0.0;
  s.sample_decimation = 1;
  if (!r.has("sample_rate")) return;
  const double step_rate = 1.0 / s.dt;
  constexpr double max_decimation = 1000.0;  // the filter has about 38 x decimation taps
  const double rate =
      r.real("sample_rate", input::Use{}.at_least(step_rate / max_decimation).at_most(step_rate));
  const std::string at = r.where("sample_rate") + "key '" + r.path("sample_rate") + "': ";
  if (r.has("record_every") && s.record_every != 1)
    throw InputError(at +
                     "give either record_every (every n-th step, unfiltered) or sample_rate (anti-alias "
                     "filtered), not both; remove one of them");
  const double n = step_rate / rate;
  const double whole = std::round(n);
  if (std::abs(n - whole) > 1e-9 * n) {
    const double below = step_rate / std::ceil(n), above = step_rate / std::floor(n);
    throw InputError(at + io::number_text(rate, 6) +
                     " Hz is not the step rate 1/time_step = " + io::number_text(step_rate, 6) +
                     " Hz divided by a whole number; allowed: " + io::number_text(step_rate, 6) +
                     "/n Hz, e.g. " + io::number_text(below, 6) + " or " + io::number_text(above, 6) + " Hz");
  }
  s.sample_rate = rate;
  s.sample_decimation = static_cast<std::size_t>(whole);
}

void read_output(Reader& root, Scenario& s) {
  Reader r = root.table_or_empty("output");
  s.probes.clear();
  nlohmann::json probes = nlohmann::json::array();
  std::set<std::string> names;
  for (auto& p : r.tables("probes")) {
    Probe pr;
    pr.name = p.text("name");
    pr.position = p.real("position");
    if (pr.position < 0.0 || pr.position > s.length)
      throw InputError(p.where("position") + "key '" + p.path("position") +
                       "': " + io::number_text(pr.position, 4) + " m is outside the rail [0, " +
                       io::number_text(s.length, 4) + "] m");
    if (!names.insert(pr.name).second)
      throw InputError(p.where("name") + "key '" + p.path("name") + "': probe name \"" + pr.name +
                       "\" is used twice");
    p.finish();
    probes.push_back(p.resolved);
    s.probes.push_back(pr);
  }
  r.resolved["probes"] = probes;
  s.record_every = static_cast<std::size_t>(r.integer("record_every"));
  s.foundation_forces = r.flag("foundation_forces");
  s.foundation_every = static_cast<std::size_t>(r.integer("foundation_every"));
  read_output_rate_and_format(r, s);
  s.summary_windows = {};
  if (auto w = r.table("summary")) {
    auto& sw = s.summary_windows;
    sw.contact_half_width = w->real("contact_window");
    sw.passage_half_width = w->real("passage_window");
    sw.entry_fraction = w->real("entry_fraction");
    sw.exit_fraction = w->real("exit_fraction");
    if (sw.exit_fraction < sw.entry_fraction)
      throw InputError(w->where("exit_fraction") + "key '" + w->path("exit_fraction") +
                       "': " + io::number_text(sw.exit_fraction, 4) +
                       " starts the exit window before the entry window ends (" +
                       io::number_text(sw.entry_fraction, 4) + "); allowed: exit_fraction >= entry_fraction");
    w->finish();
    r.resolved["summary"] = w->resolved;
  }
  r.finish();
  root.resolved["output"] = r.resolved;
}

/// [irregularity]: a random profile from a spectrum, or a measured file, plus defects. Absent:
/// smooth (nothing is added to the resolved scenario, so smooth runs keep their hash).
void read_irregularity(Reader& root, Scenario& s) {
  auto t = root.table("irregularity");
  if (!t) return;
  if (!has_wheels(s))
    throw InputError(
        t->where_table() +
        "key 'irregularity': an irregularity acts at the wheels' contacts, and this vehicle has no "
        "wheels (moving forces ride on the rail); remove [irregularity] or use a wheeled vehicle");
  auto model = std::make_shared<irregularity::Model>();
  const double step_travel = s.speed * s.dt;  // m the wheel moves per time step
  const double path_end = s.start_position + s.speed * s.duration;
  if (t->has("spectrum") && t->has("file"))
    throw InputError(t->where("file") +
                     "keys 'irregularity.spectrum', 'irregularity.file': give either a spectrum (a random "
                     "profile) or a measured file, not both");
  double band_lo = 0.0;  // shortest wavelength of the profile, m (0: no profile)
  if (t->has("spectrum")) {
    t->select("spectrum");
    const auto sp = irregularity::spectrum(t->word("spectrum"));
    band_lo = sp.lambda_min;
    irregularity::RandomOptions o;
    o.seed = static_cast<std::uint64_t>(t->integer("seed"));
    const input::Use band = input::Use().at_least(sp.lambda_min).at_most(sp.lambda_max);
    input::Use lo = band, hi = band;
    lo.fallback = sp.lambda_min;
    hi.fallback = sp.lambda_max;
    o.lambda_min = t->real("wavelength_min", lo);
    o.lambda_max = t->real("wavelength_max", hi);
    o.harmonics = static_cast<std::size_t>(t->integer("harmonics"));
    o.scale = t->real("scale");
    o.x_start = 0.0;
    o.x_end = s.length;
    if (!(o.lambda_max > o.lambda_min))
      throw InputError(t->where("wavelength_max") +
                       "key 'irregularity.wavelength_max': " + io::number_text(o.lambda_max, 4) +
                       " m is not longer than wavelength_min = " + io::number_text(o.lambda_min, 4) + " m");
    model->profile = irregularity::random_profile(sp, o);
  } else if (t->has("file")) {
    t->select("file");
    const std::string name = t->text("file");
    const std::filesystem::path file = s.file.parent_path() / name;
    const bool filter = t->has("wavelength_min") || t->has("wavelength_max");
    const double lo = t->real("wavelength_min");
    const double hi = t->real("wavelength_max");
    if (filter && !(hi > lo && lo > 0.0))
      throw InputError(
          t->where("wavelength_max") +
          "keys 'irregularity.wavelength_min', "
          "'irregularity.wavelength_max': the band-pass needs 0 < wavelength_min < wavelength_max, "
          "found " +
          io::number_text(lo, 4) + " and " + io::number_text(hi, 4) + " m");
    if (!std::filesystem::exists(file))
      throw InputError(t->where("file") + "key 'irregularity.file': cannot read '" + file.string() +
                       "' (no such file; the path is relative to the scenario file)");
    if (!std::filesystem::is_regular_file(file) ||
        std::filesystem::file_size(file) > (std::uintmax_t{1} << 30))
      throw InputError(t->where("file") + "key 'irregularity.file': '" + file.string() +
                       "' is not a regular file of at most 1 GiB (a CSV x_m,irregularity_m)");
    model->profile = irregularity::read_measured(file, filter ? lo : 0.0, filter ? hi : 0.0);
    if (filter) band_lo = lo;
    const auto& p = model->profile;
    if (p.x0 > s.start_position + 1e-9 || p.x_end() < path_end - 1e-9)
      throw InputError(t->where("file") + "key 'irregularity.file': '" + name +
                       "' covers x = " + io::number_text(p.x0, 4) + " ... " + io::number_text(p.x_end(), 4) +
                       " m, but the wheel runs over " + io::number_text(s.start_position, 4) + " ... " +
                       io::number_text(path_end, 4) + " m; the file must cover the whole path");
    t->resolved["file_hash"] = io::fnv1a64_file_hex(file);
  }
  if (!model->profile.r.empty()) {
    model->taper_start = s.start_position;
    model->taper_length = t->real("taper_length", input::Use().at_most(s.length));
  }
  if (band_lo > 0.0 && band_lo < 20.0 * step_travel)
    throw InputError(
        t->where("wavelength_min") + "key 'irregularity.wavelength_min': " + io::number_text(band_lo, 4) +
        " m is crossed in fewer than 20 time steps (the wheel moves " + io::number_text(step_travel, 4) +
        " m per step); use wavelength_min >= " + io::number_text(20.0 * step_travel, 4) +
        " m or a smaller time_step");
  nlohmann::json defects = nlohmann::json::array();
  for (auto& d : t->tables("defects")) {
    const std::string type = d.word("type");
    d.select(type);
    irregularity::Defect def;
    std::string length_key = "length";
    if (type == "wheel_flat") {
      const double radius = d.real("wheel_radius");
      const double flat = d.real("length", input::Use().at_most(0.5 * radius));
      const double first = d.real("first_contact", input::Use().or_else(M_PI * radius));
      const auto wheel = static_cast<std::size_t>(d.integer("wheel"));
      def = irregularity::wheel_flat(flat, radius, first, wheel);
      d.finish();
    } else {
      def.type = type == "cosine_dip" ? irregularity::Defect::Type::cosine_dip
                                      : irregularity::Defect::Type::dipped_joint;
      def.depth = d.real("depth");
      if (type == "cosine_dip") {
        def.length = d.real("length");
      } else {
        length_key = "half_length";
        def.length = d.real("half_length");
      }
      def.position = d.real("position");
      if (def.position < 0.0 || def.position > s.length)
        throw InputError(d.where("position") + "key '" + d.path("position") +
                         "': " + io::number_text(def.position, 4) + " m is not on the rail [0, " +
                         io::number_text(s.length, 4) + "] m");
      d.finish();
    }
    const double resolved_length =
        type == "cosine_dip" ? def.length : (type == "wheel_flat" ? def.length : 2.0 * def.length);
    if (resolved_length < 10.0 * step_travel)
      throw InputError(d.where(length_key) + "key '" + d.path(length_key) + "': the defect (" +
                       io::number_text(resolved_length, 4) +
                       " m long) is crossed in fewer than 10 time steps (the wheel moves " +
                       io::number_text(step_travel, 4) + " m per step); use a smaller time_step");
    model->defects.push_back(def);
    if (type == "wheel_flat") d.resolved["depth"] = def.depth;
    defects.push_back(d.resolved);
  }
  t->resolved["defects"] = defects;
  t->finish();
  if (!model->empty()) s.irregularity = model;
  root.resolved["irregularity"] = t->resolved;
}

/// The track's cut-on frequency; a failing K* is a plugin error placed at the law's key.
/// [initial]: the state at t = 0 (rest, static equilibrium, or given rail fields). Without the
/// table: rest for the wheeled vehicles (today's start: nothing changes in their resolved scenario),
/// the static equilibrium for point forces that act at t = 0 (else rest), and a scenario without a
/// vehicle must give its fields (a free vibration).
void read_initial(Reader& root, Scenario& s) {
  bool loaded = false;
  for (const auto& f : s.forces)
    loaded = loaded || vehicle::ramp_factor(s.ramp, 0.0) * f.signal.at(0.0) != 0.0;
  const bool none = s.vehicle_type == vehicle::VehicleType::none;
  const std::string fallback =
      s.vehicle_type == vehicle::VehicleType::moving_force && loaded ? "static" : "rest";
  auto state_of = [](const std::string& w) {
    return w == "static"  ? InitialChoice::State::static_equilibrium
           : w == "given" ? InitialChoice::State::given
                          : InitialChoice::State::rest;
  };
  auto t = root.table("initial");
  if (!t) {
    if (none)
      throw InputError(
          root.where_table() +
          "a scenario without [vehicle] is a free vibration: give its state at t = 0 in [initial] "
          "(state = \"given\" with shape = \"sine\" or a file), or add a [vehicle]");
    s.initial.state = state_of(fallback);
    if (s.vehicle_type == vehicle::VehicleType::moving_force)
      root.resolved["initial"] = {{"state", fallback}};
    return;
  }
  const std::string state = t->word("state", input::Use().or_word(none ? std::string("given") : fallback));
  s.initial.state = state_of(state);
  if (state != "given") {
    for (const char* given : {"sine", "file"})
      for (const auto& k : t->keys_of(given))
        if (t->has(k))
          throw InputError(t->where(k) + "key 'initial." + k +
                           "' gives initial fields; it needs state = \"given\"");
    t->finish();
    root.resolved["initial"] = t->resolved;
    return;
  }
  if (s.foundation == FoundationType::discrete)
    throw InputError(
        t->where("state") +
        "key 'initial.state': given initial fields are for a continuous or nodal foundation (the "
        "sleepers' and blocks' state of a discrete track would be undefined); use state = \"static\"");
  if (t->has("shape") == t->has("file"))
    throw InputError(
        t->where_table() +
        "keys 'initial.shape', 'initial.file': state = \"given\" needs exactly one of shape = "
        "\"sine\" (w = amplitude sin(n pi x / L)) or file = \"FIELDS.csv\" (x_m,deflection_m[,slope_rad]"
        "[,velocity_m_per_s])");
  if (t->has("shape")) {
    t->select("sine");
    t->word("shape");
    s.initial.sine = true;
    s.initial.amplitude = t->real("amplitude");
    s.initial.half_waves = static_cast<int>(t->integer("half_waves"));
    s.initial.velocity_amplitude = t->real("velocity_amplitude");
    t->finish();
  } else {
    t->select("file");
    const std::string name = t->text("file");
    const auto path = s.file.parent_path() / name;
    if (!std::filesystem::is_regular_file(path))
      throw InputError(t->where("file") + "key 'initial.file': cannot read '" + path.string() +
                       "' (no such file; the path is relative to the scenario file)");
    auto cols = input::read_numeric_csv(path, {"x_m", "deflection_m"}, {"slope_rad", "velocity_m_per_s"},
                                        "initial fields", 3);
    s.initial.x = cols["x_m"];
    s.initial.deflection = cols["deflection_m"];
    if (cols.count("slope_rad")) s.initial.slope = cols["slope_rad"];
    if (cols.count("velocity_m_per_s")) s.initial.velocity = cols["velocity_m_per_s"];
    const double eps = 1e-9 * std::max(1.0, s.length);
    if (s.initial.x.front() > eps || s.initial.x.back() < s.length - eps)
      throw InputError(t->where("file") + "key 'initial.file': '" + name +
                       "' covers x = " + io::number_text(s.initial.x.front(), 4) + " ... " +
                       io::number_text(s.initial.x.back(), 4) +
                       " m; the initial fields must cover the whole rail [0, " +
                       io::number_text(s.length, 4) + "] m");
    t->resolved["file_hash"] = io::fnv1a64_file_hex(path);
    t->finish();
  }
  root.resolved["initial"] = t->resolved;
}

/// The cut-on frequencies along the track (Hz, the distinct ones: the base foundation, its zones
/// and the nodes of its tapers); a failing K* is a plugin error placed at the law's key.
std::vector<double> cut_on_frequencies_at(const Scenario& s) {
  std::vector<double> out;
  auto add = [&](double f) {
    if (f > 0.0 && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  };
  try {
    add(cut_on_frequency(s));
  } catch (const plugin::PluginError& e) {
    throw plugin::PluginError(s.law_where + e.what());
  }
  if (!s.winkler_zones.empty()) {
    const track::FoundationProfile profile{s.winkler_stiffness, s.winkler_damping, s.winkler_zones, s.length};
    const auto mesh = track::Mesh::uniform(s.length, s.element_size);
    for (std::size_t i = 0; i < mesh.nodes(); ++i) {
      double k = 0.0, c = 0.0;
      profile.at(mesh.node_position(i), k, c);
      if (k > 0.0 && s.mass_per_length > 0.0) add(std::sqrt(k / s.mass_per_length) / (2.0 * M_PI));
    }
  }
  for (const auto& st : s.nodal_stretches) {
    if (st.law == s.law_instance) continue;
    try {
      add(cut_on_frequency(*st.law, s.mass_per_length));
    } catch (const plugin::PluginError& e) {
      throw plugin::PluginError(st.where + e.what());
    }
  }
  return out;
}

/// The moving contact excites the track at the mesh-passing frequency v/h (the load moves from
/// node to node); near the cut-on frequency the track's resonance amplifies that mesh artefact
/// more than twice, so the scenario is refused (see mesh_passing_band in scenario.hpp). Every
/// foundation along the track (zones) is checked.
void check_mesh_passing_at(Reader& root, const Scenario& s, double cut_on) {
  if (!(cut_on > 0.0)) return;
  const double h = element_length(s);
  const double fp = s.speed / h;
  if (fp <= mesh_passing_band.lower * cut_on || fp >= mesh_passing_band.upper * cut_on) return;
  auto t = root.table("track");
  throw InputError(
      t->where("element_size") +
      "key 'track.element_size': the mesh-passing frequency v/h = " + io::number_text(fp, 4) + " Hz (speed " +
      io::number_text(s.speed, 4) + " m/s, element " + io::number_text(h, 4) +
      " m) is too close to the track's cut-on frequency f0 = " + io::number_text(cut_on, 4) +
      " Hz (rail mass on its foundation): its resonance would amplify the load's node-to-node "
      "ripple 1/|1 - (v/(h f0))^2| = " +
      io::number_text(1.0 / std::abs(1.0 - (fp / cut_on) * (fp / cut_on)), 4) +
      " times (allowed: <= 2, v/h outside (0.707, 1.225) f0); use element_size <= v/(1.225 f0) = " +
      io::number_text(s.speed / (mesh_passing_band.upper * cut_on), 4) + " m");
}

void check_mesh_passing(Reader& root, const Scenario& s, const std::vector<double>& cut_ons) {
  for (const double cut_on : cut_ons) check_mesh_passing_at(root, s, cut_on);
}

Scenario read_scenario(Reader& root, const std::filesystem::path& file, const plugin::Registry& registry,
                       const std::string& variant) {
  Scenario s;
  s.file = file;
  s.name = variant;
  root.consume("variants");
  root.consume("sweep");
  if (!variant.empty()) {
    root.select("variant");
    root.consume("name");
  }
  root.text("description");
  read_track(root, s);
  read_foundation(root, s, registry);
  read_vehicle(root, s);
  const auto cut_ons = cut_on_frequencies_at(s);
  check_mesh_passing(root, s, cut_ons);
  read_contact(root, s);
  read_integrator(root, s, cut_ons.empty() ? 0.0 : *std::max_element(cut_ons.begin(), cut_ons.end()));
  read_irregularity(root, s);
  read_initial(root, s);
  read_output(root, s);
  root.finish();
  s.resolved = root.resolved;
  s.units = root.units();
  return s;
}

const toml::table& variant_table(const toml::table& doc, std::size_t i) {
  return *(*doc.get("variants")->as_array())[i].as_table();
}

}  // namespace

double element_length(const Scenario& s) {
  return s.length / std::max(1.0, std::round(s.length / s.element_size));
}

std::size_t Scenario::DiscreteTrack::sleepers(double rail_length) const {
  if (first_sleeper > rail_length) return 0;
  return static_cast<std::size_t>(std::floor((rail_length - first_sleeper) / spacing + 1e-9)) + 1;
}

double cut_on_frequency(const Scenario& s) {
  if (!(s.mass_per_length > 0.0)) return 0.0;
  if (s.foundation == FoundationType::continuous)
    return s.winkler_stiffness > 0.0 ? std::sqrt(s.winkler_stiffness / s.mass_per_length) / (2.0 * M_PI)
                                     : 0.0;
  if (!s.law_instance) return 0.0;
  return cut_on_frequency(*s.law_instance, s.mass_per_length);
}

double cut_on_frequency(const plugin::LawInstance& law, double mass_per_length) {
  if (!(mass_per_length > 0.0) || !law.law().has_complex_stiffness()) return 0.0;
  const auto frequency = [&](double k) {
    return k > 0.0 ? std::sqrt(k / mass_per_length) / (2.0 * M_PI) : 0.0;
  };
  // Fixed point f = sqrt(Re K*(2 pi f) / m) / 2 pi, from the static stiffness: a viscoelastic
  // stiffness rises slowly with frequency, so this converges in a few iterations.
  double f = frequency(law.complex_stiffness(0.0, 0.0, 1.0)->real());
  for (int i = 0; i < 50 && f > 0.0; ++i) {
    const double next = frequency(law.complex_stiffness(2.0 * M_PI * f, 0.0, 1.0)->real());
    const bool converged = std::abs(next - f) <= 1e-9 * f;
    f = next;
    if (converged) break;
  }
  return f;
}

bool has_wheels(const Scenario& s) {
  return s.vehicle_type != vehicle::VehicleType::moving_force && s.vehicle_type != vehicle::VehicleType::none;
}

std::vector<TimeStepLimit> time_step_limits(const Scenario& s, double cut_on) {
  std::vector<TimeStepLimit> out;
  const double h = element_length(s);
  if (s.speed > 0.0)
    out.push_back({h / (4.0 * s.speed), std::string(has_wheels(s) ? "the wheel" : "a moving force") +
                                            " must cross at most h/4 = " + io::number_text(h / 4, 4) +
                                            " m per step"});
  if (!has_wheels(s)) {
    if (cut_on > 0.0)
      out.push_back({1.0 / (20.0 * cut_on), "20 steps per period of the track's cut-on frequency " +
                                                io::number_text(cut_on, 4) + " Hz"});
    return out;
  }
  // Linearised contact stiffness: the spring itself, or Hertz dF/d(delta) at the static load,
  // 1.5 C^(2/3) P^(1/3).
  double k_contact = 0.0;
  if (s.contact.kind == contact::ContactKind::linear)
    k_contact = s.contact.coefficient;
  else if (s.static_load > 0.0)
    k_contact = 1.5 * std::cbrt(s.contact.coefficient * s.contact.coefficient * s.static_load);
  if (k_contact > 0.0)
    out.push_back({2.0 * M_PI * std::sqrt(s.vehicle_mass / k_contact) / 20.0,
                   s.contact.kind == contact::ContactKind::linear
                       ? "20 steps per wheel-on-contact-spring period"
                       : "20 steps per wheel-on-contact-spring period, Hertz stiffness at the static load " +
                             io::number_text(k_contact, 4) + " N/m"});
  if (cut_on > 0.0)
    out.push_back({1.0 / (20.0 * cut_on), "20 steps per period of the track's cut-on frequency " +
                                              io::number_text(cut_on, 4) + " Hz"});
  return out;
}

std::string Scenario::hash() const { return io::fnv1a64_hex(resolved.dump()); }

std::vector<std::string> variant_names(const toml::table& doc, const std::filesystem::path& file) {
  const std::string f = file.string();
  std::vector<std::string> names;
  const toml::node* variants = doc.get("variants");
  if (variants == nullptr) return names;
  const toml::array* arr = variants->as_array();
  if (arr == nullptr || arr->empty())
    throw InputError(where(*variants, f) + "key 'variants': expected [[variants]] tables, each with a name");
  std::size_t i = 0;
  for (const auto& item : *arr) {
    const toml::table* vt = item.as_table();
    const std::string key = "variants[" + std::to_string(i) + "]";
    if (vt == nullptr) throw InputError(where(item, f) + "key '" + key + "': expected a table");
    const toml::node* nn = vt->get("name");
    if (nn == nullptr)
      throw InputError(where(*vt, f) + "key '" + key +
                       ".name': missing; every variant needs a name (its result folder)");
    if (const toml::node* sw = vt->get("sweep"))
      throw InputError(where(*sw, f) + "key '" + key +
                       ".sweep': a [sweep] belongs at the top level of the file, not in a variant");
    Reader name_reader({vt}, key, f, scenario_keys(), scenario_keys().root());
    name_reader.select("variant");
    const std::string name = name_reader.text("name");
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw InputError(where(*nn, f) + "key '" + key + ".name': \"" + name +
                       "\" is used by an earlier variant");
    names.push_back(name);
    ++i;
  }
  return names;
}

Scenario load_case(const toml::table& doc, const std::filesystem::path& file, const std::string& variant,
                   const toml::table& overrides, const plugin::Registry& registry) {
  const std::vector<std::string> names = variant_names(doc, file);
  std::vector<const toml::table*> layers{&overrides};
  if (!variant.empty()) {
    const auto it = std::find(names.begin(), names.end(), variant);
    if (it == names.end()) throw InputError(file.string() + ": no variant named \"" + variant + "\"");
    layers.push_back(&variant_table(doc, static_cast<std::size_t>(it - names.begin())));
  } else if (!names.empty()) {
    throw InputError(file.string() + ": the file has [[variants]]; name the variant of the case");
  }
  layers.push_back(&doc);
  Reader root(layers, "", file.string(), scenario_keys(), scenario_keys().root());
  return read_scenario(root, file, registry, variant);
}

Study load_study(const std::filesystem::path& file, const plugin::Registry& registry) {
  const std::string f = file.string();
  toml::table doc = parse_toml_file(file, "scenario");
  if (const toml::node* sw = doc.get("sweep"))
    throw InputError(where(*sw, f) +
                     "this file defines a [sweep] (a parameter study): run it with `trackdyn sweep " + f +
                     " --out DIR`");
  Study study;
  study.file = file;
  const std::vector<std::string> names = variant_names(doc, file);
  if (names.empty()) {
    Reader root({&doc}, "", f, scenario_keys(), scenario_keys().root());
    study.runs.push_back(read_scenario(root, file, registry, ""));
    return study;
  }
  study.has_variants = true;
  for (std::size_t i = 0; i < names.size(); ++i) {
    Reader root({&variant_table(doc, i), &doc}, "", f, scenario_keys(), scenario_keys().root());
    study.runs.push_back(read_scenario(root, file, registry, names[i]));
    study.runs.back().resolved["variant"] = names[i];
  }
  return study;
}

std::string describe_keys() { return input::keys_text(scenario_keys()); }

std::string keys_page() {
  return "# Input keys\n\n"
         "Generated from the key declarations (`core/scenario/scenario_keys.cpp`, `core/input/keys.hpp`) by\n"
         "`trackdyn scenario-keys --markdown > docs/keys.md`; a test fails when this page is stale. Units "
         "are SI;\n"
         "a key without a default is required; \"only for\" names the variants (the value of the table's "
         "type,\n"
         "scheme, signal, ... key) a key belongs to. A law's own parameters are declared by its plugin\n"
         "(`trackdyn plugins describe LAW`).\n\n" +
         input::keys_markdown(scenario_keys());
}

}  // namespace trackdyn::scenario
