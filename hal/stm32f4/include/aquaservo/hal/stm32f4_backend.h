// Board backend for the STM32F407 at register level (RM0090 rev 19).
//
// Clock: 128 MHz from the PLL (HSE crystal, or HSI by build option;
// stm32f4_clock_tree.h). Tick: TIM2 update at 1 kHz; the position front
// end chosen at build time (stm32f4_position.h) turns it into a position
// sample and runs the loop through aquaservo_on_tick(): analog, ADC1
// converts IN1 (PA1) n times on TIM2 TRGO into DMA2 (double-buffered) and
// the DMA's transfer-complete interrupt sums them; ssi, the TIM2 update
// interrupt starts one SSI frame clocked by DMA and the receive DMA's
// transfer-complete interrupt decodes it. The backend tracks every tick's
// due time in DWT cycles, so late and skipped ticks are measured. Valve:
// DAC channel 1 (PA4), valve-card enable on PB0 (push-pull, external
// pull-down: off while the pin floats at reset), both read back from the
// pins for the supervisor: PB0's input register, PA4 converted by ADC2
// on every TIM2 trigger (stm32f4_valve.cc). End-of-stroke switches: PC0/PC1,
// pulled-up inputs on normally-closed contacts (stm32f4_end_switches.h).
// IWDG: 3.4-9.4 ms over the LSI's range, started before the
// valve can first be enabled, refreshed by ticks that met their deadline;
// in link mode (host-paced ticks, entered only on the master's request)
// the valve-enable line stays low for good and the main loop services the
// IWDG instead (once per poll and per byte sent). Link: USART2 (PA2 TX,
// PA3 RX with pull-up, AF7) at 115200 8N1, received by DMA into a ring.
// Register access goes through stm32f4_mmio.h (fixed addresses on the
// target, the register model on the host).
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/hal/board_concept.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/end_switches.h"
#include "aquaservo/hal/stm32f4_clock_tree.h"
#include "aquaservo/hal/stm32f4_position.h"
#include "aquaservo/hal/stm32f4_scaling.h"
#include "aquaservo/protocol/messages.h"

namespace aquaservo::hal {

/// STM32F407 board. The ADC interrupt and the main context share it; the
/// methods marked "tick" run in the interrupt, the rest in main.
class Stm32f4Backend {
 public:
  static constexpr std::uint32_t kCoreHz = stm32f4::clock::kHclkHz;  ///< core clock, 128 MHz (PLL)

  /// Reset cause, brown-out level, clocks, pins (valve enable low first),
  /// DAC at its centre code, the front end armed on the TIM2 trigger,
  /// USART2 and its receive ring, DWT. Ticks start with
  /// start_hardware_ticks().
  void init();

  // ---- hal::Backend (see backend_concept.h); tick context ----
  /// The conversion the ADC interrupt latched, or the injected link sample.
  SensorSample read_sensors() const { return link_mode_ ? injected_ : latched_; }
  /// Writes the 12-bit DAC holding register; the output follows one APB1 clock later.
  void write_valve(std::int32_t code);
  /// PB0 high (valve card enabled) or low, atomically through BSRR. In
  /// link mode PB0 stays low: the plant is on the host.
  void set_valve_enabled(bool on);
  /// Reloads the IWDG, once it has been started.
  void refresh_watchdog();
  /// The end-of-stroke switches on PC0/PC1 (stm32f4_end_switches.h): 1 at
  /// the pin is tripped; both open in link mode.
  EndSwitches end_switches() const;
  /// ADC conversions (or link samples) since reset.
  Tick now_ticks() const { return ticks_; }
  /// DWT cycle counter at the core clock.
  std::uint32_t timestamp() const;
  /// kCoreHz.
  std::uint32_t timestamp_hz() const { return kCoreHz; }
  /// The image's position front end (stm32f4_position.h): summed 4-20 mA
  /// codes, or decoded SSI counts.
  AdcScale position_scale() const { return stm32f4::kPositionScale; }
  /// DAC through the +/-10 V difference amplifier (stm32f4_scaling.h).
  DacScale valve_scale() const { return stm32f4::kValveDac; }

