// Applies injected faults at the plant side of the loop: to the position
// sample, the valve output, the piston, the tick's compute time and the
// master's messages. The host backend and the processor-in-the-loop
// harness call the same methods in the same order each tick, so an
// injection does the same thing on both paths.
#pragma once

#include <cstdint>
#include <vector>

#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/noise.h"

namespace aquaservo::plant_sim {

/// Burst length of kNoiseBurst, ticks.
inline constexpr std::int64_t kNoiseBurstTicks = 50;

/// Active faults of one run. Host-only; one per simulated board.
class FaultInjector {
 public:
  /// faults in any order; adc is the converter the codes are in; seed
  /// drives the noise burst (logged by the caller).
  FaultInjector(std::vector<FaultSpec> faults, const hal::AdcScale& adc, std::uint64_t seed);

  /// Adds an injection while the run goes on (the virtual axis's control
  /// file); it acts at its tick() like those given at construction.
  void add(const FaultSpec& f) { faults_.push_back(f); }

  /// Call first in each tick: activates what is due at tick.
  void begin_tick(std::int64_t tick);

  /// The sample the firmware sees instead of the clean one.
  hal::SensorSample sensor(const hal::SensorSample& clean);

  /// The DAC code the converter actually outputs for the code written
  /// (and reads back): frozen after kValveStuck.
  std::int32_t dac_output(std::int32_t written);

  /// Volts the valve card applies for the converter output's volts.
  double valve_volts(double volts) const { return sign_reversed_ ? -volts : volts; }

  /// True once kLoadJam is active: the piston does not move.
  bool jammed() const { return jammed_; }

  /// Extra compute time of this tick, seconds (kOverrun), else 0.
  double compute_stall_s() const { return stall_s_; }

  /// True once kLinkLoss is active: the master sends nothing.
  bool link_silent() const { return link_silent_; }

  /// First tick of the earliest fault (INT64_MAX when there is none).
  std::int64_t first_tick() const;

  /// The faults of the run.
  const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  std::vector<FaultSpec> faults_;
  hal::AdcScale adc_;
  GaussianNoise noise_;
  std::int64_t tick_ = -1;
  bool open_wire_ = false;
  bool stuck_ = false;
  bool have_last_code_ = false;
  std::int32_t last_code_ = 0;     // last code handed to the firmware
  std::int32_t stuck_code_ = 0;
  std::int32_t offset_codes_ = 0;
  double burst_std_m_ = 0.0;
  std::int64_t burst_end_ = -1;
  bool dac_stuck_ = false;
  bool have_last_dac_ = false;
  std::int32_t last_dac_ = 0;
  std::int32_t stuck_dac_ = 0;
  bool sign_reversed_ = false;
  bool jammed_ = false;
  double stall_s_ = 0.0;
  bool link_silent_ = false;
};

}  // namespace aquaservo::plant_sim
