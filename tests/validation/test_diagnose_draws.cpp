// Validation group (ctest -L validation): the hidden-effect trials of tests/diagnose over more
// draws and noise levels (each trial runs a whole campaign and diagnosis: ~1 s each). The success
// rates over 20 draws per case are measured by bench/bench_diagnose (README, "How well it works").
#include "support/diagnose_trials.hpp"

#include <doctest/doctest.h>

using namespace trackdyn;
using diagnose::Effect;

TEST_CASE("validation: no hidden effect gives `none` at 1 % and 3 % noise (factorial, 2 draws each)") {
  for (double noise : {0.01, 0.03})
    for (auto s : testing::trial_seeds(101, 2)) testing::check_trial({}, noise, s);
}

TEST_CASE("validation: each single hidden effect is named at 1 % and 3 % noise (factorial, 2 draws each)") {
  for (Effect e : {Effect::frequency, Effect::amplitude, Effect::preload})
    for (double noise : {0.01, 0.03})
      for (auto s : testing::trial_seeds(202 + 101 * static_cast<int>(e), 2))
        testing::check_trial({e}, noise, s);
}

TEST_CASE("validation: two hidden effects are both named (1 % noise)") {
  testing::check_trial({Effect::frequency, Effect::amplitude}, 0.01, testing::trial_seeds(505, 1)[0]);
  testing::check_trial({Effect::amplitude, Effect::preload}, 0.01, testing::trial_seeds(606, 1)[0]);
  testing::check_trial({Effect::frequency, Effect::preload}, 0.01, testing::trial_seeds(707, 1)[0]);
}

TEST_CASE("validation: the one-factor designs and the isotherm grid, 1 % and 3 % noise (2 draws each)") {
  for (double noise : {0.01, 0.03}) {
    for (auto s : testing::trial_seeds(808, 2)) {
      testing::check_trial({}, noise, s, "amplitude_sweep");
      testing::check_trial({Effect::amplitude}, noise, s, "amplitude_sweep");
      testing::check_trial({}, noise, s, "master_curve");
      testing::check_trial({Effect::frequency}, noise, s, "master_curve");
      testing::check_trial({}, noise, s, "preload_series");
      if (noise < 0.02) {
        testing::check_trial({Effect::preload}, noise, s, "preload_series");
      } else {
        // Power limit, measured (README, Limits): a damping exponent on a 10-point preload series
        // at 3 % noise leaves the baseline a non-centrality of only 1-30 noise units^2 (median 12
        // over 20 draws; `bench_diagnose --oracle`), and the test needs about 13: even with the
        // noise known, 8 of 20 draws are found. Required here: no wrong cause.
        const auto r = diagnose::run_trial({Effect::preload}, noise, 1, s, testing::diagnose_registry(), {},
                                           "preload_series");
        for (const auto& c : r.causes) CHECK(c == "preload_dependence");
      }
      testing::check_trial({}, noise, s, "isotherms");
      testing::check_trial({Effect::temperature}, noise, s, "isotherms");
    }
  }
}

TEST_CASE("validation: a second cause that gains only over a local minimum of the first is not named") {
  // Payne softening on the factorial grid at 1 % noise, bench_diagnose draw 195615: the Iwan
  // extension's first fit stops at 5.2 noise units held out; a damping exponent on top of it then
  // gains 53 %, but so does the Iwan model alone refitted from that candidate's values (0.913
  // against 0.912): the diagnosis names amplitude_dependence only (about 20 s of CPU).
  testing::check_trial({Effect::payne}, 0.01, 195615);
}
