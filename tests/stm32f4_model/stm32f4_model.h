// A register model of the STM32F407 peripherals the board backend touches
// (RM0090 rev 19, DS8626), for running hal/stm32f4 on the host: RCC (clock
// tree, reset flags), GPIO, TIM2, ADC1 + DMA2 stream 0, DAC, SPI1 + DMA2
// streams 2/3, USART2 + DMA1 stream 5, IWDG, FLASH, NVIC, DWT. Addresses
// are the model's own (from RM0090), not the backend's constants, so a
// wrong address in the backend shows up as an unmodelled access.
//
// Time: every register access costs kAccessCycles core cycles; the test
// can also advance() time (the main loop doing something else). Time runs
// in units of 1/256 MHz, a common multiple of every clock the backend
// configures (16 MHz HSI = 16 units, 128 MHz PLL = 2 units). Events (timer
// updates, conversions, UART bytes, the watchdog) happen at their times as
// time passes; an interrupt whose line is pending and enabled is taken at
// the next access point (between two register accesses of the main code).
//
// Timing that matters for the issue-21 defects: the flash stalls code
// fetched from flash while it erases or programs (code not inside a
// RamCode scope waits for BSY to clear, the tick's vector fetch too), the
// IWDG counts down on an LSI set anywhere in 17-47 kHz and records its
// expiry, NVIC lines are level-sensitive with a pending latch (a source
// flag cleared after the latch was set still leaves the latch), a tick can
// be delayed, UART bytes arrive at their line times whatever the CPU does.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <vector>

#include "aquaservo/hal/stm32f4_flash_times.h"

namespace aquaservo::stm32model {

/// Model time unit: 1/256 MHz.
inline constexpr std::uint64_t kUnitsPerSecond = 256000000ull;
/// Core cycles one register access (with its share of loop code) costs.
inline constexpr std::uint64_t kAccessCycles = 4;

/// Flash timings used by the model: DS8626 "Flash memory programming",
/// x32 parallelism, maximum values (typical: 250 ms, 550 ms, 1 s, 16 us).
struct FlashTimes {
  double erase_16k_s = hal::stm32f4::kErase16kMaxS;
  double erase_64k_s = hal::stm32f4::kErase64kMaxS;
  double erase_128k_s = hal::stm32f4::kErase128kMaxS;
  double program_word_s = hal::stm32f4::kProgramWordMaxS;
};

/// The whole chip. One instance (model()), reset with power_on().
class Model {
 public:
  // ---- test controls ----
  double lsi_hz = 32000.0;       ///< LSI frequency, 17-47 kHz (DS8626)
  double hse_hz = 8000000.0;     ///< crystal on OSC_IN
  bool hse_fails = false;        ///< HSE never becomes ready / stops (CSS)
  std::uint16_t adc_code = 2000; ///< every conversion of IN1 returns this...
  /// ...unless set: conversion i of a sequence returns adc_sequence[i]
  std::vector<std::uint16_t> adc_sequence;
  /// ...unless set: conversion i of sequence n (0 = the first) returns adc_source(n, i)
  std::function<std::uint16_t(std::uint64_t, int)> adc_source;
  int force_dac_dor = -1;        ///< DAC output register stuck at this code (>= 0)
  /// The pin PA4 (DAC1_OUT1 and ADC12_IN4, stm32f4_model_analog.cc): the
  /// converters' errors of a healthy part, and pin faults.
  double dac_offset_v = 0.0;     ///< DAC output offset, volts (DS8626: within +-10 mV, buffer on)
  double dac_gain_error = 0.0;   ///< DAC gain error, fraction (DS8626: within +-0.5 %)
  double adc_error_lsb = 0.0;    ///< ADC2 error added to every conversion, LSB (DS8626 TUE: within +-5)
  double pa4_stuck_v = -1.0;     ///< >= 0: PA4 held at this voltage (a short, an amplifier fault)
  bool dac_output_open = false;  ///< the DAC's buffer drives nothing (dead, disconnected)
  double pa4_bias_v = 0.0;       ///< where the valve amplifier's input network pulls an undriven PA4
  /// The end-of-stroke switches on PC0 (stroke_min_m) and PC1 (stroke_max_m):
  /// normally-closed contacts to ground, so a healthy switch holds its pin
  /// at 0 whatever the pull; true = actuated or its wire broken (the pin
  /// floats: the pull decides).
  bool end_switch_low_open = false;
  bool end_switch_high_open = false;  ///< see end_switch_low_open
  std::uint32_t ssi_word = 0;    ///< the 32 bits the transducer shifts out per frame
  FlashTimes flash_times{};
  /// Handlers by NVIC line (the test registers Position_IRQHandler etc.).
  std::map<unsigned, void (*)()> handlers;
  /// Cycles the next tick interrupt entry is delayed by (a late tick),
  /// consumed by the next entry of that line.
  std::map<unsigned, std::uint64_t> entry_delay_units;
  /// When > 0: an ADC sequence completes (DMA TC) right after this many
  /// more register accesses (the race tests).
  std::uint64_t complete_after_accesses = 0;

