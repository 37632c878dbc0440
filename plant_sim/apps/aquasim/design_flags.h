// The flags that choose a parameter set for `aquasim design` and
// `aquasim run`: --params FILE, then the individual flags, which override
// the file whatever their order on the command line.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/params/param_set.h"

namespace aquaservo::aquasim {

/// A --params file and the field overrides given by other flags.
struct ParamFlags {
  std::string file;                                 ///< --params; empty: the defaults
  std::vector<std::pair<std::size_t, double>> set;  ///< (field index, checked value)

  /// Handles flag f if it is --params or a field flag (--kp, --pf, --design,
  /// --estimator); false when f is none of them. Values are range-checked
  /// against the field table now; raises cli::UsageError.
  bool take(const std::string& f, cli::Args& args);

  /// Records a checked value for the field with this key.
  void override_field(const char* key, double v);

  /// The file (or the defaults) with the overrides applied, validated by
  /// the shared code; raises cli::UsageError with the file's one-line error.
  params::ParamSet resolve() const;
};

/// Multiplies the set's plant parameters (design --wn-scale etc.); the
/// result is validated by resolve()'s caller through check_design().
struct PlantScaleFlags {
  double wn = 1.0, kqa = 1.0, delta = 1.0;
  /// Handles --wn-scale, --kqa-scale, --delta-scale; false for another flag.
  bool take(const std::string& f, cli::Args& args);
};

}  // namespace aquaservo::aquasim
