// The setpoint-source flags of `aquasim run` (--start, --target, --profile,
// --max-velocity/-accel/-jerk, --then, --sine, --trajectory) as flag-table
// entries, and the checks that need the whole command line.
#pragma once

#include <vector>

#include "aquaservo/cli/cli.h"
#include "run_options.h"

namespace aquaservo::aquasim {

/// Table entries bound to o.
std::vector<cli::Flag> setpoint_flags(RunOptions& o);

/// After parsing: exactly one source (--scenario, --target, --sine,
/// --trajectory), the flags that only go with one of them, --then times
/// inside the run and ascending, every given position (--start, --target,
/// --then, --observer-x0, the sine's extremes, the trajectory's rows)
/// inside the parameter set's soft limits [soft_min_m, soft_max_m], the
/// trajectory file loaded and valid. Fills o.spec.setpoint; raises
/// cli::UsageError (one line naming the flag, or the file's line).
void finish_setpoint(RunOptions& o, double soft_min_m, double soft_max_m);

/// Help notes of the setpoint sources.
const char* setpoint_notes();

}  // namespace aquaservo::aquasim
