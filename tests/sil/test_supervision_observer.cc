// The supervision observer (issue 16): the reproductions, with the
// plant's TRUE position as the judge. A sensor stuck near the extended end
// (observer and differentiator estimators) is caught within 20 ms of the
// injection and the true piston never passes stroke.max_m = 0.5 m (before:
// 0.5062 m and 0.817 m); a load jam within 1.5 mm of the setpoint is caught
// within 200 ms and the valve is off (before: 2.12 V held for the whole
// run); a 0.5 mm offset at rest is caught at its tick with the measured
// and the differentiator estimators (before: never, no innovation without
// an observer); and the fault-free configurations the issue lists as false
// alarms (analog sensor, 12-bit ADC, Kp 1000, differentiator, 20 um noise,
// Kalman) take no fault, on steps and on a profiled move.
#include <cstdio>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/supervisor/device_state.h"
#include "check.h"

using namespace aquaservo;
using plant_sim::FaultKind;

namespace {

plant_sim::RunSpec step_spec(double start_m, double target_m, double seconds) {
  plant_sim::RunSpec spec{};
  spec.setpoint.kind = plant_sim::SetpointKind::kStep;
  spec.setpoint.start_m = start_m;
  spec.setpoint.target_m = target_m;
  spec.supervised = true;
  spec.ticks = static_cast<std::int64_t>(seconds * 1000.0 + 0.5);
  return spec;
}

struct Result {
  std::int64_t fault_tick = -1;
  std::uint8_t code = 0;
  double x_max_m = -1.0, x_min_m = 1.0;  // true piston position
  std::uint8_t final_state = 0;
  double final_u_v = 0.0;
};

Result run(plant_sim::RunSpec spec) {
  spec.supervisor = plant_sim::supervisor_config_for(spec.controller, spec.converters);
  const plant_sim::Trace t = plant_sim::run_sil(spec);
  Result r{};
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& row = t.rows[k];
    if (row.x[0] > r.x_max_m) r.x_max_m = row.x[0];
    if (row.x[0] < r.x_min_m) r.x_min_m = row.x[0];
    if (row.fault_taken != 0 && r.fault_tick < 0) {
      r.fault_tick = static_cast<std::int64_t>(k);
      r.code = row.fault_taken;
    }
  }
  r.final_state = t.rows.back().state;
  r.final_u_v = t.rows.back().u_v;
  return r;
}

constexpr auto kFaultDisabled = static_cast<std::uint8_t>(supervisor::DeviceState::kFaultDisabled);

void stuck_near_end(core::Estimator e, double start_m, double t_s) {
  plant_sim::RunSpec spec = step_spec(start_m, 0.495, 1.0);
  spec.controller.estimator = e;
  spec.faults = {{FaultKind::kStuck, t_s, 0.0}};
  const Result r = run(spec);
  const std::int64_t inject = spec.faults[0].tick();
  std::printf("stuck@%.2f from %.3f (estimator %d): fault %s at tick %lld, true x in [%.6f, %.6f] m\n", t_s,
              start_m, static_cast<int>(e), plant_sim::fault_code_name(r.code),
              static_cast<long long>(r.fault_tick), r.x_min_m, r.x_max_m);
  CHECK(r.fault_tick >= inject && r.fault_tick - inject <= 20);
  CHECK(r.x_max_m <= 0.5);
  CHECK(r.final_state == kFaultDisabled && r.final_u_v == 0.0);
}

void no_fault(const char* what, plant_sim::RunSpec spec) {
  const Result r = run(spec);
  std::printf("fault-free %-28s: %s (tick %lld)\n", what, r.fault_tick < 0 ? "no fault" : plant_sim::fault_code_name(r.code),
              static_cast<long long>(r.fault_tick));
  CHECK(r.fault_tick < 0);
  CHECK(r.final_state == static_cast<std::uint8_t>(supervisor::DeviceState::kActive));
}

}  // namespace

