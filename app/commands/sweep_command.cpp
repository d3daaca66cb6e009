#include "commands/sweep_command.hpp"

#include "io/interrupt.hpp"

#include "commands/sweep_collect.hpp"
#include "engine/simulation.hpp"
#include "input/input_error.hpp"
#include "io/text.hpp"
#include "parallel/parallel_for.hpp"
#include "runner/run_study.hpp"
#include "sweep/definition.hpp"
#include "sweep/mpi_world.hpp"
#include "sweep/schedule.hpp"
#include "sweep/store.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <optional>
#include <thread>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::sweep {

namespace fs = std::filesystem;

namespace {

enum class Outcome { ok, failed, interrupted };

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

std::string describe(const Case& c) {
  std::string s = "case " + std::to_string(c.number) + " [" + c.id + "]";
  if (!c.variant.empty()) s += " " + c.variant;
  for (const auto& [key, value] : c.axes.items())
    s += " " + key + "=" + (value.is_number() ? io::number_text(value.get<double>()) : value.dump());
  return s;
}

/// One case: the scenario run by runner::run_study into DIR/cases/<id>/ (atomically).
Outcome run_case(const Definition& d, const Case& c, const Store& store, const std::string& command_line,
                 std::string& error) {
  scenario::Study study;
  study.file = d.file;
  study.runs.push_back(*c.scenario);
  runner::RunOptions options;
  options.out = store.case_dir(c.id);
  options.jobs = 1;
  options.quiet = true;
  options.command_line = command_line;
  options.provenance["sweep"] = {{"case", c.number},
                                 {"id", c.id},
                                 {"variant", c.variant},
                                 {"axes", c.axes},
                                 {"results", store.dir().string()}};
  try {
    (void)runner::run_study(study, options);
    store.clear_failure(c.id);
    return Outcome::ok;
  } catch (const std::exception& e) {
    if (io::interrupt_signal() != 0) return Outcome::interrupted;
    error = e.what();
    const char* kind = dynamic_cast<const engine::NumericalFailure*>(&e) ? "numerical"
                       : dynamic_cast<const input::InputError*>(&e)      ? "input"
                                                                         : "runtime";
    store.record_failure(c.id, {{"id", c.id},
                                {"case", c.number},
                                {"variant", c.variant},
                                {"axes", c.axes},
                                {"kind", kind},
                                {"error", error},
                                {"finished_utc", utc_now()}});
    return Outcome::failed;
  }
}

struct Counts {
  long long run = 0, failed = 0, interrupted = 0;
};

/// Run `todo` (indices into d.cases, largest first) on `jobs` threads.
Counts run_pool(const Definition& d, std::vector<std::size_t> todo, unsigned jobs, const Store& store,
                const SweepRequest& rq, const std::string& who, std::size_t total, std::size_t skipped) {
  std::sort(todo.begin(), todo.end(),
            [&](std::size_t a, std::size_t b) { return d.cases[a].cost > d.cases[b].cost; });
  Counts counts;
  std::vector<std::optional<Outcome>> outcomes(todo.size());  // none: not started (a signal came)
  std::vector<std::string> errors(todo.size());
  std::vector<double> seconds(todo.size(), 0.0);
  std::size_t done = 0;
  parallel::parallel_for(
      todo.size(), jobs,
      [&](std::size_t k) {
        if (io::interrupt_signal() != 0) return;  // the rest stay interrupted (not started)
        const auto t0 = std::chrono::steady_clock::now();
        outcomes[k] = run_case(d, d.cases[todo[k]], store, rq.command_line, errors[k]);
        seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      },
      [&](std::size_t k, std::size_t) {
        if (!outcomes[k]) return;
        const Outcome o = *outcomes[k];
        if (o == Outcome::interrupted) {
          ++counts.interrupted;
          return;
        }
        ++done;
        ++(o == Outcome::ok ? counts.run : counts.failed);
        if (rq.quiet) return;
        const Case& c = d.cases[todo[k]];
        if (o == Outcome::ok)
          spdlog::info("sweep{}: {}/{} done ({} skipped): {} in {:.2f} s", who, done + skipped, total,
                       skipped, describe(c), seconds[k]);
        else
          spdlog::warn("sweep{}: {}/{} done ({} skipped): {} FAILED: {}", who, done + skipped, total, skipped,
                       describe(c), errors[k]);
      });
  return counts;
}

/// Part `part` of `parts` of the cases `of` (indices into d.cases), balanced by estimated cost.
std::vector<std::size_t> slice(const Definition& d, const std::vector<std::size_t>& of, std::size_t part,
                               std::size_t parts) {
  std::vector<double> cost;
  std::vector<std::string> ids;
  for (const std::size_t i : of) {
    cost.push_back(d.cases[i].cost);
    ids.push_back(d.cases[i].id);
  }
  const std::vector<std::vector<std::size_t>> split = partition(cost, ids, parts);
  std::vector<std::size_t> out;
  for (const std::size_t k : split[part]) out.push_back(of[k]);
  return out;
}

int sweep_on(const World& world, const SweepRequest& rq, const plugin::Registry& registry) {
  const bool lead = world.rank() == 0;
  std::optional<Shard> shard;
  if (!rq.shard.empty())
    shard = parse_shard(rq.shard);
  else
    shard = shard_from_environment();

  const Definition d = load_definition(rq.file, registry);
  const Store store(rq.out);
  if (lead) store.prepare();  // the other ranks use the folders rank 0 made

  // This process' slice of the sweep: the shard (a partition of all cases, so every task agrees
  // whatever is finished), then what is left to do.
  std::vector<std::size_t> runnable;
  for (std::size_t i = 0; i < d.cases.size(); ++i)
    if (d.cases[i].scenario) runnable.push_back(i);
  const std::vector<std::size_t> mine =
      shard && shard->count > 1 ? slice(d, runnable, shard->index - 1, shard->count) : runnable;
  if (lead) {
    nlohmann::json definition = to_json(d);
    definition["trackdyn_version"] = TRACKDYN_VERSION;
    definition["command_line"] = rq.command_line;
    definition["written_utc"] = utc_now();
    write_file_atomically(store.dir() / "sweep.json", definition.dump(2) + "\n");
  }

  std::vector<std::size_t> pending;
  std::size_t skipped = 0;
  for (const std::size_t i : mine) {
    if (store.finished(d.cases[i].id))
      ++skipped;
    else
      pending.push_back(i);
  }
  if (lead)
    for (const std::size_t i : pending) store.remove_stale(d.cases[i].id);
  world.barrier();  // every rank has seen the same finished cases before any writes

  const std::vector<std::size_t> todo =
      world.size() > 1
          ? slice(d, pending, static_cast<std::size_t>(world.rank()), static_cast<std::size_t>(world.size()))
          : pending;
  const unsigned jobs = rq.jobs            ? rq.jobs
                        : world.size() > 1 ? 1u
                                           : std::max(1u, std::thread::hardware_concurrency());
  std::string who;
  if (shard && shard->count > 1)
    who += " shard " + std::to_string(shard->index) + "/" + std::to_string(shard->count);
  if (world.size() > 1) who += " rank " + std::to_string(world.rank()) + "/" + std::to_string(world.size());
  const std::size_t input_failed = static_cast<std::size_t>(
      std::count_if(d.cases.begin(), d.cases.end(), [](const Case& c) { return !c.scenario; }));
  if (lead && !rq.quiet) {
    spdlog::info("sweep{}: {} cases in {} ({} in this slice: {} finished earlier, {} to run{}){}", who,
                 d.cases.size(), rq.file.string(), mine.size(), skipped, pending.size(),
                 world.size() > 1 ? " over " + std::to_string(world.size()) + " ranks" : "",
                 input_failed ? "; " + std::to_string(input_failed) + " cases have input errors" : "");
    if (d.duplicates)
      spdlog::info("sweep: {} generated cases resolve to the same scenario as an earlier case and run once",
                   d.duplicates);
  }
  const std::size_t total = world.size() > 1 ? todo.size() : mine.size();
  const std::size_t my_skipped = world.size() > 1 ? 0 : skipped;
  const Counts local = run_pool(d, todo, jobs, store, rq, who, total, my_skipped);

  Counts all;
  all.run = world.sum(local.run);
  all.failed = world.sum(local.failed);
  all.interrupted = world.sum(local.interrupted) + world.sum(io::interrupt_signal() != 0 ? 1 : 0);
  if (!lead) return all.failed || all.interrupted ? 1 : 0;

  const std::string slice = shard && shard->count > 1
                                ? "shard " + std::to_string(shard->index) + "/" +
                                      std::to_string(shard->count) + " (" + shard->source + "): "
                                : "";
  // The whole sweep counts its cases with input errors (never run) as failed; a shard only its own.
  const bool sharded = shard && shard->count > 1;
  std::cout << "sweep: " << slice << (sharded ? mine.size() : d.cases.size()) << " cases: " << all.run
            << " run, " << skipped << " skipped (finished earlier), "
            << all.failed + static_cast<long long>(sharded ? 0 : input_failed) << " failed";
  if (all.interrupted) {
    std::cout << "; interrupted: rerun the same command to resume\n";
    std::cerr << "error: interrupted by a signal: finished cases are kept in " << store.dir().string()
              << "/cases; rerun the same command to run the rest\n";
    return 1;
  }
  if (sharded) {
    std::cout << "; when every shard is done: trackdyn sweep --collect " << store.dir().string() << "\n";
    if (all.failed) std::cerr << "error: " << all.failed << " cases of this shard failed (see failed/)\n";
    return all.failed ? 1 : 0;
  }
  const CollectResult c = collect(store.dir(), rq.figures, rq.quiet);
  std::cout << "; summary in " << (store.dir() / "summary.csv").string() << " (" << c.figures
            << " figures)\n";
  if (c.failed || c.missing) {
    std::cerr << "error: " << c.failed << " of " << d.cases.size() << " cases failed"
              << (c.missing ? " and " + std::to_string(c.missing) + " are missing" : "") << " (see "
              << (store.dir() / "summary.csv").string() << ", column error)\n";
    return 1;
  }
  return 0;
}

}  // namespace

int run_sweep(const SweepRequest& rq, const plugin::Registry& registry) {
  const World world;
  try {
    return sweep_on(world, rq, registry);
  } catch (const input::InputError&) {
    if (world.rank() != 0) return 2;  // every rank reads the same file: rank 0 reports it
    throw;
  } catch (const std::exception& e) {
    if (world.size() > 1) {
      std::cerr << "error: rank " << world.rank() << ": " << e.what() << "\n";
      world.abort(1);  // the other ranks would wait for this one forever
    }
    throw;
  }
}

int run_collect(const fs::path& dir, bool figures, bool quiet) {
  const CollectResult c = collect(dir, figures, quiet);
  const fs::path summary = Store(dir).dir() / "summary.csv";
  std::cout << "sweep --collect: " << c.ok + c.failed + c.missing << " cases: " << c.ok << " ok, " << c.failed
            << " failed, " << c.missing << " missing; summary in " << summary.string() << " (" << c.figures
            << " figures)\n";
  if (c.failed || c.missing) {
    std::cerr << "error: " << c.failed << " cases failed and " << c.missing
              << " have not been run (see the status column of " << summary.string() << ")\n";
    return 1;
  }
  return 0;
}

}  // namespace trackdyn::sweep
