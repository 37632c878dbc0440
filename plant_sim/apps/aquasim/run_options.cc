#include "run_options.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/core/stability.h"

#include "aquaservo/plant_sim/pil_image.h"
#include "aquaservo/plant_sim/pil_link.h"

namespace aquaservo::aquasim {

using namespace cli;

const char* estimator_name(core::Estimator e) {
  switch (e) {
    case core::Estimator::kMeasured: return "measured";
    case core::Estimator::kDifferentiator: return "differentiator";
    case core::Estimator::kObserver: break;
  }
  return "observer";
}

RunOptions parse_run_options(int argc, char** argv) {
  using L = core::ConfigLimits;
  RunOptions o;
  core::ControllerConfig& c = o.spec.controller;
  double duration_s = 0.6;
  Args args(argc, argv, 2);
  std::string f;
  while (args.next_flag(f)) {
    if (f == "--scenario") {
      o.spec.scenario = parse_choice(f, args.value(f), {"short", "long"}) == 0
                            ? plant_sim::Scenario::kShort
                            : plant_sim::Scenario::kLong;
      o.scenario_given = true;
    } else if (f == "--estimator") {
      c.estimator = static_cast<core::Estimator>(
          parse_choice(f, args.value(f), {"measured", "observer", "differentiator"}));
    } else if (f == "--design") {
      c.design = static_cast<core::Design>(parse_choice(f, args.value(f), {"paper", "discrete"}));
    } else if (f == "--kp") {
      c.kp_v_per_m = static_cast<float>(
          parse_number(f, args.value(f), L::kMinKpVPerM, L::kMaxKpVPerM, "V/m"));
    } else if (f == "--pf") {
      c.pf_rad_s = static_cast<float>(
          parse_number(f, args.value(f), L::kMinPfRadS, L::kMaxPfRadS, "rad/s"));
    } else if (f == "--wn-scale") {
      o.spec.scales.wn = parse_number(f, args.value(f), 0.5, 2.0, "(multiplier of wn)");
    } else if (f == "--kqa-scale") {
      o.spec.scales.kqa = parse_number(f, args.value(f), 0.5, 2.0, "(multiplier of Kqa)");
    } else if (f == "--delta-scale") {
      o.spec.scales.delta = parse_number(f, args.value(f), 0.1, 10.0, "(multiplier of the damping ratio)");
    } else if (f == "--observer-x0") {
      c.observer_x0_m = static_cast<float>(
          parse_number(f, args.value(f), L::kMinPositionM, L::kMaxPositionM, "m"));
      c.observer_x0_given = true;
    } else if (f == "--duration") {
      duration_s = parse_number(f, args.value(f), 0.001, 60.0, "s");
    } else if (f == "--noise-std") {
      o.spec.converters.noise_std_m = parse_number(f, args.value(f), 0.0, 0.01, "m");
    } else if (f == "--seed") {
      o.spec.converters.seed = parse_u64(f, args.value(f));
    } else if (f == "--adc-bits") {
      o.spec.converters.adc_bits = parse_bits(f, args.value(f));
    } else if (f == "--dac-bits") {
      o.spec.converters.dac_bits = parse_bits(f, args.value(f));
    } else if (f == "--csv") {
      o.csv_path = args.value(f);
      require_creatable(f, o.csv_path);
    } else if (f == "--svg") {
      o.svg_path = args.value(f);
      require_creatable(f, o.svg_path);
    } else if (f == "--pil") {
      o.pil_elf = args.value(f);
      std::string why;
      if (!plant_sim::check_arm_elf(o.pil_elf, why))
        throw UsageError("--pil: " + why +
                         " (expected the qemu-m4f image, build/qemu-m4f/bin/aquaservo_qemu_mps2.elf)");
    } else if (f == "--serial") {
      o.serial_device = args.value(f);
      std::string why;
      if (!plant_sim::check_serial_device(o.serial_device, why))
        throw UsageError("--serial: " + why + " (expected a serial device, e.g. /dev/ttyUSB0)");
    } else {
      throw UsageError("run: unknown flag '" + f + "'");
    }
  }
  if (!o.scenario_given) throw UsageError("run: --scenario short|long is required");
  if (!o.pil_elf.empty() && !o.serial_device.empty())
    throw UsageError("--pil and --serial exclude each other (one target per run)");
  o.spec.ticks = static_cast<std::int64_t>(std::llround(duration_s / core::kControlPeriodS));
  if (core::validate_design(c) == core::ConfigError::kUnstable) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "--kp/--pf/--design/--estimator: the nominal closed loop is unstable at 1 kHz "
                  "(largest |eigenvalue| %.5f >= 1); lower --kp",
                  std::sqrt(core::spectral_radius_sq(c)));
    throw UsageError(buf);
  }
  return o;
}

}  // namespace aquaservo::aquasim