int main() {
  // The first reproduction (observer) and the differentiator one.
  stuck_near_end(core::Estimator::kObserver, 0.49, 0.05);
  stuck_near_end(core::Estimator::kDifferentiator, 0.493, 0.02);
  stuck_near_end(core::Estimator::kMeasured, 0.49, 0.05);

  {  // Load jam within 1.5 mm of the setpoint.
    plant_sim::RunSpec spec = step_spec(0.275, 0.28, 1.0);
    spec.converters.noise_std_m = 2e-6;
    spec.faults = {{FaultKind::kLoadJam, 0.05, 0.0}};
    const Result r = run(spec);
    std::printf("load-jam@0.05: fault %s at tick %lld\n", plant_sim::fault_code_name(r.code),
                static_cast<long long>(r.fault_tick));
    CHECK(r.fault_tick >= 50 && r.fault_tick - 50 <= 200);
    CHECK(r.final_state == kFaultDisabled && r.final_u_v == 0.0);
  }

  // A 0.5 mm offset at rest, whatever the estimator: the residual's tick.
  for (core::Estimator e : {core::Estimator::kObserver, core::Estimator::kDifferentiator, core::Estimator::kMeasured}) {
    // At 0.8 s: the differentiator's loop settles only after 0.6 s.
    plant_sim::RunSpec spec = step_spec(0.275, 0.28, 0.9);
    spec.controller.estimator = e;
    spec.converters.noise_std_m = 5e-6;
    spec.faults = {{FaultKind::kOffset, 0.8, 0.0005}};
    const Result r = run(spec);
    std::printf("offset 0.5 mm @0.8 (estimator %d): fault %s at tick %lld\n", static_cast<int>(e),
                plant_sim::fault_code_name(r.code), static_cast<long long>(r.fault_tick));
    CHECK(r.fault_tick >= 800 && r.fault_tick <= 802);
  }

  // The false alarms the issue lists, fault-free.
  {
    plant_sim::RunSpec s = step_spec(0.275, 0.28, 0.6);
    s.converters.sensor = plant_sim::PositionSensor::kAnalog;
    no_fault("--sensor analog", s);
  }
  {
    plant_sim::RunSpec s = step_spec(0.275, 0.28, 0.6);
    s.converters.adc_bits = 12;
    no_fault("--adc-bits 12", s);
  }
  {
    plant_sim::RunSpec s = step_spec(0.275, 0.28, 0.6);
    s.controller.kp_v_per_m = 1000.0f;
    no_fault("--kp 1000", s);
  }
  {
    plant_sim::RunSpec s = step_spec(0.25, 0.28, 0.6);
    s.controller.estimator = core::Estimator::kDifferentiator;
    no_fault("--estimator differentiator", s);
  }
  {
    plant_sim::RunSpec s = step_spec(0.275, 0.28, 0.6);
    s.converters.noise_std_m = 20e-6;
    no_fault("--noise-std 2e-5", s);
  }
  {
    plant_sim::RunSpec s = step_spec(0.275, 0.28, 0.6);
    s.converters.noise_std_m = 1e-5;
    s.controller.observer_gain = core::ObserverGain::kKalman;
    s.controller.design_noise_std_m = 1e-5f;
    no_fault("--observer kalman --noise-std 1e-5", s);
  }
  {  // A profiled move across 150 mm, supervised.
    plant_sim::RunSpec s = step_spec(0.25, 0.4, 2.0);
    s.setpoint.kind = plant_sim::SetpointKind::kMove;
    s.converters.noise_std_m = 5e-6;
    no_fault("profiled move 0.25 -> 0.4 m", s);
  }
  {  // A profiled move re-targeted mid-way, supervised.
    plant_sim::RunSpec s = step_spec(0.25, 0.4, 2.0);
    s.setpoint.kind = plant_sim::SetpointKind::kMove;
    s.setpoint.moves = {{400, 0.3f}};
    s.converters.noise_std_m = 5e-6;
    no_fault("move re-targeted to 0.3 m", s);
  }
  {  // A streamed sine (5 mm, 1 Hz) and a recorded trajectory, supervised.
    plant_sim::RunSpec s = step_spec(0.3, 0.3, 1.5);
    s.setpoint.kind = plant_sim::SetpointKind::kSine;
    s.setpoint.sine_amplitude_m = 0.005;
    s.setpoint.sine_freq_hz = 1.0;
    no_fault("sine 5 mm 1 Hz", s);
    s.setpoint.kind = plant_sim::SetpointKind::kTrajectory;
    s.setpoint.trajectory = {{0.0, 0.3}, {0.5, 0.31}, {1.0, 0.29}, {1.5, 0.29}};
    no_fault("trajectory 0.3 -> 0.31 -> 0.29 m", s);
  }
  return test::finish("test_supervision_observer");
}
