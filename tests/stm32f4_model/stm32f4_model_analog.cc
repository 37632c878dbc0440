// The register model's analogue pin and clock failure (stm32f4_model.h):
// PA4, which is both DAC1_OUT1 and ADC12_IN4 (DS8626 pin table), so ADC2
// converts the voltage the DAC puts on the pin; and the clock security
// system's reaction to a crystal that stops (RM0090 6.2.7).
#include <algorithm>
#include <cmath>

#include "stm32f4_model.h"
#include "stm32f4_model_map.h"

namespace aquaservo::stm32model {

using namespace detail;

namespace {
constexpr double kVdda = 3.3;            // VDDA = VREF+
constexpr double kBufferHeadroomV = 0.2;  // DS8626: buffer on, 0.2 V .. VDDA - 0.2 V
constexpr std::uint32_t kSmp[8] = {3, 15, 28, 56, 84, 112, 144, 480};
}  // namespace

// The DAC converts DOR1 (RM0090 14.3.5: V = VREF+ x DOR / 4095) through
// its offset and gain errors; the output buffer (BOFF1 = 0) cannot leave
// its headroom. A DAC that is off (EN1 = 0) or whose output is open
// drives nothing: the valve amplifier's input network sets the pin.
double Model::pa4_volts() const {
  if (pa4_stuck_v >= 0.0) return pa4_stuck_v;
  if (dac_output_open || (dac_cr_ & 1u) == 0) return pa4_bias_v;
  const std::uint32_t dor = force_dac_dor >= 0 ? static_cast<std::uint32_t>(force_dac_dor) : dac_dor_;
  double v = kVdda * static_cast<double>(dor) / 4095.0 * (1.0 + dac_gain_error) + dac_offset_v;
  if ((dac_cr_ & 2u) == 0) v = std::clamp(v, kBufferHeadroomV, kVdda - kBufferHeadroomV);
  return std::clamp(v, 0.0, kVdda);
}

// ADC2: one regular conversion (SQR1.L = 0) of the channel in SQ1, on
// TIM2 TRGO (EXTSEL 0110, EXTEN rising) or SWSTART. The pin is sampled
// when the conversion ends (the sampling window's few microseconds make
// no difference: the DAC changes only in a tick, long after).
void Model::adc2_start() {
  if ((adc2_cr2_ & 1u) == 0 || adc2_next_done_ != ~0ull) return;
  const std::uint32_t ch = adc2_sqr3_ & 0x1F;
  const std::uint32_t smp = ch < 10 ? (adc2_smpr2_ >> (3 * ch)) & 7 : 0;
  const std::uint32_t adc_hz = pclk2_hz() / (2 * (((adc_ccr_ >> 16) & 3) + 1));
  adc2_next_done_ = now_ + kUnitsPerSecond * (kSmp[smp] + 12) / adc_hz;
}

// 12 bits, 1 LSB = VREF+ / 4096 (RM0090 13.3: the ideal code is
// V x 4096 / VREF+, saturating at 4095), plus the part's error.
void Model::adc2_finish() {
  adc2_next_done_ = ~0ull;
  const double v = (adc2_sqr3_ & 0x1F) == 4 ? pa4_volts() : 0.0;
  const double code = std::floor(v / kVdda * 4096.0 + 0.5 + adc_error_lsb);
  adc2_dr_ = static_cast<std::uint32_t>(std::clamp(code, 0.0, 4095.0));
  adc2_sr_ |= 2u;  // EOC (no DMA, EOCS 0: no overrun detection, DR just overwritten)
  ++adc2_conversions;
}

bool Model::adc2_read(std::uintptr_t off, std::uint32_t& v) {
  switch (off) {
    case 0x00: v = adc2_sr_; return true;
    case 0x04: v = adc2_cr1_; return true;
    case 0x08: v = adc2_cr2_; return true;
    case 0x10: v = adc2_smpr2_; return true;
    case 0x2C: v = adc2_sqr1_; return true;
    case 0x34: v = adc2_sqr3_; return true;
    case 0x4C: v = adc2_dr_; adc2_sr_ &= ~2u; return true;
    default: return false;
  }
}

bool Model::adc2_write(std::uintptr_t off, std::uint32_t v) {
  switch (off) {
    case 0x00: adc2_sr_ &= v; return true;  // rc_w0
    case 0x04: adc2_cr1_ = v; return true;
    case 0x08:
      adc2_cr2_ = v & ~(1u << 30);  // SWSTART reads 0 once the conversion starts
      if (v & (1u << 30)) adc2_start();
      return true;
    case 0x10: adc2_smpr2_ = v; return true;
    case 0x2C: adc2_sqr1_ = v; return true;
    case 0x34: adc2_sqr3_ = v; return true;
    default: return false;
  }
}

// CSS on (RCC_CR.CSSON) and the HSE stops: the HSE is switched off, a
// PLL fed from it stops, SYSCLK falls back to HSI, CSSF is set in RCC_CIR
// and the NMI runs (RM0090 6.2.7). DWT keeps counting core cycles.
void Model::fail_crystal() {
  hse_fails = true;
  if ((rcc_cr_ & (1u << 19)) == 0) {  // no CSS: the clock just stops (not modelled)
    ++clock_errors;
    return;
  }
  const std::uint32_t cyc =
      (dwt_ctrl_ & 1) ? dwt_start_ + static_cast<std::uint32_t>((now_ - dwt_base_) / core_units()) : dwt_start_;
  rcc_cr_ &= ~((1u << 16) | (1u << 17));                                    // HSEON, HSERDY
  if (rcc_pllcfgr_ & (1u << 22)) rcc_cr_ &= ~((1u << 24) | (1u << 25));  // PLLON, PLLRDY
  rcc_cfgr_ &= ~0xFu;                                                       // SW = SWS = HSI
  dwt_start_ = cyc;
  dwt_base_ = now_;
  rcc_cir_ |= 1u << 7;  // CSSF
  nmi_taken = true;
  const bool was = in_handler_;
  in_handler_ = true;  // the NMI preempts everything, and nothing preempts it
  if (nmi_handler != nullptr) nmi_handler();
  in_handler_ = was;
}

bool Model::wait_for_reset(double max_s) {
  const bool was = in_handler_;
  in_handler_ = true;
  const std::uint64_t end = now_ + static_cast<std::uint64_t>(max_s * kUnitsPerSecond);
  while (!watchdog_expired && now_ < end) run_to(std::min(end, now_ + kUnitsPerSecond / 1000));
  in_handler_ = was;
  in_reset = watchdog_expired;
  return watchdog_expired;
}

}  // namespace aquaservo::stm32model
