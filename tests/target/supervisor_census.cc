// Bare-metal census of Supervisor::step on the Cortex-M4F: every tick of
// several closed-loop scenarios is counted, not a few hand-made ticks
// (docs/supervisor.md, "Cost per tick"). The image closes the loop itself:
// the plant G(s) = 324 / (s^3 + 36 s^2 + 32400 s) (exact zero-order-hold
// discretisation computed here at compile time), the project's controller
// (firmware/core, pole-placement observer, Kp 2500 V/m) and the tick shell
// of firmware/loop's ControlLoop::tick(MasterInputs) rebuilt field by field
// (position code through the QEMU board's converter, read-back, compute
// time, the last step's estimate and innovation), with Gaussian sensor noise
// (5 um by default) from a seeded LCG. Each Supervisor::step runs between mark_begin()
// and mark_end(); after each tick a kind_*() marker names its class and a
// scen_begin() marker opens each scenario. tests/target/supervisor_census.sh
// counts the instructions between the markers under QEMU; the image prints
// (semihosting) the seed and, per scenario, what happened and whether it is
// what the scenario was built to show ("ok"/"FAIL"), then exits.
#include <cstdint>

#include "aquaservo/core/controller.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/innovation_bound.h"
#include "aquaservo/supervisor/supervisor.h"
#include "census_plant.h"
#include "semihosting.h"

#ifndef CENSUS_SEED
#define CENSUS_SEED 1u
#endif
#ifndef CENSUS_NOISE_UM
#define CENSUS_NOISE_UM 5
#endif

using namespace aquaservo;
using supervisor::ControlWord;
using supervisor::DeviceState;
using supervisor::FaultCode;
using supervisor::Supervisor;
using supervisor::TickInputs;
using supervisor::TickOutputs;

extern "C" {
[[gnu::noinline, gnu::used]] void mark_begin() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void mark_end() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void scen_begin() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_quiet() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_moving() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_setpoint() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_transition() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_fault() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_other() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_baseline() { asm volatile(""); }
}

// The measured call and its empty twin of the same shape, a call taking
// the same arguments and returning a pointer (its body: the address load
// and the return), subtracted from every tick as
// tests/target/supervisor_cost.sh subtracts its empty call. noipa: the
// caller may assume nothing about either.
[[gnu::noipa]] const TickOutputs* sup_step(Supervisor& s, const TickInputs& in) { return &s.step(in); }
TickOutputs g_empty_out;
[[gnu::noipa]] const TickOutputs* sup_empty(Supervisor&, const TickInputs&) { return &g_empty_out; }

