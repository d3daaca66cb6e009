#include "lab/measured_table.hpp"

#include "input/csv_reader.hpp"
#include "input/input_error.hpp"
#include "io/text.hpp"
#include "lab/measured_columns.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

namespace trackdyn::lab {

namespace {

/// A condition (preload or amplitude) of one row and its nominal label: the measured value where a
/// column gives it, else the label, else the nominal column; the nominal is the label where there
/// is a measured value, else the nominal column.
std::pair<std::optional<double>, std::optional<double>> measured_over_label(std::optional<double> measured,
                                                                            std::optional<double> label,
                                                                            std::optional<double> nominal) {
  if (measured) return {measured, label ? label : nominal};
  if (label) return {label, nominal};
  return {nominal, nominal};
}

using input::InputError;
using Q = Quantity;
using D = Dimension;

// Columns the lab bench (`trackdyn lab`, table.csv) writes after the response columns: other
// definitions of stiffness and damping, kept for the reader's information and ignored here, so a
// simulated table can be fitted as it is. Matched as written, before any other reading.
const std::vector<std::string> kInformational{
    "loss_factor",           "k_abs_N_per_m2",           "c_energy_Ns_per_m2",     "k_secant_N_per_m2",
    "static_displacement_m", "displacement_amplitude_m", "force_amplitude_N",      "loop_energy_J",
    "model_k_eq_N_per_m2",   "model_c_eq_Ns_per_m2",     "sample_k_eq_N_per_m",    "sample_c_eq_Ns_per_m",
    "sample_k_abs_N_per_m",  "sample_c_energy_Ns_per_m", "sample_k_secant_N_per_m"};

std::string plain(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A recognised column of the header.
struct Column {
  std::size_t index = 0;
  std::string header;  // as written
  Quantity quantity{};
  Unit unit{};
  std::string unit_source;     // how the unit was found, for the conversions list
  bool declared = false;       // an explicit declaration: a bound warns instead of refusing
  char mode = 0;               // moduli: 'E', 'G' or 0
  std::size_t overridden = 0;  // rows outside a bound, kept because the unit is declared
};

std::string unquote(std::string s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return io::trim(s);
}

std::vector<std::string> unquoted(std::vector<std::string> cells) {
  for (auto& c : cells) c = unquote(std::move(c));
  return cells;
}

bool is_si(const Unit& u) { return u.factor == 1.0 && u.offset == 0.0; }

bool is_modulus(Quantity q) {
  return q == Q::storage_modulus || q == Q::loss_modulus || q == Q::complex_modulus;
}

// Plausible magnitudes (SI) of the condition and modulus columns: outside, the unit is most likely
// mixed up (`hint` says which, for the SI unit; for another unit the message asks about it).
struct Bound {
  double lower, upper;
  bool magnitude;  // |value| in [lower, upper] unless 0; else value in [lower, upper]
  const char* range;
  const char* hint;
};

std::optional<Bound> bound_of(Quantity q, Dimension d) {
  switch (q) {
    case Q::preload:
    case Q::nominal_preload:
      return Bound{10.0, 1e7, true,
                   "a static load on a rail pad or ERS sample lies in 10 N .. 10 MN (a wheel load is ~1e5 N)",
                   "is the column in kN or MN instead of N (convert: N = kN x 1000)?"};
    case Q::measured_preload:
      return Bound{0.0, 1e7, true, "a mean force on a sample lies below 10 MN",
                   "is the column in kN or MN instead of N (convert: N = kN x 1000)?"};
    case Q::amplitude:
    case Q::measured_amplitude:
    case Q::nominal_amplitude:
      if (d == D::force)
        return Bound{1.0, 1e7, true, "a force amplitude lies in 1 N .. 10 MN",
                     "is the column in kN instead of N (convert: N = kN x 1000)?"};
      return Bound{1e-9, 0.05, true, "a displacement amplitude of a resilient component lies in 1 nm .. 5 cm",
                   "is the column in mm instead of m (convert: m = mm x 0.001)?"};
    case Q::temperature:
      return Bound{-100.0, 200.0, false, "a lab temperature lies in -100 .. 200 deg C",
                   "is the column in K or deg F instead of deg C?"};
    case Q::strain_amplitude:
      return Bound{1e-7, 1.0, true, "a strain amplitude lies in 1e-7 .. 1 m/m (100 %)",
                   "is the column in % while m/m is stated?"};
    case Q::stress_amplitude:
      return Bound{1e-3, 1e9, true, "a stress amplitude lies in 1 mPa .. 1 GPa",
                   "is the column in MPa while Pa is stated, or the reverse?"};
    case Q::storage_modulus:
    case Q::complex_modulus:
      return Bound{1e3, 1e11, false, "a modulus of a resilient material lies in 1 kPa .. 100 GPa",
                   "is the column in MPa while Pa is stated (below), or in Pa while MPa is stated (above)?"};
    case Q::loss_modulus:
      // Negative values are refused below with their own message (a passive material dissipates).
      return Bound{-std::numeric_limits<double>::infinity(), 1e11, false,
                   "a loss modulus lies in 0 .. 100 GPa", "is the column in Pa while MPa or GPa is stated?"};
    case Q::tan_delta:
      return Bound{-std::numeric_limits<double>::infinity(), 10.0, false,
                   "tan delta of a passive material lies in 0 .. 10",
                   "is the column a phase angle in degrees rather than tan delta?"};
    default:
      return std::nullopt;
  }
}

std::string modulus_fix() {
  return "moduli are never guessed: say the unit in the header (e.g. 'Storage Modulus (MPa)') or, leaving "
         "the file as it is, read it through a tables index (.toml) that declares it: [measured] "
         "modulus_unit = \"MPa\" and one [[table]] with file = \"...\" (README, Measured tables)";
}

std::string specimen_text(const Specimen& s) {
  const bool shear = s.mode == "shear";
  std::string t = s.mode + ", A = " + plain(s.area) + " m^2, " + (shear ? "thickness h = " : "length l = ") +
                  plain(s.thickness) + " m: K = " + (shear ? "G A / h" : "E A / l");
  if (s.shape_factor)
    t += " x (1 + 2 k S^2) = x " + plain(s.correction()) + " (shape factor S = " + plain(*s.shape_factor) +
         ", k = " + plain(*s.shape_factor_k) + ", Gent and Lindley)";
  return t;
}

}  // namespace

void add_unique(std::vector<std::string>& list, const std::string& text) {
  if (std::find(list.begin(), list.end(), text) == list.end()) list.push_back(text);
}

MeasuredTable read_measured_table(const std::filesystem::path& file, const TableDeclarations& decl) {
  input::CsvReader csv(file, "cannot read measured table: the file could not be opened");
  const std::string& f = csv.file();
  MeasuredTable table;
  table.file = file;
  table.sources = {file};
  input::CsvLine line;
  std::vector<std::string> header;
  std::size_t header_row = 0;
  if (csv.header(line, true)) {
    header = unquoted(line.cells);
    header_row = line.number;
  }
  auto at = [&](std::size_t r) { return csv.at(r); };
  for (const auto& comment : csv.preamble()) {
    const std::string& t = comment.text;
    const auto eq = t.find('=');
    if (t.find("sample_length_m") != std::string::npos && eq != std::string::npos) {
      const std::string v = io::trim(t.substr(eq + 1));
      const auto L = input::parse_number(v.substr(0, v.find_first_of(" \t")));  // a unit after it is ignored
      if (!L || !(*L > 0.0) || !std::isfinite(*L))
        throw InputError(f + ": sample_length_m = '" + v + "' is not a positive length in m");
      table.sample_length = *L;
    }
  }
  if (header.empty()) throw InputError(f + ": empty measured table (no header line)");
  if (decl.sample_length) {
    if (table.sample_length && *table.sample_length != *decl.sample_length)
      throw InputError(at(header_row) + "the file says '# sample_length_m = " + plain(*table.sample_length) +
                       "' but " + decl.sample_length_at + "sample_length = " + plain(*decl.sample_length) +
                       " m is declared: give it once");
    table.sample_length = decl.sample_length;
  }

  // A units row: the line after the header when none of its cells is a number.
  std::vector<std::string> unit_row;
  std::size_t unit_row_line = 0;
  const bool first_row = csv.next(line);  // the units row, or the first data row
  if (first_row) {
    const auto cells = unquoted(line.cells);
    bool any_number = false;
    for (const auto& c : cells) any_number = any_number || input::parse_number(c).has_value();
    if (!any_number) {
      unit_row = cells;
      unit_row_line = line.number;
    }
  }
  bool pending = first_row && unit_row_line == 0;  // `line` is a data row not yet read

  // ---- the columns ----
  std::vector<Column> cols;
  std::set<std::string> seen_headers;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& h = header[i];
    if (h.empty() && i + 1 == header.size() && i > 0) continue;  // a trailing separator
    if (std::find(kInformational.begin(), kInformational.end(), h) != kInformational.end()) continue;
    if (!seen_headers.insert(h).second) throw InputError(at(header_row) + "column '" + h + "' appears twice");
    if (h.find(';') != std::string::npos)
      throw InputError(at(header_row) + "header cell '" + h +
                       "' holds ';': the separator is ',' or a tab (a decimal comma is not read: use '.')");
    HeaderCell cell = parse_header_cell(h, Context::table);
    if (!cell.column) {
      std::string guess = input::closest(h, si_column_names(Context::table));
      if (guess.empty()) {
        std::vector<std::string> names;
        for (const auto& n : column_names())
          if (n.context == Context::table) names.emplace_back(n.name);
        guess = input::closest(normalise_name(h), names);
      }
      std::string allowed;
      for (const auto& k : si_column_names(Context::table)) allowed += (allowed.empty() ? "" : ", ") + k;
      throw InputError(at(header_row) + "unknown column '" + h + "'" +
                       (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; allowed: " + allowed +
                       ", or the DMA names of the README (Measured tables), e.g. 'Storage Modulus (MPa)'");
    }
    Column c;
    c.index = i;
    c.header = h;
    c.quantity = cell.column->quantity;
    c.mode = cell.column->mode;
    const auto& dims = cell.column->dimensions;
    std::optional<Unit> unit;
    std::string problem;
    const auto declared_unit = decl.units.find(h);
    if (declared_unit != decl.units.end()) {
      unit = find_unit(declared_unit->second, dims, &problem);
      if (!unit)
        throw InputError(decl.units_at.at(h) + "key 'measured.units.\"" + h + "\"' (for " + at(header_row) +
                         "column '" + h + "'): " + problem);
      c.declared = true;
      c.unit_source = "declared at " + decl.units_at.at(h).substr(0, decl.units_at.at(h).size() - 2);
      if (!cell.unit_text.empty()) c.unit_source += ", in place of the header's '" + cell.unit_text + "'";
    } else if (!cell.unit_text.empty()) {
      if (!cell.unit)
        throw InputError(at(header_row) + "column '" + h + "': " + cell.unit_problem + " (a " +
                         quantity_name(c.quantity) + ")");
      unit = cell.unit;
      c.unit_source = "in the header";
      if (is_modulus(c.quantity) && decl.modulus_unit) {
        const auto declared = find_unit(*decl.modulus_unit, dims);
        if (declared && declared->factor != unit->factor)
          throw InputError(at(header_row) + "column '" + h + "' states '" + cell.unit_text + "' but " +
                           decl.modulus_unit_at + "modulus_unit = \"" + *decl.modulus_unit +
                           "\" is declared: to override the header, declare this column's unit in [measured] "
                           "units = { \"" +
                           h + "\" = \"" + *decl.modulus_unit + "\" }");
      }
    } else if (i < unit_row.size() && !unit_row[i].empty()) {
      unit = find_unit(unit_row[i], dims, &problem);
      if (!unit)
        throw InputError(at(unit_row_line) + "column '" + h + "' (units row): " + problem + " (a " +
                         quantity_name(c.quantity) + ")");
      c.unit_source = "in the units row (line " + std::to_string(unit_row_line) + ")";
    } else if (is_modulus(c.quantity) && decl.modulus_unit) {
      unit = find_unit(*decl.modulus_unit, dims, &problem);
      if (!unit) throw InputError(decl.modulus_unit_at + "key 'measured.modulus_unit': " + problem);
      c.declared = true;
      c.unit_source =
          "declared modulus_unit at " + decl.modulus_unit_at.substr(0, decl.modulus_unit_at.size() - 2);
    } else if (cell.unit) {
      unit = cell.unit;
      c.unit_source = "the name's unit (the header names none)";
    } else if (is_modulus(c.quantity)) {
      throw InputError(at(header_row) + "column '" + h + "' (" + quantity_name(c.quantity) +
                       ") states no unit and none is declared: " + modulus_fix());
    } else {
      throw InputError(at(header_row) + "column '" + h + "' (" + quantity_name(c.quantity) +
                       ") states no unit: write it in the header, e.g. '" + h + " (" + si_unit(dims.front()) +
                       ")' (units of " + dimension_name(dims.front()) + ": " + unit_list(dims.front()) + ")");
    }
    c.unit = *unit;
    for (const Column& other : cols)
      if (other.quantity == c.quantity)
        throw InputError(at(header_row) + "columns '" + other.header + "' and '" + h + "' both give the " +
                         quantity_name(c.quantity) + ": keep one");
    cols.push_back(c);
  }
  auto find = [&](Quantity q) -> Column* {
    for (auto& c : cols)
      if (c.quantity == q) return &c;
    return nullptr;
  };
  Column* frequency = find(Q::frequency);
  if (!frequency)
    throw InputError(
        at(header_row) +
        "missing column 'frequency_Hz' (or an angular frequency, e.g. 'Angular Frequency (rad/s)')");

  // Response pair: k_eq + c_eq, k_storage + k_loss, E' + E'', |E*| + tan delta, E' + tan delta.
  // A modulus table may give more of E', E'', |E*| and tan delta than one pair (DMA software
  // exports all of them): the first pair in this order is used, and every other modulus column
  // is checked against it on every row.
  struct Pair {
    Quantity k, c;
  };
  const std::vector<Pair> pairs{{Q::k_eq, Q::c_eq},
                                {Q::k_storage, Q::k_loss},
                                {Q::storage_modulus, Q::loss_modulus},
                                {Q::complex_modulus, Q::tan_delta},
                                {Q::storage_modulus, Q::tan_delta}};
  constexpr std::size_t kFirstModulusPair = 2;
  Column *k_col = nullptr, *c_col = nullptr;
  std::size_t response = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    Column *k = find(pairs[i].k), *c = find(pairs[i].c);
    if (!k || !c) continue;
    if (k_col && (response < kFirstModulusPair || i < kFirstModulusPair))
      throw InputError(at(header_row) + "two response pairs ('" + k_col->header + "' + '" + c_col->header +
                       "' and '" + k->header + "' + '" + c->header + "'): keep one");
    if (!k_col) k_col = k, c_col = c, response = i;
  }
  if (!k_col)
    throw InputError(at(header_row) +
                     "missing response columns: give k_eq_N_per_m and c_eq_Ns_per_m, or "
                     "k_storage_N_per_m and k_loss_N_per_m (per sample), or the same with _per_m2 "
                     "(per unit length), or a storage and a loss modulus (e.g. 'E' (MPa)', 'E'' (MPa)'), or "
                     "'|E*|' and 'tan delta', or a storage modulus and 'tan delta'");
  const bool modulus = response >= kFirstModulusPair;
  std::vector<Column*> redundant;  // further modulus columns of a modulus table, checked per row
  for (const auto& p : pairs)
    for (Quantity q : {p.k, p.c})
      if (Column* other = find(q); other && other != k_col && other != c_col) {
        const bool modulus_column =
            q == Q::storage_modulus || q == Q::loss_modulus || q == Q::complex_modulus || q == Q::tan_delta;
        if (!(modulus && modulus_column))
          throw InputError(at(header_row) + "column '" + other->header + "' is a second response besides '" +
                           k_col->header + "' + '" + c_col->header + "': keep one response pair");
        if (std::find(redundant.begin(), redundant.end(), other) == redundant.end())
          redundant.push_back(other);
      }
  table.quantity = modulus ? "modulus" : "stiffness";

