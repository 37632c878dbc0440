// The two ways a tool run can fail, and their exit codes (docs/design.md,
// "Exit codes"): a command line that is refused before anything runs, and a
// failure while running or writing results.
#pragma once

#include <stdexcept>

namespace aquaservo::cli {

/// Exit code for a refused command line (bad flag, value, path): nothing ran.
inline constexpr int kUsageExit = 2;

/// Exit code for a failure after the command line was accepted: the run,
/// the target link or writing an output file failed.
inline constexpr int kFailureExit = 1;

/// A rejected command line; what() is the one-line message. Exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run-time failure; what() is the one-line message. Exit 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aquaservo::cli
