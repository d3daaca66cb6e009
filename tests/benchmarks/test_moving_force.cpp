// Benchmarks: massless moving forces on a simply supported beam — Frýba's single force at four
// speed parameters, and a train of axles at a resonant speed (Yang, Yau & Hsu). References:
// the closed-form modal solutions (tests/support/closed_forms.hpp, tests/support/modal_beam.hpp).
#include "benchmark.hpp"
#include "support/closed_forms.hpp"
#include "support/modal_beam.hpp"

using namespace trackdyn;
using namespace trackdyn::benchmarks;

namespace {

const reference::SimpleBeam kBridge{25.0, 8.323e9, 2303.0};  // Yang & Yau's bridge
constexpr double kForce = 100e3;                             // N

/// The force's speed as the engine ran it (from its positions).
double speed_of(const Trace& tr) { return (tr.force_x[0].back() - tr.force_x[0].front()) / tr.t.back(); }

void fryba_row(const std::string& variant, const std::string& alpha, Mode mode) {
  // Expectation: the finite-element beam (h = 0.25 m) under Newmark (2000 steps per crossing)
  // follows Frýba's 200-mode series at mid-span to well within 1 % (peak) and 2 % (NRMS); the
  // coarser mesh and step show the error's order.
  const std::string file = "scenarios/benchmarks/fryba.toml";
  const Trace tr = run_scenario(file, variant);
  auto compare = [](const Trace& t) {
    Comparison c;
    const double v = speed_of(t);
    c.x = t.probe[0];
    for (const double ti : t.t)
      c.ref.push_back(reference::fryba_simply_supported_deflection(12.5, std::min(ti, kBridge.L / v), kForce,
                                                                   kBridge.EI, kBridge.m, kBridge.L, v, 200));
    return c;
  };
  const Comparison c = compare(tr);
  const double w_static = kForce * std::pow(kBridge.L, 3) / (48.0 * kBridge.EI);
  Row row("fryba_alpha_" + alpha, "Frýba: a moving force on a simply supported beam, α = " + alpha, mode);
  row.set("group", "Moving forces")
      .set("scenario", file)
      .set("variant", variant)
      .set("compared", "mid-span deflection while the force crosses")
      .set("reference", "Frýba's modal series, 200 modes (closed form per mode)")
      .set("source",
           "L. Frýba, Vibration of Solids and Structures under Moving Loads, 3rd ed., Thomas Telford "
           "1999, ch. 1")
      .set("speed_m_per_s", speed_of(tr))
      .set("dynamic_amplification", max_abs(tr.probe[0]) / w_static)
      .set("dynamic_amplification_reference", max_abs(c.ref) / w_static);
  compare_and_converge(row, file, variant, tr, compare, 0.01, 0.02, "mid-span deflection");
  row.figure("time_s", "mid-span deflection (m)",
             {{"time_s", tr.t}, {"engine_m", c.x}, {"reference_m", c.ref}}, 10);
  row.write();
}

void train_row(Mode mode) {
  // Expectation: eight 100 kN axles 24 m apart at v = f1 d / 2 build the span's first mode up
  // axle after axle (Yang, Yau & Hsu's resonance); the engine's mid-span deflection over the
  // passage and the free vibration after it follows the superposed modal solution (100 modes,
  // each axle's free vibration after it leaves) within 1 % (peak) and 2 % (NRMS).
  const std::string file = "scenarios/benchmarks/train.toml";
  const Trace tr = run_scenario(file, "");
  auto compare = [](const Trace& t) {
    Comparison c;
    const double v = speed_of(t);
    std::vector<double> P, entry;
    for (std::size_t k = 0; k < t.force_x.size(); ++k) {
      P.push_back(kForce);
      entry.push_back(-t.force_x[k].front() / v);  // the time it reaches x = 0
    }
    c.x = t.probe[0];
    for (const double ti : t.t)
      c.ref.push_back(reference::moving_force_train_deflection(kBridge, 12.5, ti, P, entry, v, 100));
    return c;
  };
  const Comparison c = compare(tr);
  // The resonance: the last axle's peak against the first's (a single axle gives ~1).
  const double v = speed_of(tr), T1 = (kBridge.L) / v;
  double first = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] <= T1) first = std::max(first, std::abs(tr.probe[0][i]));
  Row row("train_resonance", "A train of eight axles at the second resonant speed (Yang, Yau & Hsu)", mode);
  row.set("group", "Moving forces")
      .set("scenario", file)
      .set("variant", "")
      .set("compared", "mid-span deflection during the passage and 0.9 s of free vibration after it")
      .set("reference",
           "Frýba's modal solution superposed over the axles, with the free vibration after "
           "each leaves (100 modes)")
      .set("source",
           "Y.B. Yang, J.D. Yau, L.C. Hsu, Vibration of simple beams due to trains moving at high "
           "speeds, Engineering Structures 19 (1997) 936-944; L. Frýba (1999), ch. 1")
      .set("build_up", max_abs(tr.probe[0]) / first);
  compare_and_converge(row, file, "", tr, compare, 0.01, 0.02, "mid-span deflection");
  row.figure("time_s", "mid-span deflection (m)",
             {{"time_s", tr.t}, {"engine_m", c.x}, {"reference_m", c.ref}}, 4);
  row.write();
}

}  // namespace

TEST_CASE("validation_ci: benchmark: Frýba alpha 0.1") { fryba_row("alpha_0.1", "0.1", Mode::check); }
TEST_CASE("validation_ci: benchmark: Frýba alpha 0.25") { fryba_row("alpha_0.25", "0.25", Mode::check); }
TEST_CASE("validation_ci: benchmark: Frýba alpha 0.5") { fryba_row("alpha_0.5", "0.5", Mode::check); }
TEST_CASE("validation_ci: benchmark: Frýba alpha 1") { fryba_row("alpha_1", "1", Mode::check); }
TEST_CASE("validation_ci: benchmark: a train of axles at a resonant speed") { train_row(Mode::check); }

TEST_CASE("validation: benchmark: Frýba alpha 0.1, convergence") {
  fryba_row("alpha_0.1", "0.1", Mode::convergence);
}
TEST_CASE("validation: benchmark: Frýba alpha 0.25, convergence") {
  fryba_row("alpha_0.25", "0.25", Mode::convergence);
}
TEST_CASE("validation: benchmark: Frýba alpha 0.5, convergence") {
  fryba_row("alpha_0.5", "0.5", Mode::convergence);
}
TEST_CASE("validation: benchmark: Frýba alpha 1, convergence") {
  fryba_row("alpha_1", "1", Mode::convergence);
}
TEST_CASE("validation: benchmark: a train of axles at a resonant speed, convergence") {
  train_row(Mode::convergence);
}
