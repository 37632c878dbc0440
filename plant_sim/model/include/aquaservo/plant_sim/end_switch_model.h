// The plant's end-of-stroke switches: each trips when the TRUE piston
// position is within kEndSwitchInsetM of its end stop (or past it), so the
// switches see the piston, never the position sensor. The host-sim backend
// reads them each tick; the PIL harness sends them to the QEMU image in the
// plant-side message. Host-only, pure.
#pragma once

#include "aquaservo/hal/end_switches.h"

namespace aquaservo::plant_sim {

/// How far inside each end stop a switch trips, metres: 1 mm, or 0.5 % of
/// a stroke shorter than 0.2 m (end_switch_inset_m()). That is half the
/// least room the soft limits keep from the stops (min(2 mm, 1 % of the
/// stroke), loop::apply_stroke), so a healthy loop on its soft limits never
/// trips a switch, and a piston that trips one still has the inset before
/// the stop (what the drive's stopping distance must fit in:
/// docs/supervisor.md, "End-of-stroke switches").
inline constexpr double kEndSwitchInsetM = 0.001;

/// The inset for a stroke of stroke_m metres: min(kEndSwitchInsetM, 0.5 % of it).
constexpr double end_switch_inset_m(double stroke_m) {
  return 0.005 * stroke_m < kEndSwitchInsetM ? 0.005 * stroke_m : kEndSwitchInsetM;
}

/// The two switches of one axis, placed from its stroke.
class EndSwitchModel {
 public:
  /// Switches end_switch_inset_m() inside [stroke_min_m, stroke_max_m]
  /// (the parameter set's stroke.min_m, stroke.max_m).
  constexpr EndSwitchModel(double stroke_min_m, double stroke_max_m)
      : low_m_(stroke_min_m + end_switch_inset_m(stroke_max_m - stroke_min_m)),
        high_m_(stroke_max_m - end_switch_inset_m(stroke_max_m - stroke_min_m)) {}

  /// No switches fitted: never tripped (tests that show what they stop).
  static constexpr EndSwitchModel none() { return EndSwitchModel(); }

  /// The switches for the true piston position, metres.
  constexpr hal::EndSwitches read(double true_position_m) const {
    if (!fitted_) return {};
    return {true_position_m <= low_m_, true_position_m >= high_m_};
  }

  /// Trip positions, metres.
  constexpr double low_m() const { return low_m_; }
  constexpr double high_m() const { return high_m_; }  ///< see low_m()

 private:
  constexpr EndSwitchModel() : low_m_(0.0), high_m_(0.0), fitted_(false) {}
  double low_m_;
  double high_m_;
  bool fitted_ = true;
};

}  // namespace aquaservo::plant_sim
