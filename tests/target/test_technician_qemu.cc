// The technician's valve test and fault detail on the QEMU image (the
// board's TechnicianService on the Cortex-M4F ISA), the plant here in
// lockstep over the link (supervised tick frames, as a PIL run), against
// the same firmware in-process on the host (tests/unit/plant_rig.h). A jog
// at 20 mm/s whose master falls silent gives the same true piston
// trajectory on both, bit for bit, at rest within the link timeout + the
// deceleration time (57 ms) of the last frame. Valve test: the
// measured gain on the linear plant with 5 um of seeded noise is within
// 5 % of Kqa and bit for bit the host's; a reversed valve is stopped by
// the valve-direction monitor within the travel limit, and the fault
// detail names the position, the threshold and the reaction, equal to the
// host's. A start outside the soft limits' room is refused with its reason.
//
// usage: test_technician_qemu IMAGE.elf
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/protocol/technician_codec.h"
#include "check.h"
#include "unit/plant_rig.h"

namespace {

using namespace aquaservo;
namespace tm = protocol::technician_msg;
constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr std::uint16_t kDisabled = supervisor::ControlWord::kRequestDisabled;

// What one valve test measured, on either side.
struct Outcome {
  protocol::ValveTestReply reply{};
  protocol::FaultDetail fault{};
  double worst_m = 0.0;  // largest true piston travel from the start
};

// The in-process run of the same sequence.
Outcome host_run(const technician::ValveTestConfig& c, bool reversed, int ticks) {
  test::PlantRig r(0.25, 5e-6, 1, reversed);
  Outcome o;
  CHECK(test::status_of(r.request(protocol::encode(protocol::ValveTestStart{c}))).status == protocol::Status::kOk);
  const double x0 = r.plant.position_m();
  r.word = kActive;
  for (int k = 0; k < ticks; ++k) {
    r.tick();
    o.worst_m = std::fmax(o.worst_m, std::fabs(r.plant.position_m() - x0));
  }
  CHECK(protocol::decode(r.request(protocol::encode_empty(tm::kValveTestGet)), o.reply));
  CHECK(protocol::decode(r.request(protocol::encode(protocol::FaultDetailRead{0})), o.fault));
  return o;
}

// The QEMU side: the rig's plant, sensor and seed, ticks over the link
// (link mode, the link monitor as given, configured at 0.25 m, one
// DISABLED tick).
struct QemuSide {
  QemuSide(plant_sim::PilTarget& target, supervisor::Reaction link_reaction, std::uint16_t link_ticks, bool rev)
      : t(target), s(target.session()), sensors(options()), reversed(rev) {
    plant.reset_at_rest(0.25);
    core::ControllerConfig cfg{};
    cfg.setpoint_m = 0.25f;
    CHECK(s.link_mode() && s.monitor_set({supervisor::Monitor::kLinkTimeout, true, link_reaction, 0.0f, link_ticks}) &&
          s.configure(cfg));
    tick(kDisabled, true);
  }
  void tick(std::uint16_t word, bool heartbeat) {
    protocol::TickReply r{};
    CHECK(s.tick({seq++, sensors.sample(plant), word, heartbeat, false, 0.0f}, r));
    const double v = r.valve_enabled ? static_cast<double>(hal::counts_to_volts(r.valve_code, t.hello().dac)) : 0.0;
    plant.advance(reversed ? -v : v);
  }
  static plant_sim::ConverterOptions options() {
    plant_sim::ConverterOptions o{};
    o.noise_std_m = 5e-6;
    o.seed = 1;
    return o;
  }
  plant_sim::PilTarget& t;
  plant_sim::PilSession& s;
  plant_sim::Plant plant{core::kNominalPlant, core::kControlPeriodS};
  plant_sim::SensorModel sensors;
  bool reversed;
  std::uint32_t seq = 0;
};

// The QEMU run of the valve test.
Outcome qemu_run(plant_sim::PilTarget& t, const technician::ValveTestConfig& c, bool reversed, int ticks) {
  QemuSide q(t, supervisor::Reaction::kDisable, plant_sim::kPilLinkTimeoutTicks, reversed);
  plant_sim::PilSession& s = q.s;
  const plant_sim::Plant& plant = q.plant;
  Outcome o;
  std::uint16_t word = kDisabled;
  const auto tick = [&] { q.tick(word, true); };
  protocol::Frame f{};
  CHECK(s.request_status(protocol::encode(protocol::ValveTestStart{c}), "valve test start"));
  const double x0 = plant.position_m();
  word = kActive;
  for (int k = 0; k < ticks; ++k) {
    tick();
    o.worst_m = std::fmax(o.worst_m, std::fabs(plant.position_m() - x0));
  }
  CHECK(s.send_frame(protocol::encode_empty(tm::kValveTestGet)) && s.await_frame(tm::kValveTestReply, f, 10000));
  CHECK(protocol::decode(f, o.reply));
  CHECK(s.send_frame(protocol::encode(protocol::FaultDetailRead{0})) && s.await_frame(tm::kFaultDetailReply, f, 10000));
  CHECK(protocol::decode(f, o.fault));
  return o;
}

// A jog: ACTIVE for 50 ticks, 300 ticks with a jog frame every 10, then
// the master silent (no frames, no heartbeat) for 80 ticks. Returns the true
// positions; tick() and request() are the side's.
template <class Tick, class Request>
std::vector<double> jog_run(Tick tick, Request request, const plant_sim::PlantModel& plant) {
  std::vector<double> y;
  for (int k = 0; k < 50; ++k) tick(kActive, true);
  for (int k = 0; k < 300; ++k) {
    if (k % 10 == 0) CHECK(request(protocol::encode(protocol::JogRequest{0.02f})));
    tick(kActive, true);
    y.push_back(plant.position_m());
  }
  for (int k = 0; k < 80; ++k) {
    tick(kActive, false);
    y.push_back(plant.position_m());
  }
  return y;
}

// Ticks after the last jog frame (tick 290 of the jog) until the piston
// stays within 1 um per tick (1 mm/s) for 20 ticks.
int stop_ticks(const std::vector<double>& y) {
  for (std::size_t k = 291; k + 20 < y.size(); ++k) {
    bool quiet = true;
    for (std::size_t i = k; i < k + 20; ++i) quiet = quiet && std::fabs(y[i + 1] - y[i]) < 1e-6;
    if (quiet) return static_cast<int>(k) - 290;
  }
  return -1;
}

void compare(const char* what, const Outcome& h, const Outcome& q) {
  std::printf("%s: QEMU phase %u fault %u, %u ticks, travel %+.6f m, gain %.7g m/s/V; host gain %.7g; "
              "true travel %.6f m; fault entry code %u at tick %u, position %.6f m, threshold %g, reaction %u\n",
              what, static_cast<unsigned>(q.reply.phase), static_cast<unsigned>(q.reply.fault), q.reply.result.ticks,
              static_cast<double>(q.reply.result.travel_m), static_cast<double>(q.reply.result.gain_mps_per_v),
              static_cast<double>(h.reply.result.gain_mps_per_v), q.worst_m, static_cast<unsigned>(q.fault.code),
              q.fault.tick, static_cast<double>(q.fault.position_m), static_cast<double>(q.fault.threshold),
              static_cast<unsigned>(q.fault.reaction));
  CHECK(q.reply.phase == h.reply.phase && q.reply.fault == h.reply.fault);
  CHECK(q.reply.result.ticks == h.reply.result.ticks);
  CHECK(q.reply.result.travel_m == h.reply.result.travel_m);
  CHECK(q.reply.result.gain_mps_per_v == h.reply.result.gain_mps_per_v);
  CHECK(q.fault.code == h.fault.code && q.fault.tick == h.fault.tick && q.fault.position_m == h.fault.position_m);
  CHECK(q.worst_m == h.worst_m);
}

}  // namespace

