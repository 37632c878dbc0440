#include "aquaservo/plant_sim/pil_session.h"

#include "aquaservo/plant_sim/pil_checks.h"
#include "aquaservo/protocol/telemetry_messages.h"
#include "aquaservo/supervisor/fault_history.h"

#include <chrono>
#include <cstdio>

namespace aquaservo::plant_sim {

namespace {

const char* type_name(protocol::Type t) {
  namespace d = protocol::device;
  if (t == d::kLinkMode) return "link mode";
  if (t == d::kControl) return "control";
  if (t == d::kHeartbeat) return "heartbeat";
  if (t == d::kMonitorSet) return "monitor set";
  if (t == d::kMonitorGet) return "monitor get";
  if (t == d::kStatusReply) return "device status";
  if (t == d::kMonitorReply) return "monitor reply";
  if (t == d::kFaultRead) return "fault read";
  if (t == d::kFaultClear) return "fault clear";
  if (t == d::kFaultReply) return "fault reply";
  if (t == d::kTick) return "tick";
  if (t == d::kTickReply) return "tick reply";
  namespace tl = protocol::telemetry;
  if (t == tl::kTraceArm) return "trace arm";
  if (t == tl::kTraceTrigger) return "trace trigger";
  if (t == tl::kTraceInfo || t == tl::kTraceInfoReply) return "trace info";
  if (t == tl::kTraceRead) return "trace read";
  if (t == tl::kTraceRecord) return "trace record";
  if (t == tl::kTimingSnapshot || t == tl::kTimingSummary) return "timing snapshot";
  if (t == tl::kTimingRead || t == tl::kTimingBins) return "timing bins";
  switch (t) {
    case protocol::Type::kHello: return "hello";
    case protocol::Type::kConfig: return "config";
    case protocol::Type::kSample: return "sample";
    case protocol::Type::kSetpoint: return "setpoint";
    case protocol::Type::kBench: return "bench";
    case protocol::Type::kObserve: return "observe";
    case protocol::Type::kObserveReply: return "observe reply";
    case protocol::Type::kStatus: return "status";
    case protocol::Type::kHelloReply: return "hello reply";
    case protocol::Type::kCommand: return "command";
    case protocol::Type::kBenchReply: return "bench reply";
  }
  if (t == protocol::kMoveToType) return "move-to";
  if (t == protocol::kPlantSideType) return "plant side";
  if (t == protocol::kSupervisorSettingsType) return "supervisor settings";
  if (t == protocol::kBenchMotionType) return "motion bench";
  if (t == protocol::ident_msg::kStart) return "identification start";
  if (t == protocol::ident_msg::kAbort) return "identification abort";
  if (t == protocol::ident_msg::kGet) return "identification get";
  if (t == protocol::ident_msg::kReply) return "identification reply";
  return "unknown";
}

}  // namespace

const char* status_name(protocol::Status s) {
  if (s == protocol::kBadState) return "not allowed in the device's present state";
  if (s == protocol::kBadVersion) return "frame of another protocol version";
  if (s == protocol::kStaleFrame) return "stale frame (duplicate, old or out-of-order sequence number)";
  switch (s) {
    case protocol::Status::kOk: return "ok";
    case protocol::Status::kBadConfig: return "configuration rejected";
    case protocol::Status::kBadFrame: return "malformed frame";
    case protocol::Status::kUnknownType: return "unknown message type";
    case protocol::Status::kBusy: return "busy (board is running its own loop)";
    case protocol::Status::kBadValue: return "value out of range";
  }
  return "unknown status";
}

bool PilSession::fail(std::string why) {
  error_ = std::move(why);
  return false;
}

// Every commanding frame leaves with the session's next sequence number
// (protocol/frame_sequence.h); reads go as they are.
bool PilSession::send(const protocol::Wire& w) {
  const bool numbered = w.size >= protocol::kHeaderBytes && protocol::sequenced(w.bytes[2]);
  const protocol::Wire out = numbered ? protocol::with_sequence(w, next_sequence_) : w;
  if (out.size == 0) return fail("frame too long for its sequence number");
  if (!link_.write_all(out.bytes, out.size)) return fail("target link write failed");
  if (numbered) ++next_sequence_;
  return true;
}

bool PilSession::await(protocol::Type want, protocol::Frame& out, int timeout_ms) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::milliseconds(timeout_ms);
  std::uint8_t buf[256];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) break;
    const long n = link_.read_some(buf, sizeof buf, static_cast<int>(left));
    if (n < 0) return fail("target link closed while waiting for a " +
                           std::string(type_name(want)) + " frame");
    for (long i = 0; i < n; ++i) {
      if (parser_.push(buf[i]) != protocol::ParseResult::kFrame) continue;
      const protocol::Frame& f = parser_.frame();
      if (f.version != protocol::kVersion) {
        // A version-1 target answers a version-2 frame with a version-1
        // refusal (or, for a hello, a hello reply naming version 1).
        return fail("target speaks link protocol version " + std::to_string(f.version) +
                    ", this host speaks " + std::to_string(protocol::kVersion) +
                    ": flash an image built from this tree");
      }
      if (f.type == static_cast<std::uint8_t>(want)) {
        out = f;
        const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
        if (waited.count() > slowest_reply_ms_) slowest_reply_ms_ = static_cast<int>(waited.count());
        return true;
      }
      protocol::StatusReply st{};
      if (protocol::decode(f, st) && want != protocol::Type::kStatus) {
        char line[160];
        std::snprintf(line, sizeof line, "target refused the %s request: %s (detail %u)",
                      type_name(st.request), status_name(st.status),
                      static_cast<unsigned>(st.detail));
        return fail(line);
      }
      // Anything else is stale (e.g. a second reply to a repeated hello).
    }
  }
  char line[160];
  std::snprintf(line, sizeof line, "target did not send a %s frame within %d ms", type_name(want),
                timeout_ms);
  return fail(line);
}

