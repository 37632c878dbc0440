#include "run_options.h"

#include "aquaservo/params/design_check.h"
#include "aquaservo/params/field_table.h"
#include "aquaservo/plant_sim/sil_run.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "aquaservo/core/stability.h"
#include "aquaservo/loop/fixed_step.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/loop_check.h"

#include "setpoint_flags.h"
#include "target_flags.h"

namespace aquaservo::aquasim {

using cli::Flag;

const char* estimator_name(core::Estimator e) {
  switch (e) {
    case core::Estimator::kMeasured: return "measured";
    case core::Estimator::kDifferentiator: return "differentiator";
    case core::Estimator::kObserver: break;
  }
  return "observer";
}

std::string run_settings(const RunOptions& o) {
  const core::ControllerConfig& c = o.spec.controller;
  const plant_sim::ConverterOptions& v = o.spec.converters;
  const plant_sim::PlantScales& p = o.spec.scales;
  std::string s = estimator_name(c.estimator);
  if (c.estimator == core::Estimator::kDifferentiator) s += " (p_f " + cli::shortest(c.pf_rad_s) + " rad/s)";
  if (c.observer_x0_given) s += " (x0 " + cli::shortest(c.observer_x0_m) + " m)";
  s += std::string(c.design == core::Design::kPaper ? ", paper K" : ", discrete Kd");
  s += ", Kp " + cli::shortest(c.kp_v_per_m) + " V/m";
  const auto bits = [](int b) { return b == 0 ? std::string("ideal") : std::to_string(b) + "-bit"; };
  s += v.adc_bits == 0 && v.dac_bits == 0 ? std::string(", ideal converters")
                                          : ", ADC " + bits(v.adc_bits) + ", DAC " + bits(v.dac_bits);
  if (v.noise_std_m > 0) s += ", noise " + cli::shortest(v.noise_std_m) + " m (seed " + std::to_string(v.seed) + ")";
  if (v.sensor != plant_sim::PositionSensor::kIdeal) s += std::string(", sensor ") + sensor_name(v.sensor);
  if (c.estimator == core::Estimator::kObserver && c.observer_gain == core::ObserverGain::kKalman)
    s += ", Kalman gain for " + cli::shortest(c.design_noise_std_m) + " m";
  // The plant simulated: a --params file's plant is not the nominal one.
  const bool scaled = !(p.wn == 1.0 && p.kqa == 1.0 && p.delta == 1.0);
  const std::string scales = " wn x" + cli::shortest(p.wn) + " Kqa x" + cli::shortest(p.kqa) + " delta x" +
                             cli::shortest(p.delta);
  if (o.spec.plant == plant_sim::PlantKind::kNonlinear) s += ", nonlinear plant";
  else if (!o.params.file.empty()) s += ", plant of " + o.params.file + (scaled ? "," + scales : "");
  else s += scaled ? ", plant" + scales : std::string(", nominal plant");
  if (o.spec.arithmetic == plant_sim::Arithmetic::kFixed) s += ", fixed point";
  if (o.spec.arithmetic == plant_sim::Arithmetic::kDouble) s += ", double";
  s += !o.pil_elf.empty() ? ", PIL (QEMU)" : !o.serial_device.empty() ? ", PIL (board)" : ", SIL";
  return s;
}

namespace {

// --fault KIND@T_S[:PARAM], repeatable: one injection each; implies --supervise.
Flag fault_flag(RunOptions& o) {
  std::string kinds;
  for (plant_sim::FaultKind k : plant_sim::kAllFaultKinds) {
    if (!kinds.empty()) kinds += '|';
    kinds += plant_sim::fault_name(k);
  }
  Flag f;
  f.name = "--fault";
  f.value = "KIND@T_S[:PARAM]";
  f.fallback = "none";
  f.accepts = "KIND@T_S[:PARAM], KIND " + kinds + ", T_S in [0, 60] s";
  f.help = "inject a fault at T_S seconds (repeatable; implies --supervise; PARAM: offset m, "
           "noise-burst std m, overrun s)";
  f.kind = cli::Kind::kText;
  f.apply = [&o](const Flag& self, const std::string& v) {
    std::string why;
    const std::optional<plant_sim::FaultSpec> spec = plant_sim::parse_fault(v, 60.0, why);
    if (!spec) throw cli::UsageError(why + ", got '" + v + "'");
    (void)self;
    o.spec.faults.push_back(*spec);
    o.spec.supervised = true;
  };
  return std::move(f).repeats();
}

// --arithmetic: no image runs the double loop, and a board on a serial line
// runs float; with --pil the arithmetic must be the image's own (fixed for
// the qemu-m0 image, float for qemu-m4f: run_pil() checks it against the
// board the image reports). A fixed-point loop must hold the run's design
// inside the compiled format (loop::step_fits), checked here so a refusal
// is a usage error (a --params design is checked by the loop).
void check_arithmetic(const RunOptions& o) {
  if (o.spec.arithmetic == plant_sim::Arithmetic::kFloat) return;
  if (o.spec.arithmetic == plant_sim::Arithmetic::kDouble && (!o.pil_elf.empty() || !o.serial_device.empty()))
    throw cli::UsageError("--arithmetic double: SIL only (no target image runs the double loop)");
  if (!o.serial_device.empty())
    throw cli::UsageError("--arithmetic fixed with --serial: a board on a serial line runs float "
                          "(the fixed-point image is qemu-m0's, --pil)");
  if (o.spec.arithmetic != plant_sim::Arithmetic::kFixed || o.spec.axis) return;
  const core::DesignTables d = o.spec.design_plant_given
                                   ? core::make_design(o.spec.design_plant, core::kControlPeriodS)
                                   : core::kDesign;
  const core::ControllerConfig& c = o.spec.controller;
  if (d.ok && !loop::step_fits(core::make_step_gains<double>(c, d), static_cast<double>(c.kp_v_per_m)))
    throw cli::UsageError("--arithmetic fixed: this design's signal bounds exceed the Q" +
                          std::to_string(loop::kStepIntegerBits) + "." + std::to_string(loop::kStepFractionBits) +
                          " format's headroom (aquasim design --arithmetic fixed)");
}

std::string scenario_notes() {
  const auto s = plant_sim::targets(plant_sim::Scenario::kShort);
  const auto l = plant_sim::targets(plant_sim::Scenario::kLong);
  return "scenarios (the plant starts at rest at the start position, setpoint from t = 0):\n"
         "  short  " + cli::shortest(s.start_m) + " m -> " + cli::shortest(s.setpoint_m) + " m\n"
         "  long   " + cli::shortest(l.start_m) + " m -> " + cli::shortest(l.setpoint_m) + " m\n"
         "stdout: one summary line; --csv/--svg are written only after the run completed.\n" +
         std::string(setpoint_notes());
}

}  // namespace

cli::Command run_command(RunOptions& o) {
  core::ControllerConfig& c = o.spec.controller;
  plant_sim::ConverterOptions& conv = o.spec.converters;
  std::vector<Flag> flags = {
      cli::choice("--scenario", o.spec.scenario, {"short", "long"},
                  "step test to run (see scenarios below); also what runs without a setpoint flag")
          .also([&o] { o.scenario_given = true; }),
      params_flag(o.params),
      field_flag("--estimator", "", "design.estimator", o.params,
                 "state estimate fed to the state feedback"),
      field_flag("--design", "", "design.feedback", o.params,
                 "gains: the paper's continuous K, or the discrete pole placement Kd"),
      field_flag("--kp", "V_PER_M", "design.kp_v_per_m", o.params, "outer-loop position gain Kp"),
      field_flag("--pf", "RAD_S", "design.differentiator_bandwidth_rad_s", o.params,
                 "filter pole of the differentiator estimator"),
      cli::choice("--plant", o.spec.plant, {"linear", "nonlinear"},
                  "plant model: the paper's linear G(s), or the valve-cylinder model (docs/nonlinear_model.md)"),
      cli::number("--wn-scale", "S", "x wn", o.spec.scales.wn, 0.5, 2.0, "linear plant: natural frequency as a multiple of the model's"),
      cli::number("--kqa-scale", "S", "x Kqa", o.spec.scales.kqa, 0.5, 2.0, "linear plant: velocity gain as a multiple of the model's"),
      cli::number("--delta-scale", "S", "x delta", o.spec.scales.delta, 0.1, 10.0, "linear plant: damping ratio as a multiple of the model's"),
      cli::number("--observer-x0", "M", "m", c.observer_x0_m, params::kFields[params::find_field("stroke.min_m")].min,
                  params::kFields[params::find_field("stroke.max_m")].max,
                  "observer's initial position estimate, inside limits.soft_min_m..soft_max_m of the parameter "
                  "set (default 0 to 0.5 m)")
          .also([&c] { c.observer_x0_given = true; })
          .defaults_to("the first measured position"),
      cli::number("--duration", "S", "s", o.duration_s, 0.001, 60.0, "simulated time"),
      cli::integer("--seed", "N", "", conv.seed, 0, UINT64_MAX, "seed of the sensor noise (logged)"),
      converter_bits("--dac-bits", conv.dac_bits, "valve DAC resolution over +-10 V"),
      cli::choice("--arithmetic", o.spec.arithmetic, {"float", "fixed", "double"},
                  "the loop's scalar: float (the M4F image), fixed (Q" + std::to_string(loop::kStepIntegerBits) + "." +
                      std::to_string(loop::kStepFractionBits) +
                      " integer, FPU-less cores: the qemu-m0 image; docs/design.md), double (the host reference, "
                      "SIL only)"),
      cli::option("--supervise", o.spec.supervised,
                  "run the device state machine and monitors (docs/supervisor.md); the master requests ACTIVE"),
      fault_flag(o),
      cli::option("--allow-unstable", o.allow_unstable,
                  "simulation only: run a loop the firmware refuses as unstable (the paper's section 6, "
                  "p_f = 100 rad/s, Fig. 23's limit cycle)"),
      cli::output("--csv", o.csv_path, "trace as CSV (t,r,y,x1..3,xh1..3,u, more by run; docs/design.md)",
                  cli::kStdoutAllowed),
      cli::output("--svg", o.svg_path, "figure of the run"),
      cli::output("--json", o.json_path, "settings and summary figures as JSON (docs/design.md)",
                  cli::kStdoutAllowed),
      pil_flag(o.pil_elf, "run the loop in QEMU (processor in the loop)",
               " (expected the qemu-m4f image, build/qemu-m4f/bin/aquaservo_qemu_mps2.elf)"),
      serial_flag(o.serial_device, "run the loop on a board on this serial device"),
  };
  for (Flag& f : sensor_flags(conv, c, o.sensor)) {
    // --params' sensor.noise_std_m is the default; an explicit --noise-std wins.
    if (f.name == "--noise-std") f = std::move(f).also([&o] { o.noise_given = true; });
    flags.push_back(std::move(f));
  }
  for (Flag& f : setpoint_flags(o)) flags.push_back(std::move(f));
  return {"aquasim run",
          "one closed-loop run of the firmware loop against the plant model (SIL), or on a target (PIL)",
          std::move(flags), scenario_notes()};
}

bool parse_run_options(int argc, char** argv, RunOptions& o) {
  if (!cli::parse(run_command(o), argc, argv)) return false;
  finish_run_options(o);
  return true;
}

void finish_run_options(RunOptions& o) {
  const plant_sim::PlantScales& sc = o.spec.scales;
  if (o.spec.plant == plant_sim::PlantKind::kNonlinear && (sc.wn != 1.0 || sc.kqa != 1.0 || sc.delta != 1.0))
    throw cli::UsageError("--wn-scale, --kqa-scale and --delta-scale apply to --plant linear only");
  if (!o.pil_elf.empty() && !o.serial_device.empty())
    throw cli::UsageError("--pil and --serial exclude each other (one target per run)");
  if (o.allow_unstable && (!o.pil_elf.empty() || !o.serial_device.empty()))
    throw cli::UsageError("--allow-unstable: simulation only; the firmware refuses an unstable loop (no --pil/--serial)");
  if (o.csv_path == "-" && o.json_path == "-")
    throw cli::UsageError("--json: --csv already writes to stdout");
  o.spec.ticks = static_cast<std::int64_t>(std::llround(o.duration_s / core::kControlPeriodS));
  // A fault that would act after the last row never happens: a usage
  // error, not a run that reports "no fault" (or indexes past the trace).
  for (const plant_sim::FaultSpec& f : o.spec.faults)
    if (f.tick() > o.spec.ticks)
      throw cli::UsageError("--fault: " + std::string(plant_sim::fault_name(f.kind)) + "@" +
                            cli::shortest(f.t_s) + " acts after the run's end (--duration " +
                            cli::shortest(o.duration_s) + " s); inject earlier or run longer");
  // The controller flags are fields of the parameter set; without --params
  // the run keeps the compiled-in design (every paper result unchanged).
  // Its soft limits bound every position the line gives.
  const params::ParamSet set = o.params.resolve();
  finish_setpoint(o, set.soft_min_m, set.soft_max_m);
  if ((!o.pil_elf.empty() || !o.serial_device.empty()) &&
      (o.sine_given || !o.trajectory_path.empty()))
    throw cli::UsageError("--sine/--trajectory stream the reference from the host: SIL only (no --pil/--serial)");
  core::ControllerConfig& c = o.spec.controller;
  c.estimator = static_cast<core::Estimator>(set.design_estimator);
  c.design = static_cast<core::Design>(set.design_feedback);
  // Kp "auto" is the paper's 2500 V/m scaled to the set's plant (exactly
  // 2500 for the paper's plant, so the runs without --params are unchanged).
  c.kp_v_per_m = static_cast<float>(params::resolve_design(set, core::kControlPeriodS).kp_v_per_m);
  c.pf_rad_s = static_cast<float>(set.design_differentiator_bandwidth_rad_s);
  if (!o.params.file.empty()) {
    // The whole design check: the firmware's, then the loop with the set's
    // valve and the 1-tick delay (margins, valve noise, dominant pole).
    const params::DesignCheck chk = params::check_design(set);
    const plant_sim::LoopVerdict verdict = plant_sim::judge_loop(set, chk, core::kControlPeriodS);
    if (!verdict.ok()) throw cli::UsageError("--params: design refused: " + verdict.reason);
    const plant_sim::StepTargets t = plant_sim::run_targets(o.spec);
    // Name the value and the limit it broke: "target 0.28 m > limits.soft_max_m 0.27 m".
    for (const auto& [what, x] : {std::pair<const char*, double>{"start", t.start_m}, {"target", t.setpoint_m}}) {
      if (x < set.soft_min_m)
        throw cli::UsageError(std::string("--params: the run's ") + what + " " + cli::shortest(x) +
                              " m < limits.soft_min_m " + cli::shortest(set.soft_min_m) + " m");
      if (x > set.soft_max_m)
        throw cli::UsageError(std::string("--params: the run's ") + what + " " + cli::shortest(x) +
                              " m > limits.soft_max_m " + cli::shortest(set.soft_max_m) + " m");
    }
    if (!o.noise_given) o.spec.converters.noise_std_m = set.sensor_noise_std_m;
    o.spec.axis = set;
    // The host sensors span the set's stroke (the loop reads them with the
    // backend's scale, which is theirs); the board's analog front end
    // spans its own 0..0.5 m.
    o.spec.converters = plant_sim::converters_of(o.spec);
    if (o.spec.converters.sensor == plant_sim::PositionSensor::kAnalog &&
        (set.stroke_min_m != 0.0 || set.stroke_max_m != 0.5))
      throw cli::UsageError("--sensor analog: the board's 4-20 mA front end spans 0..0.5 m, the parameter set's "
                            "stroke is " + cli::shortest(set.stroke_min_m) + ".." + cli::shortest(set.stroke_max_m) +
                            " m");
    // --plant nonlinear simulates the file's cylinder, never silently the default one.
    if (o.spec.plant == plant_sim::PlantKind::kNonlinear) {
      std::string why;
      if (!plant_sim::nonlinear_cylinder_of(set, o.params.physical ? &*o.params.physical : nullptr,
                                            o.spec.cylinder, o.plant_note, why))
        throw cli::UsageError("--params: " + why);
      o.spec.cylinder_given = true;
    }
  }
  // After the parameter set: the sensor checks need the estimator, and the
  // Kalman design noise follows the set's sensor noise.
  finish_sensor_options(o.sensor);
  if (core::validate_design(c) == core::ConfigError::kUnstable) {
    o.unstable_radius = std::sqrt(core::spectral_radius_sq(c));
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "--kp/--pf/--design/--estimator: the nominal closed loop is unstable at 1 kHz "
                  "(largest |eigenvalue| %.5f >= 1); lower --kp, or simulate it with --allow-unstable",
                  o.unstable_radius);
    if (!o.allow_unstable) throw cli::UsageError(buf);
  }
  // A supervised run with the Kalman observer: the innovation monitor
  // normalises by the filter's own S (docs/supervisor.md), as the loop does
  // on the target; the pole-placement default stays as it was. With
  // --params the loop runs the set's estimator and observer (params::apply),
  // not --observer's, so the monitors are configured for the set's.
  check_arithmetic(o);
  const core::ControllerConfig run_cfg = o.spec.axis ? params::check_design(*o.spec.axis).config : c;
  if (o.spec.supervised) {
    // The supervisor is told the run's sensor noise (the residual test's
    // floor); what it cannot tell a 0.5 mm offset from is refused here.
    const double noise_m = plant_sim::declared_noise_m(o.spec.converters);
    const double kalman_m =
        run_cfg.observer_gain == core::ObserverGain::kKalman && run_cfg.estimator == core::Estimator::kObserver
            ? static_cast<double>(run_cfg.design_noise_std_m) : 0.0;
    const double most_m = supervisor::SupervisorLimits::kMaxSupervisedNoiseM;
    if (noise_m > most_m || kalman_m > most_m)
      throw cli::UsageError(std::string("--supervise/--fault: ") +
                            (noise_m > most_m ? "the sensor's noise and resolution (" + cli::shortest(noise_m) + " m std)"
                                              : "the Kalman design's noise (" + cli::shortest(kalman_m) + " m std)") +
                            " cannot be supervised: above " + cli::shortest(most_m) +
                            " m the residual test cannot tell a 0.5 mm offset from noise (docs/supervisor.md)");
    o.spec.supervisor = plant_sim::supervisor_config_for(run_cfg, o.spec.converters);
  }
  // The supervisor watches the set's stroke and soft limits (SIL and PIL).
  o.spec.supervisor = plant_sim::supervisor_of(o.spec);
}

}  // namespace aquaservo::aquasim