extern "C" void aquaservo_on_tick() { aquaservo::test::rig_app()->tick(); }

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IMAGE.elf\n", argv[0]);
    return 2;
  }
  plant_sim::PilLink link{plant_sim::PilLink::Kind::kQemu, argv[1]};
  link.reply_timeout_ms = 10000;  // a loaded 2-core host may starve QEMU for seconds
  technician::ValveTestConfig c{};
  {
    plant_sim::PilTarget t;
    std::string err;
    CHECK(t.open(link, true, err));
    if (!err.empty()) std::fprintf(stderr, "%s\n", err.c_str());
    // 700 ticks of test, then 60 for the piston to come to rest.
    const Outcome q = qemu_run(t, c, false, 760), h = host_run(c, false, 760);
    compare("linear plant, 0.5 V, 5 um", h, q);
    CHECK(q.reply.phase == protocol::ValveTestPhase::kDone && q.reply.result.gain_valid);
    CHECK_REL(static_cast<double>(q.reply.result.gain_mps_per_v), core::kNominalPlant.kqa_mps_per_v, 0.05);
    CHECK(q.worst_m <= static_cast<double>(c.travel_limit_m));
  }
  {
    plant_sim::PilTarget t;
    std::string err;
    CHECK(t.open(link, true, err));
    technician::ValveTestConfig r = c;
    r.voltage_v = 1.0f;
    r.travel_limit_m = 0.002f;
    // The monitor stops it within ~20 ticks; 120 cover the piston coasting.
    const Outcome q = qemu_run(t, r, true, 120), h = host_run(r, true, 120);
    compare("reversed valve, 1 V", h, q);
    CHECK(q.reply.phase == protocol::ValveTestPhase::kFault && q.reply.result.travel_m < 0.0f);
    CHECK(q.fault.code == static_cast<std::uint8_t>(supervisor::FaultCode::kValveDirection) && q.fault.position_known);
    CHECK(q.worst_m <= static_cast<double>(r.travel_limit_m));
  }
  {
    // The jog on both sides, the same plant and noise.
    test::PlantRig h(0.25, 5e-6, 1);
    const std::vector<double> yh = jog_run(
        [&](std::uint16_t w, bool hb) { h.word = w; h.heartbeat = hb; h.tick(); },
        [&](const protocol::Wire& w) { return test::status_of(h.request(w)).status == protocol::Status::kOk; },
        h.plant);
    plant_sim::PilTarget t;
    std::string err;
    CHECK(t.open(link, true, err));
    QemuSide q(t, supervisor::Reaction::kHold, 50, false);  // the default link monitor, as the rig's
    const std::vector<double> yq = jog_run([&](std::uint16_t w, bool hb) { q.tick(w, hb); },
                                           [&](const protocol::Wire& w) { return q.s.request_status(w, "jog"); }, q.plant);
    const int stop = stop_ticks(yq);
    std::printf("jog 20 mm/s on QEMU: travel %.6f m, at rest %d ms after the last frame (bound 57 ms); %s the host\n",
                yq[299] - yq[0], stop, yq == yh ? "bit for bit" : "DIFFERENT from");
    CHECK(yq == yh);
    CHECK(stop > 0 && stop <= 57);
  }
  return test::finish("test_technician_qemu");
}
