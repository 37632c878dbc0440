// The technician's jog on the target application (JogService behind
// FirmwareApp) with the paper's linear plant behind it and 5 um of seeded
// sensor noise (tests/unit/plant_rig.h): while the master repeats its jog
// frame every 10 ms the piston cruises at the jog speed (within 2 %);
// released, it stops within the profile's deceleration time plus the
// loop's lag; when the master falls silent (no jog frame, no heartbeat) it
// stops within the link timeout + the deceleration time of the last frame
// (measured on the TRUE piston velocity), before the link monitor's own
// reaction; jogging towards a soft limit it stops inside it with no
// stroke fault. Refused outside ACTIVE, too slow, too fast, at the limit.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "check.h"
#include "plant_rig.h"

namespace {

using namespace aquaservo;
using protocol::Status;
using test::PlantRig;
using State = supervisor::DeviceState;
constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr float kJogMps = 0.02f;
constexpr motion::Limits kProfile = motion::default_limits();

protocol::StatusReply jog(PlantRig& r, float v) {
  return test::status_of(r.request(protocol::encode(protocol::JogRequest{v})));
}

// A rig at start_m in ACTIVE, at rest.
void enable(PlantRig& r) {
  r.word = kActive;
  for (int k = 0; k < 200; ++k) r.tick();
  CHECK(r.state() == State::kActive);
}

// Jogs for n ticks, a frame every 10; returns the mean true velocity over the last half.
double jog_for(PlantRig& r, float v, int n) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k % 10 == 0) CHECK(jog(r, v).status == Status::kOk);
    r.tick();
    if (k >= n / 2) sum += r.plant.state()(1, 0);
  }
  return sum / (n - n / 2);
}

// Ticks until the true velocity stays below 1 mm/s for 20 ticks; returns
// the ticks from the call to the first of those (or -1).
int ticks_to_stop(PlantRig& r) {
  int quiet = 0;
  for (int k = 0; k < 2000; ++k) {
    r.tick();
    quiet = std::fabs(r.plant.state()(1, 0)) < 1e-3 ? quiet + 1 : 0;
    if (quiet == 20) return k - 19;
  }
  return -1;
}

// Deceleration time of the jerk-limited profile from speed v (a^2/j above v: 2 sqrt(v/j)).
double decel_s(double v) {
  const double a = kProfile.accel_mps2, j = kProfile.jerk_mps3;
  return v >= a * a / j ? v / a + a / j : 2.0 * std::sqrt(v / j);
}

void cruise_release_silence() {
  PlantRig r(0.25, 5e-6, 21);
  enable(r);
  const double v = jog_for(r, kJogMps, 300);
  std::printf("jog %.3f m/s: true mean velocity %.5f m/s\n", static_cast<double>(kJogMps), v);
  CHECK_REL(v, static_cast<double>(kJogMps), 0.02);
  CHECK(jog(r, 0.0f).status == Status::kOk);
  const int released = ticks_to_stop(r);
  std::printf("released: stopped after %d ticks (deceleration %.1f ms)\n", released, 1e3 * decel_s(kJogMps));
  CHECK(released >= 0 && released * 1e-3 <= decel_s(kJogMps) + 0.02);  // + 20 ms: the loop's lag
  CHECK(r.state() == State::kActive);
  // The master falls silent after its last jog frame.
  jog_for(r, -kJogMps, 300);
  r.heartbeat = false;
  int since_last = 0;
  for (; since_last < 9; ++since_last) r.tick();  // jog_for's last frame was 9 ticks before its end
  const int silent = ticks_to_stop(r) + 10;
  const double limit_s = 0.050 + decel_s(kJogMps);  // link timeout 50 ticks + deceleration
  std::printf("master silent: stopped %d ms after its last frame (link timeout + deceleration %.1f ms); state %u\n",
              silent, 1e3 * limit_s, static_cast<unsigned>(r.state()));
  CHECK(silent > 10 && silent * 1e-3 <= limit_s);
}

void soft_limit() {
  PlantRig r(0.49, 5e-6, 22);
  enable(r);
  double worst_m = 0.0;
  for (int k = 0; k < 1500; ++k) {
    if (k % 10 == 0) jog(r, kJogMps);
    r.tick();
    worst_m = std::fmax(worst_m, r.plant.position_m());
  }
  std::printf("jog to the soft limit 0.498 m: highest true position %.6f m, state %u, faults %u\n", worst_m,
              static_cast<unsigned>(r.state()), static_cast<unsigned>(r.app.loop().supervisor().history().size()));
  CHECK(worst_m < 0.498 && worst_m > 0.497);
  CHECK(r.state() == State::kActive && r.app.loop().supervisor().history().size() == 0);
  // At the limit: no room in that direction, room the other way.
  const protocol::StatusReply s = jog(r, kJogMps);
  CHECK(s.status == Status::kBadValue && s.detail == static_cast<std::uint8_t>(technician::JogError::kRoom));
  CHECK(jog(r, -kJogMps).status == Status::kOk);
}

void refusals() {
  PlantRig r(0.25, 0.0, 1);
  protocol::StatusReply s = jog(r, kJogMps);
  CHECK(s.status == protocol::kBadState && s.detail == static_cast<std::uint8_t>(State::kDisabled));
  enable(r);
  for (float bad : {0.0005f, -0.0005f, 0.2f, std::nanf("")}) {
    s = jog(r, bad);
    CHECK(s.status == Status::kBadValue && s.detail == static_cast<std::uint8_t>(technician::JogError::kSpeed));
  }
  const std::uint8_t one = 1;
  CHECK(test::status_of(r.request(protocol::encode_frame(0x78, &one, 1))).status == Status::kBadFrame);
  CHECK(jog(r, 0.0f).status == Status::kOk);  // releasing nothing is fine
}

}  // namespace

extern "C" void aquaservo_on_tick() { aquaservo::test::rig_app()->tick(); }

int main() {
  cruise_release_silence();
  soft_limit();
  refusals();
  return test::finish("test_jog");
}