  // Per sample or per unit length (stiffness pairs); the specimen (moduli).
  bool per_sample = false;
  if (!modulus) {
    per_sample = k_col->unit.dimension == D::stiffness;
    const bool c_per_sample = c_col->unit.dimension == (response == 0 ? D::damping : D::stiffness);
    if (per_sample != c_per_sample)
      throw InputError(
          at(header_row) + "'" + k_col->header + "' and '" + c_col->header +
          "' mix per-sample and per-unit-length units: give both per sample (N/m, N s/m) or both "
          "per unit length (N/m^2, N s/m^2)");
    if (per_sample && !table.sample_length)
      throw InputError(
          f + ": per-sample columns (" + k_col->header +
          ") need the sample length: add a line "
          "'# sample_length_m = 0.75' before the header, or give per-unit-length columns (_per_m2)");
  }
  const Specimen unit_specimen{"unit specimen", 1.0, 1.0, std::nullopt, std::nullopt};
  const Specimen& spec = decl.specimen ? *decl.specimen : unit_specimen;
  if (modulus) {
    if (decl.sample_length && !decl.specimen)
      throw InputError(
          decl.sample_length_at +
          "a sample_length with moduli needs the specimen they are turned into a stiffness with: "
          "add [measured.specimen] (mode, area, thickness or length)");
    char mode = 0;
    for (const Column* c : {k_col, c_col}) {
      if (!c->mode) continue;
      if (mode && c->mode != mode)
        throw InputError(at(header_row) + "'" + k_col->header + "' and '" + c_col->header +
                         "' mix a normal (E) and a shear (G) modulus");
      mode = c->mode;
    }
    if (decl.specimen && mode) {
      const bool shear = decl.specimen->mode == "shear";
      if (shear != (mode == 'G'))
        throw InputError(at(header_row) + "'" + k_col->header + "' is a " +
                         (mode == 'G' ? "shear" : "normal") + " modulus but " + decl.specimen_at +
                         "the specimen is in " + decl.specimen->mode + ": declare mode = \"" +
                         (mode == 'G' ? "shear" : "compression") + "\" or check the columns");
    }
    table.geometry = decl.specimen
                         ? specimen_text(spec) + "; per unit length / sample length " +
                               plain(decl.sample_length.value_or(1.0)) + " m"
                         : "unit specimen (A = 1 m^2, thickness or length 1 m, sample length 1 m): k_eq "
                           "in N/m^2 equals the modulus in Pa";
  } else {
    table.geometry = per_sample ? "stiffness per sample, divided by the sample length " +
                                      plain(*table.sample_length) + " m"
                                : "stiffness per unit length, as given";
  }
  const double L = modulus ? decl.sample_length.value_or(1.0) : per_sample ? *table.sample_length : 1.0;
  const double K_per_M = spec.area / spec.thickness * spec.correction();  // K = M x this (m)

