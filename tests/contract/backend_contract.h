// The backend contract: one set of checks that every HAL backend, driven
// through the real ControlLoop, must pass. A board adapter feeds a chosen
// sensor sample into one tick and reports what reached the valve outputs;
// the host_sim adapter does it in-process, the QEMU adapter over the PIL
// link (tests/target).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "aquaservo/core/config.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/end_switches.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"
#include "check.h"

namespace aquaservo::test {

/// What the valve outputs showed after a tick.
struct Observation {
  std::int32_t valve_code;
  bool valve_enabled;
  std::int64_t watchdog_refreshes;  ///< -1 where the board cannot report it
};

/// A board (backend + loop) under test.
class BoardUnderTest {
 public:
  virtual ~BoardUnderTest() = default;
  virtual hal::AdcScale position_scale() = 0;
  virtual hal::DacScale valve_scale() = 0;
  /// False for a board whose samples carry no rate sensors (the STM32F4's
  /// ADC and SSI front ends): the measured estimator can then only refuse.
  virtual bool has_rate_sensors() { return true; }
  /// Sends a configuration; true when the firmware accepted it. The drive
  /// is off afterwards (DISABLED) until set_drive(true).
  virtual bool configure(const core::ControllerConfig& cfg) = 0;
  /// Turns the loop's drive on (ACTIVE) or off (DISABLED): the loop on the
  /// host, the device state's control word on a target.
  virtual void set_drive(bool on) = 0;
  /// Outputs before any tick.
  virtual Observation observe() = 0;
  /// Runs one tick on the given sample.
  virtual Observation tick(const hal::SensorSample& s) = 0;
};

/// ADC code of a position on this board's scale.
inline std::int32_t code_of(double position_m, const hal::AdcScale& s) {
  return static_cast<std::int32_t>(
      std::llround((position_m - s.offset_m) / static_cast<double>(s.metres_per_count)));
}

/// Runs every clause of the contract against board; CHECK failures count.
inline void run_backend_contract(BoardUnderTest& board) {
  const hal::AdcScale adc = board.position_scale();
  const hal::DacScale dac = board.valve_scale();
  const auto sample = [&](double pos_m) { return hal::SensorSample{code_of(pos_m, adc), 0.0f, 0.0f, true}; };
  const auto refreshed = [](const Observation& before, const Observation& after) {
    return before.watchdog_refreshes < 0 || after.watchdog_refreshes == before.watchdog_refreshes + 1;
  };
  const auto not_refreshed = [](const Observation& before, const Observation& after) {
    return before.watchdog_refreshes < 0 || after.watchdog_refreshes == before.watchdog_refreshes;
  };

  // 1. Valve off and centred from reset until the loop runs.
  Observation o = board.observe();
  CHECK(!o.valve_enabled);
  CHECK(o.valve_code == dac.zero_code);

  // 2. Unconfigured ticks keep it that way and never feed the watchdog.
  Observation n = board.tick(sample(0.28));
  CHECK(!n.valve_enabled);
  CHECK(n.valve_code == dac.zero_code);
  CHECK(not_refreshed(o, n));

  // 3. Invalid configurations are refused, a valid one accepted.
  core::ControllerConfig bad;
  bad.kp_v_per_m = std::nanf("");
  CHECK(!board.configure(bad));
  bad = {};
  bad.pf_rad_s = 1e6f;
  CHECK(!board.configure(bad));
  core::ControllerConfig cfg;  // observer, paper design, Kp 2500 V/m, r = 0.28 m
  CHECK(board.configure(cfg));

  // 3b. Configured but DISABLED: the tick holds the valve off at the centre.
  n = board.tick(sample(0.27));
  CHECK(!n.valve_enabled);
  CHECK(n.valve_code == dac.zero_code);
  board.set_drive(true);

  // 4. At rest at the setpoint the observer starts on the sample and K1 = 0,
  //    so the command is exactly Kp (r - y) of the quantised reading, in float.
  o = n;
  const hal::SensorSample at_r = sample(static_cast<double>(cfg.setpoint_m));
  const float y_m = hal::counts_to_metres(at_r.position_code, adc);
  n = board.tick(at_r);
  CHECK(n.valve_enabled);
  CHECK(n.valve_code == hal::volts_to_counts(cfg.kp_v_per_m * (cfg.setpoint_m - y_m), dac));
  CHECK(std::abs(n.valve_code - dac.zero_code) <= std::abs(hal::volts_to_counts(0.1f, dac) - dac.zero_code));
  CHECK(refreshed(o, n));

  // 5. 20 mm short of the setpoint: Kp e = 50 V, saturated to +10 V.
  n = board.tick(sample(0.26));
  CHECK(n.valve_enabled);
  CHECK(n.valve_code == hal::volts_to_counts(10.0f, dac));

  // 5b. Disabling drops the enable and centres the DAC on the next tick;
  //     enabling again drives the valve (from where the axis is).
  board.set_drive(false);
  n = board.tick(sample(0.26));
  CHECK(!n.valve_enabled);
  CHECK(n.valve_code == dac.zero_code);
  board.set_drive(true);
  n = board.tick(sample(0.26));
  CHECK(n.valve_enabled);
  n = board.tick(sample(0.26));
  CHECK(n.valve_enabled);

  // 6. A code outside the valid range latches the safe state.
  if (adc.max_code < INT32_MAX) {
    o = n;
    n = board.tick(hal::SensorSample{adc.max_code + 1, 0.0f, 0.0f, true});
    CHECK(!n.valve_enabled);
    CHECK(n.valve_code == dac.zero_code);
    CHECK(not_refreshed(o, n));
    n = board.tick(sample(0.27));  // a good sample does not unlatch it
    CHECK(!n.valve_enabled);
    CHECK(n.valve_code == dac.zero_code);
  }

  // 7. Reconfiguring clears the latch; the measured estimator then refuses
  //    a sample without valid rate sensors and a NaN velocity.
  cfg.estimator = core::Estimator::kMeasured;
  CHECK(board.configure(cfg));
  board.set_drive(true);
  n = board.tick(sample(0.279));
  if (board.has_rate_sensors()) {
    CHECK(n.valve_enabled);
    CHECK(n.valve_code > dac.zero_code);  // 1 mm short: +2.5 V
  } else {
    CHECK(!n.valve_enabled);  // no rate sensor: the measured estimator refuses
  }
  CHECK(board.configure(cfg));
  board.set_drive(true);
  n = board.tick(hal::SensorSample{code_of(0.279, adc), 0.0f, 0.0f, false});
  CHECK(!n.valve_enabled);
  CHECK(board.configure(cfg));
  board.set_drive(true);
  n = board.tick(hal::SensorSample{code_of(0.279, adc), std::nanf(""), 0.0f, true});
  CHECK(!n.valve_enabled);
  CHECK(n.valve_code == dac.zero_code);
}

/// What a supervised tick decided and drove.
struct SupervisedObservation {
  std::int32_t valve_code;           ///< DAC code written
  bool valve_enabled;                ///< enable line driven
  supervisor::DeviceState state;     ///< after the tick
  supervisor::FaultCode fault_taken; ///< fault that entered FAULT_REACTION, kNone if none
};

/// What the valve read-back shows during a tick instead of what the last
/// tick wrote (nullopt: the output follows).
struct ReadbackOverride {
  std::optional<std::int32_t> code;  ///< DAC output code read back
  std::optional<bool> enabled;       ///< enable acknowledge read back
  hal::EndSwitches switches{};       ///< the end-of-stroke switches this tick (default: both open)
};

/// A board running supervised ticks (device state machine and monitors,
/// default monitor settings), for the valve read-back clauses.
class SupervisedBoardUnderTest {
 public:
  virtual ~SupervisedBoardUnderTest() = default;
  virtual hal::AdcScale position_scale() = 0;
  virtual hal::DacScale valve_scale() = 0;
  /// Configures the controller; true when accepted. State DISABLED after
  /// the next tick.
  virtual bool configure(const core::ControllerConfig& cfg) = 0;
  /// One supervised tick: the sample, the master's control word (sent
  /// with a heartbeat and setpoint r_m), and what the valve outputs read
  /// back as during this tick. After the tick the adapter checks what the
  /// board's own read-back registers show.
  virtual SupervisedObservation tick(const hal::SensorSample& s, std::uint16_t control_word,
                                     float r_m, const ReadbackOverride& readback) = 0;
};

/// The valve outputs' read-back as the supervisor uses it: an enable and a
/// DAC that follow what was written never raise a fault (on, off, centred,
/// saturated); a DAC read-back one count off what was written trips the
/// DAC read-back fault (threshold 0 counts) and an enable acknowledge
/// that disagrees with the line the enable read-back fault, in that tick,
/// with the valve off and centred at once, driven or DISABLED.
inline void run_readback_contract(SupervisedBoardUnderTest& board) {
  using S = supervisor::DeviceState;
  using F = supervisor::FaultCode;
  using W = supervisor::ControlWord;
  const hal::AdcScale adc = board.position_scale();
  const hal::DacScale dac = board.valve_scale();
  const auto sample = [&](double pos_m) { return hal::SensorSample{code_of(pos_m, adc), 0.0f, 0.0f, true}; };
  const float r = 0.28f;
  core::ControllerConfig cfg;
  CHECK(board.configure(cfg));

  // R1. DISABLED: off and centred, the centre read back, no fault.
  SupervisedObservation o = board.tick(sample(0.28), W::kRequestDisabled, r, ReadbackOverride{});
  CHECK(o.state == S::kDisabled && !o.valve_enabled && o.valve_code == dac.zero_code);
  CHECK(o.fault_taken == F::kNone);

  // R2. Enabled and driven, then a setpoint 20 mm ahead (Kp e = 50 V,
  //     saturated): the read-back follows the enable going on and the
  //     DAC's +10 V code, no fault.
  o = board.tick(sample(0.28), W::kRequestActive, r, ReadbackOverride{});
  CHECK(o.state == S::kHold && o.valve_enabled && o.fault_taken == F::kNone);
  for (int i = 0; i < 3; ++i) {
    o = board.tick(sample(0.28), W::kRequestActive, 0.30f, ReadbackOverride{});
    CHECK(o.state == S::kActive && o.valve_enabled && o.fault_taken == F::kNone);
  }
  CHECK(o.valve_code == hal::volts_to_counts(10.0f, dac));

  // R3. The DAC output reads back one count below what was written: the
  //     DAC read-back fault, the valve off and centred in the same tick.
  o = board.tick(sample(0.28), W::kRequestActive, 0.30f, ReadbackOverride{o.valve_code - 1, std::nullopt});
  CHECK(o.fault_taken == F::kDacReadback);
  CHECK(o.state == S::kFaultReaction && !o.valve_enabled && o.valve_code == dac.zero_code);
  o = board.tick(sample(0.28), W::kRequestActive, 0.30f, ReadbackOverride{});
  CHECK(o.state == S::kFaultDisabled && !o.valve_enabled && o.valve_code == dac.zero_code);

  // R4. The read-back agrees again (the cause is gone): a reset with the
  //     request lowered is accepted, DISABLED.
  o = board.tick(sample(0.28), W::kRequestDisabled | W::kFaultReset, r, ReadbackOverride{});
  CHECK(o.state == S::kDisabled && o.fault_taken == F::kNone);

  // R5. In DISABLED too: the centre code read back one count high trips it.
  o = board.tick(sample(0.28), W::kRequestDisabled, r, ReadbackOverride{dac.zero_code + 1, std::nullopt});
  CHECK(o.fault_taken == F::kDacReadback && !o.valve_enabled);
  o = board.tick(sample(0.28), W::kRequestDisabled, r, ReadbackOverride{});
  CHECK(o.state == S::kFaultDisabled);

  // R6. The enable acknowledge disagrees with the line: on while it is
  //     driven off (FAULT_DISABLED kept), then, after a reset and a drive
  //     request, off while driven on: the enable read-back fault, off at once.
  o = board.tick(sample(0.28), W::kRequestDisabled | W::kFaultReset, r, ReadbackOverride{});
  CHECK(o.state == S::kDisabled);
  o = board.tick(sample(0.28), W::kRequestDisabled, r, ReadbackOverride{std::nullopt, true});
  CHECK(o.fault_taken == F::kEnableReadback && !o.valve_enabled);
  o = board.tick(sample(0.28), W::kRequestDisabled, r, ReadbackOverride{});
  o = board.tick(sample(0.28), W::kRequestDisabled | W::kFaultReset, r, ReadbackOverride{});
  CHECK(o.state == S::kDisabled);
  o = board.tick(sample(0.28), W::kRequestActive, r, ReadbackOverride{});
  CHECK(o.state == S::kHold && o.valve_enabled);
  o = board.tick(sample(0.28), W::kRequestActive, r, ReadbackOverride{std::nullopt, false});
  CHECK(o.fault_taken == F::kEnableReadback);
  CHECK(o.state == S::kFaultReaction && !o.valve_enabled && o.valve_code == dac.zero_code);
}

/// The end-of-stroke switches (hal/end_switches.h) as the supervisor uses
/// them: a tripped switch while the valve is driven is the stroke fault in
/// that tick, the valve off and centred at once, whatever the position
/// sensor says (here mid-stroke, 0.28 m); a tripped switch with the valve
/// off is no fault (an axis may rest on its end stop), and the reset is
/// accepted once the valve is off.
inline void run_end_switch_contract(SupervisedBoardUnderTest& board) {
  using S = supervisor::DeviceState;
  using F = supervisor::FaultCode;
  using W = supervisor::ControlWord;
  const hal::AdcScale adc = board.position_scale();
  const hal::DacScale dac = board.valve_scale();
  const auto sample = [&](double pos_m) { return hal::SensorSample{code_of(pos_m, adc), 0.0f, 0.0f, true}; };
  const float r = 0.28f;
  ReadbackOverride low{}, high{}, none{};
  low.switches.low = true;
  high.switches.high = true;
  core::ControllerConfig cfg;
  CHECK(board.configure(cfg));

  // S1. DISABLED: either switch tripped is no fault, the valve stays off.
  SupervisedObservation o = board.tick(sample(0.28), W::kRequestDisabled, r, none);
  CHECK(o.state == S::kDisabled);
  o = board.tick(sample(0.28), W::kRequestDisabled, r, low);
  CHECK(o.state == S::kDisabled && o.fault_taken == F::kNone && !o.valve_enabled);
  o = board.tick(sample(0.28), W::kRequestDisabled, r, high);
  CHECK(o.state == S::kDisabled && o.fault_taken == F::kNone && !o.valve_enabled);

  // S2. Driven (HOLD, then ACTIVE) with the sensor at mid-stroke: the high
  //     switch trips the stroke fault, off and centred in the same tick.
  o = board.tick(sample(0.28), W::kRequestActive, r, none);
  CHECK(o.state == S::kHold && o.valve_enabled);
  o = board.tick(sample(0.28), W::kRequestActive, r, none);
  CHECK(o.state == S::kActive && o.valve_enabled && o.fault_taken == F::kNone);
  o = board.tick(sample(0.28), W::kRequestActive, r, high);
  CHECK(o.fault_taken == F::kStrokeLimit);
  CHECK(o.state == S::kFaultReaction && !o.valve_enabled && o.valve_code == dac.zero_code);
  o = board.tick(sample(0.28), W::kRequestActive, r, high);
  CHECK(o.state == S::kFaultDisabled && !o.valve_enabled);

  // S3. The valve off, the switch still tripped: the reset is accepted.
  o = board.tick(sample(0.28), W::kRequestDisabled | W::kFaultReset, r, high);
  CHECK(o.state == S::kDisabled && o.fault_taken == F::kNone);

  // S4. Driven again (HOLD): the low switch trips it too.
  o = board.tick(sample(0.28), W::kRequestActive, r, none);
  CHECK(o.state == S::kHold && o.valve_enabled);
  o = board.tick(sample(0.28), W::kRequestActive, r, low);
  CHECK(o.fault_taken == F::kStrokeLimit && !o.valve_enabled && o.valve_code == dac.zero_code);
  o = board.tick(sample(0.28), W::kRequestDisabled, r, none);
  o = board.tick(sample(0.28), W::kRequestDisabled | W::kFaultReset, r, none);
  CHECK(o.state == S::kDisabled);
}

}  // namespace aquaservo::test
