// The fault campaign (issue 8): every injected fault is detected, the
// configured reaction is taken, the position stays inside the stroke, and
// the detection latencies meet the numbers: <= 2 ticks for
// open-wire, <= 5 ms for valve read-back and overrun, <= 20 ms for stuck and
// offset and valve-sign (the valve-direction monitor, from the tick the
// valve is first asked for >= 2 V), within the 50 ms link timeout for
// link-loss; load-jam (no number in the issue) measured 2..60, bound 100.
// Latencies count from the
// tick the fault is observable (evaluate_fault_run). No fault is taken
// before its injection.
#include <cstdio>
#include <iostream>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/supervisor/device_state.h"
#include "check.h"

using namespace aquaservo;
using plant_sim::FaultKind;

namespace {

std::int64_t latency_bound(FaultKind k) {
  switch (k) {
    case FaultKind::kOpenWire: return 2;
    case FaultKind::kValveStuck: case FaultKind::kOverrun: return 5;
    case FaultKind::kStuck: case FaultKind::kOffset: case FaultKind::kValveSign: return 20;
    case FaultKind::kNoiseBurst: return 20;
    case FaultKind::kLinkLoss: return 50;
    default: return 100;  // load-jam: no number in the issue
  }
}

}  // namespace

int main() {
  const auto results = plant_sim::run_fault_campaign();
  plant_sim::write_campaign_markdown(std::cout, results);
  CHECK(results.size() == plant_sim::kFaultKindCount * 2 * std::size(plant_sim::kCampaignTimesS));
  for (const auto& o : results) {
    const bool ok_latency = o.detected && o.latency_ticks >= 0 && o.latency_ticks <= latency_bound(o.kind);
    if (!ok_latency || o.early_alarm || !o.inside_stroke)
      std::fprintf(stderr, "%s @ %.3f s (%s): detected %d latency %lld early %d inside %d\n",
                   std::string(plant_sim::fault_name(o.kind)).c_str(), o.t_s,
                   o.scenario == plant_sim::Scenario::kShort ? "short" : "long", o.detected,
                   static_cast<long long>(o.latency_ticks), o.early_alarm, o.inside_stroke);
    CHECK(o.detected);
    CHECK(ok_latency);
    CHECK(!o.early_alarm);
    CHECK(o.inside_stroke);
    // The reaction reached its fault state and stayed there (the master
    // never resets in the campaign); a HOLD may escalate to FAULT_DISABLED
    // when a DISABLE fault follows (an overrun mid-travel: the hold
    // overshoots the following window), never the other way.
    const auto s = static_cast<supervisor::DeviceState>(o.final_state);
    if (o.reaction == 0)
      CHECK(s == supervisor::DeviceState::kFaultHold || s == supervisor::DeviceState::kFaultDisabled);
    else
      CHECK(s == supervisor::DeviceState::kFaultDisabled);
  }
  return test::finish("test_fault_campaign");
}