namespace {

constexpr float kNoiseStdM = CENSUS_NOISE_UM * 1e-6f;  // sensor noise std dev
constexpr hal::AdcScale kAdc = hal::kIdealAdc;  // the QEMU board's converters
constexpr hal::DacScale kDac = hal::kIdealDac;
constexpr std::uint32_t kPeriodStamps = 25000;  // 25 MHz timestamps, 1 kHz
constexpr core::ControllerConfig kControllerCfg{};
constexpr core::StepGains<float> kGains = core::make_step_gains<float>(kControllerCfg);
constexpr census::Zoh kPlant = census::zoh(core::kControlPeriodS);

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

supervisor::SupervisorConfig supervisor_cfg() {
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
  census::Plant plant{};
  census::Lcg noise{CENSUS_SEED};
  core::Controller<float> controller{kControllerCfg, kGains};
  Supervisor sup{supervisor_cfg(), {kAdc.metres_per_count, kPeriodStamps}};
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
void Rig::tick() {
  // Read: the position code of the true position plus noise; then the faults.
  std::int32_t code = census::code_of(plant.x[0] + noise.gauss(kNoiseStdM), kAdc);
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
  float u_v = enabled ? census::volts_of(valve_code, kDac) : 0.0f;
  if (inject.valve_reversed) u_v = -u_v;
  plant.step(kPlant, u_v);

  // The class of the tick, from what the harness knows.
  const bool new_setpoint = send_setpoint && setpoint_m != last_sent_m;
  if (send_setpoint) last_sent_m = setpoint_m;
  const float off_m = out.drive ? plant.x[0] - out.setpoint_m : 0.0f;
  const bool moving = plant.x[1] > 5e-4f || plant.x[1] < -5e-4f || off_m > 25e-6f || off_m < -25e-6f;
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

void baseline(Rig& r) {
  mark_begin();
  const TickOutputs* o = sup_empty(r.sup, r.in);
  mark_end();
  asm volatile("" ::"r"(o));
  kind_baseline();
}

const char* state_name(DeviceState s) {
  switch (s) {
    case DeviceState::kInit: return "INIT";
    case DeviceState::kDisabled: return "DISABLED";
    case DeviceState::kHold: return "HOLD";
    case DeviceState::kActive: return "ACTIVE";
    case DeviceState::kFaultDisabled: return "FAULT_DISABLED";
    case DeviceState::kFaultHold: return "FAULT_HOLD";
    case DeviceState::kFaultReaction: return "FAULT_REACTION";
  }
  return "?";
}

// Every scenario's start: INIT, configured, DISABLED -> HOLD -> ACTIVE by
// control word, then 150 ticks at rest on 0.28 m.
Rig& start(Rig& r) {
  r = Rig(0.28f);
  scen_begin();
  baseline(r);
  r.run(3);
  r.configured = true;
  r.control_word = ControlWord::kRequestDisabled;
  r.run(20);
  r.control_word = ControlWord::kRequestHold;
  r.run(30);
  r.control_word = ControlWord::kRequestActive;
  r.setpoint_m = 0.28f;
  r.run(150);
  return r;
}

// The fault reset sequence: request DISABLED, raise the reset bit (its
// rising edge acts), drop it again; back to DISABLED.
void fault_reset(Rig& r) {
  r.control_word = ControlWord::kRequestDisabled;
  r.run(20);
  r.control_word = ControlWord::kRequestDisabled | ControlWord::kFaultReset;
  r.run(20);
  r.control_word = ControlWord::kRequestDisabled;
  r.run(20);
}

// One line per scenario: what happened, and ok when it is what the
// scenario was built to show (the census counts only scenarios that did).
void report(const char* name, const Rig& r, bool ok) {
  semi::put("scenario ");
  semi::put(name);
  semi::put(" ticks ");
  semi::put_uint(r.ticks);
  semi::put(" state ");
  semi::put(state_name(r.sup.state()));
  semi::put(" faults ");
  semi::put_uint(r.faults_taken);
  semi::put(" first ");
  semi::put_uint(static_cast<std::uint32_t>(r.first_fault));
  semi::put(" error_um ");
  semi::put_int(static_cast<std::int32_t>(r.error_m() * 1e6f));
  semi::put(ok ? " ok\n" : " FAIL\n");
}

bool settled_on(const Rig& r, float target_m) {
  return r.sup.state() == DeviceState::kActive && r.faults_taken == 0 && r.setpoint_m == target_m &&
         r.error_m() < 50e-6f && r.error_m() > -50e-6f;
}

// A step from 0.28 m to target_m, n ticks to settle.
void step_scenario(Rig& r, const char* name, float target_m, std::uint32_t n) {
  start(r);
  r.setpoint_m = target_m;
  r.send_setpoint = true;
  r.run(n);
  report(name, r, settled_on(r, target_m));
}

// A fault injected in ACTIVE at rest (or, for the reversed valve, with a
// step asked for so the valve is driven), held hold_ticks, then removed
// and reset: it must be code, and the sequence must end in DISABLED.
void fault_scenario(Rig& r, const char* name, bool Inject::*what, FaultCode code, std::uint32_t hold_ticks) {
  start(r);
  r.inject.*what = true;
  if (what == &Inject::valve_reversed) {
    r.setpoint_m = 0.30f;
    r.send_setpoint = true;
  }
  r.run(hold_ticks);
  r.inject = Inject{};
  r.run(30);
  fault_reset(r);
  report(name, r, r.first_fault == code && r.sup.state() == DeviceState::kDisabled);
}

Rig g_rig{0.28f};

}  // namespace

int main() {
  semi::put("seed ");
  semi::put_uint(CENSUS_SEED);
  semi::put(" noise_um ");
  semi::put_uint(CENSUS_NOISE_UM);
  semi::put("\n");
  Rig& r = g_rig;
  step_scenario(r, "short_step", 0.30f, 800);
  step_scenario(r, "long_step", 0.45f, 2600);

  // Quiet: ACTIVE, HOLD and DISABLED at rest, no setpoint sent.
  start(r);
  r.run(500);
  r.control_word = ControlWord::kRequestHold;
  r.run(200);
  r.control_word = ControlWord::kRequestDisabled;
  r.run(100);
  report("quiet", r, r.faults_taken == 0 && r.sup.state() == DeviceState::kDisabled);

  // A PLC sending a setpoint every tick: the same value, a 20 mm/s ramp of
  // new values to 0.30 m, the same value again.
  start(r);
  for (int i = 0; i < 300; ++i) { r.send_setpoint = true; r.tick(); }
  for (int i = 1; i <= 1000; ++i) {
    r.setpoint_m = 0.28f + 2e-5f * static_cast<float>(i);
    r.send_setpoint = true;
    r.tick();
  }
  r.setpoint_m = 0.30f;
  for (int i = 0; i < 300; ++i) { r.send_setpoint = true; r.tick(); }
  report("streamed", r, settled_on(r, 0.30f));

  // HOLD <-> ACTIVE every 40 ticks, a 5 mm setpoint change in each ACTIVE spell.
  start(r);
  for (int i = 0; i < 10; ++i) {
    r.control_word = ControlWord::kRequestHold;
    r.run(40);
    r.control_word = ControlWord::kRequestActive;
    r.run(5);
    r.setpoint_m = (i & 1) ? 0.28f : 0.285f;
    r.send_setpoint = true;
    r.run(35);
  }
  r.run(300);
  report("hold_active", r, settled_on(r, 0.28f));

  fault_scenario(r, "open_wire", &Inject::open_wire, FaultCode::kPositionRange, 20);
  fault_scenario(r, "dac_readback", &Inject::dac_mismatch, FaultCode::kDacReadback, 20);
  fault_scenario(r, "overrun", &Inject::overrun, FaultCode::kOverrun, 1);
  fault_scenario(r, "link_loss", &Inject::link_lost, FaultCode::kLinkTimeout, 80);
  fault_scenario(r, "valve_reversed", &Inject::valve_reversed, FaultCode::kValveDirection, 200);
  fault_scenario(r, "sensor_stuck", &Inject::stuck, FaultCode::kSensorFrozen, 40);
  semi::put("end\n");
  semi::exit();
}