bool PilSession::relay(const protocol::Frame& request, protocol::Frame& reply, int timeout_ms) {
  if (!send(protocol::encode_frame(request.type, request.payload, request.length, request.version))) return false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  std::uint8_t byte = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now()).count();
    const long n = link_.read_some(&byte, 1, static_cast<int>(left > 0 ? left : 1));
    if (n < 0) return fail("target link closed while relaying a request");
    if (n == 1 && parser_.push(byte) == protocol::ParseResult::kFrame) {
      reply = parser_.frame();
      return true;
    }
  }
  return fail("target did not answer a relayed request in time");
}

bool PilSession::timed_out() const {
  return error_.rfind("target did not send", 0) == 0;  // await()'s line for a missed deadline
}

bool PilSession::hello(protocol::HelloReply& out, int connect_ms) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::milliseconds(connect_ms);
  protocol::Frame f{};
  while (Clock::now() < deadline) {
    if (!send(protocol::encode(protocol::Hello{}))) return false;
    if (await(protocol::Type::kHelloReply, f, 250)) {
      if (!protocol::decode(f, out)) return fail("malformed hello reply from the target");
      if (out.protocol_version != protocol::kVersion)
        return fail("target speaks link protocol version " +
                    std::to_string(out.protocol_version) + ", this host speaks " +
                    std::to_string(protocol::kVersion));
      std::string why;
      if (!check_hello(out, why)) return fail(why + "; session refused");
      dac_ = out.dac;
      hello_ok_ = true;
      next_sequence_ = out.last_sequence + 1;  // continue where the target's count stands
      return true;
    }
    if (!timed_out()) return false;  // a real failure
  }
  return fail("target did not answer hello within " + std::to_string(connect_ms) + " ms");
}