  // Conditions.
  Column* temperature = find(Q::temperature);
  if (temperature && decl.temperature)
    throw InputError(decl.temperature_at + "a temperature is declared for '" + file.filename().string() +
                     "' but its column '" + temperature->header + "' gives one: keep one");
  Column *preload = find(Q::preload), *mean_force = find(Q::measured_preload),
         *nominal_preload = find(Q::nominal_preload);
  if (mean_force && preload && nominal_preload)
    throw InputError(at(header_row) + "three preload columns ('" + preload->header + "', '" +
                     mean_force->header + "', '" + nominal_preload->header +
                     "'): give the measured one and one label");
  if (decl.preload && (preload || mean_force || nominal_preload))
    throw InputError(decl.preload_at + "a preload is declared for '" + file.filename().string() +
                     "' but it has a preload column: keep one");
  Column* amp = find(Q::amplitude);
  Column *strain = find(Q::strain_amplitude), *stress = find(Q::stress_amplitude);
  for (Column* other : {strain, stress})
    for (Column* first : {amp, strain})
      if (first && other && first != other)
        throw InputError(
            at(header_row) + "columns '" + first->header + "' and '" + other->header +
            "' both give the amplitude: keep one (measured_amplitude_* or nominal_amplitude_* for "
            "a second)");
  Column* primary = amp ? amp : strain ? strain : stress;
  Column *measured_amp = find(Q::measured_amplitude), *nominal_amp = find(Q::nominal_amplitude);
  if (primary && measured_amp && nominal_amp)
    throw InputError(at(header_row) + "three amplitude columns: give the measured one and one label");
  // Force or displacement amplitude, the same for every amplitude column.
  auto force_kind = [&](const Column* c) {
    return c->quantity == Q::stress_amplitude ||
           (c->quantity != Q::strain_amplitude && c->unit.dimension == D::force);
  };
  std::optional<bool> force_amplitude;
  for (Column* c : {primary, measured_amp, nominal_amp}) {
    if (!c) continue;
    if (force_amplitude && *force_amplitude != force_kind(c))
      throw InputError(at(header_row) + "column '" + c->header + "' is a " +
                       (force_kind(c) ? "force" : "displacement") +
                       " amplitude but another amplitude column is not: one control per table");
    force_amplitude = force_kind(c);
  }
  if ((strain || stress) && !modulus && !decl.specimen)
    throw InputError(
        at(header_row) + "column '" + (strain ? strain : stress)->header + "': a " +
        (strain ? "strain amplitude needs the specimen's thickness" : "stress amplitude needs its area") +
        " to become a displacement (force) amplitude: declare [measured.specimen] in a tables index");