  // ---- hal::Board (board_concept.h); main context ----
  /// One byte from the USART2 receive ring (DMA1 stream 5) if one waits;
  /// never blocks.
  bool serial_read(std::uint8_t& byte);
  /// Sends n bytes on USART2, polling TXE (87 us per byte at 115200); in
  /// link mode it reloads the IWDG before each byte.
  void serial_write(const std::uint8_t* data, std::size_t n);
  /// Stops TIM2 and the tick interrupts for good and drives the valve
  /// enable low; from now on ticks come from host samples. True.
  bool enter_link_mode();
  /// Link mode only: stores the host's sample for the coming tick and
  /// starts the valve read-back's conversion (TIM2 is stopped).
  void inject_sample(const SensorSample& s);
  /// Reloads a started IWDG from the main context (link mode, bench); not
  /// counted as a loop refresh.
  void service_watchdog();
  /// Enables the tick interrupt(s) and starts TIM2; true.
  bool start_hardware_ticks();
  /// Masks or unmasks the tick interrupt in the NVIC; unmasking drops a
  /// sample that completed while masked (source flags, then the pending
  /// latch) and resynchronises the tick accounting.
  void mask_ticks(bool masked);
  /// Starts the IWDG (3.4-9.4 ms over the LSI's range); it cannot be stopped again.
  void start_watchdog();
  /// The observe reply: DAC output register (DOR1: this tick's write, one
  /// APB1 cycle after it), PB0's pin level (IDR) and the refresh count.
  protocol::ObserveReply valve_readback() const;
  /// The supervisor's valve read-back (valve-output monitor), from the
  /// pins: PA4 as ADC2 converted it at this tick's trigger (the previous
  /// tick's write), in DAC counts, with the converters' worst-case error
  /// as its tolerance (kValveReadbackToleranceCodes); PB0's input
  /// register. Tick context; in link mode it waits for the conversion
  /// inject_sample() started (4.25 us).
  ValveReadback output_readback() const;
  /// Why the chip reset, from RCC_CSR as init() found it (init() then
  /// clears the flags with RMVF, so the next reset reports its own).
  ResetCause reset_cause() const { return reset_cause_; }
  /// True when the hse build found no crystal and runs the PLL from HSI
  /// (same rates, the RC's accuracy); recorded in the fault history.
  bool on_backup_clock() const { return backup_clock_; }
  /// Reported in the hello reply.
  protocol::BoardId board_id() const { return protocol::BoardId::kStm32f407; }
  /// Tick context. Hardware ticks: the DWT count at the TIM2 update event
  /// that triggered the first sequence this tick serves (the tick that was
  /// due), tracked in core cycles from the timer's start: exact however
  /// late the handler runs, as long as it is under 2^31 cycles (12 s at
  /// 168 MHz). Link mode: now.
  std::uint32_t tick_due_timestamp() const { return link_mode_ ? timestamp() : tick_due_; }
  /// Tick context: ticks whose sequences completed and were not served
  /// before this one (a handler late by k periods: k), for the
  /// supervisor's missed-tick monitor. 0 in link mode.
  std::uint32_t missed_ticks() const { return link_mode_ ? 0 : missed_; }

  /// A new position sample (a code, or kInvalidPositionCode): latches it
  /// and runs the tick. Called through position_ready() by the front end's
  /// Position_IRQHandler only (interrupt context).
  void on_position(std::int32_t code);

 private:
  SensorSample latched_{};  // written and read in the tick context only
  SensorSample injected_{};
  Tick ticks_ = 0;
  bool link_mode_ = false;
  bool hardware_ticks_ = false;
  bool watchdog_started_ = false;
  std::uint32_t watchdog_refreshes_ = 0;  // counts the loop's refresh calls
  ResetCause reset_cause_ = ResetCause::kPowerOn;
  bool backup_clock_ = false;
  std::uint32_t next_due_ = 0;  // DWT count of the first trigger not served yet
  std::uint32_t tick_due_ = 0;  // ... as this tick found it
  std::uint32_t missed_ = 0;    // sequences this tick skipped
  void account_ticks(bool serve);
};

/// Tick context only: the front end's interrupt hands over one position
/// sample (code or kInvalidPositionCode) and the board runs its tick.
void position_ready(std::int32_t code);

static_assert(Backend<Stm32f4Backend>);
static_assert(HasEndSwitches<Stm32f4Backend>);
static_assert(Board<Stm32f4Backend>);

}  // namespace aquaservo::hal
