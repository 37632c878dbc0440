// The technician's null-offset adjustment on the target application
// (TechnicianService behind FirmwareApp) with the paper's linear plant
// behind it (tests/unit/plant_rig.h) whose valve has a null offset of
// +50 mV, 5 um of seeded sensor noise: held at rest in ACTIVE, the loop
// leaves a position error beyond 50 mV / Kp (20 um at the default
// 2500 V/m; 48 um with the observer's biased rates); the measurement finds
// the command that holds the axis at rest, -50 mV within 1 mV; stored as valve.null_offset_v (a parameter
// apply) it removes the error (below 2 um) and a second measurement finds
// about 0 V. The overlap compensation key pushes a non-zero command out by
// its value. Refusals: outside ACTIVE, a length out of range, a damaged frame.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "aquaservo/params/field_table.h"
#include "check.h"
#include "plant_rig.h"

namespace {

using namespace aquaservo;
using protocol::NullOffsetPhase;
using protocol::Status;
using test::PlantRig;
namespace tm = protocol::technician_msg;
constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr std::uint16_t kDisabled = supervisor::ControlWord::kRequestDisabled;
constexpr double kR = 0.25;

protocol::NullOffsetReply get(PlantRig& r) {
  protocol::NullOffsetReply v{};
  CHECK(protocol::decode(r.request(protocol::encode_empty(tm::kNullOffsetGet)), v));
  return v;
}

// Mean of r - y (the loop's setpoint minus the true position) over n
// ticks held in ACTIVE.
double mean_error_m(PlantRig& r, int n) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    r.tick();
    sum += static_cast<double>(r.app.loop().setpoint()) - r.plant.position_m();
  }
  return sum / n;
}

// Measures over `ticks` in ACTIVE; returns the board's reply.
protocol::NullOffsetReply measure(PlantRig& r, std::uint32_t ticks) {
  CHECK(test::status_of(r.request(protocol::encode(protocol::NullOffsetStart{ticks}))).status == Status::kOk);
  for (std::uint32_t k = 0; k < ticks + 5; ++k) r.tick();
  return get(r);
}

// Stages one field and applies the set (DISABLED).
void apply_field(PlantRig& r, const char* key, double value) {
  r.word = kDisabled;
  for (int k = 0; k < 5; ++k) r.tick();
  protocol::ParamReply rep{};
  CHECK(protocol::decode(r.request(protocol::encode(protocol::ParamCommandRequest{protocol::ParamOp::kRevert})), rep));
  const auto field = static_cast<std::uint8_t>(params::find_field(key));
  CHECK(protocol::decode(r.request(protocol::encode(protocol::ParamSetRequest{field, value})), rep));
  CHECK(rep.outcome == protocol::ParamOutcome::kOk);
  CHECK(protocol::decode(r.request(protocol::encode(protocol::ParamCommandRequest{protocol::ParamOp::kApply})), rep));
  CHECK(rep.outcome == protocol::ParamOutcome::kOk);
  r.word = kActive;
}

