// `aquasim identify-run`: the identification experiment in SIL, written as
// the trace CSV `aquasim run` writes. `aquasim identify`: Kqa, wn, delta
// fitted to such a trace (from SIL, PIL or a board), with 1-sigma
// uncertainties, optionally written as a parameter file.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/cli/output.h"
#include "aquaservo/params/field_table.h"
#include "aquaservo/params/validate.h"
#include "aquaservo/ident/start_check.h"
#include "aquaservo/plant_sim/identify_fit.h"
#include "aquaservo/plant_sim/identify_pil.h"
#include "aquaservo/plant_sim/identify_run.h"
#include "aquaservo/plant_sim/trace.h"
#include "commands.h"
#include "target_flags.h"

namespace aquaservo::aquasim {
namespace {

// The two columns the fit needs.
struct IdentData {
  std::vector<double> y_m;
  std::vector<double> u_v;
  double ts_s = 0.0;
};

}  // namespace

// The volt ranges below are written as decimals (for --help); as floats
// they are the board's (a double at or above 0.01 rounds to a float at or
// above 0.01f, so what the flags accept the board accepts).
static_assert(static_cast<float>(0.01) == ident::IdentRanges::kMinAmplitudeV &&
              static_cast<float>(5.0) == ident::IdentRanges::kMaxAmplitudeV &&
              static_cast<float>(5.0) == ident::IdentRanges::kMaxBiasV &&
              static_cast<float>(1.0) == ident::IdentRanges::kMinBiasRatio &&
              static_cast<float>(10.0) == ident::IdentRanges::kMaxBiasRatio);

cli::Command identify_run_command(IdentifyRunOptions& o) {
  plant_sim::IdentRunSpec& s = o.spec;
  ident::IdentConfig& c = s.ident;
  using R = ident::IdentRanges;  // the board checks the same ranges (ident::check_start)
  return {"aquasim identify-run",
          "the identification experiment (low-gain hold + sliding bias + PRBS) in SIL or on a target, as a trace CSV", {
      cli::choice("--plant", s.plant, {"linear", "nonlinear"}, "plant model to identify"),
      cli::number("--wn-scale", "S", "x wn", s.scales.wn, 0.5, 2.0, "linear plant: natural frequency as a multiple of the model's"),
      cli::number("--kqa-scale", "S", "x Kqa", s.scales.kqa, 0.5, 2.0, "linear plant: velocity gain as a multiple of the model's"),
      cli::number("--delta-scale", "S", "x delta", s.scales.delta, 0.1, 10.0, "linear plant: damping ratio as a multiple of the model's"),
      cli::number("--duration", "S", "s", o.duration_s, R::kMinDurationTicks * core::kControlPeriodS,
                  R::kMaxDurationTicks * core::kControlPeriodS, "experiment length"),
      cli::number("--amplitude", "V", "V", c.amplitude_v, 0.01, 5.0, "PRBS amplitude"),
      cli::integer("--bit-ticks", "N", "ticks", c.bit_ticks, R::kMinBitTicks, R::kMaxBitTicks, "PRBS bit length"),
      cli::number("--bias", "V", "V", c.bias_v, 0.0, 5.0, "sliding bias, alternating sign (keeps the piston moving through friction)"),
      cli::number("--bias-ratio", "R", "x bias", c.bias_level_ratio, 1.0, 10.0, "every second bias period runs at this multiple of --bias (1: one level)"),
      cli::integer("--bias-half-ticks", "N", "ticks", c.bias_half_ticks, R::kMinBiasHalfTicks, R::kMaxBiasHalfTicks,
                   "ticks per half-period of the bias"),
      cli::number("--hold", "M", "m", c.hold_m, 0.1, 0.4, "start and hold position"),
      cli::number("--noise-std", "M", "m", s.converters.noise_std_m, 0.0, 0.01, "position sensor noise, standard deviation (0 = off)"),
      cli::integer("--seed", "N", "", s.converters.seed, 0, UINT64_MAX, "seed of the sensor noise (logged)"),
      cli::output("--csv", o.csv_path, "trace as CSV (t,r,y,x1..3,xh1..3,u)", cli::kStdoutAllowed).needed(),
      pil_flag(o.pil_elf, "run the experiment on the QEMU image over the link (plant simulated here)"),
      serial_flag(o.serial_device, "run it on a board in link mode on this serial device (plant simulated here)"),
  }, "The hold gain is " + cli::shortest(ident::kHoldKpVPerM) +
         " V/m (stable for every plant the parameter ranges accept); the experiment stops, valve at 0 V,\n"
         "if the position leaves [" + cli::shortest(c.soft_min_m) + ", " + cli::shortest(c.soft_max_m) +
         "] m. Fit the trace with `aquasim identify --csv FILE`.\n"
         "With --pil/--serial the board runs it under its supervisor (docs/identification.md); same CSV."};
}

int cmd_identify_run(int argc, char** argv) {
  IdentifyRunOptions o;
  if (!cli::parse(identify_run_command(o), argc, argv)) return 0;
  const plant_sim::PlantScales& sc = o.spec.scales;
  if (o.spec.plant == plant_sim::PlantKind::kNonlinear && (sc.wn != 1.0 || sc.kqa != 1.0 || sc.delta != 1.0))
    throw cli::UsageError("--wn-scale, --kqa-scale and --delta-scale apply to --plant linear only");
  o.spec.ident.duration_ticks = static_cast<std::uint32_t>(std::llround(o.duration_s / core::kControlPeriodS));
  if (o.spec.ident.amplitude_v + o.spec.ident.bias_v * o.spec.ident.bias_level_ratio > o.spec.ident.limit_v)
    throw cli::UsageError("--amplitude plus --bias times --bias-ratio must not exceed the 10 V valve range");
  std::ostream& report = o.csv_path == "-" ? std::cerr : std::cout;
  if (o.spec.converters.noise_std_m > 0.0)
    report << "sensor noise " << cli::shortest(o.spec.converters.noise_std_m) << " m (std), seed "
           << o.spec.converters.seed << "\n";
  if (!o.pil_elf.empty() && !o.serial_device.empty())
    throw cli::UsageError("--pil and --serial exclude each other (one target per run)");
  ident::IdentState state{};
  plant_sim::Trace trace;
  std::string board_fault;
  if (o.pil_elf.empty() && o.serial_device.empty()) {
    trace = plant_sim::run_identification(o.spec, &state);
  } else {
    plant_sim::PilLink link = target_link(o.pil_elf, o.serial_device);
    // QEMU shares this host's cores: under load it can stall for seconds
    // (a 20 s run once waited 2 s for tick 14218's reply). The board's link
    // monitor is set to 10 s for the run; a reply may take as long.
    if (link.kind == plant_sim::PilLink::Kind::kQemu) link.reply_timeout_ms = 10000;
    plant_sim::IdentPilResult pil = plant_sim::run_identification_pil(o.spec, link);
    if (!pil.ok && pil.refused) throw cli::UsageError(pil.error);
    if (!pil.ok) throw cli::RunError(pil.error);
    trace = std::move(pil.trace);
    state = pil.final_state;
    if (pil.target.phase == protocol::IdentPhase::kFault)
      board_fault = "target: stopped by its supervisor, fault code " + std::to_string(pil.target.fault) +
                    " after " + std::to_string(pil.target.ticks) + " ticks\n";
  }
  double lo = trace.rows.front().x[0], hi = lo;
  for (const plant_sim::TraceRow& r : trace.rows) {
    lo = std::fmin(lo, r.x[0]);
    hi = std::fmax(hi, r.x[0]);
  }
  report << "identification experiment: " << trace.rows.size() << " rows, "
         << (state == ident::IdentState::kSoftLimit ? "STOPPED at the soft limits" : "completed")
         << ", position " << cli::shortest(lo) << " .. " << cli::shortest(hi) << " m\n"
         << board_fault;
  std::ostringstream csv;
  plant_sim::write_csv(csv, trace);
  cli::write_output("--csv", o.csv_path, csv.str());
  return state == ident::IdentState::kSoftLimit ? cli::kFailureExit : 0;
}

cli::Command identify_command(IdentifyOptions& o) {
  return {"aquasim identify", "fit Kqa, wn, delta to an identification trace", {
      cli::text("--csv", "TRACE.csv", o.csv_path, "a trace CSV with columns t, y, u", "the trace to fit (columns read by name, others ignored)",
                [](const cli::Flag& self, const std::string& v) {
                  std::ifstream f(v);
                  if (!f) throw cli::UsageError(self.name + ": cannot read '" + v + "'");
                }).needed(),
      cli::output("--params-out", o.params_path, "parameter file with the identified plant.* keys"),
  }, "Method: output-error fit (grid start, Levenberg-Marquardt) of the ZOH model driven by the recorded u;\n"
     "uncertainties are 1-sigma from the residual and the Jacobian (white residuals assumed)."};
}

int cmd_identify(int argc, char** argv) {
  IdentifyOptions o;
  if (!cli::parse(identify_command(o), argc, argv)) return 0;
  std::ifstream in(o.csv_path);
  plant_sim::Trace trace;
  std::string why;
  if (!plant_sim::read_csv(in, trace, why, {plant_sim::kColT, plant_sim::kColY, plant_sim::kColU})) throw cli::UsageError("--csv: " + o.csv_path + ": " + why);
  if (trace.rows.size() < 100) throw cli::UsageError("--csv: " + o.csv_path + ": need at least 100 rows");
  IdentData data;
  data.ts_s = core::kControlPeriodS;
  for (std::size_t k = 0; k < trace.rows.size(); ++k) {
    // Rows one 1 ms tick apart: the fit's model is the 1 kHz loop's ZOH.
    if (std::fabs(trace.rows[k].t_s - trace.rows[0].t_s - static_cast<double>(k) * data.ts_s) > 1e-9)
      throw cli::UsageError("--csv: " + o.csv_path + ": line " + std::to_string(k + 2) +
                            ": rows must be 1 ms apart (the 1 kHz loop)");
    data.y_m.push_back(trace.rows[k].y_m);
    data.u_v.push_back(trace.rows[k].u_v);
  }
  const plant_sim::IdentFit f = plant_sim::identify(data.y_m, data.u_v, data.ts_s);
  if (!f.ok) throw cli::RunError("identify: " + f.error);
  std::printf("identified from %zu samples (%.3f s): rms residual %.3g m, valve offset %.4g V, %d iterations\n",
              data.y_m.size(), (data.y_m.size() - 1) * data.ts_s, f.rms_residual_m, f.offset_v, f.iterations);
  std::printf("  Kqa   = %.6g +- %.2g m/(s V)\n", f.plant.kqa_mps_per_v, f.std_dev.kqa_mps_per_v);
  std::printf("  wn    = %.6g +- %.2g rad/s\n", f.plant.wn_rad_s, f.std_dev.wn_rad_s);
  std::printf("  delta = %.6g +- %.2g\n", f.plant.delta, f.std_dev.delta);
  // A direction without a sliding segment was not measured: say so, not "0".
  const auto direction = [](const char* name, double kqa) {
    char b[96];
    if (kqa > 0.0) std::snprintf(b, sizeof b, "%s %.6g m/(s V)", name, kqa);
    else std::snprintf(b, sizeof b, "%s not measured (no sliding segment that way)", name);
    return std::string(b);
  };
  std::printf("  %zu sliding segment%s, %zu samples fitted; %s, %s; "
              "damping per volt of opening %.4g, friction as valve volts %.4g\n",
              f.segments, f.segments == 1 ? "" : "s", f.samples_fitted, direction("extending", f.kqa_extend).c_str(),
              direction("retracting", f.kqa_retract).c_str(), f.kappa_per_v, f.friction_offset_v);
  // Only values the parameter set accepts are written.
  // The direction ratio only when both directions were fitted (a trace
  // with sliding segments both ways); else the file leaves it at 1.
  const bool both = f.kqa_extend > 0.0 && f.kqa_retract > 0.0;
  const int count = both ? 4 : 3;
  const double values[4] = {f.plant.kqa_mps_per_v, f.plant.wn_rad_s, f.plant.delta,
                            both ? f.kqa_extend / f.kqa_retract : 1.0};
  const char* const keys[4] = {"plant.kqa_m_per_s_per_v", "plant.wn_rad_s", "plant.damping",
                               "valve.extend_retract_ratio"};
  std::ostringstream file;
  file << "# aquaservo parameter set: plant identified by aquasim identify from " << o.csv_path << "\n"
       << "# " << data.y_m.size() << " samples; 1-sigma: Kqa " << cli::shortest(f.std_dev.kqa_mps_per_v)
       << ", wn " << cli::shortest(f.std_dev.wn_rad_s) << ", delta " << cli::shortest(f.std_dev.delta) << "\n";
  for (int i = 0; i < count; ++i) {
    const params::Field& field = ident::field(keys[i]);
    if (params::check_value(field, values[i]) != params::ParamCode::kOk)
      throw cli::RunError(std::string("identify: ") + field.key + " = " + cli::shortest(values[i]) +
                          " is outside its accepted range [" + cli::shortest(field.min) + ", " +
                          cli::shortest(field.max) + "] " + field.unit);
    file << field.key << " = " << cli::shortest_double(values[i]) << "\n";
  }
  if (!o.params_path.empty()) cli::write_output("--params-out", o.params_path, file.str());
  return 0;
}

}  // namespace aquaservo::aquasim
