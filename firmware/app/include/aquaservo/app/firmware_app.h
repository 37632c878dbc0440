// The target application: the control loop, its supervisor and the link.
//
// The main context polls the serial link and answers host requests. The
// tick runs either from the board's own sampling interrupt (a real board)
// or once per host tick frame (processor in the loop, "link mode",
// entered only by the master's explicit request from a state that does
// not drive the valve); both enter through aquaservo_on_tick(), so the
// tick path is one function on every board.
//
// Every tick is supervised (firmware/supervisor: the CiA 408 device state
// machine and its monitors decide whether the valve is driven), except
// the host's unsupervised kSample ticks in link mode, which reproduce the
// paper's runs bit for bit; their valve gate is the control word's request
// (DISABLED: off). Configuration, link mode and the bench are
// accepted only while the valve is not driven. In link mode a silent host
// means no ticks at all, so the main loop watches the link on timestamps.
#pragma once

#include <cstdint>

#include "aquaservo/app/bench.h"
#include "aquaservo/app/board.h"
#include "aquaservo/app/ident_service.h"
#include "aquaservo/app/jog_service.h"
#include "aquaservo/app/param_service.h"
#include "aquaservo/app/frame_sequence.h"
#include "aquaservo/app/plant_side.h"
#include "aquaservo/app/step_scalar.h"
#include "aquaservo/app/supervisor_settings.h"
#include "aquaservo/app/technician_service.h"
#include "aquaservo/app/telemetry_service.h"
#include "aquaservo/core/config.h"
#include "aquaservo/core/stability.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/motion_codec.h"
#include "aquaservo/supervisor/supervisor.h"
#include "aquaservo/timing/timing_recorder.h"

namespace aquaservo::app {

/// Firmware application bound to one board. One instance per image. T
/// is the control step's scalar: float, or fixed point on a board without
/// an FPU (StepScalar<B>).
template <Board B, params::FlashDriver F = NoParamFlash, class T = StepScalar<B>>
class FirmwareApp {
 public:
  /// The loop this application runs.
  using Loop = loop::ControlLoop<B, T>;
  /// Trace capture and timing download, sized for the board (hal::memory_sizes).
  using Telemetry = BasicTelemetryService<hal::memory_sizes<B>::kTraceDepth, typename Loop::TimingRecorder>;

  /// Binds to the board; call after board.init(). The valve stays disabled.
  /// The parameter set boots from the flash (newest valid copy, else the
  /// defaults; params().source() says which); the loop is configured from
  /// it only by a host request (parameter command apply).
  explicit FirmwareApp(B& board)
      : board_(board), loop_(board),
        stamps_per_tick_(board.timestamp_hz() / hal::kTicksPerSecond), params_(flash_) {
    loop_.set_drive(false);  // the unsupervised ticks' gate: a control word opens it
    // A board that can tell why it reset records it as the first fault-
    // history entry: a watchdog reset must not look like a power-on.
    if constexpr (requires(const B& b) { { b.reset_cause() } -> std::same_as<hal::ResetCause>; })
      loop_.supervisor().record_reset(reset_code(board.reset_cause()));
    if constexpr (requires(const B& b) { { b.on_backup_clock() } -> std::same_as<bool>; })
      if (board.on_backup_clock()) loop_.supervisor().record_reset(supervisor::kBootBackupClock);
    technician_.boot(loop_);
  }

  /// The parameter service (active set, its source), for tests and the shell.
  const ParamService<F>& params() const { return params_; }

  /// The identification experiment service (its phase), for tests.
  const IdentService<Loop>& ident() const { return ident_; }

  /// The technician functions (valve test phase), for tests.
  const TechnicianService<Loop>& technician() const { return technician_; }

  /// Starts the board's own tick source when it has one.
  void start() { hardware_ticks_ = board_.start_hardware_ticks(); }

  /// One control tick, timed into timing(). Interrupt context on a real
  /// board: the supervised tick with what the master sent since the last
  /// one. In link mode: the tick the current frame asked for.
  void tick() {
    const std::uint32_t due = board_.tick_due_timestamp();
    if (unsupervised_) tick_unsupervised(due);
    else tick_supervised(due);
  }

