// The plant a run specifies, behind the PlantModel interface.
#pragma once

#include <memory>

#include "aquaservo/plant_sim/plant_model.h"
#include "aquaservo/plant_sim/scenario.h"

namespace aquaservo::plant_sim {

/// The run's plant at rest at the run's start position (run_targets): the linear
/// model with spec.scales, or the nonlinear cylinder (spec.cylinder when
/// given, else nonlinear_defaults()) with the default RK4 sub-steps.
std::unique_ptr<PlantModel> make_plant(const RunSpec& spec);

/// Name of a plant kind ("linear", "nonlinear").
const char* plant_name(PlantKind kind);

}  // namespace aquaservo::plant_sim
