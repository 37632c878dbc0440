#include "aquaservo/plant_sim/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace aquaservo::plant_sim {
namespace {

std::string dir_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The rename at the end replaces whatever is at path, so only a regular
// file or a new name may be there: never a directory, a device node (as
// root, /dev/null would be replaced) or a link. An existing file must be
// one this user may replace: not read-only for everyone (mode 444: not
// even root replaces it), writable by this user (the rename would
// otherwise replace a file the user cannot write), and in a sticky directory (/tmp) owned by this user or
// the directory's owner, as the kernel requires for the rename to succeed.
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
  if ((st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0) {
    why = "'" + path + "' exists and is read-only; not replacing it";
    return false;
  }
  if (::access(path.c_str(), W_OK) != 0) {
    why = "'" + path + "' exists and is not writable: " + std::strerror(errno);
    return false;
  }
  struct stat dir{};
  const uid_t me = ::geteuid();
  if (::stat(dir_of(path).c_str(), &dir) == 0 && (dir.st_mode & S_ISVTX) != 0 && me != 0 &&
      st.st_uid != me && dir.st_uid != me) {
    why = "'" + path + "' belongs to another user in a sticky directory; it cannot be replaced";
    return false;
  }
  return true;
}

// Creates a new temporary file beside an acceptable path (same directory,
// so the final rename is atomic). Its name is short and independent of the
// target's, so a target name of up to NAME_MAX characters still works.
// Mode 0666 minus the umask, as a plain fopen would give. nullptr with why
// set on failure; tmp receives the name.
std::FILE* open_temp(const std::string& path, std::string& tmp, std::string& why) {
  if (!acceptable_target(path, why)) return nullptr;
  const std::string base = dir_of(path) + "/.aquaservo." + std::to_string(static_cast<long>(::getpid()));
  for (int n = 0; n < 100; ++n) {
    tmp = base + "." + std::to_string(n) + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      std::FILE* f = ::fdopen(fd, "wb");
      if (f == nullptr) {
        why = "cannot create '" + path + "': " + std::strerror(errno);
        ::close(fd);
        std::remove(tmp.c_str());
      }
      return f;
    }
    if (errno != EEXIST) break;
  }
  why = "cannot create '" + path + "': " + std::strerror(errno);
  return nullptr;
}

}  // namespace

bool can_create(const std::string& path, std::string& why) {
  std::string tmp;
  std::FILE* f = open_temp(path, tmp, why);
  if (f == nullptr) return false;
  std::fclose(f);
  std::remove(tmp.c_str());
  return true;
}

bool write_file_atomic(const std::string& path, const std::string& content, std::string& why) {
  std::string tmp;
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
