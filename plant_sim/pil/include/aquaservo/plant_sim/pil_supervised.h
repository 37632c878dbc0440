// Supervised processor-in-the-loop run (aquasim run --supervise/--fault
// --pil): the device state machine and monitors run on the target, the
// scenario's master, the plant and the injected faults here. Each tick the
// host sends what run_sil() hands the loop in-process: the sample (through
// the same FaultInjector), the master's control word, heartbeat and
// setpoint (scenario_master()), and, when a fault makes them differ from
// the healthy board's, the DAC output read-back and the tick's compute
// stall (protocol/plant_side_codec.h). Before the first tick the whole
// supervisor configuration crosses (monitors, supervisor_settings_codec.h).
// The trace equals run_sil()'s.
#pragma once

#include "aquaservo/plant_sim/pil_run.h"

namespace aquaservo::plant_sim {

/// Why a supervised PIL run of spec cannot reproduce run_sil() on a
/// target reporting hello, or "" when it can (a usage error otherwise).
std::string supervised_pil_refusal(const RunSpec& spec, const protocol::HelloReply& hello);

/// Runs supervised spec on an open target (QEMU image, fresh: no tick yet).
/// spec.supervised must hold and supervised_pil_refusal() be empty.
PilResult run_pil_supervised(const RunSpec& spec, PilTarget& target);

}  // namespace aquaservo::plant_sim
