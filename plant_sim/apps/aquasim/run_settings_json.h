// The settings part of `aquasim run --json`: every choice that defines the
// run, so that a JSON file alone says how to run it again (issue 17).
#pragma once

#include <string>

#include "run_options.h"

namespace aquaservo::aquasim {

/// The members "scenario", "setpoint" (the source and its parameters) and
/// "settings" (parameter file with its FNV-1a 64 hash, plant model,
/// estimator and design, converters and sensor, supervision and faults,
/// target, --allow-unstable) of the run's JSON object, as
/// `  "scenario": ...,\n  "setpoint": {...},\n  "settings": {...}`
/// (no braces around, no trailing comma). docs/design.md lists the keys.
std::string run_settings_json(const RunOptions& o);

}  // namespace aquaservo::aquasim
