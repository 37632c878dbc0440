// Supervised processor in the loop: the QEMU image's device state machine,
// monitors and fault reactions against the host SIL run of the same
// scenario, with the faults injected through the same FaultInjector on
// both paths. Each run must give the same CSV bytes, the same supervisor
// summary line and the same state, status word and fault of every tick;
// and each must reach the state and fault the supervisor's documented
// rules (docs/supervisor.md) and the campaign's bounds give.
//
// usage: test_pil_supervised IMAGE.elf
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "check.h"

namespace {

using namespace aquaservo;
using plant_sim::FaultKind;
using plant_sim::RunSpec;
using plant_sim::Scenario;
using supervisor::ControlWord;
using S = supervisor::DeviceState;
using F = supervisor::FaultCode;

std::string csv_of(const plant_sim::Trace& t) {
  std::ostringstream o;
  plant_sim::write_csv(o, t);
  return o.str();
}

std::string supervision_of(const plant_sim::Trace& t) {
  std::ostringstream o;
  plant_sim::print_supervision(o, t);
  return o.str();
}

S state_at(const plant_sim::Trace& t, std::int64_t k) {
  return static_cast<S>(t.rows.at(static_cast<std::size_t>(k)).state);
}

// First tick whose supervisor took a fault, and which (-1, kNone: none).
struct Taken {
  std::int64_t tick = -1;
  F code = F::kNone;
};
Taken first_fault(const plant_sim::Trace& t) {
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    if (t.rows[k].fault_taken != 0) return {static_cast<std::int64_t>(k), static_cast<F>(t.rows[k].fault_taken)};
  return {};
}

// Runs spec on the host and on the image; checks byte identity and returns the SIL trace.
plant_sim::Trace identical(const char* what, const RunSpec& spec, const plant_sim::PilLink& link) {
  const plant_sim::Trace sil = plant_sim::run_sil(spec);
  const plant_sim::PilResult pil = plant_sim::run_pil(spec, link);
  if (!pil.ok) std::fprintf(stderr, "%s: %s\n", what, pil.error.c_str());
  CHECK(pil.ok);
  if (!pil.ok) return sil;
  CHECK(csv_of(sil) == csv_of(pil.trace));
  CHECK(supervision_of(sil) == supervision_of(pil.trace));
  std::size_t supervised_diffs = 0;
  CHECK(sil.rows.size() == pil.trace.rows.size());
  for (std::size_t k = 0; k < sil.rows.size() && k < pil.trace.rows.size(); ++k) {
    const auto& a = sil.rows[k];
    const auto& b = pil.trace.rows[k];
    if (a.state != b.state || a.status_word != b.status_word || a.fault_taken != b.fault_taken)
      ++supervised_diffs;
  }
  CHECK(supervised_diffs == 0);
  std::string line = supervision_of(sil);
  if (!line.empty() && line.back() == '\n') line.pop_back();
  std::printf("%-22s %zu ticks, CSV %s, %zu state/status differences, slowest reply %d ms; %s\n",
              what, sil.rows.size(), csv_of(sil) == csv_of(pil.trace) ? "identical" : "DIFFERENT",
              supervised_diffs, pil.slowest_reply_ms, line.c_str());
  std::fflush(stdout);  // progress, line by line, when stdout is a file
  return sil;
}

RunSpec fault_spec(FaultKind k, Scenario sc, double t_s, double duration_s) {
  RunSpec spec{};
  spec.scenario = sc;
  spec.supervised = true;
  spec.faults = {plant_sim::FaultSpec{k, t_s, plant_sim::default_param(k)}};
  spec.ticks = static_cast<std::int64_t>(duration_s * 1000.0 + 0.5);
  return spec;
}

// enable -> ACTIVE -> move -> HOLD -> overrun -> FAULT_HOLD -> reset ->
// ACTIVE -> move -> offset -> FAULT_DISABLED -> reset -> DISABLED -> ACTIVE.
void state_machine_sequence(const plant_sim::PilLink& link) {
  RunSpec spec{};
  spec.scenario = Scenario::kShort;  // starts at rest at 0.275 m
  spec.supervised = true;
  spec.ticks = 240;
  const std::uint16_t active = ControlWord::kRequestActive, hold = ControlWord::kRequestHold,
                      off = ControlWord::kRequestDisabled, reset = ControlWord::kFaultReset;
  spec.master_script = {{0, active, 0.280f},       {100, hold, 0.280f},
                        {130, hold | reset, 0.280f}, {131, hold, 0.280f},
                        {140, active, 0.285f},     {200, off | reset, 0.285f},
                        {201, off, 0.285f},        {220, active, 0.285f}};
  spec.faults = {{FaultKind::kOverrun, 0.110, plant_sim::default_param(FaultKind::kOverrun)},
                 {FaultKind::kOffset, 0.170, plant_sim::default_param(FaultKind::kOffset)}};
  const plant_sim::Trace t = identical("state machine", spec, link);
  // One transition per tick: DISABLED, HOLD, ACTIVE.
  CHECK(state_at(t, 0) == S::kDisabled);
  CHECK(state_at(t, 1) == S::kHold);
  CHECK(state_at(t, 2) == S::kActive);
  // The 5 mm move is done (within 50 um) before the master asks for HOLD.
  CHECK(std::abs(t.rows[99].y_m - 0.280) < 50e-6);
  // HOLD holds the position captured at entry (exactly the reading).
  CHECK(state_at(t, 100) == S::kHold);
  CHECK(t.rows[100].r_m == t.rows[100].y_m && t.rows[110].r_m == t.rows[100].r_m);
  // The overrun of tick 110 is seen by tick 111 (the previous tick's
  // compute time): FAULT_REACTION then FAULT_HOLD (reaction HOLD).
  CHECK(t.rows[111].fault_taken == static_cast<std::uint8_t>(F::kOverrun));
  CHECK(state_at(t, 111) == S::kFaultReaction);
  CHECK(state_at(t, 112) == S::kFaultHold);
  CHECK(state_at(t, 129) == S::kFaultHold);
  // Reset with the request at HOLD, its cause gone: HOLD; then ACTIVE,
  // where the setpoint sent with the request is acknowledged (bit 12).
  CHECK(state_at(t, 130) == S::kHold);
  CHECK(state_at(t, 140) == S::kActive);
  CHECK(t.rows[140].r_m == static_cast<double>(0.285f));
  CHECK((t.rows[140].status_word & supervisor::StatusWord::kSetpointAck) != 0);
  // A 1 mm offset at tick 170 trips the innovation test within 20 ticks.
  const auto offset_taken = [&t] {
    for (std::size_t k = 170; k < t.rows.size(); ++k)
      if (t.rows[k].fault_taken != 0) return static_cast<std::int64_t>(k);
    return std::int64_t{-1};
  }();
  CHECK(offset_taken >= 170 && offset_taken <= 190);
  CHECK(t.rows.at(static_cast<std::size_t>(offset_taken)).fault_taken ==
        static_cast<std::uint8_t>(F::kInnovation));
  CHECK(state_at(t, offset_taken + 1) == S::kFaultDisabled);
  CHECK(t.rows.at(static_cast<std::size_t>(offset_taken + 1)).u_v == 0.0);
  // Reset asked with the request lowered: DISABLED; then DISABLED -> HOLD -> ACTIVE.
  CHECK(state_at(t, 199) == S::kFaultDisabled);
  CHECK(state_at(t, 200) == S::kDisabled);
  CHECK(state_at(t, 220) == S::kHold);
  CHECK(state_at(t, 221) == S::kActive);
  CHECK(state_at(t, 240) == S::kActive);
  std::printf("  overrun taken at tick 111, offset (innovation) at tick %lld\n",
              static_cast<long long>(offset_taken));
}

// Mask of fault codes.
constexpr std::uint32_t any_of(F a, F b = F::kNone, F c = F::kNone, F d = F::kNone) {
  return (supervisor::fault_bit(a) | supervisor::fault_bit(b) | supervisor::fault_bit(c) | supervisor::fault_bit(d)) &
         ~supervisor::fault_bit(F::kNone);
}

// One injected fault: identical on both paths, an expected fault (codes:
// a mask) within [lo, hi] ticks of the injection, and the end state.
void fault_kind(const plant_sim::PilLink& link, FaultKind k, Scenario sc, double t_s,
                double duration_s, std::uint32_t codes, std::int64_t lo, std::int64_t hi, S end) {
  const RunSpec spec = fault_spec(k, sc, t_s, duration_s);
  const std::string what = std::string(plant_sim::fault_name(k)) + (sc == Scenario::kShort ? " short" : " long");
  const plant_sim::Trace t = identical(what.c_str(), spec, link);
  const Taken f = first_fault(t);
  const std::int64_t inject = spec.faults[0].tick();
  CHECK((supervisor::fault_bit(f.code) & codes) != 0);
  CHECK(f.tick - inject >= lo && f.tick - inject <= hi);
  CHECK(state_at(t, spec.ticks) == end);
}

// The whole campaign (plant_sim::campaign_spec: 2 um of seeded sensor
// noise, monitors and innovation scale set for it, the return move at
// 0.3 s), every run against its host run; the number of runs.
int campaign(const plant_sim::PilLink& link) {
  int runs = 0;
  for (const FaultKind k : plant_sim::kAllFaultKinds)
    for (const Scenario sc : {Scenario::kShort, Scenario::kLong})
      for (const double t_s : plant_sim::kCampaignTimesS) {
        char what[64];
        std::snprintf(what, sizeof what, "%s %s %.2f s", std::string(plant_sim::fault_name(k)).c_str(),
                      sc == Scenario::kShort ? "short" : "long", t_s);
        identical(what, plant_sim::campaign_spec(k, sc, t_s), link);
        ++runs;
      }
  return runs;
}

}  // namespace

