// Axes whose stroke is not the compiled-in 0..0.5 m, run in SIL on both
// plants (issue 16 "The stroke monitor ignores the parameter set", issue 18
// cylinders). What this pins, per axis: the positions are accepted by the
// loop, the host sensor spans the set's stroke (the loop reads it with the
// backend's scale), and the supervisor's end stops and soft limits are the
// set's. Targets and bounds:
//  - lift_125_oil (1 m stroke, soft 0.02..0.98 m), supervised step
//    0.1 -> 0.6 m, linear and nonlinear plant: final position within
//    0.1 mm of 0.6 m after 4 s, no supervisor fault (a 0.5 m target lies
//    past the compiled-in 0.5 m stroke: refused before this change).
//  - lab_25_water (0.1 m stroke, soft 0.002..0.098 m), supervised step
//    0.02 -> 0.08 m at Kp = 500 V/m, both plants: within 0.1 mm, no fault.
//    Kp 500 V/m and check.min_dominant_per_wn 0.03 are kept from before
//    the family's valves and Kalman observer (issue 18), when the lab's
//    default design was refused; its default design is accepted now
//    (test_family_runs), and the stroke is what this test pins.
//  - the axis (stroke.max_m 0.283, soft_max 0.2805), Kp 20000 V/m
//    (gain margin 3.71 dB: check.min_gain_margin_db lowered to 3 to run the
//    issue's case), scenario short, supervised: the piston passes the soft
//    limit; the limit-touched bit rises and the stroke fault trips before
//    the true piston reaches the 0.283 m end stop.
//  - every run: the loop's reading equals the true position within 1e-7 m.
#include <cmath>
#include <cstdio>
#include <string>

#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/params/axis.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/param_file.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/supervisor/device_state.h"
#include "check.h"

using namespace aquaservo;

namespace {

plant_sim::ParamFileResult cylinder(const char* name) {
  plant_sim::ParamFileResult r = plant_sim::read_param_file(std::string(AQUASERVO_CYLINDERS_DIR) + "/" + name);
  if (!r.ok) std::printf("%s: %s\n", name, r.error.c_str());
  CHECK(r.ok);
  return r;
}

plant_sim::RunSpec step_spec(const plant_sim::ParamFileResult& f, bool nonlinear, double start_m, double target_m,
                             bool supervised, double seconds) {
  plant_sim::RunSpec spec{};
  spec.axis = f.params;
  spec.setpoint.kind = plant_sim::SetpointKind::kStep;
  spec.setpoint.start_m = start_m;
  spec.setpoint.target_m = target_m;
  spec.supervised = supervised;
  spec.ticks = static_cast<std::int64_t>(seconds * 1000.0);
  if (nonlinear) {
    spec.plant = plant_sim::PlantKind::kNonlinear;
    std::string note, why;
    CHECK(plant_sim::nonlinear_cylinder_of(f.params, f.physical ? &*f.physical : nullptr, spec.cylinder, note, why));
    spec.cylinder_given = true;
  }
  // A Kalman set (the family files): the innovation monitor normalised by
  // the filter's own S, as aquasim run configures it.
  if (f.params.design_observer_gain == static_cast<std::uint8_t>(core::ObserverGain::kKalman))
    spec.supervisor = plant_sim::supervisor_config_for(params::check_design(f.params).config, 0.0);
  return spec;
}

struct Outcome {
  double final_m = 0.0;
  double max_true_m = -1e9;
  int faults = 0;
  std::uint8_t first_fault = 0;
  std::int64_t fault_row = -1;
  std::int64_t touched_row = -1;
  double max_read_error_m = 0.0;  // largest |loop's y - true x|: the sensor and the loop's scale agree
};

Outcome run(const plant_sim::RunSpec& spec) {
  const plant_sim::Trace t = plant_sim::run_sil(spec);
  Outcome o{};
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const plant_sim::TraceRow& r = t.rows[i];
    if (r.x[0] > o.max_true_m) o.max_true_m = r.x[0];
    const double read_error_m = std::fabs(r.y_m - r.x[0]);
    if (read_error_m > o.max_read_error_m) o.max_read_error_m = read_error_m;
    if (r.fault_taken != 0 && o.faults++ == 0) {
      o.first_fault = r.fault_taken;
      o.fault_row = static_cast<std::int64_t>(i);
    }
    if (o.touched_row < 0 && (r.status_word & supervisor::StatusWord::kLimitTouched) != 0)
      o.touched_row = static_cast<std::int64_t>(i);
  }
  o.final_m = t.rows.back().x[0];
  return o;
}

// A noise-free sensor read by the loop: within half a float step at 1 m
// (2^-25 m = 3e-8 m) plus one 1 nm count; 1e-7 m bounds it.
constexpr double kReadBoundM = 1e-7;

Outcome checked_run(const char* what, const plant_sim::RunSpec& spec, double target_m) {
  const Outcome o = run(spec);
  std::printf("%s: final %.7f m (target %.3f), faults %d (first code %u), max |y - x| %.2e m\n", what, o.final_m,
              target_m, o.faults, static_cast<unsigned>(o.first_fault), o.max_read_error_m);
  CHECK(o.max_read_error_m <= kReadBoundM);
  CHECK(o.faults == 0);
  return o;
}

void expect_reached(const char* what, const plant_sim::RunSpec& spec, double target_m) {
  CHECK(std::fabs(checked_run(what, spec, target_m).final_m - target_m) <= 1e-4);
}

}  // namespace

