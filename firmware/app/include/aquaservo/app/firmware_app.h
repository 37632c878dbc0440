// The target application: the control loop plus the link protocol.
//
// The main context polls the serial link and answers host requests. The
// tick runs either from the board's own sampling interrupt (a real board)
// or once per host sample frame (processor in the loop, "link mode",
// entered only by the master's explicit request); both enter through
// aquaservo_on_tick(), so the tick path is one function on every board.
//
// Device state (protocol version 2, device_messages.h): INIT until
// configured, then DISABLED / HOLD / ACTIVE as the master's control word
// asks, FAULT_DISABLED / FAULT_HOLD after a fault. The valve can be
// enabled only in HOLD and ACTIVE; configuration, link mode and the bench
// are accepted only while it cannot. The link monitor (link_watch.h)
// reacts to a master that goes silent in HOLD or ACTIVE.
#pragma once

#include <atomic>
#include <cstdint>

#include "aquaservo/app/bench.h"
#include "aquaservo/app/board.h"
#include "aquaservo/app/link_watch.h"
#include "aquaservo/app/param_service.h"
#include "aquaservo/core/config.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/timing/timing_recorder.h"

namespace aquaservo::app {

/// Firmware application bound to one board. One instance per image.
template <Board B, params::FlashDriver F = NoParamFlash>
class FirmwareApp {
 public:
  /// Binds to the board; call after board.init(). The valve stays disabled.
  /// The parameter set boots from the flash (newest valid copy, else the
  /// defaults, source() says which); the loop is configured from it only by
  /// a host request (kParamCommand apply).
  explicit FirmwareApp(B& board)
      : board_(board), loop_(board),
        stamps_per_tick_(board.timestamp_hz() / hal::kTicksPerSecond), params_(flash_) {
    loop_.set_drive(false);
  }

  /// The parameter service (active set, its source), for tests and the shell.
  const ParamService<F>& params() const { return params_; }

  /// Starts the board's own tick source when it has one.
  void start() { hardware_ticks_ = board_.start_hardware_ticks(); }

  /// One control tick, timed into timing(). Interrupt context on a real
  /// board. On a board with its own ticks the link monitor counts them.
  void tick() {
    const std::uint32_t now = ticks_.load(std::memory_order_relaxed) + 1;
    ticks_.store(now, std::memory_order_relaxed);
    if (hardware_ticks_ && watching() && link_.expired(now, 1)) trip_link();
    loop_.tick(board_.tick_due_timestamp());
  }

  /// The loop's timing records (latency from tick_due_timestamp(), period,
  /// compute), in timestamp() units. read() them from the main context.
  const timing::TimingRecorder& timing() const { return loop_.timing(); }

  /// Present device state; main context.
  protocol::DeviceState state() const {
    using S = protocol::DeviceState;
    const loop::Fault f = loop_.fault();
    if (f == loop::Fault::kNotConfigured) return S::kInit;
    if (f != loop::Fault::kNone) return S::kFaultDisabled;
    if (link_fault_) return loop_.drive() ? S::kFaultHold : S::kFaultDisabled;
    switch (request_) {
      case protocol::Request::kHold: return S::kHold;
      case protocol::Request::kActive: return S::kActive;
      case protocol::Request::kDisabled: break;
    }
    return S::kDisabled;
  }

  /// Status word (device_messages.h); main context.
  std::uint16_t status_word() const {
    namespace sb = protocol::status_bits;
    std::uint16_t w = static_cast<std::uint16_t>(state());
    if (setpoint_ack_ && state() == protocol::DeviceState::kActive) w |= sb::kSetpointAck;
    if (link_mode_) w |= sb::kLinkMode;
    if (link_fault_) w |= sb::kLinkTimeout;
    const loop::Fault f = loop_.fault();
    if (f != loop::Fault::kNone && f != loop::Fault::kNotConfigured) w |= sb::kLoopFault;
    return w;
  }

