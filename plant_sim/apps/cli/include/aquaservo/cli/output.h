// Output paths of the tools: checked before the run, written atomically
// after it ("-" is standard output where a flag allows it).
#pragma once

#include <string>

namespace aquaservo::cli {

/// Raises UsageError naming flag unless a file can be created or replaced
/// at path by this user (see plant_sim::can_create). "-" always passes.
void require_creatable(const std::string& flag, const std::string& path);

/// Writes content to path atomically ("-": to stdout); raises RunError
/// naming flag on failure (exit 1: the run itself succeeded).
void write_output(const std::string& flag, const std::string& path, const std::string& content);

}  // namespace aquaservo::cli
