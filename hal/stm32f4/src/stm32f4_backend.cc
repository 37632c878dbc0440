// STM32F407 register-level backend. Register addresses, offsets and bit
// positions from RM0090 rev 19 (section numbers in the comments).
#include "aquaservo/hal/stm32f4_backend.h"

#include "aquaservo/hal/stm32f4_clock.h"
#include "aquaservo/hal/stm32f4_core.h"
#include "aquaservo/hal/stm32f4_end_switches.h"
#include "aquaservo/hal/stm32f4_serial.h"
#include "aquaservo/hal/stm32f4_valve.h"

namespace aquaservo::hal {
namespace {

using mmio::reg;

// RCC (6.3)
constexpr std::uintptr_t kRcc = 0x40023800;
constexpr std::uintptr_t kRccAhb1enr = kRcc + 0x30, kRccApb1enr = kRcc + 0x40,
                         kRccApb2enr = kRcc + 0x44;
constexpr std::uint32_t kGpioaEn = 1u << 0, kGpiobEn = 1u << 1;
constexpr std::uint32_t kGpiocEn = 1u << 2;  // the end-of-stroke switches (stm32f4_end_switches.h)
constexpr std::uint32_t kTim2En = 1u << 0, kUsart2En = 1u << 17, kDacEn = 1u << 29;
constexpr std::uint32_t kAdc2En = 1u << 9;  // RCC_APB2ENR: the valve read-back's converter

// GPIO (8.4): PB0, the valve enable.
constexpr std::uintptr_t kGpiob = 0x40020400, kBsrr = 0x18;
constexpr unsigned kValveEnablePin = 0;

// TIM2 (18.4): the APB1 timer clock (64 MHz) / (PSC + 1) = 1 MHz, / (ARR + 1) = 1 kHz.
constexpr std::uintptr_t kTim2 = 0x40000000;
constexpr std::uintptr_t kTimCr1 = 0x00, kTimCr2 = 0x04, kTimSr = 0x10, kTimEgr = 0x14, kTimCnt = 0x24,
                         kTimPsc = 0x28, kTimArr = 0x2C;
constexpr std::uint32_t kTimCen = 1u << 0, kTimMmsUpdate = 2u << 4, kTimUg = 1u << 0;
constexpr std::uint32_t kTim2CountHz = stm32f4::clock::kTim2CountHz;
static_assert(Stm32f4Backend::kCoreHz % kTicksPerSecond == 0, "a tick is a whole number of core cycles");
// Trigger to tick interrupt, core cycles (the front end's acquisition).
constexpr std::int32_t kTickAfterTrigger = static_cast<std::int32_t>(
    static_cast<std::uint64_t>(stm32f4::kTickAfterTriggerNs) * Stm32f4Backend::kCoreHz / 1000000000u);

// DAC (14.5): the holding register and the output register behind it.
constexpr std::uintptr_t kDac = 0x40007400;
constexpr std::uintptr_t kDacDhr12r1 = 0x08, kDacDor1 = 0x2C;

// IWDG (19.4): timeout = 4 x 2^PR x (RLR + 1) / f_LSI, and the LSI is
// anywhere in 17-47 kHz (DS8626, LSI oscillator characteristics). PR /4,
// RLR 39: 3.40 ms at 47 kHz, 5.0 ms at 32 kHz, 9.41 ms at 17 kHz. The
// shortest lets three late 1 ms ticks pass, so the missed-tick monitor
// (3 in a row) reports a slow loop before the watchdog resets it; the
// longest bounds a dead loop's uncontrolled travel to 0.94 mm at 0.1 m/s.
constexpr std::uintptr_t kIwdg = 0x40003000;
constexpr std::uintptr_t kIwdgKr = 0x00, kIwdgPr = 0x04, kIwdgRlr = 0x08, kIwdgSr = 0x0C;
constexpr std::uint32_t kIwdgStart = 0xCCCC, kIwdgUnlock = 0x5555, kIwdgRefresh = 0xAAAA;
constexpr std::uint32_t kIwdgPrescaler4 = 0, kIwdgReload = 39;
constexpr std::uint32_t kLsiMinHz = 17000, kLsiMaxHz = 47000;
constexpr std::uint32_t iwdg_timeout_us(std::uint32_t lsi_hz) {
  return static_cast<std::uint32_t>(4ull * (kIwdgReload + 1) * 1000000ull / lsi_hz);
}
static_assert(iwdg_timeout_us(kLsiMaxHz) >= 3 * 1000000 / kTicksPerSecond,
              "the shortest watchdog timeout must outlast three tick periods");
static_assert(iwdg_timeout_us(kLsiMinHz) <= 10000, "the longest watchdog timeout must stay within 10 ms");

// RCC_CSR (6.3.21): reset flags, cleared by RMVF.
constexpr std::uintptr_t kRccCsr = kRcc + 0x74;
constexpr std::uint32_t kCsrRmvf = 1u << 24, kCsrBorrstf = 1u << 25, kCsrPorrstf = 1u << 27,
                        kCsrIwdgrstf = 1u << 29, kCsrWwdgrstf = 1u << 30;

// A watchdog reset also sets PINRSTF (the chip drives NRST), a power-on
// sets BORRSTF too: the most specific flag wins.
ResetCause reset_cause_of(std::uint32_t csr) {
  if (csr & (kCsrIwdgrstf | kCsrWwdgrstf)) return ResetCause::kWatchdog;
  if (csr & kCsrPorrstf) return ResetCause::kPowerOn;
  if (csr & kCsrBorrstf) return ResetCause::kBrownOut;
  return ResetCause::kOther;
}
// PVU/RVU clear within 5 LSI cycles (<= 300 us at 17 kHz, < 5000 core
// cycles); the cap only keeps a dead LSI from hanging the caller.
constexpr int kIwdgSrPolls = 100000;

void wait_iwdg_idle() {
  for (int i = 0; i < kIwdgSrPolls && reg(kIwdg + kIwdgSr) != 0; ++i) {
  }
}

// PR and RLR take writes only while PVU/RVU are clear (19.4.4), hence the
// wait before; the one after makes the final refresh load the new reload.
// The first refresh gives the update a full period of the old timeout.
void program_iwdg(std::uint32_t prescaler, std::uint32_t reload) {
  reg(kIwdg + kIwdgKr) = kIwdgRefresh;
  reg(kIwdg + kIwdgKr) = kIwdgUnlock;
  wait_iwdg_idle();
  reg(kIwdg + kIwdgPr) = prescaler;
  reg(kIwdg + kIwdgRlr) = reload;
  wait_iwdg_idle();
  reg(kIwdg + kIwdgKr) = kIwdgRefresh;  // also write-protects PR/RLR again
}

// USART2 clock enable (RCC_APB1ENR) and DMA1's (RCC_AHB1ENR, its receive ring).
constexpr std::uint32_t kDma1En = 1u << 21;

Stm32f4Backend* g_board = nullptr;

// Brown-out reset at level 3 (2.7 V, DS8626 BOR thresholds) in the option
// bytes (FLASH_OPTCR BOR_LEV, RM0090 3.6.1): the flash programs at x32
// only from 2.7 V, so below it the chip holds in reset rather than run a
// parameter store it cannot do. The option bytes persist: this programs
// them once, on the first boot of a fresh part (a stall of the order of a
// sector erase, before any tick or watchdog runs).
constexpr std::uintptr_t kFlashSr = 0x40023C0C, kFlashOptkeyr = 0x40023C08, kFlashOptcr = 0x40023C14;
constexpr std::uint32_t kOptLock = 1u << 0, kOptStrt = 1u << 1, kBorLevMask = 3u << 2, kBorLevel3 = 0u << 2;
constexpr std::uint32_t kFlashBsy = 1u << 16;

void set_brown_out_level() {
  const std::uint32_t optcr = reg(kFlashOptcr);
  if ((optcr & kBorLevMask) == kBorLevel3) return;
  reg(kFlashOptkeyr) = 0x08192A3B;
  reg(kFlashOptkeyr) = 0x4C5D6E7F;
  reg(kFlashOptcr) = (optcr & ~(kBorLevMask | kOptLock)) | kBorLevel3;
  reg(kFlashOptcr) = ((optcr & ~(kBorLevMask | kOptLock)) | kBorLevel3) | kOptStrt;
  while (reg(kFlashSr) & kFlashBsy) {
  }
  reg(kFlashOptcr) = reg(kFlashOptcr) | kOptLock;
}

}  // namespace

void Stm32f4Backend::init() {
  g_board = this;
  set_brown_out_level();
  reset_cause_ = reset_cause_of(reg(kRccCsr));
  reg(kRccCsr) |= kCsrRmvf;
  const stm32f4::ClockSetup clk = stm32f4::clock_init();
  backup_clock_ = clk.backup_clock;
  if (!clk.running) {
    // The PLL did not lock: every rate would be wrong (the link too).
    // Stay safe; there is nothing useful to run.
    stm32f4::valve_safe();
    for (;;) {
    }
  }
  reg(kRccAhb1enr) |= kGpioaEn | kGpiobEn | kDma1En;
  reg(kRccAhb1enr) |= kGpiocEn;
  reg(kRccApb1enr) |= kTim2En | kUsart2En | kDacEn;
  reg(kRccApb2enr) |= kAdc2En;
  mmio::barrier();  // clocks on before the first peripheral access

  stm32f4::valve_init();  // PB0 low, DAC at its centre, ADC2 reading PA4 back

  stm32f4::serial_init();  // USART2 on PA2/PA3 and its receive ring

  stm32f4::end_switches_init();  // PC0/PC1 inputs, pulled up

  // The position front end (stm32f4_position.h): ADC1 + DMA2 on TIM2 TRGO,
  // or SPI1 read by the TIM2 update interrupt.
  stm32f4::position_init();

  // TIM2: 1 kHz update event as TRGO; counting starts in start_hardware_ticks().
  reg(kTim2 + kTimPsc) = stm32f4::clock::kTim2Psc;
  reg(kTim2 + kTimArr) = kTim2CountHz / kTicksPerSecond - 1;
  reg(kTim2 + kTimCr2) = kTimMmsUpdate;
  reg(kTim2 + kTimEgr) = kTimUg;  // load PSC now (it is buffered)
  reg(kTim2 + kTimSr) = 0;        // the UG update is not a tick (SSI: no early interrupt)
  reg(kTim2 + kTimCnt) = 0;

  // DWT cycle counter for compute times.
  reg(stm32f4::kDemcr) |= 1u << 24;  // TRCENA
  reg(stm32f4::kDwtCyccnt) = 0;
  reg(stm32f4::kDwtCtrl) |= 1u << 0;  // CYCCNTENA

  stm32f4::nvic_priority(stm32f4::kPositionIrq, 0x40);
  if (stm32f4::kHasPositionStart) stm32f4::nvic_priority(stm32f4::kPositionStartIrq, 0x40);
}

void Stm32f4Backend::write_valve(std::int32_t code) {
  // volts_to_counts has clamped the code to kValveDac's range.
  reg(kDac + kDacDhr12r1) = static_cast<std::uint32_t>(code) & 0xFFFu;
}

void Stm32f4Backend::set_valve_enabled(bool on) {
  const bool drive = on && !link_mode_;
  reg(kGpiob + kBsrr) = drive ? (1u << kValveEnablePin) : (1u << (kValveEnablePin + 16));
}

EndSwitches Stm32f4Backend::end_switches() const { return stm32f4::end_switches_read(link_mode_); }

void Stm32f4Backend::refresh_watchdog() {
  ++watchdog_refreshes_;
  if (watchdog_started_) reg(kIwdg + kIwdgKr) = kIwdgRefresh;
}

void Stm32f4Backend::service_watchdog() {
  if (watchdog_started_) reg(kIwdg + kIwdgKr) = kIwdgRefresh;
}

// The observe reply: the command as the DAC holds it (DOR1, this tick's
// write) and the enable at the pin (PB0's input register).
protocol::ObserveReply Stm32f4Backend::valve_readback() const {
  return {static_cast<std::int32_t>(reg(kDac + kDacDor1) & 0xFFFu), stm32f4::valve_enable_pin(),
          watchdog_refreshes_};
}

// The supervisor's: both from the pins (stm32f4_valve.cc). PA4 as ADC2
// measured it at this tick's trigger, i.e. the previous tick's write.
ValveReadback Stm32f4Backend::output_readback() const {
  return {stm32f4::valve_readback_code(link_mode_), stm32f4::valve_enable_pin(),
          stm32f4::kValveReadbackToleranceCodes};
}

std::uint32_t Stm32f4Backend::timestamp() const { return reg(stm32f4::kDwtCyccnt); }

// Tick accounting in core cycles. Trigger n is at next_due_ + n x P; its
// sequence completes kTickAfterTrigger cycles later. At time now the
// sequences from next_due_ on that have completed number
// k = floor((now - next_due_ - A) / P) + 1 (k < 1: the one served started
// before next_due_, after a resync). A tick serves the latest of them and
// skips k - 1; the next tick's first trigger is next_due_ + k x P.
// serve = false (unmasking) only resynchronises: the sequences that
// completed while masked were dropped, not missed.
void Stm32f4Backend::account_ticks(bool serve) {
  constexpr std::int32_t kPeriod = static_cast<std::int32_t>(kCoreHz / kTicksPerSecond);
  const std::int32_t late = static_cast<std::int32_t>(timestamp() - next_due_) - kTickAfterTrigger;
  const std::int32_t k = (late >= 0 ? late / kPeriod : -((-late + kPeriod - 1) / kPeriod)) + 1;
  if (!serve) {
    next_due_ += static_cast<std::uint32_t>(k * kPeriod);  // the first to complete from now
    return;
  }
  tick_due_ = k >= 1 ? next_due_ : next_due_ + static_cast<std::uint32_t>((k - 1) * kPeriod);
  missed_ = k >= 1 ? static_cast<std::uint32_t>(k - 1) : 0;
  next_due_ = k >= 1 ? next_due_ + static_cast<std::uint32_t>(k * kPeriod) : tick_due_ + kPeriod;
}

bool Stm32f4Backend::enter_link_mode() {
  if (hardware_ticks_) {
    reg(kTim2 + kTimCr1) = 0;
    stm32f4::nvic_disable(stm32f4::kPositionIrq);
    if (stm32f4::kHasPositionStart) stm32f4::nvic_disable(stm32f4::kPositionStartIrq);
    hardware_ticks_ = false;
  }
  link_mode_ = true;
  stm32f4::valve_safe();  // enable low, DAC at the centre: the plant is on the host now
  return true;
}

void Stm32f4Backend::inject_sample(const SensorSample& s) {
  if (!link_mode_) return;
  injected_ = s;
  ++ticks_;
  stm32f4::valve_readback_start();  // TIM2 is stopped: the tick's read-back conversion
}

bool Stm32f4Backend::start_hardware_ticks() {
  stm32f4::nvic_enable(stm32f4::kPositionIrq);
  if (stm32f4::kHasPositionStart) stm32f4::nvic_enable(stm32f4::kPositionStartIrq);
  // The counter starts at 0 with CEN: the first update (trigger) is one
  // period after this write.
  next_due_ = timestamp() + kCoreHz / kTicksPerSecond;
  reg(kTim2 + kTimCr1) = kTimCen;
  hardware_ticks_ = true;
  return true;
}

// The start interrupt (SSI: TIM2 starting frames) is masked with the
// tick: an interrupt whose handler is in flash would stall a parameter
// store's RAM loop (and its watchdog reloads) until the erase ends.
void Stm32f4Backend::mask_ticks(bool masked) {
  if (!hardware_ticks_) return;
  if (masked) {
    if (stm32f4::kHasPositionStart) stm32f4::nvic_disable(stm32f4::kPositionStartIrq);
    stm32f4::nvic_disable(stm32f4::kPositionIrq);
    return;
  }
  // A result that completed while masked (configuration takes a few
  // milliseconds) is ours, not a late tick: the front end drops it and the
  // next tick uses the latest sample.
  stm32f4::position_clear_stale();
  account_ticks(false);
  stm32f4::nvic_enable(stm32f4::kPositionIrq);
  if (stm32f4::kHasPositionStart) stm32f4::nvic_enable(stm32f4::kPositionStartIrq);
}

void Stm32f4Backend::start_watchdog() {
  if (watchdog_started_) return;
  reg(kIwdg + kIwdgKr) = kIwdgStart;  // also starts the LSI
  program_iwdg(kIwdgPrescaler4, kIwdgReload);
  watchdog_started_ = true;
}

void Stm32f4Backend::on_position(std::int32_t code) {
  account_ticks(true);
  latched_ = {code, 0.0f, 0.0f, false};
  ++ticks_;
  ::aquaservo::hal::aquaservo_on_tick();  // board_concept.h; defined by the application
}

void position_ready(std::int32_t code) {
  if (g_board != nullptr) g_board->on_position(code);
}

}  // namespace aquaservo::hal
