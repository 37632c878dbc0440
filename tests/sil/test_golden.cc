// Golden traces: FNV-1a hashes of the applied-voltage sequence of fixed
// scenarios. Any change to the numerics (gains, rounding, operation order,
// compiler flags such as -ffp-contract) changes them. When a change is
// intended, update the constants and say why in the commit.
#include <cinttypes>
#include <cstdio>

#include "check.h"
#include "sil_helpers.h"

using namespace aquaservo;

namespace {

struct Golden {
  const char* name;
  plant_sim::Scenario scenario;
  core::Estimator estimator;
  std::uint64_t hash;
};

constexpr Golden kGolden[] = {
    {"short/observer", plant_sim::Scenario::kShort, core::Estimator::kObserver, 0x99694d35c78dd9c1ull},
    {"long/observer", plant_sim::Scenario::kLong, core::Estimator::kObserver, 0x98b4add4c3ca96c5ull},
    {"long/differentiator", plant_sim::Scenario::kLong, core::Estimator::kDifferentiator, 0xef7130b06bc34c83ull},
};

}  // namespace

int main() {
  for (const Golden& g : kGolden) {
    const auto run = [&] {
      return test::run_case(g.scenario, [&](plant_sim::RunSpec& r) { r.controller.estimator = g.estimator; });
    };
    const std::uint64_t h = plant_sim::command_hash(run());
    if (h != g.hash) {
      std::fprintf(stderr, "%s: hash 0x%016" PRIx64 ", golden 0x%016" PRIx64 "\n", g.name, h, g.hash);
      test::fail(__FILE__, __LINE__, g.name);
    }
    CHECK(plant_sim::command_hash(run()) == h);  // repeatable within a process
  }
  // The Kalman observer (issue 7): short step, 5 um of noise (seed 1), the
  // gain designed for that sensor, 1 s.
  {
    const auto run = [] {
      return test::run_case(plant_sim::Scenario::kShort, [](plant_sim::RunSpec& r) {
        r.ticks = 1000;
        r.converters.noise_std_m = 5e-6;
        r.controller.observer_gain = core::ObserverGain::kKalman;
        r.controller.design_noise_std_m = 5e-6f;
        r.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(r.converters));
      });
    };
    const std::uint64_t h = plant_sim::command_hash(run());
    constexpr std::uint64_t kKalmanGolden = 0xef05c9c8a536e14dull;
    if (h != kKalmanGolden) {
      std::fprintf(stderr, "short/kalman 5um: hash 0x%016" PRIx64 ", golden 0x%016" PRIx64 "\n", h, kKalmanGolden);
      test::fail(__FILE__, __LINE__, "short/kalman 5um");
    }
    CHECK(plant_sim::command_hash(run()) == h);
  }
  return test::finish("test_golden");
}
