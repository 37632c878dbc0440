#include "flags.h"

#include <cmath>

#include "aquaservo/cli/cli.h"

namespace aquaservo::aquabench {

std::int64_t parse_int(const std::string& flag, const std::string& text, std::int64_t lo,
                       std::int64_t hi, const char* unit) {
  const double v = cli::parse_number(flag, text, static_cast<double>(lo),
                                         static_cast<double>(hi), unit);
  if (v != std::floor(v))
    throw cli::UsageError(flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                              std::to_string(hi) + "] " + unit + ", got '" + text + "'");
  return static_cast<std::int64_t>(v);
}

}  // namespace aquaservo::aquabench