bool PilSession::request_ok(const protocol::Wire& w, const char* what) {
  if (!send(w)) return false;
  protocol::Frame f{};
  if (!await(protocol::Type::kStatus, f, timeout_ms_)) return false;
  protocol::StatusReply st{};
  if (!protocol::decode(f, st)) return fail(std::string("malformed status reply to ") + what);
  if (st.status != protocol::Status::kOk) {
    char line[200];
    std::snprintf(line, sizeof line, "target rejected the %s: %s (detail %u)", what,
                  status_name(st.status), static_cast<unsigned>(st.detail));
    return fail(line);
  }
  return true;
}

bool PilSession::configure(const core::ControllerConfig& cfg) {
  return request_ok(protocol::encode(cfg), "configuration");
}

bool PilSession::move_to(const protocol::MoveTo& m) {
  return request_ok(protocol::encode(m), "move");
}

bool PilSession::link_mode() {
  return request_ok(protocol::encode_empty(protocol::device::kLinkMode), "link mode request");
}

bool PilSession::setpoint(float r_m) {
  return request_ok(protocol::encode(protocol::Setpoint{r_m}), "setpoint");
}

bool PilSession::plant_side(const protocol::PlantSide& p) {
  return request_ok(protocol::encode(p), "plant side");
}

bool PilSession::supervisor_settings(const protocol::SupervisorSettings& s) {
  return request_ok(protocol::encode(s), "supervisor settings");
}

bool PilSession::monitor_set(const protocol::MonitorWire& m) {
  return request_ok(protocol::encode(m), "monitor configuration");
}

bool PilSession::monitor_get(supervisor::Monitor id, protocol::MonitorWire& out) {
  if (!send(protocol::encode(protocol::MonitorGet{id}))) return false;
  protocol::Frame f{};
  if (!await(protocol::device::kMonitorReply, f, timeout_ms_)) return false;
  if (!protocol::decode(f, out, true)) return fail("malformed monitor reply");
  return true;
}

bool PilSession::fault_read(std::uint8_t index, protocol::FaultReply& out) {
  if (!send(protocol::encode(protocol::FaultRead{index}))) return false;
  protocol::Frame f{};
  if (!await(protocol::device::kFaultReply, f, timeout_ms_)) return false;
  if (!protocol::decode(f, out)) return fail("malformed fault history reply");
  if (out.index != index || out.size > supervisor::FaultHistory::kDepth)
    return fail("target sent fault history entry " + std::to_string(out.index) + " of " +
                std::to_string(out.size) + " for entry " + std::to_string(index) +
                "; session refused");
  return true;
}

bool PilSession::fault_clear() {
  return request_ok(protocol::encode_empty(protocol::device::kFaultClear), "fault history clear");
}

namespace {
bool known_state(std::uint16_t status_word) {
  return supervisor::valid(static_cast<supervisor::DeviceState>(
      status_word & supervisor::StatusWord::kStateMask));
}
}  // namespace

bool PilSession::device_reply(const protocol::Wire& w, protocol::DeviceStatus& out) {
  if (!send(w)) return false;
  protocol::Frame f{};
  if (!await(protocol::device::kStatusReply, f, timeout_ms_)) return false;
  if (!protocol::decode(f, out)) return fail("malformed device status reply");
  if (!known_state(out.status_word))
    return fail("target reports unknown device state " +
                std::to_string(out.status_word & supervisor::StatusWord::kStateMask) +
                "; session refused");
  return true;
}

bool PilSession::control(std::uint16_t word, protocol::DeviceStatus& out) {
  return device_reply(protocol::encode(protocol::Control{word}), out);
}

bool PilSession::heartbeat(protocol::DeviceStatus& out) {
  return device_reply(protocol::encode_empty(protocol::device::kHeartbeat), out);
}

