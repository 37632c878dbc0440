#include "aquaservo/plant_sim/pil_link.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace aquaservo::plant_sim {

SerialLink& SerialLink::operator=(SerialLink&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

SerialLink::~SerialLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool check_serial_device(const std::string& path, std::string& why) {
  // O_NONBLOCK: a tty without carrier would otherwise block the open.
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = "cannot open '" + path + "' for reading and writing: " + std::strerror(errno);
    return false;
  }
  const bool tty = ::isatty(fd) == 1;
  ::close(fd);
  if (!tty) why = "'" + path + "' is not a terminal (serial) device";
  return tty;
}

bool SerialLink::open(const std::string& path, std::string& err) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    err = "cannot open serial device " + path + ": " + std::strerror(errno);
    return false;
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    err = path + " is not a serial device: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    err = "cannot configure " + path + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  return true;
}

bool SerialLink::write_all(const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

long SerialLink::read_some(std::uint8_t* buf, std::size_t cap, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  if ((p.revents & POLLIN) == 0) return -1;  // hang-up or error without data
  const ssize_t n = ::read(fd_, buf, cap);
  if (n < 0) return (errno == EINTR || errno == EAGAIN) ? 0 : -1;
  // Readable but nothing to read: the other end is gone (a pty whose QEMU
  // died reads end-of-file). Report it now instead of polling until the
  // reply timeout.
  if (n == 0) return -1;
  return n;
}

void SerialLink::discard_input() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

QemuProcess::~QemuProcess() {
  if (pid_ > 0) {
    // SIGTERM first (QEMU cleans up its pty); SIGCONT so a stopped QEMU
    // can act on it; SIGKILL after a bounded wait, since a process that
    // ignores both must not hang the harness in waitpid.
    ::kill(pid_, SIGTERM);
    ::kill(pid_, SIGCONT);
    int status = 0;
    bool reaped = false;
    for (int i = 0; i < kTermWaitMs / 10 && !reaped; ++i) {
      reaped = ::waitpid(pid_, &status, WNOHANG) == pid_;
      if (!reaped) ::usleep(10 * 1000);
    }
    if (!reaped) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
  }
  if (out_fd_ >= 0) ::close(out_fd_);
}

bool QemuProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    return false;
  }
  return true;
}

bool QemuProcess::start(const std::string& binary, const std::string& elf_path,
                        const std::vector<std::string>& extra_args, int timeout_ms,
                        std::string& err) {
  std::vector<std::string> args = {binary,   "-M",      machine_,     "-display", "none",
                                   "-monitor", "none",  "-serial",    "pty",      "-kernel",
                                   elf_path};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    err = std::string("cannot create a pipe for QEMU: ") + std::strerror(errno);
    return false;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    err = std::string("cannot fork QEMU: ") + std::strerror(errno);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    return false;
  }
  if (pid == 0) {
    // QEMU busy-polls its UART: it must not outlive a harness that crashed.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() == 1) ::_exit(127);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::dup2(pipe_fd[1], 1);
    ::dup2(pipe_fd[1], 2);
    ::execvp(argv[0], argv.data());
    const char msg[] = "exec failed\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  pid_ = pid;
  out_fd_ = pipe_fd[0];

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  const std::string marker = "redirected to ";
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count()) + 1) <= 0) continue;
    char buf[512];
    const ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n <= 0) break;  // QEMU exited
    output_.append(buf, static_cast<std::size_t>(n));
    const std::size_t at = output_.find(marker);
    if (at == std::string::npos) continue;
    const std::size_t begin = at + marker.size();
    const std::size_t end = output_.find_first_of(" \n", begin);
    if (end == std::string::npos) continue;
    pty_ = output_.substr(begin, end - begin);
    return true;
  }
  std::string said = output_;
  while (!said.empty() && (said.back() == '\n' || said.back() == '\r')) said.pop_back();
  for (char& c : said)
    if (c == '\n') c = ' ';
  err = binary + " did not provide a UART pty" +
        (said.empty() ? std::string(" (no output; is it installed? tests/ensure_packages.sh)")
                      : ": " + said);
  return false;
}

}  // namespace aquaservo::plant_sim
