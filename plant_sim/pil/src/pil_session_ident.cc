// PilSession's requests of the identification group (protocol/ident_codec.h):
// start, abort, get. A refused start names the board's reason.
#include <cstdio>

#include "aquaservo/ident/start_check.h"
#include "aquaservo/plant_sim/pil_session.h"

namespace aquaservo::plant_sim {

bool PilSession::ident_start(const protocol::IdentStart& s) {
  if (!send(protocol::encode(s))) return false;
  protocol::Frame f{};
  if (!await(protocol::Type::kStatus, f, timeout_ms_)) return false;
  protocol::StatusReply st{};
  if (!protocol::decode(f, st)) return fail("malformed status reply to the identification start");
  if (st.status == protocol::Status::kOk) return true;
  // A refused value names the board's check (ident::check_start), any
  // other refusal its status.
  const char* why = st.status == protocol::Status::kBadValue
                        ? ident::describe(static_cast<ident::IdentError>(st.detail))
                        : status_name(st.status);
  char line[200];
  std::snprintf(line, sizeof line, "target refused the identification start: %s (detail %u)", why,
                static_cast<unsigned>(st.detail));
  return fail(line);
}

bool PilSession::ident_abort() {
  return request_ok(protocol::encode_empty(protocol::ident_msg::kAbort), "identification abort");
}

bool PilSession::ident_get(protocol::IdentReply& out) {
  if (!send(protocol::encode_empty(protocol::ident_msg::kGet))) return false;
  protocol::Frame f{};
  if (!await(protocol::ident_msg::kReply, f, timeout_ms_)) return false;
  if (!protocol::decode(f, out)) return fail("malformed identification reply");
  if (static_cast<std::uint8_t>(out.phase) > static_cast<std::uint8_t>(protocol::IdentPhase::kFault) ||
      out.fault > supervisor::kMaxFaultCode)
    return fail("target reports an unknown identification phase or fault; session refused");
  return true;
}

}  // namespace aquaservo::plant_sim
