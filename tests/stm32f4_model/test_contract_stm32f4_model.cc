// The backend contract (tests/contract/backend_contract.h) against the
// STM32F4 backend running on the register model, built once per position
// front end: samples enter as ADC conversions moved by DMA2 on TIM2's
// trigger (analog) or as the transducer's SSI frame clocked in by DMA
// (ssi); the tick is the DMA interrupt, the outputs are read from the DAC
// and GPIO registers.
#include "aquaservo/loop/control_loop.h"
#include "../contract/backend_contract.h"
#include "aquaservo/hal/ssi_frame.h"
#include "model_board.h"

using namespace aquaservo;
using stm32model::Model;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

class ModelBoard final : public test::BoardUnderTest {
 public:
  ModelBoard() : m_(stm32model::fresh_model()), loop_(board_) {
    board_.init();
    loop_.set_drive(false);
    stm32model::g_on_tick = [] { self->loop_.tick(); };
    self = this;
    CHECK(board_.start_hardware_ticks());
  }
  hal::AdcScale position_scale() override { return board_.position_scale(); }
  hal::DacScale valve_scale() override { return board_.valve_scale(); }
  bool has_rate_sensors() override { return false; }
  bool configure(const core::ControllerConfig& cfg) override {
    board_.mask_ticks(true);
    loop_.set_drive(false);
    const bool ok = loop_.configure(cfg) == core::ConfigError::kOk;
    board_.mask_ticks(false);
    return ok;
  }
  void set_drive(bool on) override {
    board_.mask_ticks(true);
    loop_.set_drive(on);
    board_.mask_ticks(false);
  }
  test::Observation observe() override {
    const protocol::ObserveReply r = board_.valve_readback();
    return {r.valve_code, r.valve_enabled, static_cast<std::int64_t>(r.watchdog_refreshes)};
  }
  test::Observation tick(const hal::SensorSample& s) override {
    // The model feeds whichever front end this image has.
    m_.adc_sequence = stm32model::conversions_for(s.position_code, hal::stm32f4::kOversampling);
    m_.ssi_word = hal::ssi_word(static_cast<std::uint32_t>(s.position_code), false, hal::stm32f4::kSsiFormat);
    CHECK(stm32model::run_one_tick(m_));
    CHECK(loop_.last_measurement().velocity_mps == 0.0f);
    return observe();
  }
  static inline ModelBoard* self = nullptr;

 private:
  Model& m_;
  hal::Stm32f4Backend board_;
  loop::ControlLoop<hal::Stm32f4Backend> loop_;
};

}  // namespace

int main() {
  ModelBoard board;
  test::run_backend_contract(board);
  CHECK(stm32model::model().unmodelled_accesses == 0);
  return test::finish("test_contract_stm32f4_model");
}