  // ---- observations ----
  bool watchdog_expired = false;   ///< the IWDG reached 0 (the chip would reset)
  std::uint64_t watchdog_min_left_units = ~0ull;  ///< closest approach to expiry while running
  std::uint64_t watchdog_last_reload_units = 0;   ///< time of the last reload
  std::uint64_t watchdog_expired_units = 0;       ///< time of the expiry
  std::uint64_t unmodelled_accesses = 0;  ///< accesses to an address the model does not know
  std::uint64_t clock_errors = 0;         ///< a switch to a clock the flash wait states do not allow
  std::uint64_t uart_bytes_lost = 0;      ///< USART2 overruns (a byte arrived with RXNE set)
  std::uint64_t adc_sequences = 0;        ///< completed ADC sequences
  std::uint64_t adc2_conversions = 0;     ///< completed ADC2 conversions (PA4)
  bool nmi_taken = false;                 ///< the clock security system raised the NMI
  /// wait_for_reset() saw the IWDG expire: the chip is in reset, no
  /// interrupt is taken (the registers stay as they were, for the test to
  /// read) until reset() or power_on().
  bool in_reset = false;
  std::uint64_t accesses = 0;             ///< register accesses so far
  std::vector<std::uint8_t> uart_tx;      ///< bytes the firmware sent

  /// Cold power-on: every register at its reset value, flash erased
  /// (0xFF), RCC_CSR = PORRSTF | PINRSTF | BORRSTF.
  void power_on();
  /// A reset that keeps the flash contents: kind 'w' watchdog, 'p' pin,
  /// 'b' brown-out; RCC_CSR gets that flag (+ PINRSTF as the chip does).
  void reset(char kind);

  /// Lets time pass in the main context (interrupts are taken).
  void advance_s(double s) { advance_units(static_cast<std::uint64_t>(s * kUnitsPerSecond)); }
  void advance_units(std::uint64_t u);
  /// Queues a byte on USART2 RX arriving at its line time after the last
  /// queued one (back to back at the configured baud rate).
  void uart_receive(std::uint8_t b);
  /// Bytes still queued on the line.
  std::size_t uart_pending() const { return rx_line_.size(); }

  std::uint64_t now_units() const { return now_; }
  double now_s() const { return static_cast<double>(now_) / kUnitsPerSecond; }
  /// Present clocks as configured in RCC.
  std::uint32_t sysclk_hz() const;
  std::uint32_t hclk_hz() const;
  std::uint32_t pclk1_hz() const;
  std::uint32_t pclk2_hz() const;
  std::uint32_t tim2_clk_hz() const;  ///< APB1 timer clock (x2 when PPRE1 > 1)
  /// Flash word at a byte address (0x08000000 based).
  std::uint32_t flash_word(std::uint32_t address) const;
  /// GPIO pin forced at its input (a pin or amplifier fault), or released.
  void force_pin(char port, unsigned pin, int level) { forced_[port_index(port)][pin] = level; }
  /// The tick line's handler entries that ran.
  std::uint64_t entries(unsigned irq) const;
  /// Voltage on PA4: the DAC's output (DOR1 through its errors, within the
  /// buffer's 0.2 V .. VDDA - 0.2 V swing), or the fault the test set.
  double pa4_volts() const;
  /// The crystal stops now: with CSS on, the hardware switches SYSCLK to
  /// HSI, stops the PLL and HSE, sets CSSF and runs nmi_handler (which on
  /// the target never returns; here it returns once the chip resets).
  void fail_crystal();
  /// The NMI handler (NMI_Handler).
  void (*nmi_handler)() = nullptr;
  /// The seam's wait for a reset: time passes, no interrupt is taken,
  /// until the IWDG expires (at most max_s). True when it did.
  bool wait_for_reset(double max_s = 2.0);

  // ---- the seam (mmio_model/stm32f4_mmio.h) ----
  std::uint32_t read(std::uintptr_t a, unsigned bytes);
  void write(std::uintptr_t a, std::uint32_t v, unsigned bytes);
  std::uint32_t address_of(const volatile void* p);
  void barrier();
  void ram_code(bool enter) { ram_depth_ += enter ? 1 : -1; }

 private:
  static int port_index(char port) { return port - 'A'; }
  void access_point();
  void run_to(std::uint64_t t);
  void step_events(std::uint64_t t);
  void take_interrupts();
  void flash_stall();
  bool line_level(unsigned irq) const;
  void adc_trigger();
  void adc2_start();
  void adc2_finish();
  bool adc2_read(std::uintptr_t off, std::uint32_t& v);
  bool adc2_write(std::uintptr_t off, std::uint32_t v);
  void adc_complete_sequence();
  void dma_write(unsigned stream, std::uint16_t v);
  void iwdg_advance(std::uint64_t t);
  void spi_start_word();
  void spi_feed();
  std::uint64_t core_units() const;
  void* host_pointer(std::uint32_t bus);
  void erase_sector(unsigned sector);