void adjust() {
  PlantRig r(kR, 5e-6, 11);
  r.valve_offset_v = 0.05;
  // The parameter set's setpoint: the loop holds where the rig started.
  apply_field(r, "valve.null_offset_v", 0.0);
  CHECK(r.app.loop().axis().valve_null_offset_v == 0.0f);
  for (int k = 0; k < 3000; ++k) r.tick();
  CHECK(r.state() == supervisor::DeviceState::kActive);
  const double before_m = mean_error_m(r, 1000);
  const protocol::NullOffsetReply m = measure(r, 3000);
  std::printf("null offset: error before %.3f um; measured %.5f V over %u ticks, drift %.3f um, "
              "at rest %d\n", 1e6 * before_m, static_cast<double>(m.result.mean_v), m.result.ticks,
              1e6 * static_cast<double>(m.result.drift_m), m.result.at_rest);
  // The offset pushes the piston out past the setpoint: at least 50 mV /
  // Kp (20 um) with the proportional law alone, more with the observer's
  // biased rate estimates (the offset is a disturbance its model lacks).
  CHECK(before_m < -0.05 / 2500.0);
  CHECK(m.phase == NullOffsetPhase::kDone && m.result.done && m.result.at_rest && m.result.ticks == 3000);
  CHECK_NEAR(static_cast<double>(m.result.mean_v), -0.05, 0.001);
  CHECK(m.offset_now_v == 0.0f);
  // Store it: the error is gone, a second measurement finds ~0 V more.
  apply_field(r, "valve.null_offset_v", static_cast<double>(m.result.mean_v));
  CHECK(r.app.loop().axis().valve_null_offset_v == m.result.mean_v);
  for (int k = 0; k < 3000; ++k) r.tick();
  const double after_m = mean_error_m(r, 1000);
  const protocol::NullOffsetReply m2 = measure(r, 3000);
  std::printf("null offset stored: error after %.3f um; measured again %.5f V (offset now %.5f V)\n", 1e6 * after_m,
              static_cast<double>(m2.result.mean_v), static_cast<double>(m2.offset_now_v));
  CHECK(std::fabs(after_m) < 2e-6 && std::fabs(after_m) < std::fabs(before_m) / 10.0);
  CHECK_NEAR(static_cast<double>(m2.result.mean_v), -0.05, 0.001);  // the total command, offset included
  CHECK(m2.offset_now_v == m.result.mean_v);
}

// Refusals, and the abort when the axis leaves ACTIVE.
void refusals() {
  PlantRig r(kR, 0.0, 1);
  protocol::StatusReply s = test::status_of(r.request(protocol::encode(protocol::NullOffsetStart{1000})));
  CHECK(s.status == protocol::kBadState && s.detail == static_cast<std::uint8_t>(supervisor::DeviceState::kDisabled));
  r.word = kActive;
  for (int k = 0; k < 10; ++k) r.tick();
  for (std::uint32_t bad : {199u, 10001u}) {
    s = test::status_of(r.request(protocol::encode(protocol::NullOffsetStart{bad})));
    CHECK(s.status == Status::kBadValue && s.detail == static_cast<std::uint8_t>(technician::NullOffsetError::kTicks));
  }
  const std::uint8_t one = 1;
  CHECK(test::status_of(r.request(protocol::encode_frame(0x76, &one, 1))).status == Status::kBadFrame);
  CHECK(test::status_of(r.request(protocol::encode(protocol::NullOffsetStart{1000}))).status == Status::kOk);
  for (int k = 0; k < 10; ++k) r.tick();
  r.word = kDisabled;
  for (int k = 0; k < 10; ++k) r.tick();
  const protocol::NullOffsetReply v = get(r);
  CHECK(v.phase == NullOffsetPhase::kAborted && !v.result.done && v.result.ticks < 1000);
}

// Overlap compensation: a non-zero command is pushed out by the key's
// volts in its own direction; the default 0 leaves it as it is.
void deadband() {
  PlantRig r(kR, 0.0, 1);
  apply_field(r, "valve.deadband_v", 0.3);
  CHECK(r.app.loop().axis().valve_deadband_v == 0.3f);
  for (int k = 0; k < 5; ++k) r.tick();
  CHECK(r.state() == supervisor::DeviceState::kActive);
  r.tick(true, 0.2501f);  // 0.1 mm step: Kp e = 0.25 V
  for (int k = 0; k < 3; ++k) r.tick();
  const float u = r.app.loop().last_command().valve_v;
  std::printf("deadband 0.3 V: controller %.4f V, valve %.4f V\n", static_cast<double>(u), r.last_v);
  CHECK(u != 0.0f);
  CHECK_NEAR(r.last_v, static_cast<double>(u) + (u > 0.0f ? 0.3 : -0.3), 1e-5);
}

}  // namespace

extern "C" void aquaservo_on_tick() { aquaservo::test::rig_app()->tick(); }

int main() {
  adjust();
  refusals();
  deadband();
  return test::finish("test_null_offset");
}
