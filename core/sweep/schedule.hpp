// Which process runs which case: job-array shards and a balanced static partition.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace trackdyn::sweep {

/// The I-th of N slices of a sweep (1 <= index <= count).
struct Shard {
  std::size_t index = 1, count = 1;
  std::string source;  ///< "--shard" or "SLURM_ARRAY_TASK_ID"
};

/// Parse "I/N" (from --shard). Throws input::InputError with the expected form.
[[nodiscard]] Shard parse_shard(const std::string& text);

/// The shard of a Slurm job array task, when SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are
/// set: index = (ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP + 1 (MIN 0 and STEP 1 when
/// unset). Throws input::InputError when the variables are inconsistent.
[[nodiscard]] std::optional<Shard> shard_from_environment();

/// Split items into `parts` lists of similar total cost (longest processing time first: each
/// item, largest cost first and ties by key, goes to the least loaded part). The same inputs give
/// the same partition on every process, whatever the items' order.
[[nodiscard]] std::vector<std::vector<std::size_t>> partition(const std::vector<double>& cost,
                                                              const std::vector<std::string>& key,
                                                              std::size_t parts);

}  // namespace trackdyn::sweep