int main() {
  // The 1 m lift.
  plant_sim::ParamFileResult lift = cylinder("lift_125_oil.params");
  // The stroke is what this pins: the lift as it ran before its file gained
  // the 40 Hz valve and the Kalman observer (issue 18). With them a
  // supervised 0.5 m plain step trips the innovation monitor at its start
  // (code 6; on the nonlinear plant even with the ideal valve: the Kalman
  // floor of 350 um does not cover a saturated half-metre step's model
  // error; docs/design.md, "The family's runs"), a supervisor matter the
  // family's 1 % steps do not reach.
  lift.params.valve_bandwidth_hz = 0.0;
  lift.params.design_observer_gain = static_cast<std::uint8_t>(core::ObserverGain::kPoles);
  CHECK(lift.params.stroke_max_m == 1.0);
  for (bool nonlinear : {false, true}) {
    const plant_sim::RunSpec spec = step_spec(lift, nonlinear, 0.1, 0.6, true, 4.0);
    // The sensor spans the set's stroke: 2^30 counts over 1 m from 0.
    const hal::AdcScale adc = plant_sim::adc_scale_for(plant_sim::converters_of(spec));
    CHECK(adc.metres_per_count == 1.0f / 1073741824.0f && adc.offset_m == 0.0f);
    // The supervisor watches the set's limits.
    const supervisor::SupervisorConfig sc = plant_sim::supervisor_of(spec);
    CHECK(sc.stroke_max_m == 1.0f && sc.soft_min_m == 0.02f && sc.soft_max_m == 0.98f);
    expect_reached(nonlinear ? "lift nonlinear" : "lift linear", spec, 0.6);
  }
  // The same sensor with the default set: exactly the ideal converter.
  CHECK(plant_sim::adc_scale_for(plant_sim::ConverterOptions{}) == hal::kIdealAdc);

  // The 0.1 m laboratory slide, Kp 500 V/m.
  plant_sim::ParamFileResult lab = cylinder("lab_25_water.params");
  lab.params.design_kp_v_per_m = 500.0;
  // Kp and the relaxed limit as before the family's default design was
  // accepted (issue 18): the stroke, not the design, is what runs here.
  lab.params.check_min_dominant_per_wn = 0.03;
  {
    const plant_sim::RunSpec spec = step_spec(lab, false, 0.02, 0.08, true, 4.0);
    const supervisor::SupervisorConfig sc = plant_sim::supervisor_of(spec);
    CHECK(sc.stroke_max_m == 0.1f && sc.soft_min_m == 0.002f && sc.soft_max_m == 0.098f);
    plant_sim::ConverterOptions q = plant_sim::converters_of(spec);
    q.adc_bits = 16;  // a quantised converter spans the 0.1 m too
    CHECK(plant_sim::adc_scale_for(q).metres_per_count == 0.1f / 65535.0f);
    expect_reached("lab linear", spec, 0.08);
    expect_reached("lab nonlinear", step_spec(lab, true, 0.02, 0.08, true, 4.0), 0.08);
  }

  // The short stroke.
  const plant_sim::ParamFileResult shortp =
      plant_sim::parse_param_text("stroke.max_m = 0.283\nlimits.soft_max_m = 0.2805\ndesign.kp_v_per_m = 20000\n"
                                  "check.min_gain_margin_db = 3\n",  // Kp 20000 V/m leaves 3.71 dB
                                  "short_stroke.txt");
  CHECK(shortp.ok);
  plant_sim::RunSpec spec{};
  spec.axis = shortp.params;
  spec.supervised = true;
  {
    // The loop itself hands the set's limits to its supervisor (the
    // target's path: no host merges them in).
    const auto plant = plant_sim::make_plant(spec);
    hal::HostSimBackend backend(*plant, plant_sim::converters_of(spec));
    loop::ControlLoop<hal::HostSimBackend> control(backend);
    core::ControllerConfig run_cfg{};
    run_cfg.setpoint_m = 0.28f;
    const params::Applied a = params::apply(shortp.params, run_cfg);
    CHECK(a.check.ok());
    CHECK(control.configure(a.config, a.gains, a.axis) == core::ConfigError::kOk);
    const supervisor::SupervisorConfig& lc = control.supervisor().config();
    CHECK(lc.stroke_max_m == 0.283f && lc.soft_max_m == 0.2805f && lc.soft_min_m == 0.002f);
    // The 1 m lift on a sensor that reads only 0..0.283 m: refused.
    core::ControllerConfig lift_cfg{};
    lift_cfg.setpoint_m = 0.5f;
    const params::Applied la = params::apply(lift.params, lift_cfg);
    CHECK(la.check.ok());
    CHECK(control.configure(la.config, la.gains, la.axis) == core::ConfigError::kSensorSpan);
    CHECK(control.supervisor().config().stroke_max_m == 0.283f);  // the refusal changed nothing
    // A plain configure() afterwards brings the compiled-in stroke back.
    CHECK(control.configure(run_cfg) == core::ConfigError::kOk);
    CHECK(control.supervisor().config().stroke_max_m == 0.5f && control.supervisor().config().soft_max_m == 0.498f);
  }
  const Outcome o = run(spec);
  std::printf("short stroke: max true position %.6f m, first fault %u at row %lld, limit touched from row %lld\n",
              o.max_true_m, static_cast<unsigned>(o.first_fault), static_cast<long long>(o.fault_row),
              static_cast<long long>(o.touched_row));
  CHECK(o.max_true_m > 0.2805);  // the run does pass the soft limit
  CHECK(o.first_fault == static_cast<std::uint8_t>(supervisor::FaultCode::kStrokeLimit));
  CHECK(o.touched_row >= 0 && o.touched_row <= o.fault_row);
  CHECK(o.max_true_m < 0.283);  // stopped before the end stop
  return test::finish("test_stroke_axes");
}
