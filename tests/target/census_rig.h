// The closed loop of tests/target/supervisor_census.cc: plant, sensor,
// the project's controller and the supervisor, with the loop shell's part
// rebuilt from firmware/loop's ControlLoop::tick(MasterInputs) field by
// field (it cannot be used itself: it is bound to a HAL backend), the
// faults the scenarios inject, and the class of each tick.
#pragma once

#include <cstdint>

#include "aquaservo/core/controller.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/innovation_bound.h"
#include "aquaservo/supervisor/supervisor.h"
#include "census_plant.h"

#ifndef CENSUS_SEED
#define CENSUS_SEED 1u
#endif
#ifndef CENSUS_NOISE_UM
#define CENSUS_NOISE_UM 5
#endif

// Markers and the measured call, defined in supervisor_census.cc.
extern "C" {
[[gnu::noinline]] void mark_begin();
[[gnu::noinline]] void mark_end();
[[gnu::noinline]] void kind_quiet();
[[gnu::noinline]] void kind_moving();
[[gnu::noinline]] void kind_setpoint();
[[gnu::noinline]] void kind_transition();
[[gnu::noinline]] void kind_fault();
[[gnu::noinline]] void kind_other();
}
[[gnu::noipa]] const aquaservo::supervisor::TickOutputs* sup_step(aquaservo::supervisor::Supervisor& s,
                                                   const aquaservo::supervisor::TickInputs& in);

namespace census {

using namespace aquaservo;
using supervisor::ControlWord;
using supervisor::DeviceState;
using supervisor::FaultCode;
using supervisor::Supervisor;
using supervisor::TickInputs;
using supervisor::TickOutputs;

constexpr float kNoiseStdM = CENSUS_NOISE_UM * 1e-6f;  // sensor noise std dev
constexpr hal::AdcScale kAdc = hal::kIdealAdc;  // the QEMU board's converters
constexpr hal::DacScale kDac = hal::kIdealDac;
constexpr std::uint32_t kPeriodStamps = 25000;  // 25 MHz timestamps, 1 kHz
constexpr core::ControllerConfig kControllerCfg{};
constexpr core::StepGains<float> kGains = core::make_step_gains<float>(kControllerCfg);
constexpr Zoh kPlant = zoh(core::kControlPeriodS);

// The census plant's own discretisation agrees with the design code's
// (core::kDesign, computed independently) to float precision: the plant
// is the nominal G(s), and both computations are checked by the other.
consteval bool zoh_matches_design() {
  constexpr double kTol = 1e-6;
  auto near = [](double x, double y) { return (x > y ? x - y : y - x) <= kTol * (1.0 + (y < 0 ? -y : y)); };
  for (int i = 0; i < 3; ++i) {
    if (!near(kPlant.gamma[i], core::kDesign.gamma(i, 0))) return false;
    for (int j = 0; j < 3; ++j)
      if (!near(kPlant.phi[i][j], core::kDesign.phi(i, j))) return false;
  }
  return true;
}
static_assert(zoh_matches_design());

inline supervisor::SupervisorConfig supervisor_cfg() {
  supervisor::SupervisorConfig c = supervisor::default_config();
  c.sensor_noise_m = kNoiseStdM;
  constexpr double sigma = supervisor::innovation_sigma_for(
      kControllerCfg, kNoiseStdM, supervisor::kInnovationModelFloorM, supervisor::kKalmanInnovationModelFloorM);
  c.innovation_sigma_m = static_cast<float>(sigma);
  return c;
}

// What the test injects; each field models one fault of issue 8's list.
struct Inject {
  bool open_wire = false;       // the position input reads below the converter range
  bool dac_mismatch = false;    // the DAC read-back differs from the code written
  bool overrun = false;         // the last tick's compute time exceeds the period
  bool link_lost = false;       // no command or heartbeat arrives
  bool valve_reversed = false;  // the plant gets the valve command negated
  bool stuck = false;           // the position code stops changing
  bool any() const { return open_wire || dac_mismatch || overrun || link_lost || valve_reversed || stuck; }
};

enum class Kind { kQuiet, kMoving, kSetpoint, kTransition, kFault, kOther };

// One axis: plant, converters, controller, supervisor and the loop shell's
// bookkeeping between ticks. Everything restarts with the scenario.
struct Rig {
  Plant plant{};
  Lcg noise{CENSUS_SEED};
  core::Controller<float> controller{kControllerCfg, kGains};
  Supervisor sup{supervisor_cfg(), {kAdc.metres_per_count, kPeriodStamps}};
  // The supervision observer's model, as the loop's configure() hands it over (issue 16).
  bool model_set = (sup.set_model(supervisor::plant_model(kGains, 0.0)), true);
  TickInputs in{};
  bool configured = false;
  // The master: control word, heartbeat, setpoint sent this tick.
  std::uint16_t control_word = 0;
  bool send_setpoint = false;
  float setpoint_m = 0.0f;
  float last_sent_m = -1.0f;
  Inject inject{};
  // Loop shell state carried to the next tick.
  float measured_m = 0.0f;
  std::int32_t valve_code = kDac.zero_code;
  bool enabled = false;
  std::uint32_t compute_stamps = 0;
  std::int32_t stuck_code = 0;
  std::uint16_t last_word = 0;
  std::uint32_t ticks = 0;
  std::uint32_t faults_taken = 0;
  FaultCode first_fault = FaultCode::kNone;
  std::uint32_t first_fault_tick = 0;

