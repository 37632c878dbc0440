// The board's side of the parameter set: a staged set the host edits field
// by field, the active set the loop was (or will be) configured from, and
// its two-copy flash storage. Gains are computed on the board by the
// shared design check, only while the loop is DISABLED (valve enable off:
// not configured yet, or a latched fault), because the design takes
// milliseconds of double arithmetic; otherwise the request is refused with
// the reason. Main context only (never from the tick).
#pragma once

#include <cstdint>

#include "aquaservo/params/axis.h"
#include "aquaservo/params/storage.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/param_codec.h"

namespace aquaservo::app {

/// A flash driver for boards without parameter flash: reads erased, every
/// write fails, so the board always boots on the compiled-in defaults.
struct NoParamFlash {
  bool erase_slot(std::uint32_t) { return false; }
  bool program_word(std::uint32_t, std::uint32_t, std::uint32_t) { return false; }
  std::uint32_t read_word(std::uint32_t, std::uint32_t) const { return 0xFFFFFFFFu; }
};
static_assert(params::FlashDriver<NoParamFlash>);

/// Parameter set handling over one flash driver F. Not interrupt-safe.
template <params::FlashDriver F>
class ParamService {
 public:
  /// Boot: the newest valid flash copy, else the defaults (source() says which).
  explicit ParamService(F& flash) : flash_(flash) { load(); }

  /// The active set and where it came from.
  const params::ParamSet& active() const { return active_; }
  params::Source source() const { return source_; }
  std::uint32_t sequence() const { return seq_; }

  /// True when f is a parameter request this service answers.
  static constexpr bool handles(std::uint8_t type) {
    return type == std::uint8_t(protocol::ParamType::kSet) ||
           type == std::uint8_t(protocol::ParamType::kCommand) ||
           type == std::uint8_t(protocol::ParamType::kGet);
  }

  /// Answers one parameter request. disabled: the loop is not driving the
  /// valve (DISABLED). may_stall: nothing would miss a tick if the CPU
  /// stalled for a flash erase (DISABLED, or a link-paced board whose ticks
  /// only come with host samples). configure(applied) arms the loop with a
  /// checked set (called only for an accepted kApply). stall(true) just
  /// before a store's flash writes and stall(false) just after: the board
  /// masks its tick meanwhile (the flash stalls every fetch from it).
  template <class Configure, class Stall>
  protocol::Wire handle(const protocol::Frame& f, bool disabled, bool may_stall, Configure configure,
                        Stall stall) {
    using protocol::ParamOutcome;
    if (f.type == std::uint8_t(protocol::ParamType::kGet)) {
      protocol::ParamGetRequest g{};
      if (!protocol::decode(f, g) || g.field >= params::kFieldCount)
        return reply(f.type, ParamOutcome::kBadRequest, 0, 0);
      const params::Field& fd = params::kFields[g.field];
      return protocol::encode(protocol::ParamValue{g.field, params::get(staged_, fd),
                                                   params::get(active_, fd),
                                                   static_cast<std::uint8_t>(source_), seq_});
    }
    if (f.type == std::uint8_t(protocol::ParamType::kSet)) {
      protocol::ParamSetRequest s{};
      if (!protocol::decode(f, s)) return reply(f.type, ParamOutcome::kBadRequest, 0, 0);
      const params::ParamError e = params::check_field(s.field, s.value);
      if (!e.ok())
        return reply(f.type, ParamOutcome::kValueRefused, static_cast<std::uint8_t>(e.code), s.field);
      params::set(staged_, params::kFields[s.field], s.value);
      return reply(f.type, ParamOutcome::kOk, 0, s.field);
    }
    protocol::ParamCommandRequest c{};
    if (!protocol::decode(f, c)) return reply(f.type, ParamOutcome::kBadRequest, 0, 0);
    switch (c.op) {
      case protocol::ParamOp::kApply: {
        if (!disabled) return reply(f.type, ParamOutcome::kNotDisabled, 0, 0);
        // Armed at mid soft-limit range; the host sends the setpoint it wants.
        core::ControllerConfig run{};
        run.setpoint_m = static_cast<float>(0.5 * (staged_.soft_min_m + staged_.soft_max_m));
        params::apply(staged_, run, applied_);
        if (!applied_.check.ok())
          return reply(f.type, ParamOutcome::kDesignRefused,
                       static_cast<std::uint8_t>(applied_.check.code), applied_.check.param.field);
        if (!configure(applied_)) return reply(f.type, ParamOutcome::kDesignRefused, 0, 0);
        active_ = staged_;
        return reply(f.type, ParamOutcome::kOk, 0, 0);
      }
      case protocol::ParamOp::kStore: {
        // The staged set, checked by the same design check as kApply: a
        // set that cannot work is never stored. It becomes the active set;
        // the loop keeps running on what it was configured with.
        if (!may_stall) return reply(f.type, ParamOutcome::kNotDisabled, 0, 0);
        params::check_design(staged_, applied_.check);
        if (!applied_.check.ok())
          return reply(f.type, ParamOutcome::kDesignRefused,
                       static_cast<std::uint8_t>(applied_.check.code), applied_.check.param.field);
        stall(true);
        const params::StoreResult r = params::store(flash_, staged_);
        stall(false);
        if (r != params::StoreResult::kOk)
          return reply(f.type, ParamOutcome::kStoreFailed, static_cast<std::uint8_t>(r), 0);
        const params::Loaded l = params::load(flash_);
        active_ = l.set;
        source_ = l.source;
        seq_ = l.seq;
        return reply(f.type, ParamOutcome::kOk, 0, 0);
      }
      case protocol::ParamOp::kLoad:
        load();
        return reply(f.type, ParamOutcome::kOk, 0, 0);
      case protocol::ParamOp::kRevert:
        staged_ = active_;
        return reply(f.type, ParamOutcome::kOk, 0, 0);
      case protocol::ParamOp::kDefaults:
        staged_ = params::kDefaults;
        return reply(f.type, ParamOutcome::kOk, 0, 0);
    }
    return reply(f.type, ParamOutcome::kBadRequest, 0, 0);
  }

 private:
  void load() {
    const params::Loaded l = params::load(flash_);
    active_ = staged_ = l.set;
    source_ = l.source;
    seq_ = l.seq;
  }

  protocol::Wire reply(std::uint8_t request, protocol::ParamOutcome o, std::uint8_t detail,
                       std::uint8_t field) const {
    return protocol::encode(protocol::ParamReply{request, o, detail, field,
                                                 static_cast<std::uint8_t>(source_), seq_});
  }

  F& flash_;
  params::ParamSet active_ = params::kDefaults;
  params::ParamSet staged_ = params::kDefaults;
  params::Source source_ = params::Source::kDefaults;
  std::uint32_t seq_ = 0;
  params::Applied applied_{};  // the last design (static storage: ~2 kB, off the stack)
};

}  // namespace aquaservo::app
