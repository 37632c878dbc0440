// Output files that never exist half-written: content is written to a
// temporary file beside the target and renamed over it only when complete.
#pragma once

#include <string>

namespace aquaservo::plant_sim {

/// True when a file can be created at path: path is non-empty, names a
/// regular file or nothing yet, and a temporary file beside it can be
/// created (and is removed again). On false, why holds a one-line reason.
bool can_create(const std::string& path, std::string& why);

/// Writes content to path atomically (temporary file, then rename) under
/// the same rules as can_create(); on false, why holds a one-line reason
/// and no file at path was created or changed.
bool write_file_atomic(const std::string& path, const std::string& content, std::string& why);

}  // namespace aquaservo::plant_sim