// usage: test_pil_supervised IMAGE.elf [--campaign]
// --campaign: only the whole fault campaign (72 runs of 601 ticks, a few
// minutes), each against its host run.
int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || (argc == 3 && std::string(argv[2]) != "--campaign")) {
    std::fprintf(stderr, "usage: test_pil_supervised IMAGE.elf [--campaign]\n");
    return 2;
  }
  plant_sim::PilLink link;
  link.path = argv[1];
  // On a loaded machine (2 cores, load 10) a tick reply under -icount
  // took up to 0.5 s and now and then beyond aquasim's 2 s; the plant
  // waits here, and the test is about what the target computes, not when.
  link.reply_timeout_ms = 10000;
  if (argc == 3) {
    link.reply_timeout_ms = 30000;
    std::printf("%d campaign runs compared\n", campaign(link));
    return test::finish("test_pil_supervised --campaign");
  }
  // One campaign run, cut short: the noisy configuration over the link.
  const RunSpec noisy = [] {
    RunSpec spec = plant_sim::campaign_spec(FaultKind::kStuck, Scenario::kShort, 0.02);
    spec.ticks = 40;
    return spec;
  }();
  const plant_sim::Trace n = identical("campaign stuck (2 um)", noisy, link);
  CHECK(first_fault(n).code == F::kSensorFrozen || first_fault(n).code == F::kInnovation);
  CHECK(first_fault(n).tick - 20 >= 0 && first_fault(n).tick - 20 <= 20);
  state_machine_sequence(link);
  // Bounds: the (open-wire 1-2 ticks; stuck, offset, valve-sign
  // 20 ms) and the campaign's (load-jam 100 ticks); the link timeout's
  // default is 50 ticks, counted from the first silent tick.
  struct Case {
    FaultKind kind;
    Scenario scenario;
    double t_s, duration_s;
    std::uint32_t codes;
    std::int64_t lo, hi;
    S end;
  };
  const Scenario sh = Scenario::kShort, lg = Scenario::kLong;
  const Case cases[] = {
      {FaultKind::kOpenWire, sh, 0.03, 0.04, any_of(F::kPositionRange), 0, 1, S::kFaultDisabled},
      {FaultKind::kStuck, lg, 0.02, 0.045, any_of(F::kSensorFrozen, F::kInnovation), 0, 20, S::kFaultDisabled},
      {FaultKind::kOffset, sh, 0.03, 0.04, any_of(F::kInnovation), 0, 20, S::kFaultDisabled},
      {FaultKind::kValveStuck, sh, 0.02, 0.03, any_of(F::kDacReadback), 0, 5, S::kFaultDisabled},
      {FaultKind::kValveSign, sh, 0.01, 0.05, any_of(F::kValveDirection), 0, 20, S::kFaultDisabled},
      {FaultKind::kLoadJam, lg, 0.01, 0.06, any_of(F::kInnovation, F::kFollowingError, F::kValveDirection, F::kSensorFrozen), 0, 100, S::kFaultDisabled},
      {FaultKind::kLinkLoss, lg, 0.02, 0.075, any_of(F::kLinkTimeout), 49, 50, S::kFaultHold},
      {FaultKind::kNoiseBurst, sh, 0.02, 0.03, any_of(F::kInnovation, F::kValveDirection), 0, 20, S::kFaultDisabled},
  };
  for (const Case& c : cases)
    fault_kind(link, c.kind, c.scenario, c.t_s, c.duration_s, c.codes, c.lo, c.hi, c.end);
  return test::finish("test_pil_supervised");
}