  /// Drains the link: every complete frame gets exactly one reply. Main
  /// context; never blocks beyond the UART transmit of the replies. Where
  /// the host paces the ticks, also runs the link monitor on timestamps
  /// and services the watchdog (the valve is off there on a real board).
  void poll() {
    std::uint8_t byte = 0;
    while (board_.serial_read(byte)) {
      const protocol::ParseResult r = parser_.push(byte);
      if (r == protocol::ParseResult::kFrame) {
        const protocol::Frame& f = parser_.frame();
        if (f.version == protocol::kVersion) handle(f);
        else refuse_legacy(f);
      } else if (r != protocol::ParseResult::kNeedMore) {
        reply_status(0, Status::kBadFrame, static_cast<std::uint8_t>(r));
      }
    }
    if (!hardware_ticks_) {
      if (link_mode_) board_.service_watchdog();
      if (watching() && link_.expired(board_.timestamp(), stamps_per_tick_)) {
        // No tick will come to take a hold reaction: the valve goes off now.
        link_fault_ = true;
        loop_.drive_safe_now();
      }
    }
  }

 private:
  using Status = protocol::Status;
  using Type = protocol::Type;
  using Request = protocol::Request;

  bool running() const { return loop_.fault() != loop::Fault::kNotConfigured; }
  // The link monitor watches while the valve may be driven on request.
  bool watching() const { return loop_.drive() && !link_fault_; }

  void handle(const protocol::Frame& f) {
    if (ParamService<F>::handles(f.type)) return on_param(f);
    const Type t = static_cast<Type>(f.type);
    switch (t) {
      case Type::kHello: return on_hello(f);
      case Type::kConfig: return on_config(f);
      case Type::kSample: return on_sample(f);
      case Type::kSetpoint: return on_setpoint(f);
      case Type::kBench: return on_bench(f);
      case Type::kObserve: return on_observe(f);
      default: break;
    }
    if (t == protocol::device::kLinkMode) return on_link_mode(f);
    if (t == protocol::device::kControl) return on_control(f);
    if (t == protocol::device::kHeartbeat) return on_heartbeat(f);
    if (t == protocol::device::kMonitorSet) return on_monitor_set(f);
    if (t == protocol::device::kMonitorGet) return on_monitor_get(f);
    reply_status(f.type, Status::kUnknownType, 0);
  }

  // A version-1 host: its hello gets a version-1 hello reply naming this
  // version, which the old host reports as a version mismatch; anything
  // else of version 1 is refused. Nothing changes here either way.
  void refuse_legacy(const protocol::Frame& f) {
    if (f.type == static_cast<std::uint8_t>(Type::kHello) && f.length == 0)
      return send(protocol::reframed(protocol::encode(hello_reply()), protocol::kLegacyVersion));
    send(protocol::reframed(
        protocol::encode(protocol::StatusReply{static_cast<Type>(f.type), protocol::kBadVersion,
                                               protocol::kVersion}),
        protocol::kLegacyVersion));
  }

  // The master was heard (an accepted command, setpoint, sample or heartbeat).
  void heard() {
    link_.heard(hardware_ticks_ ? ticks_.load(std::memory_order_relaxed) : board_.timestamp());
  }

  // Tick context (own ticks): the configured reaction.
  void trip_link() {
    link_fault_ = true;
    if (link_.config().reaction == protocol::Reaction::kHold) loop_.hold_here();
    else loop_.set_drive(false);
  }

  protocol::HelloReply hello_reply() const {
    return {protocol::kVersion, board_.board_id(), board_.timestamp_hz(), board_.position_scale(),
            board_.valve_scale()};
  }

  void on_hello(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    send(protocol::encode(hello_reply()));
  }

  // Only while the valve cannot be driven. A real board running its own
  // ticks is not reconfigured at all: computing the gains takes
  // milliseconds of soft double arithmetic, longer than a tick and than
  // its watchdog's timeout.
  void on_config(const protocol::Frame& f) {
    core::ControllerConfig cfg{};
    if (!protocol::decode(f, cfg)) return reply_status(f.type, Status::kBadFrame, 0);
    if (loop_.drive() || (hardware_ticks_ && running()))
      return reply_status(f.type, Status::kBusy, static_cast<std::uint8_t>(state()));
    board_.mask_ticks(true);
    const core::ConfigError err = loop_.configure(cfg);
    if (err == core::ConfigError::kOk) {
      fresh_config_ = true;
      link_fault_ = false;
      request_ = Request::kDisabled;
    }
    board_.mask_ticks(false);
    if (err != core::ConfigError::kOk)
      return reply_status(f.type, Status::kBadConfig, static_cast<std::uint8_t>(err));
    reply_status(f.type, Status::kOk, 0);
  }

