// The host side of `aquasim virtual-axis` around the firmware: the
// pseudo-terminal the board link is served on, the optional symlink to
// it, the stop signals, the pacing of ticks to the wall clock, the ticks'
// lateness, and the control file that injects plant-side faults while the
// axis runs. None of it is firmware: time inside the axis is the tick
// count; these only decide when a tick runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/fault_injector.h"

namespace aquaservo::aquasim {

/// A pseudo-terminal (posix_openpt, grantpt, unlockpt) in raw mode. The
/// axis serves its master side (non-blocking) and keeps the slave open
/// itself, so a master program may open and close the slave path at will
/// without the pty hanging up in between.
class VirtualPty {
 public:
  /// Opens it; false with a one-line reason in err.
  bool open(std::string& err);
  ~VirtualPty();
  /// The master side's file descriptor (the board's UART).
  int fd() const { return master_; }
  /// The slave's path, which a master opens as a serial port.
  const std::string& path() const { return path_; }

 private:
  int master_ = -1, slave_ = -1;
  std::string path_;
};

/// `--link PATH`: a symlink to the pty, removed again by remove() (and on
/// destruction). An existing symlink is replaced (a previous axis killed
/// with -9 leaves one); any other file at PATH is refused.
class LinkSymlink {
 public:
  /// Makes path point at target; false with a reason in err.
  bool make(const std::string& target, const std::string& path, std::string& err);
  /// Removes the symlink if this object made it.
  void remove();
  ~LinkSymlink() { remove(); }

 private:
  std::string path_;
};

/// SIGINT, SIGTERM and SIGHUP request a stop (SIGPIPE is ignored); the
/// shell ends at the next tick boundary, never inside a request.
void install_stop_signals();
/// True once a stop signal arrived.
bool stop_requested();

/// Wall-clock pacing: tick k is due at start + k * 1 ms / speed; speed 0
/// means as fast as possible (every tick is due at once).
class Pacer {
 public:
  /// Starts the clock now.
  explicit Pacer(double speed);
  /// Nanoseconds (CLOCK_MONOTONIC) at which tick k is due.
  std::int64_t due_ns(std::int64_t tick) const;
  /// Now, CLOCK_MONOTONIC nanoseconds.
  static std::int64_t now_ns();
  /// Waits until tick k is due or fd has input (ppoll, so link requests
  /// are answered between ticks) or a signal arrives; true when it is due.
  bool wait(std::int64_t tick, int fd) const;
  /// Waits up to 10 ms for input on fd (or a signal): link mode, where
  /// the host's frames are the ticks.
  static void wait_input(int fd);
  /// True when ticks are paced (speed > 0).
  bool paced() const { return period_ns_ > 0.0; }

 private:
  std::int64_t start_ns_;
  double period_ns_;  // 0: not paced
};

/// Lateness of the ticks against their due time, 1 µs bins up to 100 ms.
class Lateness {
 public:
  /// Records one tick's lateness (now - due, clamped at 0).
  void add(std::int64_t late_ns);
  /// Ticks recorded.
  std::uint64_t count() const { return count_; }
  /// The p-quantile (0..1) in µs (upper bin edge); 0 with no ticks.
  double quantile_us(double p) const;
  /// The largest lateness seen, µs.
  double max_us() const { return static_cast<double>(max_ns_) / 1e3; }

 private:
  std::vector<std::uint64_t> bins_ = std::vector<std::uint64_t>(100001, 0);
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

/// `--control FILE`: lines appended to FILE while the axis runs inject a
/// plant-side fault: `KIND[:PARAM]` at the next tick, or `KIND@T[:PARAM]`
/// T seconds of axis time after it (the kinds and parameters of
/// `--fault`; T up to 3600 s). Read every 10 ticks;
/// lines present when the axis starts are skipped (an old session's). A
/// bad line is reported on stderr and ignored: the axis keeps running.
class ControlFile {
 public:
  /// Watches path (empty: nothing); false with a reason in err when the
  /// file cannot be created.
  bool open(const std::string& path, std::string& err);
  /// Adds the faults of the lines appended since the last call, acting
  /// from tick next_tick; returns a one-line note per line taken.
  std::vector<std::string> poll(std::int64_t next_tick, plant_sim::FaultInjector& faults);

 private:
  std::string path_;
  long offset_ = 0;
  std::string partial_;
};

}  // namespace aquaservo::aquasim
