// `aquasim board ACTION... (--serial DEVICE | --pil IMAGE)`: what a person
// at the bench needs to drive a board over the link (protocol version 2):
// read its status and fault history, enable / hold / disable, reset a
// fault, move to a setpoint, keep the link alive, put a parameter set on
// it. Actions run in the order given, in one session; an action's value
// is the word after it (`wait 0.3`, `move 0.31`), so any action may
// appear any number of times; the first refusal ends the command (exit
// 1); bad flags, values or files are refused before anything is sent
// (exit 2).
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/cli/numbers.h"
#include "aquaservo/ident/start_check.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/trace/trace_ring.h"
#include "commands.h"
#include "target_flags.h"

namespace aquaservo::aquasim {

using namespace cli;
namespace {

const char* kActions[] = {"status", "faults", "clear-faults", "enable", "hold", "disable", "reset",
                          "move", "wait", "trace-arm", "trace-trigger", "trace-download", "timing",
                          "ident-start", "ident-abort", "ident-status", "params-apply", "params-store",
                          "params-show",
                          "valve-test", "null-offset", "jog"};

// The actions joined by sep: the help's operand line and the error of an
// unknown action, both from kActions so they cannot drift from it.
std::string action_list(const char* sep) {
  std::string out;
  for (const char* k : kActions) out += (out.empty() ? "" : sep) + std::string(k);
  return out;
}


// One action of the command line with its value: the number written after
// move/wait, else the --setpoint/--seconds flag's.
struct Step {
  std::string action;
  double value = 0.0;
};

// The actions with their values; refuses an unknown action, a value after
// an action that takes none, and a value outside its range (exit 2).
std::vector<Step> board_steps(const BoardOptions& o) {
  std::vector<Step> steps;
  for (std::size_t i = 0; i < o.actions.size(); ++i) {
    const std::string& a = o.actions[i];
    bool known = false;
    for (const char* k : kActions) known = known || a == k;
    if (!known) {
      if (cli::decimal(a)) throw UsageError("'" + a + "': a value follows only move (metres) or wait (seconds)");
      throw UsageError("unknown action '" + a + "' (expected " + action_list("|") + ")");
    }
    Step st{a, a == "move" ? static_cast<double>(o.setpoint_m) : o.seconds};
    if ((a == "move" || a == "wait") && i + 1 < o.actions.size()) {
      const std::string& w = o.actions[i + 1];
      if (const std::optional<double> v = cli::decimal(w)) {
        const double hi = a == "move" ? 0.5 : 3600.0;
        if (*v < 0.0 || *v > hi)
          throw UsageError(a + ": expected [0, " + cli::shortest(hi) + "] " + (a == "move" ? "m" : "s") +
                           ", got '" + w + "'");
        st.value = *v;
        ++i;
      }
    }
    steps.push_back(st);
  }
  return steps;
}

}  // namespace

const char* state_name(std::uint16_t status_word) {
  using S = supervisor::DeviceState;
  switch (static_cast<S>(status_word & supervisor::StatusWord::kStateMask)) {
    case S::kInit: return "INIT";
    case S::kDisabled: return "DISABLED";
    case S::kHold: return "HOLD";
    case S::kActive: return "ACTIVE";
    case S::kFaultDisabled: return "FAULT_DISABLED";
    case S::kFaultHold: return "FAULT_HOLD";
    case S::kFaultReaction: return "FAULT_REACTION";
  }
  return "?";
}

Command board_command(BoardOptions& o) {
  return {"aquasim board", "drive a board over the link: status, faults, enable/hold/disable, move, trace, timing", {
      serial_flag(o.serial_device, "the board on this serial device"),
      pil_flag(o.pil_elf, "the QEMU image instead of a board"),
      number("--setpoint", "METRES", "m", o.setpoint_m, 0.0, 0.5,
             "target of a move written without its own value (stroke 0..0.5 m)"),
      number("--seconds", "S", "s", o.seconds, 0.0, 3600.0,
             "length of a wait written without its own value (heartbeat every 10 ms)"),
      integer("--link-timeout-ms", "MS", "ms", o.link_timeout_ms, 0, 10000,
              "set the board's link monitor first (0: leave it; 2..10000 ms)"),
      integer("--post-ticks", "TICKS", "ticks", o.post_ticks, 0, static_cast<int>(trace::kTargetDepth) - 1,
              "trace-arm: ticks recorded after the trigger tick (the ring holds 512: the rest before it)"),
      choice("--trigger", o.trigger, {"fault", "command"},
             "trace-arm: fault = a fault entering FAULT_REACTION or trace-trigger freezes the capture; command = only trace-trigger"),
      number("--freeze-wait", "S", "s", o.freeze_wait_s, 0.0, 3600.0,
             "trace-download: how long to wait for the capture to freeze (heartbeats meanwhile)"),
      output("--csv", o.csv_path, "trace-download: the capture as the CSV `aquasim run --csv` writes"),
      output("--json", o.json_path, "timing: the timing records as JSON (without it: printed only)"),
      number("--ident-seconds", "S", "s", o.ident_seconds,
             ident::IdentRanges::kMinDurationTicks * core::kControlPeriodS,
             ident::IdentRanges::kMaxDurationTicks * core::kControlPeriodS,
             "ident-start: experiment length (the trace capture holds the last 512 ticks)"),
      number("--ident-amplitude", "V", "V", o.ident.amplitude_v, 0.01, 5.0, "ident-start: PRBS amplitude"),
      number("--ident-bias", "V", "V", o.ident.bias_v, 0.0, 5.0, "ident-start: sliding bias (alternating sign)"),
      number("--ident-bias-ratio", "R", "x bias", o.ident.bias_level_ratio, 1.0, 10.0,
             "ident-start: every second bias period at this multiple of --ident-bias"),
      params_flag(o.params),
      number("--test-volts", "V", "V", o.test_volts, -2.0, 2.0, "valve-test: open-loop command (0.05..2 V in magnitude; its sign the direction)"),
      number("--test-seconds", "S", "s", o.test_seconds, 0.1, 2.0, "valve-test: how long it drives (the gain is measured after the first 3/7)"),
      number("--test-travel", "METRES", "m", o.test_travel_m, 0.0005, 0.02, "valve-test: the piston stays within this of its start"),
      number("--null-seconds", "S", "s", o.null_seconds, 0.2, 10.0, "null-offset: how long the board averages the command holding the axis"),
      number("--jog-velocity", "MPS", "m/s", o.jog_velocity_mps, -0.09, 0.09, "jog: velocity (0.001..0.09 m/s in magnitude; sign: direction)"),
      number("--jog-seconds", "S", "s", o.jog_seconds, 0.0, 60.0, "jog: how long the jog frames keep coming (then the release)"),
  },
  "actions, in order: status (state, status word, position), faults (the fault history),\n"
  "clear-faults, enable (ACTIVE), hold (HOLD), disable (DISABLED), reset (fault reset with\n"
  "the request lowered), move METRES (setpoint, ACTIVE only), wait SECONDS (heartbeats).\n"
  "The value is the word after move/wait (`enable wait 0.3 move 0.31 wait 1.5 status`);\n"
  "written without one they take --setpoint / --seconds. Any action may repeat.\n"
  "A control word takes effect at the board's next tick. Without heartbeats the board's link\n"
  "monitor takes its reaction after its timeout (default 50 ms): use wait, or --link-timeout-ms.\n"
  "With --pil the QEMU image has no ticks of its own (its ticks come from a PIL run), so\n"
  "enable/hold are refused there; status, faults and the monitor settings answer.\n"
  "Telemetry: trace-arm (--post-ticks, --trigger), trace-trigger, trace-download (waits up to\n"
  "--freeze-wait for the capture to freeze, writes --csv; x1..x3 there are y, xh2, xh3: a board\n"
  "does not know the plant's true state), timing (latency, period, compute; --json).\n"
  "Identification: ident-start (DISABLED only: arms the experiment at the present position,\n"
  "default settings, --ident-seconds; it runs from the next enable), ident-abort, ident-status.\n"
  "Parameters: params-apply (every field of --params FILE, then apply: the board designs the\n"
  "gains and configures the loop; DISABLED only), params-store (every field, then store: the\n"
  "board's design check, flash, the active set), params-show (the active set as the file\n"
  "`aquasim params` writes, with its source and sequence number).\n"
  "Technician (docs/technician.md): status and faults in words; valve-test (DISABLED only: an\n"
  "open-loop --test-volts for --test-seconds within --test-travel; direction, velocity gain,\n"
  "reversed valve: exit 1); null-offset (ACTIVE at rest: measures for --null-seconds, then\n"
  "applies and stores valve.null_offset_v; ends DISABLED); jog (ACTIVE: --jog-velocity for\n"
  "--jog-seconds, frames every 10 ms; the board stops the axis if they stop coming).\n",
  {"ACTION...", action_list(" | "), &o.actions, 1}};
}

int board_failed(const char* action, const std::string& why) {
  std::fprintf(stderr, "aquasim board %s: %s\n", action, why.c_str());
  return 1;
}

int cmd_board(int argc, char** argv) {
  BoardOptions o;
  if (!parse(board_command(o), argc, argv)) return 0;
  if (o.serial_device.empty() == o.pil_elf.empty())
    throw UsageError("give exactly one of --serial DEVICE and --pil IMAGE");
  if (o.link_timeout_ms == 1) throw UsageError("--link-timeout-ms: expected 0 or [2, 10000] ms, got '1'");
  const std::vector<Step> steps = board_steps(o);
  bool downloads = false, timing = false, sends_params = false;
  for (const std::string& a : o.actions) {
    downloads = downloads || a == "trace-download";
    timing = timing || a == "timing";
    sends_params = sends_params || a == "params-apply" || a == "params-store";
  }
  if (sends_params && o.params.file.empty()) throw UsageError("params-apply/params-store: give --params FILE");
  if (!sends_params && !o.params.file.empty()) throw UsageError("--params: only with params-apply or params-store");
  // The file was read and range-checked when the flag was parsed; the set
  // as a whole is checked here, before anything is sent.
  const params::ParamSet set = o.params.resolve();
  if (downloads && o.csv_path.empty()) throw UsageError("trace-download: give --csv FILE");
  if (!downloads && !o.csv_path.empty()) throw UsageError("--csv: only with the trace-download action");
  if (!timing && !o.json_path.empty()) throw UsageError("--json: only with the timing action");
  const plant_sim::PilLink link = target_link(o.pil_elf, o.serial_device);
  plant_sim::PilTarget target;
  std::string err;
  if (!target.open(link, false, err)) {
    std::fprintf(stderr, "aquasim board: %s\n", err.c_str());
    return 1;
  }
  plant_sim::PilSession& s = target.session();
  auto fail = [&](const char* action) { return board_failed(action, s.error()); };
  if (o.link_timeout_ms > 0) {
    const protocol::MonitorWire m{supervisor::Monitor::kLinkTimeout, true, supervisor::Reaction::kHold,
                                  0.0f, static_cast<std::uint16_t>(o.link_timeout_ms)};
    if (!s.monitor_set(m)) return fail("--link-timeout-ms");
  }
  using CW = supervisor::ControlWord;
  protocol::DeviceStatus st{};
  for (const Step& step : steps) {
    const std::string& a = step.action;
    const char* name = a.c_str();
    const int t = board_telemetry_action(a, s, target.hello(), o);
    if (t > 0) return 1;
    if (t == 0) continue;
    const int id = board_ident_action(a, s, o);
    if (id > 0) return 1;
    if (id == 0) continue;
    const int pa = board_params_action(a, s, set, target.hello().board);
    if (pa > 0) return 1;
    if (pa == 0) continue;
    const int tc = board_technician_action(a, s, o);
    if (tc > 0) return 1;
    if (tc == 0) continue;
    if (a == "clear-faults") {
      if (!s.fault_clear()) return fail(name);
      std::printf("fault history cleared\n");
    } else if (a == "enable" || a == "hold" || a == "disable" || a == "reset") {
      const std::uint16_t w = a == "enable" ? CW::kRequestActive
                              : a == "hold" ? CW::kRequestHold
                              : a == "disable" ? CW::kRequestDisabled
                                               : static_cast<std::uint16_t>(CW::kRequestDisabled | CW::kFaultReset);
      if (!s.control(w, st)) return fail(name);
      board_print_status((a + " requested").c_str(), st);
    } else if (a == "move") {
      const float target_m = static_cast<float>(step.value);
      if (!s.setpoint(target_m)) return fail(name);
      std::printf("setpoint %.6f m accepted\n", static_cast<double>(target_m));
    } else {  // wait: heartbeats (host wall time: this is the bench master, not firmware)
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(step.value);
      while (std::chrono::steady_clock::now() < end) {
        if (!s.heartbeat(st)) return fail(name);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      board_print_status("after wait", st);
    }
  }
  return 0;
}

}  // namespace aquaservo::aquasim
