#include "aquaservo/plant_sim/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace aquaservo::plant_sim {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a file";
  if (S_ISSOCK(mode)) return "is a socket, not a file";
  return "is not a regular file";
}

// Closes the descriptor on every path out of read_text_file().
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

bool read_text_file(const std::string& path, std::string& text, std::string& why,
                    std::size_t max_bytes) {
  if (path.empty()) {
    why = "empty input path";
    return false;
  }
  // O_NONBLOCK: opening a FIFO with no writer must not hang; such a FIFO
  // then reads as empty.
  const Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) {
    why = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  struct stat st{};
  if (::fstat(f.fd, &st) != 0) {
    why = path + ": cannot stat: " + std::strerror(errno);
    return false;
  }
  // A pipe is text too (a shell's <(...)): read blocking from here on,
  // bounded like a file, so an endless writer is refused, not waited out.
  if (S_ISFIFO(st.st_mode)) ::fcntl(f.fd, F_SETFL, ::fcntl(f.fd, F_GETFL) & ~O_NONBLOCK);
  else if (!S_ISREG(st.st_mode)) {
    why = path + ": " + kind_of(st.st_mode);
    return false;
  }
  std::string out;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      why = path + ": read failed: " + std::strerror(errno);
      return false;
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      why = path + ": larger than " + std::to_string(max_bytes) + " bytes; not a text input of this tool";
      return false;
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  const std::size_t nul = out.find('\0');
  if (nul != std::string::npos) {
    long line = 1;
    for (std::size_t i = 0; i < nul; ++i) line += out[i] == '\n';
    why = path + ":" + std::to_string(line) + ": a NUL byte; not a text file";
    return false;
  }
  text = std::move(out);
  return true;
}

}  // namespace aquaservo::plant_sim
