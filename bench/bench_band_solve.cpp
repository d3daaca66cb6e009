// Micro benchmark: one banded solve A x = b of the time loop's matrix (a 160 m pinned rail,
// A = 3 K + a0 M + Winkler stiffness: Rayleigh beta 2e-5 s on K, Newmark a0 = 1e10 and a1 = 1e5
// at dt = 2e-5 s, foundation 80e6 N/m^2), for element sizes 0.4, 0.1, 0.025 m (n = 802, 3 202,
// 12 802). The default kernel (SIMD lanes) runs against the previous one (BandKernel::
// scalar_chains) in alternating batches; prints the median time of one solve of each and the
// median of the per-pair ratios. Each solve restores b first (a copy of n doubles, timed alone
// and subtracted: repeated in-place solves would underflow). Not a test.
//   bench_band_solve [PAIRS]     (default 21)
#include "random/rng.hpp"
#include "solver/spd_solver.hpp"
#include "track/beam.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace trackdyn;

namespace {
solver::SymmetricBandMatrix time_loop_matrix(double h) {
  const auto mesh = track::Mesh::uniform(160.0, h);
  auto r =
      track::assemble_rail(mesh, {6.4155e6, 60.21}, track::EndCondition::pinned, track::EndCondition::pinned);
  solver::SymmetricBandMatrix a = r.stiffness, damping(r.stiffness.size(), 3);
  a.add_scaled(2.0, r.stiffness);
  a.add_scaled(1e10, r.mass);
  track::add_winkler_foundation(mesh, 80e6, 0.0, a, damping);
  for (auto d : r.constrained) a.set_identity_row(d);
  return a;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Seconds per call of `work`, over a batch of `m` calls.
template <class F>
double per_call(std::size_t m, F&& work) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < m; ++i) work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
         static_cast<double>(m);
}
}  // namespace

int main(int argc, char** argv) {
  const int pairs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 21;
  std::printf("%8s %12s %12s %10s %10s %14s\n", "n", "old us", "new us", "speed-up", "copy us",
              "max rel diff");
  for (double h : {0.4, 0.1, 0.025}) {
    const auto a = time_loop_matrix(h);
    const std::size_t n = a.size();
    auto fresh = solver::make_spd_solver(solver::SolverKind::banded);
    auto old = solver::make_spd_solver(solver::SolverKind::banded, solver::BandKernel::scalar_chains);
    fresh->factor(a);
    old->factor(a);
    std::vector<double> b0(n), x(n), y(n);
    random::Rng rng(3);
    for (auto& v : b0) v = rng.uniform(-1.0, 1.0);
    x = b0;
    y = b0;
    fresh->solve_in_place(x);
    old->solve_in_place(y);
    double diff = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      diff = std::max(diff, std::abs(x[i] - y[i]));
      scale = std::max(scale, std::abs(y[i]));
    }
    const std::size_t m = std::max<std::size_t>(20, 4'000'000 / n);  // ~1-3 ms a batch
    auto copy = [&] { std::memcpy(x.data(), b0.data(), n * sizeof(double)); };
    std::vector<double> t_old, t_new, t_copy, ratio;
    for (int p = 0; p < pairs; ++p) {
      t_copy.push_back(per_call(m, copy));
      const double to = per_call(m, [&] {
        copy();
        old->solve_in_place(x);
      });
      const double tn = per_call(m, [&] {
        copy();
        fresh->solve_in_place(x);
      });
      t_old.push_back(to);
      t_new.push_back(tn);
      ratio.push_back((to - t_copy.back()) / (tn - t_copy.back()));
    }
    const double c = median(t_copy);
    std::printf("%8zu %12.3f %12.3f %10.2f %10.3f %14.2e   old: %s, new: %s\n", n, 1e6 * (median(t_old) - c),
                1e6 * (median(t_new) - c), median(ratio), 1e6 * c, diff / scale, old->name().c_str(),
                fresh->name().c_str());
  }
  return 0;
}
