// The one thread pool of trackdyn: body(i) for every index of a range on a number of jobs. Used
// by the study runner (variants), the sweep (cases) and the FRF (frequency points and peaks).
#pragma once

#include <cstddef>
#include <functional>

namespace trackdyn::parallel {

/// Serialised report after an index has finished: its index and how many have finished so far
/// (1..n, in the order they finished).
using Progress = std::function<void(std::size_t index, std::size_t done)>;

/// Runs body(i) for i = 0..n-1 on min(jobs, n) threads, the calling thread being one of them
/// (jobs = 0: one per hardware thread). Indices are handed out one at a time in increasing order,
/// so callers that sort their work largest first keep the threads busy until the end.
///
/// Determinism: each body(i) must write only what belongs to index i; the result is then the same
/// for every job count. Exceptions: after a body throws, no further index is started, the running
/// ones finish, and the exception of the lowest index that threw is rethrown in the caller. As the
/// indices start in increasing order, that is the exception a serial loop would have stopped at.
/// `progress` (optional) runs after each successful body(i), under a lock (never two at once); an
/// exception from it counts as one of body(i). Owns no state after it returns.
void parallel_for(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& body,
                  const Progress& progress = {});

/// The number of threads parallel_for uses for `jobs` and `n` (at least 1).
[[nodiscard]] unsigned thread_count(unsigned jobs, std::size_t n);

}  // namespace trackdyn::parallel
