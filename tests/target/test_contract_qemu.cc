// The backend contract (tests/contract/backend_contract.h) against the
// QEMU mps2-an386 backend: each clause's sample goes over the PIL link,
// the image ticks once, and the valve outputs are read back from the
// board with an observe request.
//
// usage: test_contract_qemu IMAGE.elf
#include <cstdio>
#include <string>

#include "aquaservo/plant_sim/pil_run.h"
#include "contract/backend_contract.h"
#include "qemu_target.h"

using namespace aquaservo;

namespace {

class QemuBoard final : public test::BoardUnderTest {
 public:
  explicit QemuBoard(plant_sim::PilTarget& t) : t_(t) {}
  hal::AdcScale position_scale() override { return t_.hello().adc; }
  hal::DacScale valve_scale() override { return t_.hello().dac; }
  bool configure(const core::ControllerConfig& cfg) override {
    set_drive(false);  // a master lowers its request before it reconfigures
    return t_.session().configure(cfg);
  }
  void set_drive(bool on) override {
    protocol::DeviceStatus st{};
    // The contract runs the unsupervised ticks (kSample): the control
    // word's request is their valve gate.
    const bool ok = t_.session().control(on ? supervisor::ControlWord::kRequestActive
                                            : supervisor::ControlWord::kRequestDisabled,
                                         st);
    if (!ok) std::fprintf(stderr, "control: %s\n", t_.session().error().c_str());
    CHECK(ok);
    CHECK((st.status_word & protocol::kStatusLinkMode) != 0);
  }
  test::Observation observe() override {
    protocol::ObserveReply o{};
    if (!t_.session().observe(o)) {
      std::fprintf(stderr, "observe: %s\n", t_.session().error().c_str());
      CHECK(false);
    }
    return {o.valve_code, o.valve_enabled, static_cast<std::int64_t>(o.watchdog_refreshes)};
  }
  test::Observation tick(const hal::SensorSample& s) override {
    protocol::CommandReply c{};
    const bool ok = t_.session().sample(seq_, s, c);
    if (!ok) std::fprintf(stderr, "sample: %s\n", t_.session().error().c_str());
    CHECK(ok);
    ++seq_;
    const test::Observation o = observe();
    CHECK(o.valve_code == c.valve_code);  // the reply and the outputs agree
    return o;
  }

 private:
  plant_sim::PilTarget& t_;
  std::uint32_t seq_ = 0;
};

// Supervised tick frames on a second image (the first ran unsupervised
// samples, which it keeps for its session); the read-back seam is the
// plant-side request, and the board's own registers are read back with an
// observe request after every tick.
class QemuSupervisedBoard final : public test::SupervisedBoardUnderTest {
 public:
  explicit QemuSupervisedBoard(plant_sim::PilTarget& t) : t_(t) {}
  hal::AdcScale position_scale() override { return t_.hello().adc; }
  hal::DacScale valve_scale() override { return t_.hello().dac; }
  bool configure(const core::ControllerConfig& cfg) override { return t_.session().configure(cfg); }
  test::SupervisedObservation tick(const hal::SensorSample& s, std::uint16_t word, float r_m,
                                   const test::ReadbackOverride& readback) override {
    plant_sim::PilSession& session = t_.session();
    if (readback.code || readback.enabled || readback.switches.low || readback.switches.high)
      CHECK(session.plant_side({readback.code.has_value(), readback.code.value_or(0), 0,
                                readback.enabled.has_value(), readback.enabled.value_or(false),
                                readback.switches.low, readback.switches.high}));
    protocol::TickReply r{};
    const bool ok = session.tick({seq_++, s, word, true, true, r_m}, r);
    if (!ok) std::fprintf(stderr, "tick: %s\n", session.error().c_str());
    CHECK(ok);
    protocol::ObserveReply o{};
    CHECK(session.observe(o));
    CHECK(o.valve_code == r.valve_code && o.valve_enabled == r.valve_enabled);
    return {r.valve_code, r.valve_enabled,
            static_cast<supervisor::DeviceState>(r.status_word & supervisor::StatusWord::kStateMask),
            r.fault_taken};
  }

 private:
  plant_sim::PilTarget& t_;
  std::uint32_t seq_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  // The plant is simulated here: a link timeout beyond any host pause, as run_pil() sets.
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true,
                                    supervisor::Reaction::kDisable, 0.0f,
                                    plant_sim::kPilLinkTimeoutTicks};
  // A second argument "icount" runs the unsupervised clauses under
  // -icount too: the Cortex-M0 image's fixed-point tick is long enough that
  // a loaded host stretches it past the 1 ms period in wall time, and the
  // watchdog clause would time the host.
  const bool icount_all = argc == 3 && std::string(argv[2]) == "icount";
  if (argc == 3 && !icount_all) {
    std::fprintf(stderr, "usage: %s IMAGE.elf [icount]\n", argv[0]);
    return 2;
  }
  const int image_argc = icount_all ? 2 : argc;
  // Starts the image into t in link mode with that watch; 0 or the exit code.
  const auto start_image = [&](plant_sim::PilTarget& t, bool icount) {
    if (const int rc = test::open_qemu_target(image_argc, argv, "test_contract_qemu", icount, t)) return rc;
    if (!t.session().link_mode() || !t.session().monitor_set(watch)) {
      std::fprintf(stderr, "test_contract_qemu: %s\n", t.session().error().c_str());
      return 1;
    }
    return 0;
  };
  plant_sim::PilTarget target;
  if (const int rc = start_image(target, icount_all)) return rc;
  QemuBoard board(target);
  test::run_backend_contract(board);

  plant_sim::PilTarget supervised_target;
  // -icount shift=0: the overrun monitor sees the image's instruction
  // count, not this host's scheduling (a loaded host stretches a tick
  // beyond the 1 ms period in wall time).
  if (const int rc = start_image(supervised_target, true)) return rc;
  QemuSupervisedBoard supervised(supervised_target);
  test::run_readback_contract(supervised);

  // The end-of-stroke switches arrive in the plant-side message: a third
  // image, from INIT (the read-back clauses leave the second in a fault).
  plant_sim::PilTarget switched_target;
  if (const int rc = start_image(switched_target, true)) return rc;
  QemuSupervisedBoard switched(switched_target);
  test::run_end_switch_contract(switched);
  return test::finish("test_contract_qemu");
}
