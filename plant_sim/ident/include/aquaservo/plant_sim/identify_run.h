// The identification experiment in software in the loop: the firmware's
// IdentExperiment (firmware/ident) closed around a plant through the host
// backend, read -> step -> write, recorded as the trace `aquasim run` writes.
#pragma once

#include <memory>

#include "aquaservo/ident/experiment.h"
#include "aquaservo/plant_sim/plant_model.h"
#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// One identification run: plant, converters, experiment settings.
struct IdentRunSpec {
  PlantKind plant = PlantKind::kLinear;
  PlantScales scales{};           ///< linear plant only
  bool cylinder_given = false;    ///< nonlinear plant: false = nonlinear_defaults()
  CylinderParams cylinder{};
  ConverterOptions converters{};  ///< noise and its seed, converter resolution
  ident::IdentConfig ident{};     ///< the plant starts at rest at ident.hold_m
};

/// The spec's plant, at rest at the hold position (the SIL and the PIL run's).
std::unique_ptr<PlantModel> make_ident_plant(const IdentRunSpec& spec);

/// Runs the experiment for ident.duration_ticks (rows 0..duration) and
/// returns the trace: r = hold position, y = measured position, x = true
/// state, xh = 0 (no estimator runs), u = applied volts. The valve goes
/// to 0 V from the tick the experiment stops (soft limit or a sensor
/// code the ADC cannot produce); std::invalid_argument if !valid(ident).
Trace run_identification(const IdentRunSpec& spec, ident::IdentState* final_state = nullptr);

}  // namespace aquaservo::plant_sim
