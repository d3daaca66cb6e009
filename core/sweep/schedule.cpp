#include "sweep/schedule.hpp"

#include "input/input_error.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <regex>

namespace trackdyn::sweep {

using input::InputError;

Shard parse_shard(const std::string& text) {
  static const std::regex form("([0-9]{1,9})/([0-9]{1,9})");
  std::smatch m;
  if (std::regex_match(text, m, form)) {
    Shard s;
    s.index = std::stoul(m[1]);
    s.count = std::stoul(m[2]);
    s.source = "--shard";
    if (s.count >= 1 && s.index >= 1 && s.index <= s.count) return s;
  }
  throw InputError("--shard: \"" + text +
                   "\" is not a slice; expected I/N with 1 <= I <= N, e.g. --shard 2/4");
}

std::optional<Shard> shard_from_environment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr || count == nullptr) return std::nullopt;
  auto number = [](const char* name, const char* fallback) -> long long {
    const char* v = std::getenv(name);
    const std::string text = v ? v : fallback;
    static const std::regex digits("[0-9]{1,9}");
    if (!std::regex_match(text, digits))
      throw InputError(std::string(name) + "=\"" + text +
                       "\" is not a non-negative integer (Slurm job array)");
    return std::stoll(text);
  };
  const long long i = number("SLURM_ARRAY_TASK_ID", "0"), n = number("SLURM_ARRAY_TASK_COUNT", "0");
  const long long min = number("SLURM_ARRAY_TASK_MIN", "0"), step = number("SLURM_ARRAY_TASK_STEP", "1");
  const long long index = step > 0 ? (i - min) / step + 1 : 0;
  if (n < 1 || step < 1 || i < min || (i - min) % step != 0 || index > n)
    throw InputError("Slurm job array: SLURM_ARRAY_TASK_ID=" + std::to_string(i) +
                     " with SLURM_ARRAY_TASK_MIN=" + std::to_string(min) + ", SLURM_ARRAY_TASK_STEP=" +
                     std::to_string(step) + ", SLURM_ARRAY_TASK_COUNT=" + std::to_string(n) +
                     " is not one of the array's tasks; pass --shard I/N to choose the slice");
  Shard s;
  s.index = static_cast<std::size_t>(index);
  s.count = static_cast<std::size_t>(n);
  s.source = "SLURM_ARRAY_TASK_ID";
  return s;
}

std::vector<std::vector<std::size_t>> partition(const std::vector<double>& cost,
                                                const std::vector<std::string>& key, std::size_t parts) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cost[a] != cost[b] ? cost[a] > cost[b] : key[a] < key[b];
  });
  std::vector<std::vector<std::size_t>> out(std::max<std::size_t>(1, parts));
  std::vector<double> load(out.size(), 0.0);
  for (const std::size_t i : order) {
    const auto p = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    out[p].push_back(i);
    load[p] += cost[i];
  }
  for (auto& part : out) std::sort(part.begin(), part.end());
  return out;
}

}  // namespace trackdyn::sweep
