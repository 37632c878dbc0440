// Bare-metal census of the whole supervised tick on the Cortex-M4F (issue
// 16): every tick of several closed-loop scenarios is counted, not a few
// hand-made ticks (docs/supervisor.md, "Cost per tick"). The image closes
// the loop itself: the plant G(s) = 324 / (s^3 + 36 s^2 + 32400 s)
// (census_plant.h: exact zero-order-hold discretisation computed at
// compile time), and the firmware's tick as the target runs it
// (census_rig.h): loop::ControlLoop's supervised tick (sample verdict,
// supervisor, the project's controller with the pole-placement observer,
// Kp 2500 V/m, profiled moves, the timing record, the valve write) and the
// trace ring's record, with Gaussian sensor noise (5 um by default) from a
// seeded LCG. Each tick runs between mark_begin() and mark_end(); after
// each tick a kind_*() marker names its class and a scen_begin() marker
// opens each scenario. tests/target/supervisor_census.sh counts the
// instructions between the markers under QEMU; the image prints
// (semihosting) the seed and, per scenario, what happened and whether it is
// what the scenario was built to show ("ok"/"FAIL"), then exits.
#include <new>

#include "census_rig.h"
#include "semihosting.h"

using namespace census;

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

// The empty twin of the measured call (whole_tick(), census_rig.h): the
// same arguments, no body, subtracted from every tick. noipa: the caller
// may assume nothing about either.
[[gnu::noipa]] void empty_tick(Firmware&, const aquaservo::loop::MasterInputs&) { asm volatile(""); }

namespace {

void baseline(Rig& r) {
  const aquaservo::loop::MasterInputs m{};
  mark_begin();
  empty_tick(r.fw, m);
  mark_end();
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
  const Lcg noise = r.noise;  // one noise sequence through every scenario
  r.~Rig();  // the loop holds its board by reference: made anew in place
  new (&r) Rig(0.28f);
  r.noise = noise;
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
  semi::put(state_name(r.sup().state()));
  semi::put(" faults ");
  semi::put_uint(r.faults_taken);
  semi::put(" first ");
  semi::put_uint(static_cast<std::uint32_t>(r.first_fault));
  semi::put(" at ");
  semi::put_uint(r.first_fault_tick);
  semi::put(" error_um ");
  semi::put_int(static_cast<std::int32_t>(r.error_m() * 1e6f));
  semi::put(ok ? " ok\n" : " FAIL\n");
}

bool settled_on(const Rig& r, float target_m) {
  return r.sup().state() == DeviceState::kActive && r.faults_taken == 0 && r.setpoint_m == target_m &&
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
  // A reversed valve and (since the supervision observer, issue 16) a
  // stuck sensor show once the valve commands motion: a move.
  if (what == &Inject::valve_reversed || what == &Inject::stuck) {
    r.setpoint_m = 0.30f;
    r.send_setpoint = true;
  }
  r.run(hold_ticks);
  r.inject = Inject{};
  r.run(30);
  fault_reset(r);
  report(name, r, r.first_fault == code && r.sup().state() == DeviceState::kDisabled);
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

  // A profiled move (default limits) re-targeted in mid-move.
  start(r);
  bool planned = r.move_to(0.40f);
  r.run(200);
  planned = planned && r.move_to(0.33f);
  r.run(1300);
  report("profiled_move", r, planned && settled_on(r, 0.33f));

  // Quiet: ACTIVE, HOLD and DISABLED at rest, no setpoint sent.
  start(r);
  r.run(500);
  r.control_word = ControlWord::kRequestHold;
  r.run(200);
  r.control_word = ControlWord::kRequestDisabled;
  r.run(100);
  report("quiet", r, r.faults_taken == 0 && r.sup().state() == DeviceState::kDisabled);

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
  // Since issue 16 the supervision observer's residual sees the reversal first.
  fault_scenario(r, "valve_reversed", &Inject::valve_reversed, FaultCode::kInnovation, 200);
  fault_scenario(r, "sensor_stuck", &Inject::stuck, FaultCode::kSensorFrozen, 40);
  semi::put("end\n");
  semi::exit();
}
