// The fault campaign's figure (fault_campaign.svg of `aquasim faults`) as
// panels, so tests/sil/test_figures.cc checks what `aquasim faults` draws.
#pragma once

#include <vector>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/svg.h"

namespace aquaservo::aquasim {

/// Position after the injection at 0.1 s, both steps, one panel per fault
/// kind, each detection marked; re-runs those 0.1 s cases of `results`.
plant_sim::Figure campaign_figure(const std::vector<plant_sim::FaultOutcome>& results);

}  // namespace aquaservo::aquasim
