// The parameter actions of `aquasim board` (docs/commissioning.md, "Store"
// and "Verify"): params-apply stages every field of --params FILE on the
// board (param set, 0x20) and applies it (param command apply: the board
// designs the gains and configures the loop, DISABLED only); params-store
// stages it the same way and stores it (the board's design check, two
// flash copies, the active set; the running loop keeps its configuration);
// params-show reads every field back (param get, 0x22) and prints the
// active set in the format `aquasim params` writes, so it diffs against
// the file. The file was read and validated when the flag was parsed; the
// board checks every value again and its refusal is printed with its reason.
#include <chrono>
#include <cstdio>
#include <string>

#include "aquaservo/hal/stm32f4_flash_times.h"
#include "aquaservo/params/record.h"

#include "aquaservo/params/design_check.h"
#include "aquaservo/params/field_table.h"
#include "aquaservo/params/storage.h"
#include "aquaservo/params/validate.h"
#include "aquaservo/plant_sim/param_file.h"
#include "commands.h"

namespace aquaservo::aquasim {

namespace {

using protocol::ParamOutcome;

std::string source_name(std::uint8_t source) {
  switch (static_cast<params::Source>(source)) {
    case params::Source::kDefaults: return "defaults";
    case params::Source::kSlot0: return "flash slot 0";
    case params::Source::kSlot1: return "flash slot 1";
  }
  return "unknown source " + std::to_string(source);
}

const char* key_of(std::uint8_t field) {
  return field < params::kFieldCount ? params::kFields[field].key : "(no such field)";
}

// The board's reason for a refused param reply, one line.
std::string refusal(const protocol::ParamReply& r) {
  switch (r.outcome) {
    case ParamOutcome::kOk: return "accepted";
    case ParamOutcome::kValueRefused:
      return std::string(key_of(r.field)) + ": refused by the board: " +
             params::describe(static_cast<params::ParamCode>(r.detail));
    case ParamOutcome::kDesignRefused: {
      const auto code = static_cast<params::DesignCode>(r.detail);
      std::string why = std::string("design refused by the board: ") + params::describe(code);
      if (code == params::DesignCode::kInvalidSet) why += " (" + std::string(key_of(r.field)) + ")";
      return why;
    }
    case ParamOutcome::kNotDisabled:
      return "refused by the board: the valve may be driven (apply needs DISABLED and no board-timed "
             "loop running; store needs the valve off)";
    case ParamOutcome::kStoreFailed:
      return std::string("store failed on the board: ") +
             params::describe(static_cast<params::StoreResult>(r.detail));
    case ParamOutcome::kBadRequest: return "the board did not understand the request";
  }
  return "unknown outcome " + std::to_string(static_cast<int>(r.outcome));
}

// What a store is about to do and how long it may take on this board: the
// STM32F407's datasheet maxima (stm32f4_flash_times.h), or none for a
// board whose flash is emulated (QEMU).
std::string storing_line(protocol::BoardId board) {
  std::string line = "storing: design check, erase one flash sector, program " +
                     std::to_string(params::kRecordWords) + " words";
  if (board != protocol::BoardId::kStm32f407) return line + " (emulated flash: no erase time)";
  char n[96];
  std::snprintf(n, sizeof n, " (STM32F407: typically %.2f s, up to %.2f s)",
                hal::stm32f4::store_time_typ_s(params::kRecordWords),
                hal::stm32f4::store_time_max_s(params::kRecordWords));
  return line + n;
}

// Stages every field of set, then sends op; the first refusal ends it
// (nothing sent after it but a revert, so no half-staged set is left).
int send_set(const char* action, plant_sim::PilSession& s, const params::ParamSet& set, protocol::ParamOp op,
             protocol::BoardId board) {
  protocol::ParamReply r{};
  const auto link_fail = [&] { return board_failed(action, s.error()); };
  const auto refused = [&] {
    board_failed(action, refusal(r));
    protocol::ParamReply ignored{};
    s.param_command(protocol::ParamOp::kRevert, ignored, 2000);  // staged := active
    return 1;
  };
  for (std::size_t i = 0; i < params::kFieldCount; ++i) {
    const auto field = static_cast<std::uint8_t>(i);
    if (!s.param_set(field, params::get(set, params::kFields[i]), r)) return link_fail();
    if (r.outcome != ParamOutcome::kOk || r.field != field) return refused();
  }
  // A store says so before the wait: the board answers only once the
  // sector is erased and the record programmed.
  const bool store = op == protocol::ParamOp::kStore;
  if (store) {
    std::printf("%s\n", storing_line(board).c_str());
    std::fflush(stdout);
  }
  const auto t0 = std::chrono::steady_clock::now();
  // A design or a flash erase takes milliseconds to about a second.
  if (!s.param_command(op, r, 5000)) return link_fail();
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.outcome != ParamOutcome::kOk) return refused();
  char stored[48];
  std::snprintf(stored, sizeof stored, "stored in %.3f s", took_s);
  std::printf("%zu fields sent, %s; active set: %s, sequence %u\n", params::kFieldCount,
              store ? stored : "applied (loop configured)", source_name(r.source).c_str(), r.seq);
  return 0;
}

// Reads every field's active value back; the set is validated before it
// is printed (the host never trusts what it did not check).
int show(plant_sim::PilSession& s) {
  params::ParamSet set = params::kDefaults;
  protocol::ParamValue v{};
  std::uint8_t source = 0;
  std::uint32_t seq = 0;
  for (std::size_t i = 0; i < params::kFieldCount; ++i) {
    const auto field = static_cast<std::uint8_t>(i);
    if (!s.param_get(field, v)) return board_failed("params-show", s.error());
    if (v.field != field || (i > 0 && (v.source != source || v.seq != seq))) {
      std::fprintf(stderr, "aquasim board params-show: %s: the board answered for another field or set\n",
                   params::kFields[i].key);
      return 1;
    }
    source = v.source;
    seq = v.seq;
    params::set(set, params::kFields[i], v.active);
  }
  const params::ParamError e = params::validate(set);
  if (!e.ok()) {
    std::fprintf(stderr, "aquasim board params-show: the board's %s does not validate: %s\n",
                 params::kFields[e.field].key, params::describe(e.code));
    return 1;
  }
  std::printf("# the board's active set: source %s, sequence %u\n%s", source_name(source).c_str(), seq,
              plant_sim::format_param_file(set).c_str());
  return 0;
}

}  // namespace

int board_params_action(const std::string& action, plant_sim::PilSession& s, const params::ParamSet& set,
                        protocol::BoardId board) {
  if (action == "params-apply") return send_set("params-apply", s, set, protocol::ParamOp::kApply, board);
  if (action == "params-store") return send_set("params-store", s, set, protocol::ParamOp::kStore, board);
  if (action == "params-show") return show(s);
  return -1;
}

}  // namespace aquaservo::aquasim
