// The closed loop of tests/target/supervisor_census.cc: plant, sensor and
// faults on the census side, and on the firmware side the whole supervised
// tick as the target's FirmwareApp::tick_supervised() runs it: the real
// loop::ControlLoop (sample verdict, supervisor, controller, profiled moves,
// timing record, valve write) on a census backend, then the trace ring's
// record (app::TelemetryService, armed for every scenario). Each scenario's
// ticks are classed for the census.
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/app/telemetry_service.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/motion/limits.h"
#include "aquaservo/protocol/telemetry_codec.h"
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

// Markers, defined in supervisor_census.cc.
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

// The census board: what the firmware's HAL facade asks for, fed by the rig
// before each tick (the sample, the read-back) and read by it after (the
// valve code and enable). Time stamps advance by the tick's compute time
// per call, so the loop measures (end - start) the compute time the rig chose.
struct CensusBackend {
  hal::SensorSample sample{};
  std::int32_t code = kDac.zero_code;
  bool enabled = false;
  bool readback_given = false;    // the read-back shows readback_code instead of code
  std::int32_t readback_code = 0;
  mutable std::uint32_t stamp = 0;
  std::uint32_t compute = 5000;  // stamps each timestamp() call moves on: the loop's compute time
  hal::SensorSample read_sensors() { return sample; }
  void write_valve(std::int32_t c) { code = c; }
  void set_valve_enabled(bool on) { enabled = on; }
  void refresh_watchdog() {}
  hal::Tick now_ticks() const { return 0; }
  std::uint32_t timestamp() const { return stamp += compute; }
  std::uint32_t timestamp_hz() const { return 25000000; }
  hal::AdcScale position_scale() const { return kAdc; }
  hal::DacScale valve_scale() const { return kDac; }
  hal::ValveReadback valve_readback() const { return {readback_given ? readback_code : code, enabled}; }
};
static_assert(hal::Backend<CensusBackend>);

// The trace capture's link for arming it: nothing is sent anywhere.
struct NullLink {
  void serial_write(const std::uint8_t*, std::size_t) {}
  void mask_ticks(bool) {}
  std::uint32_t timestamp() const { return 0; }
  std::uint32_t timestamp_hz() const { return 25000000; }
};

using Loop = loop::ControlLoop<CensusBackend>;

// The firmware's part of one tick, measured: FirmwareApp::tick_supervised()
// without the identification hooks (no experiment runs here): the loop's
// supervised tick with its timing record, then the trace ring's record.
struct Firmware {
  CensusBackend board{};
  Loop loop{board};
  app::TelemetryService telemetry{};
  TickOutputs last{};
};

[[gnu::noipa]] inline void whole_tick(Firmware& f, const loop::MasterInputs& m) {
  f.last = f.loop.tick(m, f.board.stamp);
  if (f.telemetry.ring().recording()) f.telemetry.record(f.loop, f.last, f.last.status_word);
}

// One axis: plant, converters, the firmware and the master. Everything
// restarts with the scenario.
struct Rig {
  Plant plant{};
  Lcg noise{CENSUS_SEED};
  Firmware fw{};
  bool configured = false;
  // The master: control word, heartbeat, setpoint sent this tick.
  std::uint16_t control_word = 0;
  bool send_setpoint = false;
  float setpoint_m = 0.0f;
  float last_sent_m = -1.0f;
  Inject inject{};
  std::int32_t stuck_code = 0;
  std::uint16_t last_word = 0;
  std::uint32_t ticks = 0;
  std::uint32_t faults_taken = 0;
  FaultCode first_fault = FaultCode::kNone;
  std::uint32_t first_fault_tick = 0;

  explicit Rig(float x0_m) {
    plant.x[0] = x0_m;
    // The trace capture armed, triggered by a fault, as a master would leave it.
    NullLink link;
    const protocol::Wire w = protocol::encode(protocol::TraceArm{100, true});
    protocol::Frame f{};
    f.type = w.bytes[2];
    f.length = w.bytes[3];
    for (std::size_t i = 0; i < f.length; ++i) f.payload[i] = w.bytes[protocol::kHeaderBytes + i];
    fw.telemetry.handle(f, link, fw.loop.timing());
  }
  // The configuration, then the monitors for the census's sensor noise.
  bool configure() {
    return fw.loop.configure(kControllerCfg) == core::ConfigError::kOk &&
           fw.loop.supervisor().configure(supervisor_cfg());
  }
  // A profiled move to target_m under motion::default_limits(), as the link's
  // 0x30 takes it: the loop plans it, the master's setpoint is its target.
  bool move_to(float target_m) {
    if (!fw.loop.move_to(target_m, motion::default_limits())) return false;
    setpoint_m = target_m;
    send_setpoint = true;
    return true;
  }
  const supervisor::Supervisor& sup() const { return fw.loop.supervisor(); }
  void tick();
  void run(std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i) tick();
  }
  float error_m() const { return plant.x[0] - setpoint_m; }
};

// One tick: the sample and the master's side, the firmware's tick
// measured, then the plant over the period and the class of the tick.
inline void Rig::tick() {
  const float x_m = plant.x[0], v_mps = plant.x[1];  // the axis at the sample
  std::int32_t code = code_of(x_m + noise.gauss(kNoiseStdM), kAdc);
  if (inject.stuck) code = stuck_code;
  stuck_code = code;
  if (inject.open_wire) code = kAdc.min_code - 5;
  CensusBackend& b = fw.board;
  b.sample = {code, 0.0f, 0.0f, false};
  b.readback_given = inject.dac_mismatch;
  b.readback_code = b.code + 4096;
  // The tick's compute time as the timer would give it: 20-24 % of the
  // period, or beyond it (overrun).
  b.compute = inject.overrun ? kPeriodStamps + 5000 : 5000 + (noise.next() >> 22);
  const loop::MasterInputs m{control_word, !inject.link_lost, send_setpoint, setpoint_m, 0};
  const DeviceState before = sup().state();
  if (configured && before == DeviceState::kInit) configure();

  mark_begin();
  whole_tick(fw, m);
  mark_end();
  const TickOutputs out = fw.last;

  // The plant over the period under the valve's held voltage (closed centre when disabled).
  float u_v = b.enabled ? volts_of(b.code, kDac) : 0.0f;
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
