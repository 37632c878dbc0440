// Output files that never exist half-written: content is written to a
// temporary file beside the target and renamed over it only when complete.
#pragma once

#include <string>

namespace aquaservo::plant_sim {

/// True when a file can be created at path (probes and removes a temporary
/// file next to it); on false, why holds a one-line reason.
bool can_create(const std::string& path, std::string& why);

/// Writes content to path atomically; on false, why holds a one-line reason
/// and no file at path was created or changed.
bool write_file_atomic(const std::string& path, const std::string& content, std::string& why);

}  // namespace aquaservo::plant_sim
