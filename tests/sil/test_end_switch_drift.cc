// Issue 16: a position sensor drifting at 1 mm/s is stopped by the
// end-of-stroke switch before the piston leaves the stroke. The sensor
// reads the true position minus (plus) 1 mm/s x t, so the loop, which
// keeps the reading on its setpoint, drives the true piston up (down) at
// 1 mm/s while every sensor-side monitor sees a healthy axis (the reading
// stays on the setpoint, inside the soft limits). The plant's switch
// (kEndSwitchInsetM = 1 mm inside the 0..0.5 m stroke) trips the stroke
// fault: the true piston is then within 1 mm of the stop, the valve closed
// in that tick, and it never leaves [0, 0.5] m. Without switches
// (EndSwitchModel::none()) the same run takes the piston past the stop:
// the switch is what stops it.
#include <cmath>
#include <cstdint>

#include "aquaservo/core/model.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/end_switch_model.h"
#include "aquaservo/plant_sim/plant.h"
#include "check.h"

using namespace aquaservo;
using F = supervisor::FaultCode;

namespace {

struct DriftRun {
  F first_fault = F::kNone;
  std::int64_t fault_tick = -1;
  double x_at_fault_m = 0.0;  // true piston position at the fault's tick
  double x_min_m = 1e9;       // true piston extremes over the run
  double x_max_m = -1e9;
};

// Supervised run at setpoint r_m from rest there, the sensor drifting at
// drift_mps (reading = true position - drift_mps t), for seconds s.
DriftRun run(double r_m, double drift_mps, double seconds, bool switches) {
  plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
  plant.reset_at_rest(r_m);
  hal::HostSimBackend backend(plant, {});
  if (!switches) backend.set_end_switches(plant_sim::EndSwitchModel::none());
  loop::ControlLoop<hal::HostSimBackend> control(backend);
  core::ControllerConfig cfg;
  cfg.setpoint_m = static_cast<float>(r_m);
  CHECK(control.configure(cfg) == core::ConfigError::kOk);
  const hal::AdcScale adc = backend.position_scale();
  DriftRun out;
  const auto ticks = static_cast<std::int64_t>(seconds * 1000.0);
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const double x = plant.position_m();
    out.x_min_m = std::fmin(out.x_min_m, x);
    out.x_max_m = std::fmax(out.x_max_m, x);
    // A +-1 um deterministic dither: a real sensor's code moves every tick.
    // (Noise-free, the loop holds the drifting reading on one code while
    // the valve drives: that is the frozen-sensor monitor's case, which
    // the supervision observer then catches before a switch, issue 16.)
    const double dither_m = 1.0e-6 * (static_cast<double>((k * 7919) % 11) - 5.0) / 5.0;
    const double reading = x - drift_mps * static_cast<double>(k) * core::kControlPeriodS + dither_m;
    backend.override_next_sample(
        {static_cast<std::int32_t>(std::llround((reading - adc.offset_m) / adc.metres_per_count)), 0.0f, 0.0f,
         true});
    const supervisor::TickOutputs o = control.tick(
        loop::MasterInputs{supervisor::ControlWord::kRequestActive, true, true, static_cast<float>(r_m), 0});
    if (o.fault_taken != F::kNone && out.first_fault == F::kNone) {
      out.first_fault = o.fault_taken;
      out.fault_tick = k;
      out.x_at_fault_m = x;
      CHECK(!backend.valve_enabled());  // closed in the tick that saw the switch
    }
    backend.advance();
  }
  return out;
}

}  // namespace

int main() {
  const double inset = plant_sim::kEndSwitchInsetM;
  // Up: 0.496 m, 3 mm below the high switch at 0.499 m: ~3 s of drift.
  const DriftRun up = run(0.496, 1.0e-3, 5.0, true);
  CHECK(up.first_fault == F::kStrokeLimit);
  CHECK(up.fault_tick > 2500 && up.fault_tick < 3500);
  CHECK(up.x_at_fault_m >= 0.5 - inset && up.x_at_fault_m <= 0.5);
  CHECK(up.x_max_m <= 0.5 && up.x_min_m >= 0.0);
  CHECK(up.x_max_m - up.x_at_fault_m < 1.0e-4);  // it stops within 0.1 mm of the switch

  // Down: 0.004 m, 3 mm above the low switch at 0.001 m.
  const DriftRun down = run(0.004, -1.0e-3, 5.0, true);
  CHECK(down.first_fault == F::kStrokeLimit);
  CHECK(down.fault_tick > 2500 && down.fault_tick < 3500);
  CHECK(down.x_at_fault_m <= inset && down.x_at_fault_m >= 0.0);
  CHECK(down.x_min_m >= 0.0 && down.x_max_m <= 0.5);

  // No switches: nothing stops the drift, the piston leaves the stroke.
  const DriftRun blind = run(0.496, 1.0e-3, 5.0, false);
  CHECK(blind.first_fault == F::kNone || blind.fault_tick > 4000);
  CHECK(blind.x_max_m > 0.5);
  std::printf("drift 1 mm/s: high switch at tick %lld (x %.6f m, max %.6f m), low at tick %lld (x %.6f m); "
              "without switches max %.6f m\n",
              static_cast<long long>(up.fault_tick), up.x_at_fault_m, up.x_max_m,
              static_cast<long long>(down.fault_tick), down.x_at_fault_m, blind.x_max_m);
  return test::finish("test_end_switch_drift");
}
