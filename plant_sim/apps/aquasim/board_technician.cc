// The technician actions of `aquasim board` (docs/technician.md): status
// and faults in words, and the valve and polarity test.
//   status      one labelled line: the state's name, time since boot, the
//               setpoint and position, the valve code, the faults held and
//               the status word's flags in words.
//   faults      each fault history entry by name, time since boot, the
//               position the axis was at, the value that tripped it and
//               its monitor's threshold (with the unit), and the reaction.
//   valve-test  from DISABLED: arms the board's open-loop test
//               (--test-volts, --test-seconds, --test-travel), enables,
//               keeps the link alive while it runs, disables, and reports
//               the direction, the measured velocity gain and, for a
//               reversed valve, the parameter to change. Exit 1 when the
//               valve is reversed or a monitor stopped the test.
//   null-offset in ACTIVE at rest: the board averages the valve command
//               that holds the axis for --null-seconds; if it was at rest,
//               the request is lowered to DISABLED and the mean is applied
//               and stored as valve.null_offset_v (the board's parameter
//               set otherwise unchanged). Ends DISABLED.
//   jog         board_jog.cc.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "aquaservo/params/field_table.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/protocol/technician_codec.h"
#include "aquaservo/supervisor/fault_history.h"
#include "commands.h"

namespace aquaservo::aquasim {

namespace {

namespace tm = protocol::technician_msg;

// The unit of a monitor's threshold (supervisor::SupervisorConfig).
const char* threshold_unit(supervisor::Monitor m) {
  using M = supervisor::Monitor;
  switch (m) {
    case M::kFrozenSensor: case M::kFollowingError: case M::kStrokeLimit: case M::kValveDirection: return " m";
    // The residual against the supervision observer (issue 16): its
    // threshold is the noise floor's factor k (k sigma + 25 um), docs/supervisor.md.
    case M::kInnovation: return " x sigma (residual noise-floor factor)";
    case M::kValveOutput: return " counts";
    case M::kOverrun: return " x the period";
    case M::kMissedTicks: return " ticks in a row";
    case M::kPositionInput: case M::kLinkTimeout: case M::kCount: break;
  }
  return "";
}

const char* reaction_name(std::uint8_t r) {
  return r == static_cast<std::uint8_t>(supervisor::Reaction::kHold) ? "FAULT_HOLD (position held)"
                                                                     : "FAULT_DISABLED (valve off)";
}

bool valve_test_get(plant_sim::PilSession& s, protocol::ValveTestReply& out) {
  protocol::Frame f{};
  if (!s.send_frame(protocol::encode_empty(tm::kValveTestGet)) || !s.await_frame(tm::kValveTestReply, f, s.reply_timeout_ms()))
    return false;
  if (!protocol::decode(f, out)) return s.refuse("malformed valve test reply");
  if (static_cast<std::uint8_t>(out.phase) > static_cast<std::uint8_t>(protocol::ValveTestPhase::kFault) ||
      out.fault > supervisor::kMaxFaultCode || !(out.valve_sign == 1.0f || out.valve_sign == -1.0f) ||
      !std::isfinite(out.result.gain_mps_per_v) || !std::isfinite(out.result.travel_m))
    return s.refuse("target reports an impossible valve test result; session refused");
  return true;
}

bool valve_test_start(plant_sim::PilSession& s, const technician::ValveTestConfig& c) {
  protocol::Frame f{};
  if (!s.send_frame(protocol::encode(protocol::ValveTestStart{c})) ||
      !s.await_frame(protocol::Type::kStatus, f, s.reply_timeout_ms()))
    return false;
  protocol::StatusReply st{};
  if (!protocol::decode(f, st)) return s.refuse("malformed status reply to the valve test start");
  if (st.status == protocol::Status::kOk) return true;
  const char* why = st.status == protocol::Status::kBadValue
                        ? technician::describe(static_cast<technician::ValveTestError>(st.detail))
                        : plant_sim::status_name(st.status);
  return s.refuse("target refused the valve test: " + std::string(why) + " (detail " + std::to_string(st.detail) + ")");
}

int faults_in_words(plant_sim::PilSession& s) {
  protocol::FaultDetail d{};
  protocol::Frame f{};
  for (std::uint8_t i = 0;; ++i) {
    if (!s.send_frame(protocol::encode(protocol::FaultDetailRead{i})) ||
        !s.await_frame(tm::kFaultDetailReply, f, s.reply_timeout_ms()))
      return board_failed("faults", s.error());
    if (!protocol::decode(f, d) || d.index != i || d.size > supervisor::FaultHistory::kDepth)
      return board_failed("faults", "malformed fault detail reply");
    if (i == 0) std::printf("faults: %u held (newest first)\n", static_cast<unsigned>(d.size));
    if (i >= d.size) return 0;
    std::printf("  %u: %s at %.3f s since boot", static_cast<unsigned>(i), plant_sim::fault_code_name(d.code),
                d.tick * core::kControlPeriodS);
    if (supervisor::is_reset_code(d.code)) {
      std::printf(" (recorded at boot)\n");
      continue;
    }
    const auto m = supervisor::monitor_of(static_cast<supervisor::FaultCode>(d.code));
    if (d.position_known) std::printf(", position %.6f m", static_cast<double>(d.position_m));
    else std::printf(", position not recorded");
    std::printf(", value %.6g%s, threshold %.6g%s%s, reaction %s\n", static_cast<double>(d.value),
                m == supervisor::Monitor::kInnovation ? " m (residual)" : threshold_unit(m),
                static_cast<double>(d.threshold), threshold_unit(m),
                d.monitor_enabled ? "" : " (monitor now off)", reaction_name(d.reaction));
  }
}

// Keeps the link alive for up to limit_s until the test has ended.
bool await_end(plant_sim::PilSession& s, double limit_s, protocol::ValveTestReply& v) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  protocol::DeviceStatus st{};
  while (std::chrono::steady_clock::now() < end) {
    if (!s.heartbeat(st) || !valve_test_get(s, v)) return false;
    if (v.phase != protocol::ValveTestPhase::kArmed && v.phase != protocol::ValveTestPhase::kRunning) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return s.refuse("the valve test did not end within " + std::to_string(limit_s) + " s");
}

int valve_test(plant_sim::PilSession& s, const BoardOptions& o) {
  const auto fail = [&] { return board_failed("valve-test", s.error()); };
  technician::ValveTestConfig c{};
  c.voltage_v = static_cast<float>(o.test_volts);
  c.duration_ticks = static_cast<std::uint32_t>(std::llround(o.test_seconds / core::kControlPeriodS));
  c.settle_ticks = c.duration_ticks * 3u / 7u;  // the default's 300 of 700: the plant's transient has decayed
  c.travel_limit_m = static_cast<float>(o.test_travel_m);
  protocol::DeviceStatus st{};
  protocol::ValveTestReply v{};
  if (!valve_test_start(s, c) || !s.control(supervisor::ControlWord::kRequestActive, st)) return fail();
  const bool ended = await_end(s, o.test_seconds + 2.0, v);
  // Hand the request back lowered whatever happened (the board holds it
  // lowered after the end until the master's is).
  if (!s.control(supervisor::ControlWord::kRequestDisabled, st) || !ended) return fail();
  const technician::ValveTestResult& r = v.result;
  const double travel_mm = 1e3 * static_cast<double>(r.travel_m);
  std::printf("valve test: %+.3f V for %.3f s, %s %.3f mm", static_cast<double>(v.voltage_v),
              r.ticks * core::kControlPeriodS, travel_mm >= 0.0 ? "extended" : "retracted", std::fabs(travel_mm));
  if (r.gain_valid)
    std::printf(", velocity %.3f mm/s, velocity gain %.6g m/s per V", 1e3 * static_cast<double>(r.velocity_mps),
                static_cast<double>(r.gain_mps_per_v));
  std::printf("\n");
  using P = protocol::ValveTestPhase;
  if (v.phase == P::kFault)
    std::printf("valve test: stopped by the %s fault (see faults; reset to clear)\n", plant_sim::fault_code_name(v.fault));
  else if (v.phase == P::kAborted)
    std::printf("valve test: aborted\n");
  else if (v.phase == P::kTravel)
    std::printf("valve test: stopped at its travel limit (%.3f mm)%s\n", 1e3 * o.test_travel_m,
                r.gain_valid ? "" : ", before the gain window: lower --test-volts or raise --test-travel for a gain");
  // Reversed: the piston moved against the command (as the loop gives it,
  // valve.sign applied). Judged on the travel, with or without a gain.
  const bool moved = std::fabs(travel_mm) >= 0.05;
  const bool reversed = moved && (r.travel_m > 0.0f) != (v.voltage_v > 0.0f);
  if (reversed) {
    std::printf("valve test: reversed: the piston moves against the command; set valve.sign = %+d in the parameter "
                "file (now %+d), then params-store\n", v.valve_sign > 0.0f ? -1 : 1, v.valve_sign > 0.0f ? 1 : -1);
    return 1;
  }
  if (!moved) {
    std::printf("valve test: the piston did not move (under 0.05 mm): check the supply, the valve enable and the null offset\n");
    return 1;
  }
  std::printf("valve test: direction correct (valve.sign %+d)\n", v.valve_sign > 0.0f ? 1 : -1);
  return v.phase == P::kFault ? 1 : 0;
}

bool null_offset_get(plant_sim::PilSession& s, protocol::NullOffsetReply& out) {
  protocol::Frame f{};
  if (!s.send_frame(protocol::encode_empty(tm::kNullOffsetGet)) ||
      !s.await_frame(tm::kNullOffsetReply, f, s.reply_timeout_ms()))
    return false;
  if (!protocol::decode(f, out)) return s.refuse("malformed null offset reply");
  if (static_cast<std::uint8_t>(out.phase) > static_cast<std::uint8_t>(protocol::NullOffsetPhase::kAborted) ||
      !(std::fabs(out.result.mean_v) <= 10.0f) || !(std::fabs(out.offset_now_v) <= 1.0f) ||
      !std::isfinite(out.result.drift_m))
    return s.refuse("target reports an impossible null offset; session refused");
  return true;
}

// One parameter request that must come back kOk.
bool param_ok(plant_sim::PilSession& s, protocol::ParamOp op, protocol::ParamReply& r) {
  if (!s.param_command(op, r, 5000)) return false;
  return r.outcome == protocol::ParamOutcome::kOk ||
         s.refuse("the board refused the parameter request (outcome " + std::to_string(static_cast<int>(r.outcome)) +
                  ", detail " + std::to_string(r.detail) + ")");
}

int null_offset(plant_sim::PilSession& s, const BoardOptions& o) {
  const auto fail = [&] { return board_failed("null-offset", s.error()); };
  const auto ticks = static_cast<std::uint32_t>(std::llround(o.null_seconds / core::kControlPeriodS));
  protocol::Frame f{};
  if (!s.send_frame(protocol::encode(protocol::NullOffsetStart{ticks})) ||
      !s.await_frame(protocol::Type::kStatus, f, s.reply_timeout_ms()))
    return fail();
  protocol::StatusReply st{};
  if (!protocol::decode(f, st)) return board_failed("null-offset", "malformed status reply");
  if (st.status != protocol::Status::kOk)
    return board_failed("null-offset", std::string("target refused the measurement: ") +
                                           (st.status == protocol::Status::kBadValue
                                                ? technician::describe(static_cast<technician::NullOffsetError>(st.detail))
                                                : plant_sim::status_name(st.status)) +
                                           " (detail " + std::to_string(st.detail) + ")");
  protocol::NullOffsetReply v{};
  protocol::DeviceStatus ds{};
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.null_seconds + 2.0);
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!s.heartbeat(ds) || !null_offset_get(s, v)) return fail();
  } while (v.phase == protocol::NullOffsetPhase::kRunning && std::chrono::steady_clock::now() < end);
  if (v.phase != protocol::NullOffsetPhase::kDone)
    return board_failed("null-offset", v.phase == protocol::NullOffsetPhase::kAborted
                                           ? "aborted: the axis left ACTIVE or a move started"
                                           : "the measurement did not end in time");
  std::printf("null offset: %.5f V holds the axis at rest (mean over %.3f s, drift %.3f um; was %.5f V)\n",
              static_cast<double>(v.result.mean_v), v.result.ticks * core::kControlPeriodS,
              1e6 * static_cast<double>(v.result.drift_m), static_cast<double>(v.offset_now_v));
  if (!v.result.at_rest)
    return board_failed("null-offset", "the axis drifted more than 0.1 mm: not at rest, nothing stored");
  // Apply and store need DISABLED: the request is lowered first.
  protocol::ParamReply r{};
  const auto field = static_cast<std::uint8_t>(params::find_field("valve.null_offset_v"));
  if (!s.control(supervisor::ControlWord::kRequestDisabled, ds)) return fail();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the board's next ticks take it
  if (!param_ok(s, protocol::ParamOp::kRevert, r) || !s.param_set(field, static_cast<double>(v.result.mean_v), r) ||
      (r.outcome != protocol::ParamOutcome::kOk && !s.refuse("the board refused the value")) ||
      !param_ok(s, protocol::ParamOp::kApply, r) || !param_ok(s, protocol::ParamOp::kStore, r))
    return fail();
  std::printf("null offset: valve.null_offset_v = %.6g applied and stored (sequence %u); the axis is DISABLED\n",
              static_cast<double>(v.result.mean_v), r.seq);
  return 0;
}

}  // namespace

