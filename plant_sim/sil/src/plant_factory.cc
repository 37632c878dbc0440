#include "aquaservo/plant_sim/plant_factory.h"

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/nonlinear_plant.h"

namespace aquaservo::plant_sim {

std::unique_ptr<PlantModel> make_plant(const RunSpec& spec) {
  std::unique_ptr<PlantModel> plant;
  if (spec.plant == PlantKind::kNonlinear) {
    plant = std::make_unique<NonlinearPlant>(
        spec.cylinder_given ? spec.cylinder : nonlinear_defaults(), core::kControlPeriodS);
  } else {
    // With a parameter set the linear plant is the set's (a valve wired
    // reversed is a plant with the opposite gain sign).
    core::PlantParams nominal = core::kNominalPlant;
    if (spec.axis) {
      nominal = params::plant_of(*spec.axis);
      nominal.kqa_mps_per_v *= spec.axis->valve_sign;
    }
    plant = std::make_unique<Plant>(scaled(nominal, spec.scales), core::kControlPeriodS);
  }
  plant->reset_at_rest(run_targets(spec).start_m);
  return plant;
}

const char* plant_name(PlantKind kind) {
  return kind == PlantKind::kNonlinear ? "nonlinear" : "linear";
}

}  // namespace aquaservo::plant_sim