  /// The loop's timing records (latency from tick_due_timestamp(), period,
  /// compute), in timestamp() units. read() them from the main context.
  const typename Loop::TimingRecorder& timing() const { return loop_.timing(); }

  /// Present device state (the supervisor's); main context.
  supervisor::DeviceState state() const { return loop_.supervisor().state(); }

  /// Status word as last computed by a tick, plus the link-mode bit; main context.
  std::uint16_t status_word() const {
    std::uint16_t w = ticked_ ? last_.status_word : supervisor::state_bits(state());
    if (link_mode_) w |= protocol::kStatusLinkMode;
    if (link_lost_) w |= protocol::kStatusLinkLost;
    return w;
  }

  /// The loop (setpoint, supervisor configuration and state, outputs), for
  /// status and tests; main context.
  const Loop& loop() const { return loop_; }
  /// What the next supervised tick will be told the master sent; main context.
  const loop::MasterInputs& master() const { return master_; }
  /// Trace capture and timing download (for tests); main context.
  const Telemetry& telemetry() const { return telemetry_; }
  /// The commanding frames' sequence check (frame_sequence.h); main context.
  const FrameSequence& sequence() const { return sequence_; }

  /// Drains the link: every complete frame gets exactly one reply. Main
  /// context; never blocks beyond the UART transmit of the replies. Where
  /// the host paces the ticks, also watches the link on timestamps and
  /// services the watchdog (the valve is off there on a real board).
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
    if (ident_.restore_due()) {
      board_.mask_ticks(true);
      ident_.restore(loop_);
      board_.mask_ticks(false);
    }
    if (technician_.restore_due()) {
      board_.mask_ticks(true);
      technician_.restore(loop_);
      board_.mask_ticks(false);
    }
    if (jog_.release_due()) {  // the master fell silent during a jog
      board_.mask_ticks(true);
      jog_.release(loop_, [this](float target_m) { take_move_target(target_m, false); });
      board_.mask_ticks(false);
    }
    if (!hardware_ticks_) {
      if (link_mode_) board_.service_watchdog();
      if (board_.timestamp() - last_heard_ >= link_timeout_stamps()) on_link_silence();
    }
  }

 private:
  using Status = protocol::Status;
  using Type = protocol::Type;
  using State = supervisor::DeviceState;

  void tick_unsupervised(std::uint32_t due) { loop_.tick(due); }
  [[gnu::always_inline]] void tick_supervised(std::uint32_t due) {
    if (link_lost_) master_.control_word = supervisor::ControlWord::kRequestDisabled;
    // A board that detects its own late ticks feeds the missed-tick
    // monitor and the timing record's missed count.
    if constexpr (requires(const B& b) { { b.missed_ticks() } -> std::same_as<std::uint32_t>; }) {
      master_.missed_in_row = board_.missed_ticks();
      if (master_.missed_in_row != 0) loop_.timing().add_missed(master_.missed_in_row);
    }
    last_ = loop_.tick(technician_.before_tick(ident_.before_tick(master_, loop_), loop_), due);
    ident_.after_tick(last_, loop_);
    technician_.after_tick(last_, loop_);
    jog_.tick(last_.state, loop_);
    ticked_ = true;
    // The status word is made only for a tick the trace records (the test
    // is record()'s own, folded into one).
    if (telemetry_.ring().recording()) telemetry_.record(loop_, last_, status_word());
    master_.command_received = false;
    master_.setpoint_received = false;
  }

  static constexpr std::uint8_t reset_code(hal::ResetCause c) {
    switch (c) {
      case hal::ResetCause::kWatchdog: return supervisor::kResetWatchdog;
      case hal::ResetCause::kBrownOut: return supervisor::kResetBrownOut;
      case hal::ResetCause::kPowerOn: return supervisor::kResetPowerOn;
      case hal::ResetCause::kOther: break;
    }
    return supervisor::kResetOther;
  }