void board_print_status(const char* label, const protocol::DeviceStatus& s) {
  std::printf("%s: state %s, %.3f s since boot, setpoint %.6f m, position %.6f m, valve code %d, %u faults held",
              label, plant_sim::device_state_name(static_cast<std::uint8_t>(s.status_word & supervisor::StatusWord::kStateMask)),
              s.tick * core::kControlPeriodS, static_cast<double>(s.setpoint_m), static_cast<double>(s.position_m),
              s.valve_code, static_cast<unsigned>(s.history_size));
  using W = supervisor::StatusWord;
  if (s.status_word & W::kCausePresent) std::printf(", fault cause still present");
  if (s.status_word & W::kLimitTouched) std::printf(", at a soft limit");
  if (s.status_word & W::kFollowingError) std::printf(", following error");
  if (s.status_word & W::kSetpointAck) std::printf(", setpoint acknowledged");
  if (s.status_word & protocol::kStatusLinkMode) std::printf(", link mode");
  if (s.status_word & protocol::kStatusLinkLost) std::printf(", link lost");
  std::printf(" (status word 0x%04x)\n", s.status_word);
}

int board_technician_action(const std::string& action, plant_sim::PilSession& s, const BoardOptions& o) {
  if (action == "status") {
    protocol::DeviceStatus st{};
    if (!s.heartbeat(st)) return board_failed("status", s.error());
    board_print_status("status", st);
    return 0;
  }
  if (action == "faults") return faults_in_words(s);
  if (action == "valve-test") return valve_test(s, o);
  if (action == "null-offset") return null_offset(s, o);
  if (action == "jog") return board_jog(s, o);
  return -1;
}

}  // namespace aquaservo::aquasim
