// The backend contract against the host_sim backend, for ideal and for
// 12-bit converters.
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "backend_contract.h"

using namespace aquaservo;

namespace {

class HostSimBoard final : public test::BoardUnderTest {
 public:
  explicit HostSimBoard(const plant_sim::ConverterOptions& conv)
      : plant_(core::kNominalPlant, core::kControlPeriodS), backend_(plant_, conv), loop_(backend_) {
    plant_.reset_at_rest(0.28);
    loop_.set_drive(false);
  }
  hal::AdcScale position_scale() override { return backend_.position_scale(); }
  hal::DacScale valve_scale() override { return backend_.valve_scale(); }
  bool configure(const core::ControllerConfig& cfg) override {
    loop_.set_drive(false);
    return loop_.configure(cfg) == core::ConfigError::kOk;
  }
  void set_drive(bool on) override { loop_.set_drive(on); }
  test::Observation observe() override {
    return {backend_.valve_code(), backend_.valve_enabled(),
            static_cast<std::int64_t>(backend_.watchdog_refreshes())};
  }
  test::Observation tick(const hal::SensorSample& s) override {
    const hal::Tick before = backend_.now_ticks();
    backend_.override_next_sample(s);
    loop_.tick();
    backend_.advance();
    CHECK(backend_.now_ticks() == before + 1);  // one period per tick, in ticks
    return observe();
  }

 private:
  plant_sim::Plant plant_;
  hal::HostSimBackend backend_;
  loop::ControlLoop<hal::HostSimBackend> loop_;
};

// Supervised ticks on the host double; the read-back seam is the
// backend's override_next_readback().
class HostSimSupervisedBoard final : public test::SupervisedBoardUnderTest {
 public:
  HostSimSupervisedBoard()
      : plant_(core::kNominalPlant, core::kControlPeriodS), backend_(plant_, {}), loop_(backend_) {
    plant_.reset_at_rest(0.28);
  }
  hal::AdcScale position_scale() override { return backend_.position_scale(); }
  hal::DacScale valve_scale() override { return backend_.valve_scale(); }
  bool configure(const core::ControllerConfig& cfg) override {
    return loop_.configure(cfg) == core::ConfigError::kOk;
  }
  test::SupervisedObservation tick(const hal::SensorSample& s, std::uint16_t word, float r_m,
                                   const test::ReadbackOverride& readback) override {
    backend_.override_next_sample(s);
    const hal::ValveReadback healthy = backend_.valve_readback();
    if (readback.switches.low || readback.switches.high) backend_.override_next_switches(readback.switches);
    const bool overridden = readback.code || readback.enabled;
    if (overridden)
      backend_.override_next_readback({readback.code.value_or(healthy.code),
                                       readback.enabled.value_or(healthy.enabled)});
    const supervisor::TickOutputs out = loop_.tick(loop::MasterInputs{word, true, true, r_m, 0});
    // Read-back registers of a healthy converter: what was written.
    const hal::ValveReadback rb = backend_.valve_readback();
    CHECK(overridden || (rb.code == backend_.valve_code() && rb.enabled == backend_.valve_enabled()));
    const test::SupervisedObservation o{backend_.valve_code(), backend_.valve_enabled(), out.state,
                                        out.fault_taken};
    backend_.advance();
    return o;
  }

 private:
  plant_sim::Plant plant_;
  hal::HostSimBackend backend_;
  loop::ControlLoop<hal::HostSimBackend> loop_;
};

}  // namespace

int main() {
  HostSimBoard ideal{plant_sim::ConverterOptions{}};
  test::run_backend_contract(ideal);
  plant_sim::ConverterOptions twelve;
  twelve.adc_bits = 12;
  twelve.dac_bits = 12;
  HostSimBoard coarse{twelve};
  test::run_backend_contract(coarse);
  HostSimSupervisedBoard supervised;
  test::run_readback_contract(supervised);
  HostSimSupervisedBoard switched;
  test::run_end_switch_contract(switched);
  // The plant's own switches (kEndSwitchInsetM inside the converters'
  // 0..0.5 m stroke) at the true piston position.
  {
    plant_sim::Plant p(core::kNominalPlant, core::kControlPeriodS);
    hal::HostSimBackend b(p, {});
    p.reset_at_rest(0.4989);
    CHECK(!b.end_switches().low && !b.end_switches().high);
    p.reset_at_rest(0.4991);
    CHECK(!b.end_switches().low && b.end_switches().high);
    p.reset_at_rest(0.0009);
    CHECK(b.end_switches().low && !b.end_switches().high);
    p.reset_at_rest(0.0011);
    CHECK(!b.end_switches().low && !b.end_switches().high);
    b.set_end_switches(plant_sim::EndSwitchModel::none());
    p.reset_at_rest(0.5);
    CHECK(!b.end_switches().high);
  }
  return test::finish("test_contract_host_sim");
}
