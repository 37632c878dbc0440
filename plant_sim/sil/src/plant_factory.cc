#include "aquaservo/plant_sim/plant_factory.h"

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/nonlinear_plant.h"
#include "aquaservo/plant_sim/valve_plant.h"

namespace aquaservo::plant_sim {

std::unique_ptr<PlantModel> make_plant(const RunSpec& spec) {
  std::unique_ptr<PlantModel> plant;
  if (spec.plant == PlantKind::kNonlinear) {
    CylinderParams cyl = spec.cylinder_given ? spec.cylinder : nonlinear_defaults();
    // A set's valve.bandwidth_hz > 0 is the spool's second-order stage;
    // 0 keeps the cylinder's own spool model.
    if (spec.axis && spec.axis->valve_bandwidth_hz > 0.0) {
      const core::ValveParams v = params::valve_of(*spec.axis);
      cyl.spool_order = 2;
      cyl.spool_bandwidth_rad_s = v.w_rad_s;
      cyl.spool_damping = v.damping;
    }
    plant = std::make_unique<NonlinearPlant>(cyl, core::kControlPeriodS);
  } else {
    // With a parameter set the linear plant is the set's (a valve wired
    // reversed is a plant with the opposite gain sign).
    core::PlantParams nominal = core::kNominalPlant;
    if (spec.axis) {
      nominal = params::plant_of(*spec.axis);
      nominal.kqa_mps_per_v *= spec.axis->valve_sign;
    }
    if (spec.axis && spec.axis->valve_bandwidth_hz > 0.0)
      plant = std::make_unique<ValvePlant>(scaled(nominal, spec.scales), params::valve_of(*spec.axis),
                                           core::kControlPeriodS);
    else
      plant = std::make_unique<Plant>(scaled(nominal, spec.scales), core::kControlPeriodS);
  }
  plant->reset_at_rest(run_targets(spec).start_m);
  return plant;
}

const char* plant_name(PlantKind kind) {
  return kind == PlantKind::kNonlinear ? "nonlinear" : "linear";
}

}  // namespace aquaservo::plant_sim
