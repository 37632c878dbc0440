// The flags that choose a parameter set: --params FILE plus flags bound to
// single fields (--kp, --pf, --design, --estimator), which override the
// file whatever their order on the command line. Each field flag takes
// its range from the parameter field table, so the flag, the file and the
// target accept exactly the same values.
#pragma once

#include <optional>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/params/param_set.h"
#include "aquaservo/plant_sim/param_file.h"

namespace aquaservo::aquasim {

/// A --params file and the fields other flags set. Build the flags with
/// params_flag() / field_flag() bound to one instance, parse, then resolve().
struct ParamFlags {
  std::string file;                 ///< --params; empty: the compiled-in defaults
  std::uint64_t file_fnv1a64 = 0;   ///< FNV-1a 64 of the file's bytes as read
  std::size_t file_bytes = 0;       ///< the file's length as read
  params::ParamSet from_file{};     ///< the file's set, read once when the flag is parsed
  params::ParamSet flagged{};       ///< values the field flags wrote
  std::vector<std::size_t> given;   ///< indices of the fields a flag set
  std::optional<plant_sim::PhysicalSection> physical;  ///< the file's physical axis, if any

  /// The file (or the defaults) with the flagged fields applied, validated
  /// by the shared code; raises cli::UsageError with the one-line error.
  params::ParamSet resolve() const;
};

/// `--params FILE`: a parameter file (aquasim params writes one).
cli::Flag params_flag(ParamFlags& p);

/// A flag setting the field with this key, with the field's range, unit
/// and (for choices) names.
cli::Flag field_flag(std::string name, std::string value, const char* key, ParamFlags& p,
                     std::string help);

}  // namespace aquaservo::aquasim
