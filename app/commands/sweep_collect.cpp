#include "commands/sweep_collect.hpp"

#include "figures/gnuplot.hpp"
#include "input/csv_reader.hpp"
#include "io/text.hpp"
#include "sweep/store.hpp"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace trackdyn::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Row {
  json info;  ///< the case entry of sweep.json
  std::string status, error;
  json metrics;  ///< summary.json of an ok case
};

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

/// A value as text: numbers exactly (the shortest text that reads back to the same double).
std::string value_text(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) return io::round_trip_text(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string file_name(const std::string& key) {
  std::string out = key;
  std::replace(out.begin(), out.end(), '.', '_');
  return out;
}

std::string short_name(const std::string& key) { return key.substr(key.rfind('.') + 1); }

/// "nonlinear, x=0.21": the variant and the axis values of a case other than `skip`.
std::string label(const Row& r, const std::string& skip) {
  std::string s = r.info.value("variant", "");
  for (const auto& [key, value] : r.info["axes"].items()) {
    if (key == skip) continue;
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", value.is_number() ? value.get<double>() : 0.0);
    s += (s.empty() ? "" : ", ") + short_name(key) + "=" +
         (value.is_number() ? std::string(b) : value_text(value));
  }
  return s.empty() ? "all" : s;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? '\'' : c;
  return out + "\"";
}

/// metrics_vs_<axis>: every metric against one numeric axis, one line per group of the others.
bool metrics_figure(const fs::path& dir, const json& axis, const std::vector<Row>& rows,
                    const std::vector<std::string>& all_metrics, bool random, bool render, bool quiet) {
  const std::string key = axis["key"];
  std::map<std::string, std::vector<const Row*>> groups;
  std::vector<std::string> order;
  for (const auto& r : rows) {
    if (r.status != "ok" || !r.info["axes"].contains(key) || !r.info["axes"][key].is_number()) continue;
    const std::string g = label(r, key);
    if (!groups.count(g)) order.push_back(g);
    groups[g].push_back(&r);
  }
  // Metrics with a value in some case (gnuplot refuses a panel without any point).
  std::vector<std::string> metrics;
  for (const auto& m : all_metrics)
    if (std::any_of(groups.begin(), groups.end(), [&](const auto& g) {
          return std::any_of(g.second.begin(), g.second.end(), [&](const Row* r) {
            return r->metrics.contains(m) && r->metrics[m].is_number();
          });
        }))
      metrics.push_back(m);
  if (order.empty() || metrics.empty()) return false;
  const std::string name = "metrics_vs_" + file_name(key);
  std::ostringstream dat;
  dat << "# " << axis["column"].get<std::string>();
  for (const auto& m : metrics) dat << " " << m;
  dat << "\n";
  for (const auto& g : order) {
    auto& members = groups[g];
    std::sort(members.begin(), members.end(), [&](const Row* a, const Row* b) {
      return a->info["axes"][key].get<double>() < b->info["axes"][key].get<double>();
    });
    dat << "# " << g << "\n";
    for (const Row* r : members) {
      dat << io::number_text(r->info["axes"][key].get<double>());
      for (const auto& m : metrics) {
        const json& v = r->metrics.contains(m) ? r->metrics[m] : json();
        dat << " " << (v.is_number() ? io::number_text(v.get<double>()) : "NaN");
      }
      dat << "\n";
    }
    dat << "\n\n";
  }
  io::write_text_file(dir / (name + ".dat"), dat.str());
  const std::size_t panels = metrics.size() + 1, columns = 3, lines = (panels + columns - 1) / columns;
  const std::string style = random ? "points pt 7 ps 0.7" : "linespoints pt 7 ps 0.6 lw 1.5";
  std::string unit = axis["unit"];
  if (unit.empty() || unit == "-") unit = "-";
  std::ostringstream gp;
  gp << "# " << name << ".png: every summary metric against " << key << " (drawn by trackdyn sweep)\n"
     << "set terminal pngcairo size 1500," << 330 * lines << " font \",9\" noenhanced\n"
     << "set output '" << name << ".png'\n"
     << "set multiplot layout " << lines << "," << columns << " title " << quoted("metrics against " + key)
     << "\n"
     << "set grid\nunset key\nset xlabel " << quoted(key + " [" + unit + "]") << "\n";
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    gp << "set title " << quoted(metrics[m]) << "\nplot ";
    for (std::size_t g = 0; g < order.size(); ++g)
      gp << (g ? ", \\\n     " : "") << "'" << name << ".dat' index " << g << " using 1:" << m + 2 << " with "
         << style << " lt " << g + 1;
    gp << "\n";
  }
  gp << "set key center center vertical\nunset border\nunset tics\nunset grid\nunset xlabel\nunset title\n"
     << "set yrange [0:1]\nplot ";
  for (std::size_t g = 0; g < order.size(); ++g)
    gp << (g ? ", \\\n     " : "") << "NaN with " << style << " lt " << g + 1 << " title "
       << quoted(order[g]);
  gp << "\nunset multiplot\n";
  return figures::render_gnuplot(dir, name, gp.str(), render, quiet);
}

