// `aquasim freqresp`: the frequency response of the closed loop (y/r) and
// of the plant (y/u) in SIL, by stepped sines about an operating point,
// reduced by correlation (freq_response.h) and set beside the design's
// model: CSV and a Bode figure (docs/technician.md, "Frequency response").
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>

#include "aquaservo/cli/output.h"
#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/freq_response.h"
#include "aquaservo/plant_sim/loop_check.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/svg.h"
#include "commands.h"
#include "run_options.h"

namespace aquaservo::aquasim {
namespace {

// The flags of `aquasim run` that describe the simulated axis, by name.
const std::set<std::string> kAxisFlags = {
    "--params", "--plant", "--wn-scale", "--kqa-scale", "--delta-scale", "--seed", "--dac-bits",
    "--noise-std", "--adc-bits", "--sensor", "--oversampling", "--adc-noise-lsb", "--arithmetic"};

struct FreqrespOptions {
  RunOptions run;
  double position_m = 0.25;
  double amplitude_m = 0.001;
  double f_min_hz = 1.0, f_max_hz = 50.0;
  int points = 24;
  double settle_s = 0.3;
  double window_s = 0.5;
  double valve_fraction = 0.5;
  int model_delay_ticks = 0;
  std::string csv_path, svg_path;
};

cli::Command freqresp_command(FreqrespOptions& o) {
  std::vector<cli::Flag> flags;
  for (cli::Flag& f : run_command(o.run).flags)
    if (kAxisFlags.count(f.name) != 0) flags.push_back(std::move(f));
  flags.push_back(cli::number("--position", "M", "m", o.position_m, 0.0, 0.5, "operating point the sines are about"));
  flags.push_back(cli::number("--amplitude", "M", "m", o.amplitude_m, 1e-5, 0.01, "sine amplitude"));
  flags.push_back(cli::number("--f-min", "HZ", "Hz", o.f_min_hz, 0.1, 200.0, "lowest frequency"));
  flags.push_back(cli::number("--f-max", "HZ", "Hz", o.f_max_hz, 0.1, 200.0, "highest frequency"));
  flags.push_back(cli::integer("--points", "N", "", o.points, 2, 200, "log-spaced frequencies"));
  flags.push_back(cli::number("--settle", "S", "s", o.settle_s, 0.0, 10.0, "start of each sine not reduced"));
  flags.push_back(cli::number("--window", "S", "s", o.window_s, 0.05, 10.0,
                              "shortest window reduced per frequency (whole periods, at least 2)"));
  flags.push_back(cli::number("--valve-fraction", "F", "", o.valve_fraction, 0.01, 1.0,
                              "largest model command per sine, as a fraction of the valve limit (shrinks the amplitude)"));
  flags.push_back(cli::integer("--model-delay", "TICKS", "ticks", o.model_delay_ticks, 0, 1,
                               "ticks of command delay the model adds (SIL: 0; the design check's board: 1)"));
  flags.push_back(cli::output("--csv", o.csv_path, "the measured and model responses, one row per frequency",
                              cli::kStdoutAllowed));
  flags.push_back(cli::output("--svg", o.svg_path, "Bode figure: measured points over the model"));
  return {"aquasim freqresp", "frequency response (closed loop y/r, plant y/u) by stepped sines in SIL",
          std::move(flags),
          "Each frequency is a run from rest at --position: --settle s cut, then whole periods\n"
          "reduced by correlation. The model is the design's loop as the design check judges it.\n"};
}

struct Row {
  plant_sim::ResponsePoint meas, model;
};

std::string csv_text(const std::vector<Row>& rows) {
  std::string s =
      "f_hz,cl_gain_db,cl_phase_deg,plant_gain_db,plant_phase_deg,model_cl_gain_db,model_cl_phase_deg,"
      "model_plant_gain_db,model_plant_phase_deg\n";
  double pcl = 0.0, ppl = -90.0;  // unwrap the model along the sweep; the measured near it
  for (const Row& r : rows) {
    pcl = plant_sim::phase_deg_near(r.model.closed_loop, pcl);
    ppl = plant_sim::phase_deg_near(r.model.plant, ppl);
    char b[400];
    std::snprintf(b, sizeof b, "%.6g,%.4f,%.3f,%.4f,%.3f,%.4f,%.3f,%.4f,%.3f\n", r.meas.f_hz,
                  plant_sim::gain_db(r.meas.closed_loop), plant_sim::phase_deg_near(r.meas.closed_loop, pcl),
                  plant_sim::gain_db(r.meas.plant), plant_sim::phase_deg_near(r.meas.plant, ppl),
                  plant_sim::gain_db(r.model.closed_loop), pcl, plant_sim::gain_db(r.model.plant), ppl);
    s += b;
  }
  return s;
}

plant_sim::Figure bode(const std::vector<Row>& rows, const std::string& settings, const params::DesignCheck& d,
                       const plant_sim::LoopPlant& lp) {
  using plant_sim::Series;
  Series mg[2], mp[2], sg[2], sp[2];
  const char* names[2] = {"closed loop y/r", "plant y/u"};
  double near_m[2] = {0.0, -90.0};
  // The model as a curve (200 log-spaced points over the sweep), the
  // measured points on it, each unwrapped near the model there.
  const double f0 = rows.front().meas.f_hz, f1 = rows.back().meas.f_hz;
  for (int k = 0; k < 200; ++k) {
    const double f = f0 * std::pow(f1 / f0, k / 199.0);
    const plant_sim::ResponsePoint m = plant_sim::model_response(d, lp, f, core::kControlPeriodS);
    const std::complex<double> h[2] = {m.closed_loop, m.plant};
    for (int i = 0; i < 2; ++i) {
      near_m[i] = plant_sim::phase_deg_near(h[i], near_m[i]);
      sg[i].x.push_back(f), sg[i].y.push_back(plant_sim::gain_db(h[i]));
      sp[i].x.push_back(f), sp[i].y.push_back(near_m[i]);
    }
  }
  double near_r[2] = {0.0, -90.0};
  for (const Row& r : rows) {
    const std::complex<double> m[2] = {r.meas.closed_loop, r.meas.plant};
    const std::complex<double> h[2] = {r.model.closed_loop, r.model.plant};
    for (int i = 0; i < 2; ++i) {
      near_r[i] = plant_sim::phase_deg_near(h[i], near_r[i]);
      mg[i].x.push_back(r.meas.f_hz), mg[i].y.push_back(plant_sim::gain_db(m[i]));
      mp[i].x.push_back(r.meas.f_hz), mp[i].y.push_back(plant_sim::phase_deg_near(m[i], near_r[i]));
    }
  }
  plant_sim::Figure f;
  f.name = "freqresp.svg";
  f.title = "Frequency response: measured (SIL) and the design's model\n" + settings;
  f.layout.columns = 2;
  for (int i = 0; i < 2; ++i) {
    for (Series* s : {&sg[i], &sp[i]}) s->label = "model", s->color = "#d62728";
    for (Series* s : {&mg[i], &mp[i]}) s->label = "measured", s->symbol = "o", s->line = false, s->symbol_px = 3;
  }
  for (int i = 0; i < 2; ++i) {
    plant_sim::Panel g{std::string(names[i]) + ": gain", "f [Hz]", "gain [dB]", {sg[i], mg[i]}};
    g.log_x = true;
    f.panels.push_back(g);
  }
  for (int i = 0; i < 2; ++i) {
    plant_sim::Panel p{std::string(names[i]) + ": phase", "f [Hz]", "phase [deg]", {sp[i], mp[i]}};
    p.log_x = true;
    f.panels.push_back(p);
  }
  return f;
}

}  // namespace

int cmd_freqresp(int argc, char** argv) {
  FreqrespOptions o;
  if (!cli::parse(freqresp_command(o), argc, argv)) return 0;
  if (o.f_min_hz >= o.f_max_hz) throw cli::UsageError("--f-min must be below --f-max");
  if (o.f_max_hz > 0.25 / core::kControlPeriodS)
    throw cli::UsageError("--f-max: at most a quarter of the 1 kHz tick rate, 250 Hz");
  const params::ParamSet set = o.run.params.resolve();
  if (o.position_m - o.amplitude_m < set.soft_min_m || o.position_m + o.amplitude_m > set.soft_max_m)
    throw cli::UsageError("--position/--amplitude: the sine leaves the soft limits [" +
                          cli::shortest(set.soft_min_m) + ", " + cli::shortest(set.soft_max_m) + "] m");
  // The run's checks judge the sines' start, not the default scenario's.
  o.run.sine_given = true;
  o.run.spec.setpoint.start_m = o.position_m;
  o.run.spec.setpoint.sine_amplitude_m = o.amplitude_m;
  finish_run_options(o.run);
  const params::DesignCheck d = params::check_design(set, core::kControlPeriodS);
  if (d.config.estimator == core::Estimator::kMeasured)
    throw cli::UsageError("freqresp: the model covers the observer and the differentiator, not the measured estimator");
  // The SIL writes the command the tick it is computed (the trace's u at
  // t_k holds over [t_k, t_k + Ts)): the model is the judged loop without
  // the check's extra tick of DAC delay, unless --model-delay says so.
  const plant_sim::LoopPlant lp{plant_sim::judged_plant(set).valve, o.model_delay_ticks};
  const double ts = core::kControlPeriodS;
  const auto plan = plant_sim::excitation_plan(o.f_min_hz, o.f_max_hz, o.points, 2, o.window_s, ts);
  const std::int64_t settle = std::llround(o.settle_s / ts);
  std::vector<Row> rows;
  double axis_s = 0.0;
  int saturated = 0;
  double min_amp_m = o.amplitude_m;
  for (const plant_sim::ExcitationPoint& e : plan) {
    plant_sim::RunSpec spec = o.run.spec;
    spec.setpoint.kind = plant_sim::SetpointKind::kSine;
    spec.setpoint.start_m = o.position_m;
    // Where the model's command per metre would drive the valve past
    // --valve-fraction of its limit, the amplitude shrinks to fit: a
    // saturated valve is not the linear loop being measured.
    const plant_sim::ResponsePoint m = plant_sim::model_response(d, lp, e.f_hz, ts);
    const double fit_m = o.valve_fraction * set.valve_supply_limit_v / std::abs(m.command);
    const double amp_m = std::min(o.amplitude_m, fit_m);
    min_amp_m = std::min(min_amp_m, amp_m);
    spec.setpoint.sine_amplitude_m = amp_m;
    spec.setpoint.sine_freq_hz = e.f_hz;
    spec.ticks = settle + e.window_ticks - 1;
    const plant_sim::Trace t = plant_sim::run_sil(spec);
    std::vector<double> r, y, u;
    for (std::size_t k = static_cast<std::size_t>(settle); k < t.rows.size(); ++k) {
      r.push_back(t.rows[k].r_m - o.position_m);
      y.push_back(t.rows[k].y_m - o.position_m);
      u.push_back(t.rows[k].u_v);
      if (std::abs(t.rows[k].u_v) >= set.valve_supply_limit_v * (1.0 - 1e-6)) ++saturated;
    }
    rows.push_back({plant_sim::reduce_window(r, y, u, e.f_hz, ts), m});
    axis_s += static_cast<double>(t.rows.size()) * ts;
  }
  std::ostream& report = o.csv_path == "-" ? std::cerr : std::cout;
  double worst_db = 0.0, worst_deg = 0.0;
  for (const Row& r : rows) {
    for (auto [m, d2] : {std::pair{r.meas.closed_loop, r.model.closed_loop}, std::pair{r.meas.plant, r.model.plant}}) {
      worst_db = std::max(worst_db, std::abs(plant_sim::gain_db(m / d2)));
      worst_deg = std::max(worst_deg, std::abs(plant_sim::phase_deg_near(m / d2, 0.0)));
    }
  }
  char line[300];
  std::snprintf(line, sizeof line,
                "freqresp: %zu frequencies %.4g..%.4g Hz, amplitude %.4g..%.4g m about %.4g m, %.2f s of axis time\n"
                "freqresp: largest difference from the model: %.3f dB, %.2f deg\n",
                rows.size(), plan.front().f_hz, plan.back().f_hz, min_amp_m, o.amplitude_m, o.position_m, axis_s, worst_db,
                worst_deg);
  report << line;
  if (saturated > 0)
    report << "freqresp: warning: the valve command saturated on " << saturated
           << " ticks: lower --amplitude (the response is not linear there)\n";
  if (!o.csv_path.empty()) cli::write_output("--csv", o.csv_path, csv_text(rows));
  if (!o.svg_path.empty()) cli::write_output("--svg", o.svg_path, plant_sim::render_svg(bode(rows, run_settings(o.run), d, lp)));
  return 0;
}

}  // namespace aquaservo::aquasim
