// The data-sheet family (docs/cylinders, issue 18): every cylinder's
// default design accepted with its valve dynamics, then profiled moves and
// a step on its nonlinear plant with the valve's second-order spool, 5 um
// rms sensor noise (seed 18, logged), the Kalman observer and the
// supervisor running. Bounds (the "Numbers to reach"):
//  - design: check_design() and the host check (valve + 1-tick delay)
//    accept it;
//  - profiled moves of 50 % and of 5 % of the stroke from 25 % of it,
//    under the set's default limits (motion::default_limits with the
//    set's valve: behind a valve with dynamics the cruise is 0.63 Kqa U):
//    settle (2 % band, 0.1 mm floor: move_metrics) within 1.3x the move's
//    own profile duration (the time its reference takes to reach the
//    target), overshoot <= 1 % (the numbers, on every member);
//  - a step of 1 % of the stroke (the paper's law, no profile): settled
//    (its overshoot, 3-16 % through the valve stage, is printed, not
//    bounded: the issue bounds moves);
//  - every run: position peak-to-peak over the last 20 % of the run
//    <= 20 um, |u| below the valve limit over that window (not at the
//    rail); the step runs supervised (run_sil supervises a step setpoint
//    only) with no supervisor fault.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/family.h"
#include "check.h"

using namespace aquaservo;

namespace {

constexpr double kSettleFactor = 1.3;     // the issue's, every profiled move
constexpr double kMaxOvershootPct = 1.0;  // the issue's, every profiled move
constexpr double kMaxTailPpM = 20e-6;

}  // namespace

int main() {
  std::vector<plant_sim::FamilyMember> family;
  std::string why;
  CHECK(plant_sim::read_family(AQUASERVO_CYLINDERS_DIR, family, why));
  if (!why.empty()) std::printf("%s\n", why.c_str());
  CHECK(family.size() >= 10);
  std::printf("sensor noise seed %llu\n", static_cast<unsigned long long>(plant_sim::kFamilySeed));
  for (const plant_sim::FamilyMember& m : family) {
    const params::ParamSet& p = m.file.params;
    CHECK(p.valve_bandwidth_hz >= 20.0 && p.valve_bandwidth_hz <= 200.0);  // valve dynamics on
    CHECK(p.sensor_noise_std_m == 5e-6);
    CHECK(p.design_observer_gain == static_cast<std::uint8_t>(core::ObserverGain::kKalman));
    const params::DesignCheck d = params::check_design(p);
    const plant_sim::LoopVerdict v = plant_sim::judge_loop(p, d, core::kControlPeriodS);
    std::printf("%s: %s\n", m.name.c_str(), v.reason.c_str());
    CHECK(d.ok() && v.ok());
    for (const plant_sim::FamilyRunKind& k : plant_sim::kFamilyRuns) {
      const plant_sim::FamilyRun j = plant_sim::run_family(m.file, k);
      std::printf("  %s %.3f -> %.3f m: settle %.4f s (profile %.4f s, 1.3x %.4f s), overshoot %.3f %%, "
                  "tail p-p %.2f um, tail |u| %.3f V, faults %d (first %u)\n",
                  j.step ? "step" : "move", j.start_m, j.target_m, j.settle_s, j.profile_s,
                  kSettleFactor * j.profile_s, j.overshoot_pct, j.tail_pp_m * 1e6, j.tail_max_u_v, j.faults,
                  j.first_fault);
      CHECK(std::isfinite(j.settle_s));
      if (!k.step) {
        CHECK(j.settle_s <= kSettleFactor * j.profile_s);
        CHECK(j.overshoot_pct <= kMaxOvershootPct);
      }
      CHECK(j.tail_pp_m <= kMaxTailPpM);
      CHECK(j.tail_max_u_v < p.valve_supply_limit_v);
      CHECK(j.faults == 0);
    }
  }
  return test::finish("test_family_runs");
}