  std::uint64_t now_ = 0;
  int ram_depth_ = 0;
  bool in_handler_ = false;
  std::map<std::uintptr_t, std::uint32_t> regs_;  // plain registers
  std::array<std::uint32_t, 256 * 1024> flash_{};  // 1 MiB
  // RCC
  std::uint32_t rcc_cr_ = 0, rcc_cfgr_ = 0, rcc_pllcfgr_ = 0, rcc_csr_ = 0, rcc_cir_ = 0;
  // NVIC
  std::array<bool, 96> nvic_enabled_{}, nvic_latch_{};
  std::map<unsigned, std::uint64_t> entries_;
  // TIM2
  std::uint32_t tim2_cr1_ = 0, tim2_sr_ = 0, tim2_dier_ = 0, tim2_psc_ = 0, tim2_psc_active_ = 0,
                tim2_arr_ = 0xFFFFFFFF, tim2_cnt_ = 0, tim2_cr2_ = 0;
  std::uint64_t tim2_next_count_ = 0;  // time of the next counter increment
  // ADC1
  std::uint32_t adc_sr_ = 0, adc_cr1_ = 0, adc_cr2_ = 0, adc_sqr1_ = 0, adc_dr_ = 0, adc_ccr_ = 0,
                adc_smpr2_ = 0;
  std::uint16_t next_conversion();
  int adc_remaining_ = 0;              // conversions left in the running sequence
  std::uint64_t adc_next_done_ = ~0ull;
  // ADC2 (one regular conversion of IN4 = PA4)
  std::uint32_t adc2_sr_ = 0, adc2_cr1_ = 0, adc2_cr2_ = 0, adc2_smpr2_ = 0, adc2_sqr1_ = 0,
                adc2_sqr3_ = 0, adc2_dr_ = 0;
  std::uint64_t adc2_next_done_ = ~0ull;
  // DMA: 2 controllers x 8 streams
  struct Stream {
    std::uint32_t cr = 0, ndtr = 0, par = 0, m0ar = 0, m1ar = 0, fcr = 0x21, reload = 0;
    std::uint32_t index = 0;
  };
  std::array<std::array<Stream, 8>, 2> dma_{};
  std::array<std::array<std::uint32_t, 2>, 2> dma_isr_{};  // LISR/HISR per controller
  // DAC
  std::uint32_t dac_cr_ = 0, dac_dhr_ = 0, dac_dor_ = 0;
  // GPIO A..C
  struct Port { std::uint32_t moder = 0, pupdr = 0, odr = 0, afrl = 0, afrh = 0; };
  std::array<Port, 3> gpio_{};
  std::array<std::array<int, 16>, 3> forced_{};
  // SPI1
  std::uint32_t spi_cr1_ = 0, spi_cr2_ = 0, spi_sr_ = 2, spi_dr_rx_ = 0;
  int spi_words_queued_ = 0, spi_word_index_ = 0;
  std::uint64_t spi_next_done_ = ~0ull;
  // USART2
  std::uint32_t us_sr_ = 0xC0, us_dr_ = 0, us_brr_ = 0, us_cr1_ = 0, us_cr3_ = 0;
  std::uint64_t us_tx_busy_until_ = 0, us_next_rx_ = ~0ull;
  std::deque<std::uint8_t> rx_line_;
  // IWDG
  bool iwdg_running_ = false, iwdg_unlocked_ = false;
  std::uint32_t iwdg_pr_ = 0, iwdg_rlr_ = 0xFFF;
  double iwdg_count_ = 0;  // in LSI/prescaler counts
  std::uint64_t iwdg_time_ = 0;
  std::uint64_t iwdg_pvu_until_ = 0, iwdg_rvu_until_ = 0;  // SR.PVU / SR.RVU
  // FLASH
  std::uint32_t fl_acr_ = 0, fl_cr_ = 0x80000000u, fl_sr_ = 0, fl_optcr_ = 0x0FFFAAEDu;
  int fl_key_state_ = 0, fl_optkey_state_ = 0;
  std::uint64_t fl_busy_until_ = 0;
  int pending_erase_sector_ = -1;
  // DWT
  std::uint32_t demcr_ = 0, dwt_ctrl_ = 0;
  std::uint64_t dwt_base_ = 0;
  std::uint32_t dwt_start_ = 0;
  // pointer map for DMA addresses
  std::vector<const volatile void*> pointers_;
};

/// The one chip the seam talks to.
Model& model();

}  // namespace aquaservo::stm32model
