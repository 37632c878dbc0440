// The parts of `aquasim design`'s text report that issue 18 added: which
// of Kp and the poles are plant-relative defaults, and the host's design
// check (the loop with the valve and the 1-tick delay, with each limit).
#pragma once

#include "aquaservo/params/design_defaults.h"
#include "aquaservo/plant_sim/loop_check.h"

namespace aquaservo::aquasim {

/// Prints Kp and the six poles, each "(default)" or "(given)", and lambda.
void print_given(const params::ResolvedDesign& rd);

/// Prints the check's loop, poles, margins and valve noise against limits.
void print_check(const plant_sim::LoopVerdict& v, const params::ParamSet& set);

}  // namespace aquaservo::aquasim