  bool running() const { return loop_.fault() != loop::Fault::kNotConfigured; }
  // True while a tick could drive the valve.
  bool driving() const {
    return unsupervised_ ? loop_.drive() && running()
                         : supervisor::drives_valve(state()) || state() == State::kFaultReaction;
  }
  std::uint8_t state_byte() const { return static_cast<std::uint8_t>(state()); }

  std::uint32_t link_timeout_stamps() const {
    const auto& mc = loop_.supervisor().config().monitors[static_cast<std::size_t>(
        supervisor::Monitor::kLinkTimeout)];
    return static_cast<std::uint32_t>(mc.debounce_ticks) * stamps_per_tick_;
  }

  // Link mode, host silent for the link timeout: no tick will come, not
  // for the supervisor's link monitor and not to hold a position with. An
  // unsupervised drive goes off at once. A supervised one gets one tick
  // with the request lowered (the valve off, centred) and the link is
  // latched lost: ticks keep the request lowered until the master resets
  // (fault-reset bit with the request lowered), as after a fault. (Missed
  // ticks are not replayed: on a frozen sample they would trip other
  // monitors with the wrong cause.)
  void on_link_silence() {
    last_heard_ = board_.timestamp();  // once per timeout, not every poll
    if (unsupervised_) {
      if (loop_.drive()) loop_.drive_safe_now();
      return;
    }
    if (!link_mode_ || !driving()) return;
    link_lost_ = true;
    master_.command_received = false;
    master_.setpoint_received = false;
    aquaservo_on_tick();
  }

  // The master's control word, as the lost link lowers it until a reset.
  void take_control_word(std::uint16_t word) {
    if (link_lost_ && (word & supervisor::ControlWord::kFaultReset) != 0 &&
        supervisor::requested_state(word) == State::kDisabled)
      link_lost_ = false;
    master_.control_word = word;
  }

  void handle(const protocol::Frame& raw) {
    // Fresh frames only (frame_sequence.h): a stale or unnumbered
    // commanding frame is refused before anything looks at it.
    protocol::Frame f = raw;
    const SequenceVerdict sv = sequence_.check(f);
    if (sv == SequenceVerdict::kStale) return reply_status(f.type, protocol::kStaleFrame, 0);
    if (sv == SequenceVerdict::kMissing) return reply_status(f.type, Status::kBadFrame, 0);
    if (ParamService<F>::handles(f.type)) return on_param(f);
    if (Telemetry::handles(f.type)) return telemetry_.handle(f, board_, loop_.timing());
    if (IdentService<Loop>::handles(f.type)) return on_ident(f);
    if (TechnicianService<Loop>::handles(f.type)) return on_technician(f);
    if (JogService<Loop>::handles(f.type)) return on_jog(f);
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
    namespace d = protocol::device;
    // The motion messages have their own codec (motion_codec.h), outside Type.
    if (t == protocol::kMoveToType) return on_move_to(f);
    if (t == protocol::kBenchMotionType) return on_bench_motion(f);
    if (t == d::kLinkMode) return on_link_mode(f);
    if (t == d::kControl) return on_control(f);
    if (t == d::kHeartbeat) return on_heartbeat(f);
    if (t == d::kTick) return on_tick_frame(f);
    if (t == d::kMonitorSet) return on_monitor_set(f);
    if (t == d::kMonitorGet) return on_monitor_get(f);
    if (t == d::kFaultRead) return on_fault_read(f);
    if (t == d::kFaultClear) return on_fault_clear(f);
    if (t == protocol::kPlantSideType)
      return send(protocol::encode(take_plant_side(board_, f, link_mode_ && !unsupervised_)));
    if (t == protocol::kSupervisorSettingsType)
      return send(protocol::encode(take_supervisor_settings(board_, loop_, f)));
    reply_status(f.type, Status::kUnknownType, 0);
  }

