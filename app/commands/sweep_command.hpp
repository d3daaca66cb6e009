// `trackdyn sweep FILE --out DIR [--jobs N] [--shard I/N] [--quiet] [--no-figure]` and
// `trackdyn sweep --collect DIR [--no-figure]`: run every case of a [sweep] (definition.hpp)
// into DIR/cases/<id>/ (store.hpp), then DIR/summary.csv and the figures (collect.hpp).
//
// Execution: a pool of --jobs threads in one process (default: one per core); under
// `mpirun -n N` the cases are split over the ranks (a balanced static partition of the cases not
// finished yet, each rank with its own pool of --jobs threads, default 1) and rank 0 writes the
// summary; with --shard I/N (or a Slurm job array) only the I-th slice runs and no summary is
// written (`--collect DIR` builds it when every slice is done). Every case is the same call of
// runner::run_study, so its results do not depend on how it was scheduled.
//
// Resume: a finished case (complete folder, same id) is skipped; what an interrupted process
// left is removed and redone. A failing case (diverging, or an input error of its values) is
// recorded (summary.csv status "failed" with the error) and the others go on.
//
// Exit codes (returned): 0 every case ok; 1 a case failed, cases are still missing (collect, or
// an interrupted run: rerun the command to resume) or a runtime error; 2 input errors (thrown
// as input::InputError before anything is written).
#pragma once

#include "plugin/registry.hpp"

#include <filesystem>
#include <string>

namespace trackdyn::sweep {

struct SweepRequest {
  std::filesystem::path file, out;
  unsigned jobs = 0;         ///< threads per process (0: one per core; under MPI: 1)
  std::string shard;         ///< "I/N" ("" : SLURM_ARRAY_TASK_ID/COUNT when set, else the whole sweep)
  bool quiet = false;        ///< no progress output
  bool figures = true;       ///< draw the PNG figures (gnuplot)
  std::string command_line;  ///< for run.json
};

/// Run the sweep; returns the exit code. Progress lines (spdlog) unless quiet, then one result line.
int run_sweep(const SweepRequest& request, const plugin::Registry& registry);

/// Build DIR/summary.csv and the figures of a sweep run earlier (e.g. by shards); returns the exit code.
int run_collect(const std::filesystem::path& dir, bool figures, bool quiet);

}  // namespace trackdyn::sweep
