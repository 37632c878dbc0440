// The host's design check: the firmware's check_design() (stability at
// 1 kHz with the ideal valve, default Kp in range, dominant pole) and on
// top what needs the valve's dynamics, the 1-tick delay and a frequency
// sweep: the whole sampled loop with the valve stage stable, gain and
// phase margins at the plant input, rms valve noise at the set's sensor
// noise, and the dominant pole again with the valve. Every limit is a
// check.* field of the set. `aquasim design` and `aquasim run --params`
// refuse what this refuses (docs/design.md, "The design check").
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/loop_margins.h"

namespace aquaservo::plant_sim {

/// Ticks of delay between the controller's output and the valve that the
/// check assumes: a board that writes its DAC at the next timer tick.
inline constexpr int kCheckDelayTicks = 1;

/// Everything the host check computed, and its verdict.
struct LoopVerdict {
  params::DesignCode code = params::DesignCode::kOk;
  std::string reason;                    ///< one line, with the numbers; "design accepted"
  LoopPlant plant{};                     ///< valve and delay judged with
  std::vector<std::complex<double>> poles_z;  ///< closed_loop_poles() (|z| > 1e-6)
  double largest_z = 0.0;                ///< largest |z| of them
  double slowest_decay_rad_s = 0.0;      ///< smallest -ln|z|/Ts of them
  double reach_rad_s = 0.0;              ///< the design's reach the decay is judged against
  LoopMargins margins{};                 ///< valid when the loop is stable
  NoiseGain noise{};                     ///< valid when the loop is stable
  double valve_noise_v_rms = 0.0;        ///< noise.valve_v_per_m x sensor.noise_std_m
  /// True when the design may be used.
  bool ok() const { return code == params::DesignCode::kOk; }
};

/// snprintf of up to three doubles into a string (the check's and the
/// family table's one-line texts; at most 239 characters).
std::string format_numbers(const char* f, double a, double b = 0.0, double c = 0.0);

/// The loop the check judges for set p: its valve, kCheckDelayTicks.
LoopPlant judged_plant(const params::ParamSet& p);

/// Judges the design d of set p (d = check_design(p, ts_s)).
LoopVerdict judge_loop(const params::ParamSet& p, const params::DesignCheck& d, double ts_s);

}  // namespace aquaservo::plant_sim
