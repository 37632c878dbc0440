// The identification experiment on a target over the link: the firmware's
// IdentExperiment runs on the board (app::IdentService, started with the
// link's identification messages) under its supervisor, while the plant
// stays here, in lockstep as in a PIL run (one supervised tick frame per
// control period). The trace is the one run_identification() writes; for
// the QEMU board it is the SIL trace byte for byte.
#pragma once

#include <string>

#include "aquaservo/plant_sim/identify_run.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/protocol/ident_codec.h"

namespace aquaservo::plant_sim {

/// Outcome of run_identification_pil: the trace, or why there is none.
struct IdentPilResult {
  bool ok = false;
  std::string error;     ///< one line, set when !ok
  bool refused = false;  ///< the settings or converters do not fit the target (usage error); nothing ran
  Trace trace;
  ident::IdentState final_state = ident::IdentState::kRunning;  ///< as run_identification() reports it
  protocol::IdentReply target{};  ///< the board's own account at the end (phase, ticks, fault)
};

/// Runs spec's experiment on the target: link mode, link monitor
/// kPilLinkTimeoutTicks, the default controller configuration (the
/// supervisor leaves INIT only with one), one DISABLED tick at the hold
/// position, the start, then rows 0..duration as tick frames requesting
/// ACTIVE, then the request lowered. A stop by the board's stop window
/// or by a monitor reports kSoftLimit, as the SIL run does for its stops.
IdentPilResult run_identification_pil(const IdentRunSpec& spec, const PilLink& link);

}  // namespace aquaservo::plant_sim