  explicit Rig(float x0_m) { plant.x[0] = x0_m; }

  void tick();
  void run(std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i) tick();
  }
  float error_m() const { return plant.x[0] - setpoint_m; }
};

// One supervised tick as ControlLoop::tick(MasterInputs) runs it.
inline void Rig::tick() {
  // Read: the position code of the true position plus noise; then the faults.
  const float x_m = plant.x[0], v_mps = plant.x[1];  // the axis at the sample
  std::int32_t code = code_of(x_m + noise.gauss(kNoiseStdM), kAdc);
  if (inject.stuck) code = stuck_code;
  stuck_code = code;
  if (inject.open_wire) code = kAdc.min_code - 5;
  in.tick = ticks;
  in.configured = configured;
  in.control_word = control_word;
  in.command_received = !inject.link_lost;  // a heartbeat every tick
  in.setpoint_received = send_setpoint;
  in.setpoint_m = setpoint_m;
  const bool valid = hal::code_valid(code, kAdc);
  in.position_input = valid ? supervisor::PositionInput::kValid : supervisor::PositionInput::kRange;
  in.position_code = code;
  if (valid) measured_m = hal::counts_to_metres(code, kAdc);
  in.position_m = measured_m;
  in.dac_readback_code = inject.dac_mismatch ? valve_code + 4096 : valve_code;
  in.enable_readback = enabled;
  in.compute_stamps = inject.overrun ? kPeriodStamps + 5000 : compute_stamps;
  in.missed_in_row = 0;
  const DeviceState before = sup.state();

  mark_begin();
  const TickOutputs* o = sup_step(sup, in);
  mark_end();
  const TickOutputs out = *o;

  // Step and write, as the loop does with the supervisor's decision.
  const bool drive = out.drive && valid;
  enabled = drive;
  valve_code = kDac.zero_code;
  in.valve_v = 0.0f;
  in.move_running = false;
  if (drive) {
    if (out.restart_estimator) controller.restart();
    controller.set_setpoint(out.setpoint_m);
    const core::Command<float> c = controller.step({measured_m, 0.0f, 0.0f});
    in.valve_v = c.valve_v;
    in.velocity_est_mps = c.estimate(1, 0);
    in.innovation_m = c.innovation_m;
    valve_code = hal::volts_to_counts(c.valve_v, kDac);
  }
  in.innovation_valid = true;
  in.dac_written_code = valve_code;
  in.enable_written = enabled;
  // The tick's compute time as the timer would give it: 20-24 % of the period.
  compute_stamps = 5000 + (noise.next() >> 22);

  // The plant over the period under the valve's held voltage (closed centre when disabled).
  float u_v = enabled ? volts_of(valve_code, kDac) : 0.0f;
  if (inject.valve_reversed) u_v = -u_v;
  plant.step(kPlant, u_v);

  // The class of the tick, from what the harness knows.
  const bool new_setpoint = send_setpoint && setpoint_m != last_sent_m;
  if (send_setpoint) last_sent_m = setpoint_m;
  const float off_m = out.drive ? x_m - out.setpoint_m : 0.0f;
  const bool moving = v_mps > 5e-4f || v_mps < -5e-4f || off_m > 25e-6f || off_m < -25e-6f;
  Kind k = Kind::kQuiet;
  if (out.fault_taken != FaultCode::kNone) k = Kind::kFault;
  else if (out.state != before) k = Kind::kTransition;
  else if (new_setpoint) k = Kind::kSetpoint;
  else if (inject.any() || control_word != last_word || out.state == DeviceState::kInit) k = Kind::kOther;
  else if (moving) k = Kind::kMoving;
  if (out.fault_taken != FaultCode::kNone) {
    if (faults_taken++ == 0) {
      first_fault = out.fault_taken;
      first_fault_tick = ticks;
    }
  }
  last_word = control_word;
  send_setpoint = false;
  ++ticks;
  switch (k) {
    case Kind::kQuiet: kind_quiet(); break;
    case Kind::kMoving: kind_moving(); break;
    case Kind::kSetpoint: kind_setpoint(); break;
    case Kind::kTransition: kind_transition(); break;
    case Kind::kFault: kind_fault(); break;
    case Kind::kOther: kind_other(); break;
  }
}

}  // namespace census