  // A version-1 host: its hello gets a version-1 hello reply naming this
  // version, which the old host reports as a version mismatch; anything
  // else of version 1 is refused. Nothing changes here either way.
  void refuse_legacy(const protocol::Frame& f) {
    if (f.type == static_cast<std::uint8_t>(Type::kHello) && f.length == 0) {
      // The version-1 layout: without the sequence fields (frame_sequence.h).
      const protocol::Wire w = protocol::encode(hello_reply());
      return send(protocol::encode_frame(w.bytes[2], w.bytes + protocol::kHeaderBytes,
                                         w.bytes[3] - 2 * sizeof(std::uint32_t), protocol::kLegacyVersion));
    }
    send(protocol::reframed(
        protocol::encode(protocol::StatusReply{static_cast<Type>(f.type), protocol::kBadVersion,
                                               protocol::kVersion}),
        protocol::kLegacyVersion));
  }

  // The master was heard: an accepted command, setpoint, tick or heartbeat.
  void heard() {
    last_heard_ = board_.timestamp();
    master_.command_received = true;
  }

  protocol::HelloReply hello_reply() const {
    return {protocol::kVersion, board_.board_id(), board_.timestamp_hz(), board_.position_scale(),
            board_.valve_scale(), sequence_.last(), sequence_.refused()};
  }

  void on_hello(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    send(protocol::encode(hello_reply()));
  }

  // Only while the valve is not driven. A real board running its own
  // ticks is not reconfigured at all: computing the gains takes
  // milliseconds of soft double arithmetic, longer than a tick and than
  // its watchdog's timeout.
  void on_config(const protocol::Frame& f) {
    core::ControllerConfig cfg{};
    if (!protocol::decode(f, cfg)) return reply_status(f.type, Status::kBadFrame, 0);
    if (driving() || (hardware_ticks_ && running()))
      return reply_status(f.type, Status::kBusy, state_byte());
    board_.mask_ticks(true);
    core::ConfigError err = core::validate_design(cfg);  // range, then nominal stability
    if (err == core::ConfigError::kOk) err = loop_.configure(cfg);
    board_.mask_ticks(false);
    if (err != core::ConfigError::kOk)
      return reply_status(f.type, Status::kBadConfig, static_cast<std::uint8_t>(err));
    reply_status(f.type, Status::kOk, 0);
  }

