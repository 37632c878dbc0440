// Host backend in lockstep with the plant simulator (software in the loop).
//
// The simulator owns time: the driver calls ControlLoop::tick() and then
// advance(), which holds the written valve code for exactly one control
// period. No wall clock is read anywhere, so a run is as fast as the CPU
// and bit-for-bit repeatable.
#pragma once

#include <cstdint>

#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/end_switches.h"
#include "aquaservo/plant_sim/end_switch_model.h"
#include "aquaservo/plant_sim/fault_injector.h"
#include "aquaservo/plant_sim/plant.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::hal {

/// Lockstep simulator backend. Not thread-safe; one per simulated board.
class HostSimBackend {
 public:
  /// Binds to plant (not owned; must outlive the backend) with the given
  /// converter models.
  HostSimBackend(plant_sim::PlantModel& plant, const plant_sim::ConverterOptions& converters)
      : plant_(plant), sensors_(converters), dac_(plant_sim::dac_scale_for(converters)),
        valve_code_(dac_.zero_code), switches_(converters.stroke_min_m, converters.stroke_max_m) {}

  /// The plant's position as an ADC code (quantised, with noise if set)
  /// and its true velocity and acceleration as rate sensors.
  SensorSample read_sensors() {
    if (override_pending_) {
      override_pending_ = false;
      return override_;
    }
    in_tick_ = true;
    const SensorSample s = sensors_.sample(plant_);
    return faults_ != nullptr ? faults_->sensor(s) : s;
  }
  /// Latches the DAC code the plant will see during the next advance().
  void write_valve(std::int32_t code) {
    valve_code_ = code;
    output_code_ = faults_ != nullptr ? faults_->dac_output(code) : code;
  }
  /// Valve-card enable line; while off the card applies 0 V.
  void set_valve_enabled(bool on) { enabled_ = on; }
  /// Counts refreshes; the simulated watchdog never bites.
  void refresh_watchdog() { ++watchdog_refreshes_; }
  /// Ticks simulated so far (advance() calls).
  Tick now_ticks() const { return tick_; }
  /// Simulated nanoseconds since start: compute time is not modelled, so a
  /// tick costs 0 timestamp units and always meets its deadline. With a
  /// time source set (real-time mode), that source's nanoseconds instead.
  std::uint32_t timestamp() const {
    if (time_source_ != nullptr) return time_source_(time_context_);
    const std::uint64_t stall_ns =
        in_tick_ && faults_ != nullptr ? static_cast<std::uint64_t>(faults_->compute_stall_s() * 1e9) : 0;
    return static_cast<std::uint32_t>(tick_ * (1000000000ull / kTicksPerSecond) + stall_ns);
  }
  /// Real-time mode: timestamp() returns source(context), a free-running
  /// nanosecond count (CLOCK_MONOTONIC in the paced driver, a fake clock in
  /// tests). nullptr restores lockstep time. Set before the loop runs.
  void set_time_source(std::uint32_t (*source)(const void*), const void* context) {
    time_source_ = source;
    time_context_ = context;
  }
  /// Timestamp units per second: nanoseconds.
  std::uint32_t timestamp_hz() const { return 1000000000u; }
  /// Scaling of the simulated position ADC.
  AdcScale position_scale() const { return sensors_.scale(); }
  /// Scaling of the simulated valve DAC.
  DacScale valve_scale() const { return dac_; }

  /// Voltage the valve card applies: the DAC code's volts while enabled,
  /// 0 V (closed centre) while the enable line is off.
  double applied_volts() const {
    if (!enabled_) return 0.0;
    const double v = counts_to_volts(output_code_, dac_);
    return faults_ != nullptr ? faults_->valve_volts(v) : v;
  }
  /// Ends the tick: the plant integrates applied_volts() over one period.
  void advance() {
    if (faults_ != nullptr && faults_->jammed()) plant_.block();
    plant_.advance(applied_volts());
    ++tick_;
    in_tick_ = false;
    readback_pending_ = false;
    switches_pending_ = false;
  }

  /// What the converter outputs and the enable acknowledge, as a board's
  /// read-back registers report them (the DAC output differs from the
  /// written code only under an injected valve-stuck fault).
  ValveReadback valve_readback() const {
    return readback_pending_ ? readback_override_ : ValveReadback{output_code_, enabled_};
  }

  /// Injects faults (not owned; nullptr: none). The driver calls
  /// faults->begin_tick() before each tick. Set before the loop runs.
  void set_faults(plant_sim::FaultInjector* faults) { faults_ = faults; }

  /// Makes the next read_sensors() return sample instead of the plant's
  /// reading: the seam for contract tests and fault injection (a broken
  /// wire, a code outside the valid range).
  void override_next_sample(const SensorSample& sample) {
    override_ = sample;
    override_pending_ = true;
  }

  /// Makes the valve read-back of the next tick (until advance()) show rb
  /// instead of the converter's output and the enable line: the contract
  /// tests' seam for a read-back that disagrees with what was written.
  void override_next_readback(const ValveReadback& rb) {
    readback_override_ = rb;
    readback_pending_ = true;
  }

  /// The end-of-stroke switches at the plant's true position (switches
  /// kEndSwitchInsetM inside the converters' stroke), or what
  /// override_next_switches() set for this tick.
  EndSwitches end_switches() const {
    return switches_pending_ ? switches_override_ : switches_.read(plant_.position_m());
  }
  /// Replaces the switch model (EndSwitchModel::none(): no switches).
  void set_end_switches(const plant_sim::EndSwitchModel& m) { switches_ = m; }
  /// Makes the switches of the next tick (until advance()) read s: the
  /// contract tests' seam for a switch that trips whatever the plant does.
  void override_next_switches(const EndSwitches& s) {
    switches_override_ = s;
    switches_pending_ = true;
  }

  /// Enable-line state, for contract tests.
  bool valve_enabled() const { return enabled_; }
  /// Last written DAC code.
  std::int32_t valve_code() const { return valve_code_; }
  /// Watchdog refreshes so far.
  std::uint64_t watchdog_refreshes() const { return watchdog_refreshes_; }

 private:
  plant_sim::PlantModel& plant_;
  plant_sim::SensorModel sensors_;
  DacScale dac_;
  std::int32_t valve_code_;
  std::int32_t output_code_ = valve_code_;  // what the DAC outputs (== valve_code_ unless stuck)
  bool enabled_ = false;
  bool in_tick_ = false;  // between read_sensors() and advance()
  plant_sim::FaultInjector* faults_ = nullptr;
  bool override_pending_ = false;
  bool readback_pending_ = false;  // override_next_readback() until advance()
  ValveReadback readback_override_{};
  SensorSample override_{};
  Tick tick_ = 0;
  std::uint64_t watchdog_refreshes_ = 0;
  plant_sim::EndSwitchModel switches_;
  bool switches_pending_ = false;  // override_next_switches() until advance()
  EndSwitches switches_override_{};
  std::uint32_t (*time_source_)(const void*) = nullptr;
  const void* time_context_ = nullptr;
};

static_assert(Backend<HostSimBackend>);
static_assert(HasEndSwitches<HostSimBackend>);

}  // namespace aquaservo::hal