  // ---- conversions, in words ----
  for (const Column& c : cols) {
    if (c.quantity == Q::tan_delta && is_si(c.unit)) continue;
    const std::string si = si_unit(c.unit.dimension);
    if (!is_si(c.unit) || c.declared || c.unit_source.rfind("the name", 0) == 0)
      add_unique(table.conversions, "'" + c.header + "': " + c.unit.name + " (" + c.unit_source + ") -> " +
                                        si + (is_si(c.unit) ? "" : " (" + conversion_text(c.unit) + ")"));
  }
  if (response == 1) add_unique(table.conversions, "c_eq = k_loss / (2 pi f)");
  if (response == 3)
    add_unique(table.conversions, "E' = |E*| cos(delta), E'' = |E*| sin(delta), delta = atan(tan delta) ('" +
                                      k_col->header + "', '" + c_col->header + "')");
  if (response == 4)
    add_unique(table.conversions, "E'' = E' tan(delta) ('" + k_col->header + "', '" + c_col->header + "')");
  if (modulus)
    add_unique(table.conversions,
               "moduli -> stiffness: " + table.geometry + "; k_eq = K' / L, c_eq = K'' / (2 pi f L)");
  else if (per_sample)
    add_unique(table.conversions, "per sample -> per unit length: / sample_length " + plain(L) + " m");
  if (strain)
    add_unique(table.conversions, "'" + strain->header + "' -> displacement amplitude = strain x " +
                                      (spec.mode == "shear" || !decl.specimen ? "thickness " : "length ") +
                                      plain(spec.thickness) + " m");
  if (stress)
    add_unique(table.conversions,
               "'" + stress->header + "' -> force amplitude = stress x area " + plain(spec.area) + " m^2");
  if (decl.temperature)
    add_unique(table.conversions, "temperature " + plain(*decl.temperature) + " deg C declared per file (" +
                                      decl.temperature_at.substr(0, decl.temperature_at.size() - 2) + ")");

