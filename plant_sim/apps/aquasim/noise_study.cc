#include "noise_study.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/run_metrics.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/valve_activity.h"

namespace aquaservo::aquasim {

namespace {

constexpr double kSigmasM[] = {1e-6, 2e-6, 5e-6, 10e-6, 20e-6, 50e-6, 100e-6};
constexpr std::int64_t kTicks = 1000;  // 1 s
constexpr double kWindowS = 0.5;

NoiseRun run(plant_sim::ConverterOptions conv, bool kalman) {
  plant_sim::RunSpec spec;
  spec.scenario = plant_sim::Scenario::kShort;
  spec.ticks = kTicks;
  spec.converters = conv;
  if (kalman) {
    spec.controller.observer_gain = core::ObserverGain::kKalman;
    spec.controller.design_noise_std_m = static_cast<float>(plant_sim::design_noise_std_m(conv));
    spec.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(conv));
  }
  const plant_sim::Trace t = plant_sim::run_sil(spec);
  const plant_sim::RunMetrics s = plant_sim::run_metrics(spec, t);
  const plant_sim::ValveActivity a = plant_sim::valve_activity(t, kWindowS);
  return {a.u_std_v, a.u_peak_to_peak_v, a.travel_v_per_s, a.position_jitter_m,
          s.settled ? t.rows[s.moves.back().settle_row].t_s : NAN};
}

std::string fmt(const char* f, double x) {
  if (std::isnan(x)) return "not settled";
  char b[48];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

}  // namespace

NoiseStudy run_noise_study() {
  NoiseStudy s;
  for (double sigma : kSigmasM) {
    plant_sim::ConverterOptions c;
    c.noise_std_m = sigma;
    s.sweep.push_back({sigma, run(c, false), run(c, true)});
  }
  auto row = [&s](std::string name, plant_sim::ConverterOptions c) {
    s.sensors.push_back({std::move(name), run(c, false), run(c, true)});
  };
  plant_sim::ConverterOptions c;
  row("ideal, no noise", c);
  c.adc_bits = 12;
  row("ideal 12-bit ADC over the stroke (0.12 mm)", c);
  c = {};
  c.sensor = plant_sim::PositionSensor::kAnalog;
  for (int n : {1, 4, 16}) {
    c.oversampling = n;
    c.adc_noise_lsb = 0.0;
    row("analog 4-20 mA, " + std::to_string(n) + "x, no converter noise", c);
    c.adc_noise_lsb = 1.0;
    row("analog 4-20 mA, " + std::to_string(n) + "x, 1 LSB rms converter noise", c);
  }
  c = {};
  c.sensor = plant_sim::PositionSensor::kSsi;
  for (double res : {1e-6, 5e-6}) {
    c.ssi_resolution_m = res;
    c.ssi_latency_us = 0.0;
    row("SSI " + fmt("%g", res * 1e6) + " um, 25-bit Gray", c);
  }
  c.ssi_resolution_m = 1e-6;
  c.ssi_latency_us = 500.0;
  row("SSI 1 um, 500 us latency", c);
  return s;
}

std::vector<plant_sim::Panel> noise_panels(const NoiseStudy& s) {
  plant_sim::Series up;
  up.label = "paper observer (poles -600, -700, -800)";
  up.color = "#d62728";
  up.symbol = 'o';  // the seven noise levels run (a char: GCC 12 -Wrestrict misfires on "o")
  up.symbol_px = 3;
  plant_sim::Series uk;
  uk.label = "Kalman, designed for the noise";
  uk.color = "#1f77b4";
  uk.symbol = 'o';
  uk.symbol_px = 3;
  plant_sim::Series tp = up, tk = uk;
  tk.dashed = true;  // the Kalman curve lies on the paper's where both settle at once
  for (const NoisePoint& p : s.sweep) {
    const double x = p.sigma_m * 1e6;  // um, on a decade axis
    up.x.push_back(x);
    up.y.push_back(p.poles.u_std_v);
    uk.x.push_back(x);
    uk.y.push_back(p.kalman.u_std_v);
    tp.x.push_back(x);
    tp.y.push_back(std::isnan(p.poles.settling_s) ? 1.0 : p.poles.settling_s);
    tk.x.push_back(x);
    tk.y.push_back(std::isnan(p.kalman.settling_s) ? 1.0 : p.kalman.settling_s);
  }
  plant_sim::Panel u{"valve command std after 0.5 s (short step, 1 s, seed 1)",
                     "position noise std [\u00b5m] (log scale)", "u std [V] (log scale)", {up, uk}};
  u.log_x = u.log_y = true;
  plant_sim::Panel t{"2 % settling time of the 5 mm step (1 s = never settled)",
                     "position noise std [\u00b5m] (log scale)", "settling time [s]", {tp, tk}};
  t.log_x = true;
  return {u, t};
}

std::string noise_markdown(const NoiseStudy& s) {
  std::string m =
      "## Position noise: paper observer against Kalman (beyond the paper)\n\n"
      "Short step, 1 s, seed 1; u statistics after 0.5 s; the Kalman gain is designed\n"
      "for each run's own sensor (R = sigma^2 + q^2/12, default disturbance 1e-3 V/sqrt(Hz)).\n"
      "Figure: fig24_noise.svg.\n\n"
      "| noise std | u std, poles | u std, Kalman | ratio | settling, poles | settling, Kalman | u p-p, poles | u p-p, Kalman |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const NoisePoint& p : s.sweep) {
    m += "| " + fmt("%g um", p.sigma_m * 1e6) + " | " + fmt("%.3g V", p.poles.u_std_v) + " | " +
         fmt("%.3g V", p.kalman.u_std_v) + " | " + fmt("%.0fx", p.poles.u_std_v / p.kalman.u_std_v) +
         " | " + fmt("%.3f s", p.poles.settling_s) + " | " + fmt("%.3f s", p.kalman.settling_s) + " | " +
         fmt("%.3g V", p.poles.u_pp_v) + " | " + fmt("%.3g V", p.kalman.u_pp_v) + " |\n";
  }
  m += "\n## Sensor front ends (beyond the paper)\n\n"
       "Same run; valve travel is sum |du| per second, jitter the position std, both after 0.5 s.\n\n"
       "| sensor | observer | u std | u p-p | valve travel | position jitter | settling |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const SensorRow& r : s.sensors)
    for (int k = 0; k < 2; ++k) {
      const NoiseRun& x = k == 0 ? r.poles : r.kalman;
      m += "| " + r.sensor + " | " + (k == 0 ? "poles" : "Kalman") + " | " + fmt("%.3g V", x.u_std_v) +
           " | " + fmt("%.3g V", x.u_pp_v) + " | " + fmt("%.3g V/s", x.travel_v_per_s) + " | " +
           fmt("%.2g m", x.jitter_m) + " | " + fmt("%.3f s", x.settling_s) + " |\n";
    }
  return m;
}

}  // namespace aquaservo::aquasim