/// history_<file>_<column>: one time history of the chosen cases, overlaid against time.
bool history_figure(const fs::path& dir, const fs::path& cases, const json& history,
                    const std::vector<Row>& rows, const json& chosen, bool render, bool quiet) {
  const std::string file = history["file"], column = history["column"];
  std::vector<const Row*> shown;
  for (const auto& n : chosen) {
    const auto k = n.get<std::size_t>();
    if (k >= 1 && k <= rows.size() && rows[k - 1].status == "ok") shown.push_back(&rows[k - 1]);
  }
  if (shown.empty()) return false;
  // Column index and row count from the first case's file.
  const fs::path first = cases / shown.front()->info["id"].get<std::string>() / file;
  std::vector<std::string> names;
  std::string header;
  std::size_t data_rows = 0;
  if (fs::exists(first)) {
    input::CsvReader csv(first, "cannot read the case's file");
    input::CsvLine line;
    if (csv.header(line)) {
      names = line.cells;
      header = line.text;
    }
    while (csv.next(line)) ++data_rows;
  }
  const auto it = std::find(names.begin(), names.end(), column);
  if (header.empty() || it == names.end()) {
    if (!quiet)
      spdlog::warn("sweep: history \"{}:{}\" skipped: {} has {}", file, column,
                   header.empty() ? "no case file " + file : file,
                   header.empty() ? "no rows" : "no column '" + column + "' (columns: " + header + ")");
    return false;
  }
  const std::size_t col = static_cast<std::size_t>(it - names.begin()) + 1;
  const std::size_t every = std::max<std::size_t>(1, data_rows / 4000);
  const std::string stem = fs::path(file).stem().string();
  const std::string name = "history_" + stem + "_" + column;
  std::ostringstream gp;
  gp << "# " << name << ".png: " << column << " of " << file
     << " for chosen cases, at the same simulation time\n"
     << "set terminal pngcairo size 1200,700 font \",10\" noenhanced\n"
     << "set output '" << name << ".png'\nset datafile separator ','\nset grid\nset key outside right\n"
     << "set xlabel 'time_s [s]'\nset ylabel " << quoted(column) << "\nset title "
     << quoted(stem + ": " + column + (every > 1 ? " (one row in " + std::to_string(every) + ")" : ""))
     << "\nplot ";
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const Row& r = *shown[k];
    gp << (k ? ", \\\n     " : "") << "'../cases/" << r.info["id"].get<std::string>() << "/" << file
       << "' every " << every << "::1 using 1:" << col << " with lines lw 1.2 title "
       << quoted("case " + std::to_string(r.info["number"].get<std::size_t>()) + ": " + label(r, ""));
  }
  gp << "\n";
  return figures::render_gnuplot(dir, name, gp.str(), render, quiet);
}

}  // namespace

