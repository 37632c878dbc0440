#include "aquaservo/cli/output.h"

#include <cstdio>

#include "aquaservo/cli/errors.h"
#include "aquaservo/plant_sim/output_file.h"

namespace aquaservo::cli {

void require_creatable(const std::string& flag, const std::string& path) {
  if (path == "-") return;
  std::string why;
  if (!plant_sim::can_create(path, why)) throw UsageError(flag + ": " + why);
}

void write_output(const std::string& flag, const std::string& path, const std::string& content) {
  if (path == "-") {
    if (std::fwrite(content.data(), 1, content.size(), stdout) != content.size() ||
        std::fflush(stdout) != 0)
      throw RunError(flag + ": cannot write to standard output");
    return;
  }
  std::string why;
  if (!plant_sim::write_file_atomic(path, content, why)) throw RunError(flag + ": " + why);
}

}  // namespace aquaservo::cli
