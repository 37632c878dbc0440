// Integer flags of aquabench, on top of aquasim's checked parsers.
#pragma once

#include <cstdint>
#include <string>

namespace aquaservo::aquabench {

/// Parses a whole number in [lo, hi] (|values| < 2^53); raises
/// cli::UsageError naming the flag and the range otherwise.
std::int64_t parse_int(const std::string& flag, const std::string& text, std::int64_t lo,
                       std::int64_t hi, const char* unit);

}  // namespace aquaservo::aquabench
