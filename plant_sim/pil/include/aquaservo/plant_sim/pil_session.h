// The host end of the link protocol (firmware/protocol): one request, one
// reply, each bounded by a timeout, so a target that stops answering is a
// clear error instead of a hang. Host-only.
#pragma once

#include <cstdint>
#include <string>

#include "aquaservo/core/config.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/plant_sim/pil_link.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/ident_codec.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/motion_codec.h"
#include "aquaservo/protocol/param_codec.h"
#include "aquaservo/protocol/frame_sequence.h"
#include "aquaservo/protocol/plant_side_codec.h"
#include "aquaservo/protocol/supervisor_settings_codec.h"

namespace aquaservo::plant_sim {

/// Request/response client over a SerialLink (not owned). Every call
/// returns false with a one-line reason in error() on timeout, link loss,
/// a malformed reply or a refusal by the target.
class PilSession {
 public:
  /// reply_timeout_ms bounds each reply; the first hello may take longer
  /// (QEMU notices a pty client only about once a second), see hello().
  PilSession(SerialLink& link, int reply_timeout_ms) : link_(link), timeout_ms_(reply_timeout_ms) {}

  /// Repeats hello every 250 ms until the target answers or connect_ms pass.
  /// The reply is checked (pil_checks.h): a target that reports impossible
  /// scalings is refused, and sample()/observe() fail until a hello passed.
  bool hello(protocol::HelloReply& out, int connect_ms);
  /// Sends the configuration; true when the target validated and applied it.
  bool configure(const core::ControllerConfig& cfg);
  /// Asks the target to take its ticks from host samples (link mode).
  bool link_mode();
  /// New setpoint, metres (the target accepts it in ACTIVE only).
  bool setpoint(float r_m);
  /// Sends a control word (supervisor::ControlWord bits); out is the
  /// device status (the word takes effect at the next tick).
  bool control(std::uint16_t word, protocol::DeviceStatus& out);
  /// Heartbeat; out is the device status.
  bool heartbeat(protocol::DeviceStatus& out);
  /// Link mode: one supervised tick; out is what it decided, checked
  /// against the board's DAC.
  bool tick(const protocol::Tick& t, protocol::TickReply& out);
  /// Forwards one frame as received from another master and returns the
  /// first frame the target sends back, whatever its type (the virtual
  /// axis's relay for `--image`: every request gets exactly one reply).
  bool relay(const protocol::Frame& request, protocol::Frame& reply, int timeout_ms);
  /// The plant side of the next tick (DAC read-back, compute stall): PIL
  /// fault injection; true when the target accepted it.
  bool plant_side(const protocol::PlantSide& p);
  /// Sets the supervisor-wide settings (soft limits, innovation scale,
  /// sensor noise); true when the target accepted them.
  bool supervisor_settings(const protocol::SupervisorSettings& s);
  /// Configures one monitor; true when the target accepted it.
  bool monitor_set(const protocol::MonitorWire& m);
  /// Reads one monitor's configuration back.
  bool monitor_get(supervisor::Monitor id, protocol::MonitorWire& out);
  /// Reads fault history entry index (0 = newest).
  bool fault_read(std::uint8_t index, protocol::FaultReply& out);
  /// Clears the target's fault history.
  bool fault_clear();
  /// One tick: sends the sample, returns the command computed from it,
  /// checked against the board's DAC (a code outside it ends the session).
  bool sample(std::uint32_t seq, const hal::SensorSample& s, protocol::CommandReply& out);
  /// Starts a profiled move on the target; true when it accepted it.
  bool move_to(const protocol::MoveTo& m);
  /// Times `iterations` profiled steps (generator + feedforward) on the target.
  bool bench_motion(core::Estimator e, std::uint32_t iterations, protocol::BenchReply& out,
                    int timeout_ms);
  /// Reads back the board's valve outputs (code, enable line, refreshes).
  bool observe(protocol::ObserveReply& out);
  /// Times `iterations` control steps of one estimator on the target.
  bool bench(core::Estimator e, std::uint32_t iterations, protocol::BenchReply& out,
             int timeout_ms);

  /// Stages one parameter field on the target; out is the target's verdict.
  bool param_set(std::uint8_t field, double value, protocol::ParamReply& out);
  /// Acts on the target's parameter set (apply, store, load, revert, defaults).
  bool param_command(protocol::ParamOp op, protocol::ParamReply& out, int timeout_ms);
  /// Reads one parameter field back (staged and active value, source).
  bool param_get(std::uint8_t field, protocol::ParamValue& out);

  /// Arms the identification experiment (ident_codec.h); a refusal names
  /// the reason (pil_session_ident.cc).
  bool ident_start(const protocol::IdentStart& s);
  /// Aborts the target's identification experiment.
  bool ident_abort();
  /// Reads where the target's identification experiment stands.
  bool ident_get(protocol::IdentReply& out);

  /// Reason of the last failure.
  const std::string& error() const { return error_; }
  /// The last failure was an awaited frame that did not arrive in time
  /// (the link is still up, so the request may be repeated).
  bool timed_out() const;
  /// Longest wait for an awaited frame so far, ms (link diagnostics).
  int slowest_reply_ms() const { return slowest_reply_ms_; }
  /// Restarts slowest_reply_ms() (e.g. after the connection's hello).
  void reset_slowest_reply() { slowest_reply_ms_ = 0; }

  /// For the clients of other message groups (telemetry_client.h): send
  /// one frame; await a frame of type want (a kStatus refusal fails it);
  /// send and expect kStatus kOk; record a failure. Errors as above.
  bool send_frame(const protocol::Wire& w) { return send(w); }
  bool await_frame(protocol::Type want, protocol::Frame& out, int timeout_ms) {
    return await(want, out, timeout_ms);
  }
  bool request_status(const protocol::Wire& w, const char* what) { return request_ok(w, what); }
  bool refuse(std::string why) { return fail(std::move(why)); }
  /// The bound of each reply, ms.
  int reply_timeout_ms() const { return timeout_ms_; }

 private:
  bool send(const protocol::Wire& w);
  // Sends w and expects a kStatus kOk; what names the request in errors.
  bool request_ok(const protocol::Wire& w, const char* what);
  // Sends w and expects a checked device status reply.
  bool device_reply(const protocol::Wire& w, protocol::DeviceStatus& out);
  // Waits for a frame of type `want`; stale frames of other types are
  // dropped, a kStatus refusal ends the wait with an error.
  bool await(protocol::Type want, protocol::Frame& out, int timeout_ms);
  bool fail(std::string why);
  // Sends w and awaits a bench reply.
  bool bench_request(const protocol::Wire& w, protocol::BenchReply& out, int timeout_ms);

  SerialLink& link_;
  int timeout_ms_;
  protocol::FrameParser parser_{};
  std::string error_;
  hal::DacScale dac_{};    // the checked hello's DAC, for checking replies
  bool hello_ok_ = false;  // a hello passed check_hello()
  // Fresh frames only (protocol/frame_sequence.h): the number the next
  // commanding frame carries; set from the hello reply's last_sequence.
  std::uint32_t next_sequence_ = 1;
  int slowest_reply_ms_ = 0;  // see slowest_reply_ms()
};

/// Text for a status code, for error messages.
const char* status_name(protocol::Status s);

}  // namespace aquaservo::plant_sim
