#include "aquaservo/plant_sim/plant_factory.h"

#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/nonlinear_plant.h"

namespace aquaservo::plant_sim {

std::unique_ptr<PlantModel> make_plant(const RunSpec& spec) {
  std::unique_ptr<PlantModel> plant;
  if (spec.plant == PlantKind::kNonlinear) {
    plant = std::make_unique<NonlinearPlant>(
        spec.cylinder_given ? spec.cylinder : nonlinear_defaults(), core::kControlPeriodS);
  } else {
    plant = std::make_unique<Plant>(scaled(core::kNominalPlant, spec.scales), core::kControlPeriodS);
  }
  plant->reset_at_rest(run_targets(spec).start_m);
  return plant;
}

const char* plant_name(PlantKind kind) {
  return kind == PlantKind::kNonlinear ? "nonlinear" : "linear";
}

}  // namespace aquaservo::plant_sim