  // Explicit, and only while the valve cannot be driven.
  void on_link_mode(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    if (loop_.drive()) return reply_status(f.type, protocol::kBadState, static_cast<std::uint8_t>(state()));
    if (!link_mode_) {
      board_.mask_ticks(true);
      // A board with its own sensors is a real board: its plant is on the
      // host now, so its valve-enable line stays off for good.
      if (hardware_ticks_) loop_.allow_enable(false);
      const bool ok = board_.enter_link_mode();
      board_.mask_ticks(false);
      if (!ok) return reply_status(f.type, Status::kBusy, 0);
      link_mode_ = true;
      hardware_ticks_ = false;
    }
    reply_status(f.type, Status::kOk, 0);
  }

  void on_sample(const protocol::Frame& f) {
    protocol::Sample s{};
    if (!protocol::decode(f, s)) return reply_status(f.type, Status::kBadFrame, 0);
    if (!link_mode_) return reply_status(f.type, protocol::kBadState, static_cast<std::uint8_t>(state()));
    heard();
    board_.inject_sample(s.sensors);
    aquaservo_on_tick();
    const core::Command<float>& c = loop_.last_command();
    send(protocol::encode(protocol::CommandReply{
        s.seq, loop_.last_valve_code(),
        {c.estimate(0, 0), c.estimate(1, 0), c.estimate(2, 0)},
        static_cast<std::uint8_t>(loop_.fault()), loop_.last_compute()}));
  }

  void on_control(const protocol::Frame& f) {
    protocol::ControlWord c{};
    if (!protocol::decode(f, c)) return reply_status(f.type, Status::kBadFrame, 0);
    if (c.request == Request::kDisabled) {
      heard();
      board_.mask_ticks(true);
      loop_.set_drive(false);
      request_ = Request::kDisabled;
      setpoint_ack_ = false;
      if (c.fault_reset) {  // the request is lowered: a reset may be honoured
        link_fault_ = false;
        loop_.reset_fault();
      }
      board_.mask_ticks(false);
      return send(protocol::encode(device_status()));
    }
    const protocol::DeviceState st = state();
    const bool from_disabled = st == protocol::DeviceState::kDisabled;
    const bool allowed = !c.fault_reset && (from_disabled || st == protocol::DeviceState::kHold ||
                                            st == protocol::DeviceState::kActive);
    // A board without sensors of its own has no tick outside link mode.
    if (!allowed || (!hardware_ticks_ && !link_mode_))
      return reply_status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    heard();
    if ((c.request == Request::kActive && st == protocol::DeviceState::kActive) ||
        (c.request == Request::kHold && st == protocol::DeviceState::kHold))
      return send(protocol::encode(device_status()));  // already there: nothing changes
    // The watchdog runs before the valve can first be enabled.
    if (hardware_ticks_) board_.start_watchdog();
    board_.mask_ticks(true);
    // The first ACTIVE after a configuration follows the configured
    // setpoint from the configured start; any other entry starts where the
    // axis is (no jump): HOLD captures the position, ACTIVE from DISABLED
    // too, ACTIVE from HOLD keeps the hold position as its setpoint.
    const bool keep_config = fresh_config_ && c.request == Request::kActive && from_disabled;
    if (from_disabled && !keep_config) {
      loop_.restart_estimate();
      loop_.hold_here();
    }
    if (c.request == Request::kHold) loop_.hold_here();
    setpoint_ack_ = keep_config;
    fresh_config_ = false;
    request_ = c.request;
    loop_.set_drive(true);
    board_.mask_ticks(false);
    send(protocol::encode(device_status()));
  }

  void on_heartbeat(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    heard();
    send(protocol::encode(device_status()));
  }

  // Accepted only in ACTIVE: HOLD holds where it is, DISABLED drives nothing.
  void on_setpoint(const protocol::Frame& f) {
    protocol::Setpoint s{};
    if (!protocol::decode(f, s)) return reply_status(f.type, Status::kBadFrame, 0);
    if (state() != protocol::DeviceState::kActive)
      return reply_status(f.type, protocol::kBadState, static_cast<std::uint8_t>(state()));
    board_.mask_ticks(true);
    const bool ok = loop_.set_setpoint(s.setpoint_m);
    if (ok) setpoint_ack_ = true;
    board_.mask_ticks(false);
    if (!ok) return reply_status(f.type, Status::kBadValue, 0);
    heard();
    reply_status(f.type, Status::kOk, 0);
  }