CollectResult collect(const fs::path& dir_in, bool render, bool quiet) {
  const Store store(dir_in);
  const fs::path dir = store.dir();
  std::ifstream in(dir / "sweep.json");
  if (!in)
    throw std::runtime_error(dir.string() +
                             " holds no sweep: no sweep.json (run `trackdyn sweep FILE --out DIR`)");
  json def;
  try {
    def = json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error((dir / "sweep.json").string() + ": unreadable: " + e.what());
  }
  CollectResult result;
  std::vector<Row> rows;
  std::vector<std::string> metrics;
  for (const auto& c : def["cases"]) {
    Row r;
    r.info = c;
    const std::string id = c["id"];
    if (c.contains("input_error")) {
      r.status = "failed";
      r.error = c["input_error"];
    } else if (store.finished(id)) {
      std::ifstream sj(store.case_dir(id) / "summary.json");
      r.metrics = json::parse(sj);
      r.status = "ok";
      for (const auto& [k, v] : r.metrics.items())
        if (std::find(metrics.begin(), metrics.end(), k) == metrics.end()) metrics.push_back(k);
    } else if (const auto f = store.failure(id)) {
      r.status = "failed";
      r.error = f->value("error", "failed");
    } else {
      r.status = "missing";
    }
    (r.status == "ok" ? result.ok : r.status == "failed" ? result.failed : result.missing)++;
    rows.push_back(std::move(r));
  }
  std::sort(metrics.begin(), metrics.end());

  const bool variants = !def["variants"].empty();
  std::ostringstream csv;
  csv << "case,id,status";
  if (variants) csv << ",variant";
  for (const auto& a : def["axes"]) csv << "," << csv_cell(a["column"]);
  for (const auto& m : metrics) csv << "," << m;
  csv << ",error\n";
  for (const auto& r : rows) {
    csv << r.info["number"].get<std::size_t>() << "," << r.info["id"].get<std::string>() << "," << r.status;
    if (variants) csv << "," << csv_cell(r.info["variant"]);
    for (const auto& a : def["axes"]) {
      const std::string key = a["key"];
      csv << "," << (r.info["axes"].contains(key) ? csv_cell(value_text(r.info["axes"][key])) : "");
    }
    for (const auto& m : metrics)
      csv << "," << (r.metrics.is_object() && r.metrics.contains(m) ? value_text(r.metrics[m]) : "");
    csv << "," << csv_cell(r.error) << "\n";
  }
  write_file_atomically(dir / "summary.csv", csv.str());

  // Figures: written into a fresh folder that replaces the previous one.
  const fs::path tmp = dir / (".figures.tmp-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  // A figure that gnuplot cannot draw is reported, not fatal: summary.csv holds the results.
  auto draw = [&](const std::string& what, auto&& make) {
    try {
      result.figures += make() ? 1 : 0;
    } catch (const std::exception& e) {
      spdlog::warn("sweep: figure {} not drawn: {}", what, e.what());
    }
  };
  const bool random = def["mode"] == "random";
  for (const auto& a : def["axes"])
    draw(a["key"].get<std::string>(),
         [&] { return metrics_figure(tmp, a, rows, metrics, random, render, quiet); });
  for (const auto& h : def["history"])
    draw(h["file"].get<std::string>() + ":" + h["column"].get<std::string>(),
         [&] { return history_figure(tmp, dir / "cases", h, rows, def["history_cases"], render, quiet); });
  fs::remove_all(dir / "figures", ec);
  fs::rename(tmp, dir / "figures", ec);
  if (ec)
    throw std::runtime_error("cannot move the figures to " + (dir / "figures").string() + ": " +
                             ec.message());
  return result;
}

}  // namespace trackdyn::sweep