  // ---- rows ----
  std::set<std::tuple<double, double, double, double, double, double>> seen;
  double redundant_worst = 0.0;  // largest disagreement of a further modulus column (share of |E*|)
  while (pending || csv.next(line)) {
    pending = false;
    const std::size_t row = line.number;
    auto cells = unquoted(line.cells);
    while (cells.size() > header.size() && cells.back().empty()) cells.pop_back();
    if (cells.size() < header.size() && header.back().empty()) cells.resize(header.size());
    if (cells.size() != header.size())
      throw InputError(at(row) + "expected " + std::to_string(header.size()) + " values, found " +
                       std::to_string(cells.size()) + " (truncated or extra cells?)");
    auto raw = [&](const Column& c) {
      const std::string& s = cells[c.index];
      const auto number = input::parse_number(s);
      if (!number)
        throw InputError(at(row) + "column '" + c.header + "': '" + s + "' is not a number" +
                         (s.find(',') != std::string::npos ? " (a decimal comma? use '.')" : ""));
      if (!std::isfinite(*number))
        throw InputError(at(row) + "column '" + c.header + "': '" + s + "' is not finite");
      return *number;
    };
    // The SI value, checked against the column's plausible range.
    auto value = [&](Column& c) {
      const double v = raw(c);
      const double si = c.unit.factor * v + c.unit.offset;
      if (const auto b = bound_of(c.quantity, c.unit.dimension)) {
        const double x = b->magnitude ? std::abs(si) : si;
        const bool zero_ok = b->magnitude && si == 0.0;
        if ((x < b->lower || x > b->upper) && !zero_ok) {
          if (c.declared) {
            ++c.overridden;
          } else {
            const std::string hint =
                is_si(c.unit) && c.unit_source != "the name's unit (the header names none)"
                    ? std::string(b->hint)
                    : "the column gives " + plain(si) + " " + si_unit(c.unit.dimension) + " in '" +
                          c.unit.name + "' (" + c.unit_source + "): is that unit right? (" + b->hint + ")";
            throw InputError(at(row) + "column '" + c.header + "': " + cells[c.index] + " is implausible (" +
                             b->range + "; " + hint + ")");
          }
        }
      }
      return si;
    };
    MeasuredPoint p;
    p.row = row;
    p.frequency = value(*frequency);
    if (!(p.frequency > 0.0))
      throw InputError(at(row) + "column '" + frequency->header + "': " + cells[frequency->index] +
                       " must be > 0 " + (frequency->unit.factor == 1.0 ? "Hz" : frequency->unit.name));
    const double w = 2.0 * M_PI * p.frequency;
    if (temperature) p.temperature = value(*temperature);
    if (decl.temperature) p.temperature = decl.temperature;
    // Preload: the measured mean force where a column gives it; the labels besides.
    const std::optional<double> label = preload ? std::optional(value(*preload)) : std::nullopt;
    const std::optional<double> nominal_label =
        nominal_preload ? std::optional(value(*nominal_preload)) : std::nullopt;
    std::tie(p.preload, p.nominal_preload) = measured_over_label(
        mean_force ? std::optional(value(*mean_force)) : std::nullopt, label, nominal_label);
    if (!p.preload) p.preload = decl.preload;
    // Amplitude: force or displacement (a strain x thickness, a stress x area).
    auto amplitude_of = [&](Column& c) {
      const double v = value(c);
      if (c.quantity == Q::strain_amplitude) return v * spec.thickness;
      if (c.quantity == Q::stress_amplitude) return v * spec.area;
      return v;
    };
    const std::optional<double> a_label = primary ? std::optional(amplitude_of(*primary)) : std::nullopt;
    const std::optional<double> a_nominal = nominal_amp ? std::optional(value(*nominal_amp)) : std::nullopt;
    std::tie(p.amplitude, p.nominal_amplitude) = measured_over_label(
        measured_amp ? std::optional(value(*measured_amp)) : std::nullopt, a_label, a_nominal);
    p.force_amplitude = force_amplitude.value_or(true);
    // Response.
    const double kv = value(*k_col), cv = value(*c_col);
    if (modulus) {
      double Ms = kv, Ml = cv;
      if (response == 3) {
        Ms = kv / std::sqrt(1.0 + cv * cv);
        Ml = Ms * cv;
      } else if (response == 4) {
        Ml = kv * cv;
      }
      // The other modulus columns must describe the same test: each, turned into modulus units
      // (tan delta as E' tan delta), within 1 % of |E*| of what the pair gives.
      const double magnitude = std::hypot(Ms, Ml);
      for (Column* r : redundant) {
        const double v = value(*r);
        const double implied = r->quantity == Q::storage_modulus   ? Ms
                               : r->quantity == Q::loss_modulus    ? Ml
                               : r->quantity == Q::complex_modulus ? magnitude
                                                                   : Ml / Ms;
        const double off = (r->quantity == Q::tan_delta ? (v - implied) * Ms : v - implied) / magnitude;
        redundant_worst = std::max(redundant_worst, std::abs(off));
        if (!(std::abs(off) <= 0.01))
          throw InputError(at(row) + "column '" + r->header + "': " + cells[r->index] + " disagrees with " +
                           plain(r->quantity == Q::tan_delta ? implied : implied / r->unit.factor) +
                           " from '" + k_col->header + "' + '" + c_col->header + "' (by " +
                           plain(100.0 * std::abs(off)) +
                           " % of |E*|, more than 1 %): the columns do not describe the same test; keep one "
                           "response pair or correct the export");
      }
      if (!(Ml >= 0.0))
        throw InputError(at(row) + "column '" + c_col->header + "': " + cells[c_col->index] +
                         " is negative (a passive material dissipates: the loss modulus is >= 0)");
      p.k_eq = Ms * K_per_M / L;
      p.c_eq = Ml * K_per_M / (w * L);
    } else {
      p.k_eq = kv / L;
      p.c_eq = (response == 1 ? cv / w : cv) / L;
      // Plausibility of a resilient track component per unit length: 1e5 .. 1e11 N/m^2 (rail pads,
      // USPs, ERS lie in 1e6 .. 1e9). Outside, the unit is most likely wrong.
      const std::string k_unit =
          is_si(k_col->unit) ? "N/m, not kN/mm or MN/m" : "'" + std::string(k_col->unit.name) + "'";
      if (!(p.k_eq > 1e5 && p.k_eq < 1e11)) {
        if (k_col->declared)
          ++k_col->overridden;
        else
          throw InputError(at(row) + "column '" + k_col->header + "': " + cells[k_col->index] + " gives " +
                           plain(p.k_eq) +
                           " N/m^2 per unit length, implausible for a resilient component (1e5..1e11); "
                           "is the unit right (" +
                           k_unit + ")?");
      }
      if (!(p.c_eq < 1e10)) {
        if (c_col->declared)
          ++c_col->overridden;
        else
          throw InputError(
              at(row) + "column '" + c_col->header + "': " + cells[c_col->index] + " gives " + plain(p.c_eq) +
              " N s/m^2 per unit length, implausible for a resilient component (< 1e10); "
              "is the unit right (" +
              (is_si(c_col->unit) ? "N s/m, not kN s/mm" : "'" + std::string(c_col->unit.name) + "'") + ")?");
      }
      if (!(p.c_eq >= 0.0))
        throw InputError(at(row) + "column '" + c_col->header + "': " + cells[c_col->index] +
                         " is negative (a passive component dissipates: c_eq >= 0)");
    }
    // An identical row twice is a copy-paste error; the same condition with other measured
    // values is a replicate (kept: the diagnosis estimates the noise from replicates).
    const auto key = std::make_tuple(p.frequency, p.preload.value_or(-1.0), p.amplitude.value_or(-1.0),
                                     p.temperature.value_or(-1e9), p.k_eq, p.c_eq);
    if (!seen.insert(key).second)
      throw InputError(
          at(row) +
          "duplicate row: identical to an earlier row (conditions and measured values); remove the copy");
    table.points.push_back(p);
  }
  if (table.points.empty()) throw InputError(f + ": the table has a header but no data rows");
  for (const Column* r : redundant)
    add_unique(table.conversions, "'" + r->header + "' checked against '" + k_col->header + "' + '" +
                                      c_col->header + "' on every row and not used (largest difference " +
                                      plain(100.0 * redundant_worst) + " % of |E*|)");
  for (const Column& c : cols)
    if (c.overridden > 0)
      add_unique(table.warnings,
                 file.filename().string() + ": column '" + c.header + "': " + std::to_string(c.overridden) +
                     " value(s) outside the plausible range kept, because its unit '" + c.unit.name +
                     "' is " + c.unit_source + " (an explicit declaration overrides the bound)");
  return table;
}

}  // namespace trackdyn::lab