  void on_monitor_set(const protocol::Frame& f) {
    protocol::MonitorConfig m{};
    if (!protocol::decode(f, m)) return reply_status(f.type, Status::kBadFrame, 0);
    const LinkWatchConfig cfg{m.debounce_ticks, m.reaction};
    if (m.monitor != protocol::MonitorId::kLink || !valid(cfg))
      return reply_status(f.type, Status::kBadValue, static_cast<std::uint8_t>(m.monitor));
    board_.mask_ticks(true);
    link_.configure(cfg);
    board_.mask_ticks(false);
    reply_status(f.type, Status::kOk, 0);
  }

  void on_monitor_get(const protocol::Frame& f) {
    protocol::MonitorGet g{};
    if (!protocol::decode(f, g)) return reply_status(f.type, Status::kBadFrame, 0);
    if (g.monitor != protocol::MonitorId::kLink)
      return reply_status(f.type, Status::kBadValue, static_cast<std::uint8_t>(g.monitor));
    const LinkWatchConfig& c = link_.config();
    send(protocol::encode(protocol::MonitorConfig{g.monitor, c.reaction, 0.0f, c.timeout_ticks},
                          true));
  }

  protocol::DeviceStatus device_status() const {
    return {status_word(), static_cast<std::uint8_t>(loop_.fault()),
            ticks_.load(std::memory_order_relaxed), loop_.setpoint(),
            loop_.last_measurement().position_m, loop_.last_valve_code()};
  }

  // The bench owns the CPU: only while the valve cannot be driven, with
  // the tick interrupt masked so it does not count towards the steps.
  void on_bench(const protocol::Frame& f) {
    protocol::Bench b{};
    if (!protocol::decode(f, b)) return reply_status(f.type, Status::kBadFrame, 0);
    if (!core::valid(b.estimator) || b.iterations == 0 ||
        b.iterations > protocol::kMaxBenchIterations)
      return reply_status(f.type, Status::kBadValue, 0);
    if (loop_.drive()) return reply_status(f.type, Status::kBusy, static_cast<std::uint8_t>(state()));
    board_.mask_ticks(true);
    const protocol::BenchReply r = run_bench(b, board_);
    board_.mask_ticks(false);
    send(protocol::encode(r));
  }

  // Parameter requests. Gains are designed on the board only where
  // on_config() may configure: the valve cannot be driven (DISABLED, INIT or
  // a fault state) and no board-timed tick runs a configured loop. A store
  // only needs the valve off: the erase stalls the CPU, the valve stays shut.
  void on_param(const protocol::Frame& f) {
    const bool may_design = !loop_.drive() && !(hardware_ticks_ && running());
    const bool may_stall = !loop_.drive();
    send(params_.handle(f, may_design, may_stall, [this](const params::Applied& a) {
      board_.mask_ticks(true);
      const core::ConfigError err = loop_.configure(a.config, a.gains, a.axis);
      if (err == core::ConfigError::kOk) {
        fresh_config_ = true;
        link_fault_ = false;
        request_ = Request::kDisabled;
      }
      board_.mask_ticks(false);
      return err == core::ConfigError::kOk;
    }));
  }

  void on_observe(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    send(protocol::encode(board_.valve_readback()));
  }

  void reply_status(std::uint8_t request, Status s, std::uint8_t detail) {
    send(protocol::encode(protocol::StatusReply{static_cast<Type>(request), s, detail}));
  }

  void send(const protocol::Wire& w) { board_.serial_write(w.bytes, w.size); }

  B& board_;
  loop::ControlLoop<B> loop_;
  F flash_{};
  protocol::FrameParser parser_{};
  LinkWatch link_{};
  std::uint32_t stamps_per_tick_;
  std::atomic<std::uint32_t> ticks_{0};  // written by tick() only
  Request request_ = Request::kDisabled;
  bool hardware_ticks_ = false;
  bool link_mode_ = false;
  bool link_fault_ = false;
  bool fresh_config_ = false;  // no drive since the last configuration
  bool setpoint_ack_ = false;
  ParamService<F> params_;  // after flash_: it boots from it
};

}  // namespace aquaservo::app