  // Explicit, and only while the valve is not driven.
  void on_link_mode(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    if (driving()) return reply_status(f.type, protocol::kBadState, state_byte());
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

  // Link mode only: the unsupervised tick of the paper's runs.
  void on_sample(const protocol::Frame& f) {
    protocol::Sample s{};
    if (!protocol::decode(f, s)) return reply_status(f.type, Status::kBadFrame, 0);
    if (!link_mode_ || supervised_session_ ||
        (!unsupervised_ && loop_.supervisor().state() != State::kInit &&
         loop_.supervisor().state() != State::kDisabled))
      return reply_status(f.type, protocol::kBadState, state_byte());
    heard();
    unsupervised_ = true;
    board_.inject_sample(s.sensors);
    aquaservo_on_tick();
    const core::Command<T>& c = loop_.last_command();
    send(protocol::encode(protocol::CommandReply{
        s.seq, loop_.last_valve_code(),
        {as_float(c.estimate(0, 0)), as_float(c.estimate(1, 0)), as_float(c.estimate(2, 0))},
        static_cast<std::uint8_t>(loop_.fault()), loop_.last_compute()}));
  }

  // Link mode only: one supervised tick with the master's side in the frame.
  void on_tick_frame(const protocol::Frame& f) {
    protocol::Tick t{};
    if (!protocol::decode(f, t)) return reply_status(f.type, Status::kBadFrame, 0);
    if (!link_mode_ || unsupervised_) return reply_status(f.type, protocol::kBadState, state_byte());
    supervised_session_ = true;  // no sample frame switches this session now
    last_heard_ = board_.timestamp();
    take_control_word(t.control_word);
    master_.command_received = t.command_received;
    // A target a request planned since the last tick (a move, a jog) stays
    // pending unless the frame brings a setpoint of its own.
    if (t.setpoint_received || !master_.setpoint_received) {
      master_.setpoint_received = t.setpoint_received;
      master_.setpoint_m = t.setpoint_m;
    }
    board_.inject_sample(t.sensors);
    aquaservo_on_tick();
    const core::Command<T>& c = loop_.last_command();
    send(protocol::encode(protocol::TickReply{
        t.seq, loop_.last_valve_code(), loop_.valve_enabled(),
        {as_float(c.estimate(0, 0)), as_float(c.estimate(1, 0)), as_float(c.estimate(2, 0))}, last_.setpoint_m,
        status_word(), last_.fault_taken, loop_.last_compute()}));
  }

  // Taken by the next tick. The watchdog runs before the valve can first
  // be enabled on a board with its own ticks. For the unsupervised ticks
  // the request is the gate itself: DISABLED off, HOLD or ACTIVE on.
  void on_control(const protocol::Frame& f) {
    protocol::Control c{};
    if (!protocol::decode(f, c)) return reply_status(f.type, Status::kBadFrame, 0);
    const bool asks_drive = supervisor::requested_state(c.word) != State::kDisabled;
    if (asks_drive && !hardware_ticks_ && !link_mode_)  // no tick would ever come
      return reply_status(f.type, protocol::kBadState, state_byte());
    if (asks_drive && hardware_ticks_) board_.start_watchdog();
    board_.mask_ticks(true);
    heard();
    take_control_word(c.word);
    loop_.set_drive(asks_drive);
    board_.mask_ticks(false);
    send(protocol::encode(device_status()));
  }

  void on_heartbeat(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    board_.mask_ticks(true);
    heard();
    board_.mask_ticks(false);
    send(protocol::encode(device_status()));
  }

  // Taken by the next tick; the supervisor acknowledges it in the status
  // word (ACTIVE and inside the soft limits) or refuses it (limit bit).
  // Outside the axis's stroke (its parameter set's) it is refused here already.
  void on_setpoint(const protocol::Frame& f) {
    protocol::Setpoint s{};
    if (!protocol::decode(f, s)) return reply_status(f.type, Status::kBadFrame, 0);
    if (!core::in_range(s.setpoint_m, loop_.axis().stroke_min_m, loop_.axis().stroke_max_m))
      return reply_status(f.type, Status::kBadValue, 0);
    if (unsupervised_ || state() != State::kActive)
      return reply_status(f.type, protocol::kBadState, state_byte());
    board_.mask_ticks(true);
    heard();
    master_.setpoint_received = true;
    master_.setpoint_m = s.setpoint_m;
    board_.mask_ticks(false);
    reply_status(f.type, Status::kOk, 0);
  }

  // The setpoint's profiled form. Unsupervised (link-mode kSample ticks,
  // before or during them, as the paper's runs): the loop plans and follows
  // the move. Supervised: in ACTIVE only, like the setpoint; the target is
  // the master's setpoint the supervisor checks and acknowledges, and the
  // loop follows the profile while the supervisor drives on that target.
  // Planning takes ~40 profile evaluations: done here, in the main
  // context, with the tick masked so it never sees half a plan.
  void on_move_to(const protocol::Frame& f) {
    protocol::MoveTo m{};
    if (!protocol::decode(f, m)) return reply_status(f.type, Status::kBadFrame, 0);
    const bool unsupervised =
        link_mode_ && !supervised_session_ &&
        (unsupervised_ || loop_.supervisor().state() == State::kInit ||
         loop_.supervisor().state() == State::kDisabled);
    if (!unsupervised && state() != State::kActive)
      return reply_status(f.type, protocol::kBadState, state_byte());
    board_.mask_ticks(true);
    const bool ok = loop_.move_to(m.target_m, m.limits);
    if (ok && !unsupervised) {
      heard();
      master_.setpoint_received = true;
      master_.setpoint_m = m.target_m;
    }
    board_.mask_ticks(false);
    reply_status(f.type, ok ? Status::kOk : Status::kBadValue, 0);
  }

  void on_monitor_set(const protocol::Frame& f) {
    protocol::MonitorWire m{};
    if (!protocol::decode(f, m)) return reply_status(f.type, Status::kBadFrame, 0);
    supervisor::SupervisorConfig cfg = loop_.supervisor().config();
    cfg.monitors[static_cast<std::size_t>(m.monitor)] = {m.enabled, m.threshold, m.debounce_ticks,
                                                         m.reaction};
    const supervisor::SupervisorConfigCheck chk = supervisor::validate(cfg);
    if (chk.error != supervisor::SupervisorConfigError::kOk)
      return reply_status(f.type, Status::kBadValue, static_cast<std::uint8_t>(chk.error));
    board_.mask_ticks(true);
    const bool ok = loop_.supervisor().configure(cfg);  // refused while the valve is driven
    board_.mask_ticks(false);
    reply_status(f.type, ok ? Status::kOk : protocol::kBadState, ok ? 0 : state_byte());
  }

  void on_monitor_get(const protocol::Frame& f) {
    protocol::MonitorGet g{};
    if (!protocol::decode(f, g)) return reply_status(f.type, Status::kBadFrame, 0);
    const supervisor::MonitorConfig& c =
        loop_.supervisor().config().monitors[static_cast<std::size_t>(g.monitor)];
    send(protocol::encode(
        protocol::MonitorWire{g.monitor, c.enabled, c.reaction, c.threshold, c.debounce_ticks}, true));
  }

  void on_fault_read(const protocol::Frame& f) {
    protocol::FaultRead r{};
    if (!protocol::decode(f, r)) return reply_status(f.type, Status::kBadFrame, 0);
    board_.mask_ticks(true);
    const supervisor::FaultHistory& h = loop_.supervisor().history();
    const supervisor::FaultRecord e = h.at(r.index);
    const protocol::FaultReply reply{r.index, static_cast<std::uint8_t>(h.size()), h.total(),
                                     e.code, e.tick, e.value};
    board_.mask_ticks(false);
    send(protocol::encode(reply));
  }

  void on_fault_clear(const protocol::Frame& f) {
    if (f.length != 0) return reply_status(f.type, Status::kBadFrame, 0);
    board_.mask_ticks(true);
    loop_.supervisor().clear_history();
    board_.mask_ticks(false);
    reply_status(f.type, Status::kOk, 0);
  }

  protocol::DeviceStatus device_status() const {
    return {status_word(), loop_.supervised_ticks(), loop_.setpoint(),
            as_float(loop_.last_measurement().position_m), loop_.last_valve_code(),
            static_cast<std::uint8_t>(loop_.supervisor().history().size())};
  }

  // The bench owns the CPU: only while the valve is not driven, with the
  // tick interrupt masked so it does not count towards the steps.
  void on_bench(const protocol::Frame& f) {
    protocol::Bench b{};
    if (!protocol::decode(f, b)) return reply_status(f.type, Status::kBadFrame, 0);
    bench(f.type, b, [this](const protocol::Bench& req) { return run_bench<T>(req, board_); });
  }

  void on_bench_motion(const protocol::Frame& f) {
    protocol::BenchMotion b{};
    if (!protocol::decode(f, b)) return reply_status(f.type, Status::kBadFrame, 0);
    bench(f.type, b.bench,
          [this](const protocol::Bench& req) { return run_bench_motion<T>(req, board_); });
  }

  // The bench owns the CPU: only while the valve cannot be driven, with
  // the tick interrupt masked so it does not count towards the steps.
  template <class Run>
  void bench(std::uint8_t type, const protocol::Bench& b, Run run) {
    if (!core::valid(b.estimator) || b.iterations == 0 ||
        b.iterations > protocol::kMaxBenchIterations)
      return reply_status(type, Status::kBadValue, 0);
    if (driving() || master_requests_drive())
      return reply_status(type, Status::kBusy, state_byte());
    board_.mask_ticks(true);
    const protocol::BenchReply r = run(b);
    board_.mask_ticks(false);
    send(protocol::encode(r));
  }

  // A drive request pending for the next tick counts as driving.
  bool master_requests_drive() const {
    return !unsupervised_ &&
           supervisor::requested_state(master_.control_word) != State::kDisabled &&
           state() == State::kDisabled;
  }

  // Parameter requests. Gains are designed on the board only where
  // on_config() may configure: the valve is not driven, no drive request
  // is pending, and no board-timed tick runs a configured loop. A store
  // needs the valve off (DISABLED, nothing pending): the flash erase
  // stalls every fetch from flash, so the tick is masked for the store's
  // duration (an erase of up to 0.5 s on the STM32F4; the board's flash
  // driver reloads the watchdog from RAM meanwhile) and its missed ticks
  // are not counted: they are ours, as in any masked section.
  void on_param(const protocol::Frame& f) {
    const bool off = !driving() && !master_requests_drive();
    const bool may_design = off && !(hardware_ticks_ && running());
    const auto configure = [this](const params::Applied& a) {
      board_.mask_ticks(true);
      const core::ConfigError err = loop_.configure(a.config, a.gains, a.axis);
      board_.mask_ticks(false);
      return err == core::ConfigError::kOk;
    };
    send(params_.handle(f, may_design, off, configure, [this](bool begin) { board_.mask_ticks(begin); }));
  }

  // Identification: a start only where a drive request would be taken by
  // supervised ticks, never while one is pending or the link is lost.
  void on_ident(const protocol::Frame& f) {
    board_.mask_ticks(true);
    const protocol::Wire w =
        ident_.handle(f, loop_, !unsupervised_ && !link_lost_ && !master_requests_drive() && !technician_.busy());
    board_.mask_ticks(false);
    send(w);
  }

  // Jog: ACTIVE only, no experiment or test armed; its moves' targets
  // reach the supervisor as the master's setpoint, as a move's do, and a
  // jog frame counts as the master heard (a release frame too). The
  // deadman is half the link monitor's timeout: a silent master's jog stops
  // with the profile's deceleration before the link monitor reacts.
  void on_jog(const protocol::Frame& f) {
    board_.mask_ticks(true);
    const protocol::Wire w = jog_.handle(f, loop_, !unsupervised_ && !link_lost_ && !ident_.busy() && !technician_.busy(),
                                         link_timeout_stamps() / stamps_per_tick_ / 2,
                                         [this](float target_m) { take_move_target(target_m, true); });
    board_.mask_ticks(false);
    send(w);
  }

  // A planned move's target as the master's setpoint; heard: the master spoke.
  void take_move_target(float target_m, bool heard_now) {
    if (heard_now) heard();
    master_.setpoint_received = true;
    master_.setpoint_m = target_m;
  }

  // Technician functions: a valve test starts under the same conditions
  // as an identification experiment, and not while one is armed.
  void on_technician(const protocol::Frame& f) {
    board_.mask_ticks(true);
    const protocol::Wire w =
        technician_.handle(f, loop_, !unsupervised_ && !link_lost_ && !master_requests_drive() && !ident_.busy());
    board_.mask_ticks(false);
    send(w);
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
  Loop loop_;
  F flash_{};
  protocol::FrameParser parser_{};
  std::uint32_t stamps_per_tick_;
  loop::MasterInputs master_{supervisor::ControlWord::kRequestDisabled, false, false, 0.0f, 0};
  supervisor::TickOutputs last_{};
  std::uint32_t last_heard_ = 0;  // timestamp() of the master's last accepted frame
  bool hardware_ticks_ = false;
  bool link_mode_ = false;
  bool unsupervised_ = false;  // link mode with kSample ticks (the paper's runs)
  bool ticked_ = false;        // last_ holds a supervised tick's outputs
  bool link_lost_ = false;     // link mode: the host fell silent; reset to clear
  bool supervised_session_ = false;  // link mode: a supervised tick frame ran; samples refused
  FrameSequence sequence_{};   // fresh commanding frames only (frame_sequence.h)
  ParamService<F> params_;     // after flash_: it boots from it
  Telemetry telemetry_{};  // trace capture, timing download
  IdentService<Loop> ident_{};  // the identification experiment
  TechnicianService<Loop> technician_{};  // valve test, fault context
  JogService<Loop> jog_{};                // jog with its deadman
};

}  // namespace aquaservo::app
