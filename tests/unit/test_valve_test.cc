// The technician's valve and polarity test on the target application
// (TechnicianService behind FirmwareApp) against the paper's linear plant
// with 5 um of seeded sensor noise (tests/unit/plant_rig.h): the measured
// velocity gain is within 5 % of the plant's Kqa (0.01 m/s/V) for both
// signs of the command and three noise seeds; a plant whose valve is
// reversed is reported reversed (negative gain, the valve.sign to set)
// and the TRUE piston travel never exceeds the travel limit, stopped by
// the valve-direction monitor or, with that monitor off, by the test's
// own travel limit. Every bad setting is refused with its reason, and
// outside DISABLED, with a drive pending and while an identification is
// armed; a test ends in DISABLED, hands the request back only after the
// master's DISABLED, and restores the two monitors it switched off. The
// fault-detail reply of the valve-direction fault names the position the
// piston was at, the monitor's threshold and its reaction.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "check.h"
#include "plant_rig.h"

namespace {

using namespace aquaservo;
using protocol::Status;
using protocol::ValveTestPhase;
using technician::ValveTestConfig;
using technician::ValveTestError;
using test::PlantRig;
using State = supervisor::DeviceState;
namespace tm = protocol::technician_msg;

constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr std::uint16_t kDisabled = supervisor::ControlWord::kRequestDisabled;
constexpr double kStartM = 0.25;
constexpr double kKqa = core::kNominalPlant.kqa_mps_per_v;

protocol::StatusReply start(PlantRig& r, const ValveTestConfig& c) {
  return test::status_of(r.request(protocol::encode(protocol::ValveTestStart{c})));
}

protocol::ValveTestReply get(PlantRig& r) {
  protocol::ValveTestReply v{};
  CHECK(protocol::decode(r.request(protocol::encode_empty(tm::kValveTestGet)), v));
  return v;
}

bool monitor_enabled(PlantRig& r, supervisor::Monitor m) {
  protocol::MonitorWire w{};
  CHECK(protocol::decode(r.request(protocol::encode(protocol::MonitorGet{m})), w, true));
  return w.enabled;
}

// Runs an armed test: ACTIVE until it ends, then DISABLED. Returns the
// largest true piston travel from where it started over the run and 300
// ticks after (the piston coasting to rest).
double run(PlantRig& r) {
  const double x0 = r.plant.position_m();
  double worst_m = 0.0;
  r.word = kActive;
  for (int k = 0; k < 3000 && get(r).phase <= ValveTestPhase::kRunning; ++k) {
    r.tick();
    worst_m = std::fmax(worst_m, std::fabs(r.plant.position_m() - x0));
  }
  // The request stays lowered after the end although the master asks ACTIVE.
  for (int k = 0; k < 300; ++k) {
    const protocol::TickReply t = r.tick();
    CHECK(!t.valve_enabled);
    worst_m = std::fmax(worst_m, std::fabs(r.plant.position_m() - x0));
  }
  r.word = kDisabled;
  r.tick();
  CHECK(r.state() == State::kDisabled || supervisor::is_fault(r.state()));
  return worst_m;
}

void refusals() {
  PlantRig r(kStartM, 5e-6, 1);
  CHECK(r.state() == State::kDisabled);
  struct Bad { const char* what; ValveTestConfig c; ValveTestError e; };
  ValveTestConfig c{};
  Bad bad[] = {{"0.01 V", c, ValveTestError::kVoltage},   {"-2.5 V", c, ValveTestError::kVoltage},
               {"NaN V", c, ValveTestError::kVoltage},    {"99 ticks", c, ValveTestError::kDuration},
               {"2001 ticks", c, ValveTestError::kDuration}, {"settle too long", c, ValveTestError::kSettle},
               {"0.4 mm", c, ValveTestError::kTravel},    {"NaN travel", c, ValveTestError::kTravel},
               {"21 mm", c, ValveTestError::kTravel}};
  bad[0].c.voltage_v = 0.01f;
  bad[1].c.voltage_v = -2.5f;
  bad[2].c.voltage_v = std::nanf("");
  bad[3].c.duration_ticks = 99;
  bad[4].c.duration_ticks = 2001;
  bad[5].c.settle_ticks = 690;
  bad[6].c.travel_limit_m = 0.0004f;
  bad[7].c.travel_limit_m = std::nanf("");
  bad[8].c.travel_limit_m = 0.021f;
  for (const Bad& b : bad) {
    const protocol::StatusReply s = start(r, b.c);
    if (s.status != Status::kBadValue || s.detail != static_cast<std::uint8_t>(b.e))
      std::fprintf(stderr, "%s: status %d detail %d\n", b.what, static_cast<int>(s.status), s.detail);
    CHECK(s.status == Status::kBadValue && s.detail == static_cast<std::uint8_t>(b.e));
  }
  // No room: 20 mm from 10 mm above the soft minimum (2 mm).
  PlantRig low(0.012, 0.0, 1);
  ValveTestConfig wide{};
  wide.travel_limit_m = 0.02f;
  CHECK(start(low, wide).detail == static_cast<std::uint8_t>(ValveTestError::kRoom));
  // A damaged frame, a get with a payload.
  const protocol::Wire w = protocol::encode(protocol::ValveTestStart{c});
  CHECK(test::status_of(r.request(protocol::encode_frame(w.bytes[2], w.bytes + 4, w.bytes[3] - 1u))).status ==
        Status::kBadFrame);
  const std::uint8_t one = 1;
  CHECK(test::status_of(r.request(protocol::encode_frame(0x72, &one, 1))).status == Status::kBadFrame);
  // An identification armed: refused busy-wise (bad state), and the reverse.
  CHECK(test::status_of(r.request(protocol::encode(protocol::IdentStart{ident::IdentConfig{}}))).status ==
        Status::kOk);
  CHECK(start(r, c).status == protocol::kBadState);
  CHECK(test::status_of(r.request(protocol::encode_empty(protocol::ident_msg::kAbort))).status == Status::kOk);
  r.tick();
  CHECK(start(r, c).status == Status::kOk);
  CHECK(test::status_of(r.request(protocol::encode(protocol::IdentStart{ident::IdentConfig{}}))).status ==
        protocol::kBadState);
  CHECK(start(r, c).status == Status::kBusy);  // already armed
  CHECK(test::status_of(r.request(protocol::encode_empty(tm::kValveTestAbort))).status == Status::kOk);
  CHECK(get(r).phase == ValveTestPhase::kAborted);
  // ACTIVE: refused with the state.
  r.word = kActive;
  for (int k = 0; k < 5; ++k) r.tick();
  CHECK(r.state() == State::kDisabled);  // the abort holds the request lowered
  r.word = kDisabled;
  r.tick();
  r.word = kActive;
  for (int k = 0; k < 5; ++k) r.tick();
  CHECK(r.state() == State::kActive);
  const protocol::StatusReply s = start(r, c);
  CHECK(s.status == protocol::kBadState && s.detail == static_cast<std::uint8_t>(State::kActive));
}

// The linear plant: the gain within 5 % of Kqa, both directions.
void gain(float volts, std::uint64_t seed, float travel_limit_m = 0.005f) {
  PlantRig r(kStartM, 5e-6, seed);
  ValveTestConfig c{};
  c.voltage_v = volts;
  c.travel_limit_m = travel_limit_m;
  CHECK(start(r, c).status == Status::kOk);
  CHECK(get(r).phase == ValveTestPhase::kArmed);
  CHECK(!monitor_enabled(r, supervisor::Monitor::kFollowingError));
  const double worst_m = run(r);
  const protocol::ValveTestReply v = get(r);
  const double g = static_cast<double>(v.result.gain_mps_per_v);
  std::printf("valve test %+.2f V seed %llu: phase %u, %u ticks, travel %+.6f m, gain %.6f m/s/V (Kqa %.4f, %+.2f %%), "
              "true travel %.6f m\n", static_cast<double>(volts), static_cast<unsigned long long>(seed),
              static_cast<unsigned>(v.phase), v.result.ticks, static_cast<double>(v.result.travel_m), g, kKqa,
              100.0 * (g - kKqa) / kKqa, worst_m);
  CHECK(v.phase == ValveTestPhase::kDone);
  CHECK(v.result.gain_valid);
  CHECK_REL(g, kKqa, 0.05);
  CHECK((v.result.travel_m > 0.0f) == (volts > 0.0f));
  CHECK(worst_m <= static_cast<double>(c.travel_limit_m));
  CHECK(v.valve_sign == 1.0f);
  CHECK(r.state() == State::kDisabled);
  r.app.poll();  // the main context restores the monitors
  CHECK(monitor_enabled(r, supervisor::Monitor::kFollowingError));
  CHECK(monitor_enabled(r, supervisor::Monitor::kInnovation));
}

// A reversed valve: reported reversed, never beyond the travel limit.
void reversed(bool direction_monitor) {
  PlantRig r(kStartM, 5e-6, 7, true);
  if (!direction_monitor) {
    const protocol::MonitorWire off{supervisor::Monitor::kValveDirection, false, supervisor::Reaction::kDisable,
                                    1.0e-4f, 1};
    CHECK(test::status_of(r.request(protocol::encode(off))).status == Status::kOk);
  }
  ValveTestConfig c{};
  c.voltage_v = 1.0f;
  c.travel_limit_m = 0.002f;
  CHECK(start(r, c).status == Status::kOk);
  const double worst_m = run(r);
  const protocol::ValveTestReply v = get(r);
  std::printf("reversed valve, direction monitor %s: phase %u fault %u, %u ticks, travel %+.6f m, gain %.6f "
              "(valid %d), true travel %.6f m (limit %.4f)\n", direction_monitor ? "on" : "off",
              static_cast<unsigned>(v.phase), static_cast<unsigned>(v.fault), v.result.ticks,
              static_cast<double>(v.result.travel_m), static_cast<double>(v.result.gain_mps_per_v),
              v.result.gain_valid, worst_m, static_cast<double>(c.travel_limit_m));
  CHECK(v.result.travel_m < 0.0f);  // the piston went against the command: reversed
  CHECK(worst_m <= static_cast<double>(c.travel_limit_m));
  if (direction_monitor) {
    CHECK(v.phase == ValveTestPhase::kFault);
    CHECK(v.fault == static_cast<std::uint8_t>(supervisor::FaultCode::kValveDirection));
    // The fault in words: its position, the monitor's threshold and reaction.
    protocol::FaultDetail d{};
    CHECK(protocol::decode(r.request(protocol::encode(protocol::FaultDetailRead{0})), d));
    CHECK(d.size == 1 && d.code == static_cast<std::uint8_t>(supervisor::FaultCode::kValveDirection));
    CHECK(d.position_known);
    // Where it tripped: past the monitor's 0.1 mm the wrong way, inside the
    // travel limit (the model-velocity run of the supervision observer,
    // issue 16, trips a few ticks after the raw 0.1 mm).
    CHECK(static_cast<double>(d.position_m) < kStartM - 1.0e-4);
    CHECK(static_cast<double>(d.position_m) > kStartM - static_cast<double>(c.travel_limit_m));
    CHECK(d.value > 1.0e-4f && d.threshold == 1.0e-4f && d.monitor_enabled);
    CHECK(d.reaction == static_cast<std::uint8_t>(supervisor::Reaction::kDisable));
  } else {
    // Stopped by its own travel limit before the gain window: reversed by
    // the travel's sign alone.
    CHECK(v.phase == ValveTestPhase::kTravel);
  }
}

}  // namespace

extern "C" void aquaservo_on_tick() { aquaservo::test::rig_app()->tick(); }

int main() {
  refusals();
  for (std::uint64_t seed : {1u, 2u, 3u}) gain(0.5f, seed);
  gain(-0.5f, 4);
  gain(2.0f, 5, 0.02f);  // 20 mm/s for 0.7 s: 14 mm
  reversed(true);
  reversed(false);
  return test::finish("test_valve_test");
}
