// No allocation in the time loop: this executable counts every operator new and checks that
// 1000 steps of the non-linear and the linear seed passage (with the standard recorders
// streaming to disk) allocate nothing after the first steps.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "engine/simulation.hpp"
#include "recorder/standard.hpp"
#include "support/setups.hpp"
#include "vehicle/half_car.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>

namespace {
std::atomic<long> allocations{0};
}

// Every heap allocation of the process goes through malloc (operator new, Eigen's aligned
// allocator, the C library): count it by interposing malloc on glibc's own implementation.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

// (operator new calls malloc, so C++ allocations are counted too.)

namespace {
/// Reads the counter at two steps; allocates nothing itself.
class Window final : public trackdyn::recorder::Recorder {
 public:
  void record(const trackdyn::recorder::StepView& v) override {
    if (v.step == 100) at_100 = allocations.load();
    if (v.step == 1100) at_1100 = allocations.load();
  }
  long at_100 = -1, at_1100 = -1;
};

/// How the general engine is asked for: not at all, HHT-alpha on the setup's track, or HHT-alpha
/// on a discretely supported track (pads and ballast at 0.6 m), or Zhai's explicit scheme.
enum class General { no, hht, discrete, zhai };

long allocations_in_window(bool nonlinear, bool half_car = false, General general = General::no) {
  using namespace trackdyn;
  auto setup = testing::seed_setup(40.0, 0.1, general == General::zhai ? 2e-7 : 2e-5, nonlinear,
                                   general == General::zhai ? 3e-4 : 0.03);
  // Four coupled contacts: the multi-contact path (LU of the contacts' small system).
  if (half_car) setup.vehicle = std::make_shared<vehicle::HalfCar>(vehicle::HalfCarParameters{}, 55.0, 22.0);
  if (general == General::zhai) {
    setup.scheme.kind = integrator::SchemeKind::zhai;
    setup.track.rayleigh_beta = 0.0;
  } else if (general != General::no) {
    setup.scheme.kind = integrator::SchemeKind::hht;
    setup.scheme.alpha_f = 0.1;
    setup.scheme.gamma = 0.6;
    setup.scheme.beta = 0.3025;
  }
  if (general == General::discrete) {
    const auto kv = [](double k, double c) {
      return testing::builtin_registry().find("kelvin_voigt").create(std::vector<double>{k, c});
    };
    engine::DiscreteSupports ds;
    engine::SupportGroup pad{kv(6.5e7, 7.5e4), {}, false, 0.0, 1.0, ""};
    engine::SupportGroup ballast{kv(1.8e8, 5.88e4), {}, true, 0.0, 1.0, ""};
    for (std::size_t k = 0; k < 66; ++k) {
      ds.node.push_back(3 + 6 * k);
      ds.sleeper_mass.push_back(125.5);
      pad.sleepers.push_back(k);
      ballast.sleepers.push_back(k);
    }
    ds.pads = {pad};
    ds.ballast = {ballast};
    setup.track.nodal_law = nullptr;
    setup.track.winkler_stiffness = setup.track.winkler_damping = 0.0;
    setup.track.discrete = ds;
  }
  engine::Simulation sim(setup);
  const auto dir = std::filesystem::temp_directory_path() / ("trackdyn_alloc_" + std::to_string(nonlinear));
  std::filesystem::create_directories(dir);
  recorder::ProbeRecorder probe(dir, "midspan", 20.0, 1);
  recorder::WheelsetRecorder wheel(dir, 0, 1);
  recorder::VehicleRecorder vehicle_dofs(dir, setup.vehicle->dof_names(), 1);
  // [output] format = "npy", sample_rate = 1/(10 dt): the anti-alias decimator and the .npy writer.
  recorder::ProbeRecorder filtered(dir, "filtered", 20.0,
                                   recorder::TableOutput(recorder::FileFormat::npy, 1, 10));
  recorder::SummaryRecorder summary(40.0, 0.72, 2e-5);
  Window window;
  recorder::Recorder* recs[] = {&probe, &wheel, &vehicle_dofs, &filtered, &summary, &window};
  sim.run(recs);
  std::filesystem::remove_all(dir);
  REQUIRE(window.at_100 >= 0);
  REQUIRE(window.at_1100 >= 0);
  return window.at_1100 - window.at_100;
}
}  // namespace

TEST_CASE("engine: no heap allocation in the step loop (non-linear and linear passage, recorders on)") {
  for (bool nonlinear : {true, false}) {
    CAPTURE(nonlinear);
    CHECK(allocations_in_window(nonlinear) == 0);
  }
}

TEST_CASE("general engine: no heap allocation in the step loop (HHT-alpha, discrete track, Zhai)") {
  for (bool nonlinear : {true, false}) {
    CAPTURE(nonlinear);
    CHECK(allocations_in_window(nonlinear, true, General::hht) == 0);
    CHECK(allocations_in_window(nonlinear, false, General::zhai) == 0);
  }
  CHECK(allocations_in_window(false, true, General::discrete) == 0);
}

TEST_CASE("engine: no heap allocation in the step loop with point forces, a load ramp and nodal zones") {
  // A moving harmonic force and a standing one on the non-linear track with a stiffer zone (two
  // law segments), a wheelset on a load ramp, a static start; on both engines.
  using namespace trackdyn;
  for (bool general : {false, true}) {
    CAPTURE(general);
    auto setup = testing::seed_setup(40.0, 0.1, 2e-5, true, 0.03);
    setup.vehicle = std::make_shared<vehicle::Wheelset>(750.0, 55e3, 55.0, 5.0);
    setup.forces = {{"f0", 10.0, 55.0, std::vector<double>(setup.steps + 1, 30e3)},
                    {"f1", 30.0, 0.0, std::vector<double>(setup.steps + 1, 10e3)}};
    for (std::size_t n = 0; n <= setup.steps; ++n)
      setup.forces[0].force[n] += 5e3 * std::sin(0.01 * static_cast<double>(n));
    setup.load_factor.assign(setup.steps + 1, 1.0);
    const std::vector<double> stiffer{124e6, 9.6e6, 0.7e6, 64e3, 0.21, 0.0, 1.0, 0.0};
    setup.track.nodal_segments = {
        {200, 201, testing::builtin_registry().find("zener_preload").create(stiffer)}};
    setup.initial.kind = engine::InitialKind::static_equilibrium;
    setup.solver.general_engine = general;
    engine::Simulation sim(setup);
    const auto dir = std::filesystem::temp_directory_path() / "trackdyn_alloc_forces";
    std::filesystem::create_directories(dir);
    recorder::ProbeRecorder probe(dir, "midspan", 20.0, 1);
    recorder::ForceRecorder force(dir, 0, 1);
    recorder::SummaryRecorder summary(40.0, 0.03, 2e-5);
    Window window;
    recorder::Recorder* recs[] = {&probe, &force, &summary, &window};
    sim.run(recs);
    std::filesystem::remove_all(dir);
    CHECK(window.at_1100 - window.at_100 == 0);
  }
}

TEST_CASE("engine: no heap allocation in the step loop with a half car (four contacts)") {
  for (bool nonlinear : {true, false}) {
    CAPTURE(nonlinear);
    CHECK(allocations_in_window(nonlinear, true) == 0);
  }
}
