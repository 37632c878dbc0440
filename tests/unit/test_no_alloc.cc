// The loop must not allocate after init: global operator new is replaced
// and counts every call; ticking the loop for 2 s must add none.
#include <cstdlib>
#include <new>

#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/nonlinear_plant.h"
#include "check.h"

namespace {
long g_allocations = 0;
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace aquaservo;

int main() {
  for (int e = 0; e < 3; ++e) {
    plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
    plant.reset_at_rest(0.25);
    plant_sim::ConverterOptions conv;
    conv.noise_std_m = 1e-6;  // exercise the noise path too
    hal::HostSimBackend backend(plant, conv);
    loop::ControlLoop<hal::HostSimBackend> control(backend);
    core::ControllerConfig cfg;
    cfg.estimator = static_cast<core::Estimator>(e);
    CHECK(control.configure(cfg) == core::ConfigError::kOk);
    const long before = g_allocations;
    for (int k = 0; k < 2000; ++k) {
      control.tick(backend.timestamp());
      backend.advance();
    }
    CHECK(g_allocations == before);
    CHECK(control.fault() == loop::Fault::kNone);
  }
  // The nonlinear plant is allocation-free per tick too (its parameters are
  // calibrated once, before the counted loop).
  {
    plant_sim::NonlinearPlant plant(plant_sim::nonlinear_defaults(), core::kControlPeriodS);
    plant.reset_at_rest(0.25);
    hal::HostSimBackend backend(plant, plant_sim::ConverterOptions{});
    loop::ControlLoop<hal::HostSimBackend> control(backend);
    CHECK(control.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
    const long before = g_allocations;
    for (int k = 0; k < 2000; ++k) {
      control.tick(backend.timestamp());
      backend.advance();
    }
    CHECK(g_allocations == before);
    CHECK(control.fault() == loop::Fault::kNone);
  }
  // The counter works: a new-expression is counted.
  const long before = g_allocations;
  { auto* p = new int(3); delete p; }
  CHECK(g_allocations == before + 1);
  return test::finish("test_no_alloc");
}
