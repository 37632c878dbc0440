#include "virtual_axis_shell.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/fault_spec.h"

namespace aquaservo::aquasim {

bool VirtualPty::open(std::string& err) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    err = std::string("cannot make a pseudo-terminal: ") + std::strerror(errno);
    return false;
  }
  const char* name = ::ptsname(master_);
  if (name == nullptr) {
    err = "cannot name the pseudo-terminal";
    return false;
  }
  path_ = name;
  // Held open so the pty does not hang up while no master has it open.
  slave_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios t{};
  if (slave_ < 0 || ::tcgetattr(slave_, &t) != 0) {
    err = "cannot open " + path_ + ": " + std::strerror(errno);
    return false;
  }
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  ::tcsetattr(slave_, TCSANOW, &t);
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  ::fcntl(master_, F_SETFD, FD_CLOEXEC);
  return true;
}

VirtualPty::~VirtualPty() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

bool LinkSymlink::make(const std::string& target, const std::string& path, std::string& err) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      err = "--link: '" + path + "' exists and is not a symlink; choose another path";
      return false;
    }
    ::unlink(path.c_str());
  }
  if (::symlink(target.c_str(), path.c_str()) != 0) {
    err = "--link: cannot make '" + path + "': " + std::strerror(errno);
    return false;
  }
  path_ = path;
  return true;
}

void LinkSymlink::remove() {
  if (!path_.empty()) ::unlink(path_.c_str());
  path_.clear();
}

namespace {
volatile sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }
}  // namespace

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() { return g_stop != 0; }

Pacer::Pacer(double speed)
    : start_ns_(now_ns()), period_ns_(speed > 0.0 ? core::kControlPeriodS * 1e9 / speed : 0.0) {}

std::int64_t Pacer::now_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

std::int64_t Pacer::due_ns(std::int64_t tick) const {
  return start_ns_ + static_cast<std::int64_t>(std::llround(static_cast<double>(tick) * period_ns_));
}

bool Pacer::wait(std::int64_t tick, int fd) const {
  const std::int64_t left = due_ns(tick) - now_ns();
  if (left <= 0) return true;
  pollfd p{fd, POLLIN, 0};
  const timespec t{static_cast<time_t>(left / 1000000000), static_cast<long>(left % 1000000000)};
  ::ppoll(&p, 1, &t, nullptr);
  return due_ns(tick) <= now_ns();
}

void Pacer::wait_input(int fd) {
  pollfd p{fd, POLLIN, 0};
  ::poll(&p, 1, 10);
}

void Lateness::add(std::int64_t late_ns) {
  if (late_ns < 0) late_ns = 0;
  const std::size_t bin = static_cast<std::size_t>(late_ns / 1000);
  ++bins_[bin < bins_.size() ? bin : bins_.size() - 1];
  ++count_;
  if (late_ns > max_ns_) max_ns_ = late_ns;
}

double Lateness::quantile_us(double p) const {
  if (count_ == 0) return 0.0;
  const auto need = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= need && seen > 0) return static_cast<double>(i + 1);
  }
  return static_cast<double>(bins_.size());
}

bool ControlFile::open(const std::string& path, std::string& err) {
  if (path.empty()) return true;
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    err = "--control: cannot open '" + path + "': " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  ::fstat(fd, &st);
  ::close(fd);
  path_ = path;
  offset_ = static_cast<long>(st.st_size);
  return true;
}

std::vector<std::string> ControlFile::poll(std::int64_t next_tick, plant_sim::FaultInjector& faults) {
  std::vector<std::string> notes;
  if (path_.empty()) return notes;
  std::FILE* f = std::fopen(path_.c_str(), "r");
  if (f == nullptr) return notes;
  if (std::fseek(f, offset_, SEEK_SET) == 0) {
    char buf[512];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
      partial_.append(buf, n);
      offset_ += static_cast<long>(n);
    }
  }
  std::fclose(f);
  std::size_t nl;
  while ((nl = partial_.find('\n')) != std::string::npos) {
    std::string line = partial_.substr(0, nl);
    partial_.erase(0, nl + 1);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    // KIND[:PARAM] is --fault's KIND@T[:PARAM] with T = 0; either way T
    // counts from the next tick.
    const std::size_t colon = line.find(':');
    const bool timed = line.find('@') != std::string::npos;
    const std::string spec_text = timed ? line
                                  : colon == std::string::npos ? line + "@0"
                                                               : line.substr(0, colon) + "@0" + line.substr(colon);
    std::string why;
    std::optional<plant_sim::FaultSpec> spec = plant_sim::parse_fault(spec_text, 3600.0, why);
    if (!spec) {
      notes.push_back("control file: '" + line + "' ignored: " + why);
      continue;
    }
    // Whole ticks from now: the delay's own ticks plus the next tick.
    spec->t_s = static_cast<double>(spec->tick() + next_tick) * core::kControlPeriodS;
    faults.add(*spec);
    notes.push_back("control file: " + line + " injected at tick " + std::to_string(spec->tick()));
  }
  return notes;
}

}  // namespace aquaservo::aquasim
