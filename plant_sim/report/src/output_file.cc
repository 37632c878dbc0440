#include "aquaservo/plant_sim/output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace aquaservo::plant_sim {
namespace {

std::string temp_path(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

// The rename at the end replaces whatever is at path, so only a regular
// file or a new name may be there: never a directory, a device node (as
// root, /dev/null would be replaced) or a link.
bool acceptable_target(const std::string& path, std::string& why) {
  if (path.empty()) {
    why = "empty output path";
    return false;
  }
  struct stat st{};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return true;
    why = "cannot use '" + path + "': " + std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    why = "'" + path + "' exists and is not a regular file";
    return false;
  }
  return true;
}

// Opens the temporary file beside an acceptable path; nullptr with why set.
std::FILE* open_temp(const std::string& path, const std::string& tmp, std::string& why) {
  if (!acceptable_target(path, why)) return nullptr;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) why = "cannot create '" + path + "': " + std::strerror(errno);
  return f;
}

}  // namespace

bool can_create(const std::string& path, std::string& why) {
  const std::string tmp = temp_path(path);
  std::FILE* f = open_temp(path, tmp, why);
  if (f == nullptr) return false;
  std::fclose(f);
  std::remove(tmp.c_str());
  return true;
}

bool write_file_atomic(const std::string& path, const std::string& content, std::string& why) {
  const std::string tmp = temp_path(path);
  std::FILE* f = open_temp(path, tmp, why);
  if (f == nullptr) return false;
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    why = "cannot write '" + path + "': " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace aquaservo::plant_sim
