// The figure and table beyond the paper (issue 7): valve activity and
// settling time versus position-sensor noise, the paper's observer against
// the Kalman observer designed for each sensor, and the three sensor front
// ends with both observers.
#pragma once

#include <string>
#include <vector>

#include "aquaservo/plant_sim/svg.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::aquasim {

/// One short-step run's figures (1 s, seed 1).
struct NoiseRun {
  double u_std_v;        ///< u std after 0.5 s
  double u_pp_v;         ///< u peak-to-peak after 0.5 s
  double travel_v_per_s; ///< valve travel after 0.5 s
  double jitter_m;       ///< position std after 0.5 s
  double settling_s;     ///< 2 % settling time; NaN when not settled
};

/// Noise sweep point: sigma, then the paper observer and the Kalman observer.
struct NoisePoint {
  double sigma_m;
  NoiseRun poles, kalman;
};

/// Sensor front end with both observers.
struct SensorRow {
  std::string sensor;  ///< e.g. "analog 16x, 1 LSB noise"
  NoiseRun poles, kalman;
};

/// Everything the figure and the table need.
struct NoiseStudy {
  std::vector<NoisePoint> sweep;  ///< 1..100 um
  std::vector<SensorRow> sensors;
};

/// Runs the sweep (1, 2, 5, 10, 20, 50, 100 um) and the sensor rows.
NoiseStudy run_noise_study();

/// Two panels on decade axes in real units: u std [V] and settling time
/// against the noise std [um].
std::vector<plant_sim::Panel> noise_panels(const NoiseStudy& s);

/// The Markdown tables of the study.
std::string noise_markdown(const NoiseStudy& s);

}  // namespace aquaservo::aquasim
