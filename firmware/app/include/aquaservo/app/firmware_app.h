// The target application: the control loop plus the link protocol.
//
// The main context polls the serial link and answers host requests
// (hello, configuration, setpoint, samples, bench). The tick runs either
// from the board's own sampling interrupt (a real board) or once per host
// sample frame (processor in the loop); both enter through
// aquaservo_on_tick(), so the tick path is one function on every board.
#pragma once

#include <cstdint>

#include "aquaservo/app/bench.h"
#include "aquaservo/app/board.h"
#include "aquaservo/app/param_service.h"
#include "aquaservo/core/config.h"
#include "aquaservo/loop/control_loop.h"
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
  /// defaults); the loop is armed only by a host request.
  explicit FirmwareApp(B& board) : board_(board), loop_(board), params_(flash_) {}

  /// The parameter service (active set, its source), for tests and the shell.
  const ParamService<F>& params() const { return params_; }

  /// Starts the board's own tick source when it has one.
  void start() { hardware_ticks_ = board_.start_hardware_ticks(); }

  /// One control tick, timed into timing(). Interrupt context on a real board.
  void tick() { loop_.tick(board_.tick_due_timestamp()); }

  /// The loop's timing records (latency from tick_due_timestamp(), period,
  /// compute), in timestamp() units. read() them from the main context.
  const timing::TimingRecorder& timing() const { return loop_.timing(); }

  /// Drains the link: every complete frame gets exactly one reply. Main
  /// context; never blocks beyond the UART transmit of the replies.
  void poll() {
    std::uint8_t byte = 0;
    while (board_.serial_read(byte)) {
      const protocol::ParseResult r = parser_.push(byte);
      if (r == protocol::ParseResult::kFrame) {
        handle(parser_.frame());
      } else if (r != protocol::ParseResult::kNeedMore) {
        reply_status(0, protocol::Status::kBadFrame, static_cast<std::uint8_t>(r));
      }
    }
  }

 private:
  using Status = protocol::Status;
  using Type = protocol::Type;

  bool running() const { return loop_.fault() != loop::Fault::kNotConfigured; }

  void handle(const protocol::Frame& f) {
    if (ParamService<F>::handles(f.type)) return on_param(f);
    switch (static_cast<Type>(f.type)) {
      case Type::kHello: return on_hello(f);
      case Type::kConfig: return on_config(f);
      case Type::kSample: return on_sample(f);
      case Type::kSetpoint: return on_setpoint(f);
      case Type::kBench: return on_bench(f);
      case Type::kObserve: return on_observe(f);
      default: return reply_status(f.type, Status::kUnknownType, 0);
    }
  }

  void on_hello(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    send(protocol::encode(protocol::HelloReply{protocol::kVersion, board_.board_id(),
                                               board_.timestamp_hz(), board_.position_scale(),
                                               board_.valve_scale()}));
  }

  // A running real board is not reconfigured: computing the gains takes
  // milliseconds of soft double arithmetic, longer than a tick.
  void on_config(const protocol::Frame& f) {
    core::ControllerConfig cfg{};
    if (!protocol::decode(f, cfg)) return reply_status(f.type, Status::kBadFrame, 0);
    if (hardware_ticks_ && running()) return reply_status(f.type, Status::kBusy, 0);
    board_.mask_ticks(true);
    const core::ConfigError err = loop_.configure(cfg);
    board_.mask_ticks(false);
    if (err != core::ConfigError::kOk)
      return reply_status(f.type, Status::kBadConfig, static_cast<std::uint8_t>(err));
    if (hardware_ticks_) board_.start_watchdog();
    reply_status(f.type, Status::kOk, 0);
  }

  void on_sample(const protocol::Frame& f) {
    protocol::Sample s{};
    if (!protocol::decode(f, s)) return reply_status(f.type, Status::kBadFrame, 0);
    board_.inject_sample(s.sensors);
    hardware_ticks_ = false;
    aquaservo_on_tick();
    const core::Command<float>& c = loop_.last_command();
    send(protocol::encode(protocol::CommandReply{
        s.seq, loop_.last_valve_code(),
        {c.estimate(0, 0), c.estimate(1, 0), c.estimate(2, 0)},
        static_cast<std::uint8_t>(loop_.fault()), loop_.last_compute()}));
  }

  void on_setpoint(const protocol::Frame& f) {
    protocol::Setpoint s{};
    if (!protocol::decode(f, s)) return reply_status(f.type, Status::kBadFrame, 0);
    board_.mask_ticks(true);
    const bool ok = loop_.set_setpoint(s.setpoint_m);
    board_.mask_ticks(false);
    reply_status(f.type, ok ? Status::kOk : Status::kBadValue, 0);
  }

  // The bench owns the CPU: refused while a real board drives the valve,
  // and the tick interrupt is masked so it does not count towards the steps.
  void on_bench(const protocol::Frame& f) {
    protocol::Bench b{};
    if (!protocol::decode(f, b)) return reply_status(f.type, Status::kBadFrame, 0);
    if (!core::valid(b.estimator) || b.iterations == 0 ||
        b.iterations > protocol::kMaxBenchIterations)
      return reply_status(f.type, Status::kBadValue, 0);
    if (hardware_ticks_ && running()) return reply_status(f.type, Status::kBusy, 0);
    board_.mask_ticks(true);
    const protocol::BenchReply r = run_bench(b, board_);
    board_.mask_ticks(false);
    send(protocol::encode(r));
  }

  // DISABLED: the loop holds the valve disabled (not configured yet, or a
  // latched fault). Only then may the board spend milliseconds designing.
  void on_param(const protocol::Frame& f) {
    const bool disabled = loop_.fault() != loop::Fault::kNone;
    const bool may_stall = disabled || !hardware_ticks_;
    send(params_.handle(f, disabled, may_stall, [this](const params::Applied& a) {
      board_.mask_ticks(true);
      const core::ConfigError err = loop_.configure(a.config, a.gains, a.axis);
      board_.mask_ticks(false);
      if (err == core::ConfigError::kOk && hardware_ticks_) board_.start_watchdog();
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
  ParamService<F> params_;
  protocol::FrameParser parser_{};
  bool hardware_ticks_ = false;
};

}  // namespace aquaservo::app