bool PilSession::tick(const protocol::Tick& t, protocol::TickReply& out) {
  if (!send(protocol::encode(t))) return false;
  protocol::Frame f{};
  if (!await(protocol::device::kTickReply, f, timeout_ms_)) return false;
  // The decoder refuses an unknown fault code too.
  if (!protocol::decode(f, out)) return fail("malformed tick reply; session refused");
  if (out.seq != t.seq)
    return fail("tick reply for tick " + std::to_string(out.seq) + " while waiting for tick " +
                std::to_string(t.seq));
  std::string why;
  if (!hello_ok_) return fail("tick reply before a checked hello");
  const protocol::CommandReply as_command{out.seq, out.valve_code,
                                          {out.estimate[0], out.estimate[1], out.estimate[2]}, 0, 0};
  if (!check_command(as_command, dac_, why)) return fail(why + "; session refused");
  if (!known_state(out.status_word))
    return fail("target reports unknown device state; session refused");
  return true;
}

bool PilSession::sample(std::uint32_t seq, const hal::SensorSample& s,
                        protocol::CommandReply& out) {
  if (!send(protocol::encode(protocol::Sample{seq, s}))) return false;
  protocol::Frame f{};
  if (!await(protocol::Type::kCommand, f, timeout_ms_)) return false;
  if (!protocol::decode(f, out)) return fail("malformed command reply");
  if (out.seq != seq)
    return fail("command reply for tick " + std::to_string(out.seq) + " while waiting for tick " +
                std::to_string(seq));
  std::string why;
  if (!hello_ok_) return fail("command reply before a checked hello");
  if (!check_command(out, dac_, why)) return fail(why + "; session refused");
  return true;
}

bool PilSession::param_set(std::uint8_t field, double value, protocol::ParamReply& out) {
  if (!send(protocol::encode(protocol::ParamSetRequest{field, value}))) return false;
  protocol::Frame f{};
  if (!await(static_cast<protocol::Type>(protocol::ParamType::kReply), f, timeout_ms_)) return false;
  return protocol::decode(f, out) || fail("malformed parameter reply");
}

bool PilSession::param_command(protocol::ParamOp op, protocol::ParamReply& out, int timeout_ms) {
  if (!send(protocol::encode(protocol::ParamCommandRequest{op}))) return false;
  protocol::Frame f{};
  if (!await(static_cast<protocol::Type>(protocol::ParamType::kReply), f, timeout_ms)) return false;
  return protocol::decode(f, out) || fail("malformed parameter reply");
}

bool PilSession::param_get(std::uint8_t field, protocol::ParamValue& out) {
  if (!send(protocol::encode(protocol::ParamGetRequest{field}))) return false;
  protocol::Frame f{};
  if (!await(static_cast<protocol::Type>(protocol::ParamType::kValue), f, timeout_ms_)) return false;
  return protocol::decode(f, out) || fail("malformed parameter value");
}

bool PilSession::observe(protocol::ObserveReply& out) {
  if (!send(protocol::encode(protocol::Observe{}))) return false;
  protocol::Frame f{};
  if (!await(protocol::Type::kObserveReply, f, timeout_ms_)) return false;
  if (!protocol::decode(f, out)) return fail("malformed observe reply");
  std::string why;
  if (!hello_ok_) return fail("observe reply before a checked hello");
  if (!check_observe(out, dac_, why)) return fail(why + "; session refused");
  return true;
}

bool PilSession::bench(core::Estimator e, std::uint32_t iterations, protocol::BenchReply& out,
                       int timeout_ms) {
  return bench_request(protocol::encode(protocol::Bench{e, iterations}), out, timeout_ms);
}

bool PilSession::bench_motion(core::Estimator e, std::uint32_t iterations,
                              protocol::BenchReply& out, int timeout_ms) {
  return bench_request(protocol::encode(protocol::BenchMotion{{e, iterations}}), out, timeout_ms);
}

bool PilSession::bench_request(const protocol::Wire& w, protocol::BenchReply& out,
                               int timeout_ms) {
  if (!send(w)) return false;
  protocol::Frame f{};
  if (!await(protocol::Type::kBenchReply, f, timeout_ms)) return false;
  if (!protocol::decode(f, out)) return fail("malformed bench reply");
  return true;
}

}  // namespace aquaservo::plant_sim
