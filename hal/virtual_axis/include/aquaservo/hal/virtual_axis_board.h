// The virtual axis's board: the Board concept (hal/board_concept.h) over
// the plant simulator and a serial port, so the target application
// (firmware/app, FirmwareApp) runs on the host exactly as on a board with
// sensors of its own.
//
// It is a board with its own tick source: start_hardware_ticks() says yes,
// and the shell (aquasim virtual-axis) calls aquaservo_on_tick() once per
// tick between two polls of the link, then end_tick() advances the plant
// one period. The converters, valve and plant-side faults are the lockstep
// simulator's (HostSimBackend), so time inside is the tick count: the
// timestamp is the simulated nanosecond of the tick (compute time 0, plus
// an injected overrun), whatever the pacing. Ticks and polls run in one
// thread, so mask_ticks() has nothing to mask.
//
// Link mode (processor in the loop, `aquasim run --serial`) is what a
// board with its own sensors does: the shell stops its own ticks for good,
// each tick reads the host's sample, the application holds the valve
// enable off (the plant is on the host now), and the timestamp becomes the
// wall clock's, so the application's watch for a silent host works.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>

#include "aquaservo/hal/board_concept.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/plant_sim/fault_injector.h"

namespace aquaservo::hal {

/// Board of the virtual axis. One thread; not copyable.
class VirtualAxisBoard {
 public:
  /// Binds to plant and faults (not owned; must outlive the board) and to
  /// serial_fd, a non-blocking file descriptor (the pty's master side).
  VirtualAxisBoard(plant_sim::PlantModel& plant, const plant_sim::ConverterOptions& converters,
                   plant_sim::FaultInjector& faults, int serial_fd)
      : sim_(plant, converters), faults_(faults), fd_(serial_fd) {
    sim_.set_faults(&faults_);
  }
  VirtualAxisBoard(const VirtualAxisBoard&) = delete;
  VirtualAxisBoard& operator=(const VirtualAxisBoard&) = delete;

  // --- the loop's backend (hal::Backend) ---
  /// The simulated sensors (plant-side faults applied); in link mode the host's sample.
  SensorSample read_sensors() { return link_mode_ ? injected_ : sim_.read_sensors(); }
  /// Latches the DAC code for the coming period.
  void write_valve(std::int32_t code) { sim_.write_valve(code); }
  /// Valve-card enable line.
  void set_valve_enabled(bool on) { sim_.set_valve_enabled(on); }
  /// Counts the loop's refreshes (the observe reply reports them).
  void refresh_watchdog() { ++refreshes_; }
  /// Ticks run so far.
  Tick now_ticks() const { return sim_.now_ticks(); }
  /// Simulated nanoseconds: the tick count times 1 ms (plus an injected
  /// overrun); in link mode CLOCK_MONOTONIC's nanoseconds.
  std::uint32_t timestamp() const { return link_mode_ ? wall_ns() : sim_.timestamp(); }
  /// Nanoseconds.
  std::uint32_t timestamp_hz() const { return sim_.timestamp_hz(); }
  /// The simulated position converter.
  AdcScale position_scale() const { return sim_.position_scale(); }
  /// The simulated valve converter.
  DacScale valve_scale() const { return sim_.valve_scale(); }
  /// The converter's output and enable as read back (valve-output monitor).
  ValveReadback output_readback() const { return sim_.valve_readback(); }

  // --- the board (hal::Board) ---
  /// Nothing to bring up: the shell made the pty and the plant.
  void init() {}
  /// One received byte, if any. While a link-loss fault is active the
  /// master's bytes are dropped unread: the cable is cut.
  bool serial_read(std::uint8_t& byte) {
    if (faults_.link_silent()) {
      while (::read(fd_, rx_, sizeof rx_) > 0) {
      }
      pos_ = len_;
      return false;
    }
    if (pos_ == len_) {
      const ssize_t n = ::read(fd_, rx_, sizeof rx_);
      if (n <= 0) return false;
      pos_ = 0;
      len_ = static_cast<std::size_t>(n);
    }
    byte = rx_[pos_++];
    return true;
  }
  /// Sends n bytes, waiting (at most 100 ms at a time) while the pty's
  /// queue is full; a master that never reads loses the rest.
  void serial_write(const std::uint8_t* data, std::size_t n) {
    if (faults_.link_silent()) return;
    while (n > 0) {
      const ssize_t w = ::write(fd_, data, n);
      if (w > 0) {
        data += w;
        n -= static_cast<std::size_t>(w);
        continue;
      }
      if (w < 0 && errno != EAGAIN && errno != EINTR) return;
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) return;
    }
  }
  /// For good (until the process ends): the shell stops its ticks.
  bool enter_link_mode() {
    link_mode_ = true;
    return true;
  }
  /// Link mode: the next read_sensors() returns s.
  void inject_sample(const SensorSample& s) { injected_ = s; }
  /// Nothing to service: the shell's ticks never stop while it runs.
  void service_watchdog() {}
  /// Yes: the shell ticks it.
  bool start_hardware_ticks() { return true; }
  /// Ticks and polls share one thread: nothing to mask.
  void mask_ticks(bool) {}
  /// Records that the application armed it (the shell reports it).
  void start_watchdog() { watchdog_started_ = true; }
  /// Ticks are due when they run, in simulated time (latency 0).
  std::uint32_t tick_due_timestamp() const { return timestamp(); }
  /// The valve outputs for the master's observe request.
  protocol::ObserveReply valve_readback() const {
    return {sim_.valve_code(), sim_.valve_enabled(), refreshes_};
  }
  /// The virtual axis.
  protocol::BoardId board_id() const { return protocol::BoardId::kVirtualAxis; }

  // --- the shell's side ---
  /// Before a tick: the plant-side faults due at this tick act.
  void begin_tick() { faults_.begin_tick(static_cast<std::int64_t>(sim_.now_ticks())); }
  /// After a tick: the plant integrates one period of the valve's output.
  void end_tick() { sim_.advance(); }
  /// Shutdown: the valve enable off and the DAC centred, whatever the loop asked.
  void force_valve_off() {
    sim_.set_valve_enabled(false);
    sim_.write_valve(sim_.valve_scale().zero_code);
  }
  /// True once the master switched the board to link mode.
  bool link_mode() const { return link_mode_; }
  /// Enable line as the valve card sees it.
  bool valve_enabled() const { return sim_.valve_enabled(); }
  /// True once the application started the watchdog (first drive request).
  bool watchdog_started() const { return watchdog_started_; }

 private:
  HostSimBackend sim_;
  plant_sim::FaultInjector& faults_;
  int fd_;
  std::uint8_t rx_[256] = {};
  std::size_t pos_ = 0, len_ = 0;
  std::uint32_t refreshes_ = 0;
  bool watchdog_started_ = false;
  bool link_mode_ = false;
  SensorSample injected_{};

  static std::uint32_t wall_ns() {
    timespec t{};
    ::clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t.tv_sec) * 1000000000u +
                                      static_cast<std::uint64_t>(t.tv_nsec));
  }
};

static_assert(Board<VirtualAxisBoard>);

}  // namespace aquaservo::hal
