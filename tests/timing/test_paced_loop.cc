// The real-time mode against a fake clock: time is injected, nothing
// sleeps. A late tick is counted as missed deadlines with the skip policy,
// the grid never drifts, and without misses the paced run is the lockstep
// run bit for bit.
#include <cstdint>
#include <vector>

#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/realtime/paced_loop.h"
#include "aquaservo/realtime/schedule.h"
#include "check.h"

namespace rt = aquaservo::realtime;
namespace ps = aquaservo::plant_sim;

namespace {

// Wakes each sleep at its deadline plus a scripted lateness. Each
// timestamp read returns the time and then advances it by read_cost_ns, so
// a healthy tick (two reads) measures a compute time of read_cost_ns and
// ends 2 * read_cost_ns after its start.
class FakeClock {
 public:
  std::int64_t now = 5000000;  // arbitrary origin
  std::int64_t read_cost_ns = 0;
  std::vector<std::int64_t> lateness_ns;  // per sleep, 0 beyond the end
  std::vector<std::int64_t> deadlines;    // every deadline slept on

  std::int64_t now_ns() const { return now; }
  void sleep_until(std::int64_t deadline_ns) {
    const std::size_t k = deadlines.size();
    deadlines.push_back(deadline_ns);
    if (deadline_ns > now) now = deadline_ns;
    if (k < lateness_ns.size()) now += lateness_ns[k];
  }
  static std::uint32_t stamp(const void* self) {
    auto* c = const_cast<FakeClock*>(static_cast<const FakeClock*>(self));
    const auto t = static_cast<std::uint32_t>(c->now);
    c->now += c->read_cost_ns;
    return t;
  }
};

void skip_policy_on_a_late_tick() {
  FakeClock clock;
  clock.read_cost_ns = 1500;
  clock.lateness_ns = {2000, 3000, 4000, 5000, 6000, 2500000};  // tick 5 wakes 2.5 ms late
  rt::PacedLoop<FakeClock> loop(ps::RunSpec{}, clock);
  const rt::PacedResult r = loop.run(20);
  // Tick 5 planned at t5 ends at t5 + 2.503 ms: t6 and t7 are passed over.
  CHECK(r.missed == 2);
  CHECK(r.ticks == 18 && r.periods == 20);
  CHECK(loop.backend().now_ticks() == 20);  // the plant lived through all 20 periods
  const auto s = loop.loop().timing().read();
  CHECK(s.missed == 2);
  CHECK(s.latency.count == 18 && s.latency.min == 0 && s.latency.max == 2500000);
  CHECK(s.compute.count == 18 && s.compute.min == 1500 && s.compute.max == 1500);
  // Grid kept: every deadline is origin + (k+1) ms, with k = 6 and 7 absent.
  const std::int64_t t0 = 5000000 + rt::kPeriodNs;
  CHECK(clock.deadlines.size() == 18);
  for (std::size_t i = 0; i < clock.deadlines.size(); ++i) {
    const std::int64_t k = static_cast<std::int64_t>(i < 6 ? i : i + 2);
    CHECK(clock.deadlines[i] == t0 + k * rt::kPeriodNs);
  }
  // Shortest period: tick 8 at t8 after tick 5 at t5 + 2.5 ms.
  CHECK(s.period.min() == 500000);
  CHECK(loop.loop().fault() == aquaservo::loop::Fault::kNone);
}

void overrunning_compute_is_a_miss() {
  FakeClock clock;
  clock.read_cost_ns = 600000;  // every tick ends 1.2 ms after its start
  rt::PacedLoop<FakeClock> loop(ps::RunSpec{}, clock);
  const rt::PacedResult r = loop.run(10);
  // Each tick ends 0.2 ms into the next period: that period is skipped.
  CHECK(r.ticks == 5 && r.missed == 5 && r.periods == 10);
  const auto s = loop.loop().timing().read();
  CHECK(s.missed == 5 && s.latency.max == 0);
  CHECK(s.period.min() == 2000000 && s.period.max() == 2000000);
}

void without_misses_equals_lockstep() {
  ps::RunSpec spec;
  spec.scenario = ps::Scenario::kLong;
  spec.ticks = 300;
  const ps::Trace trace = ps::run_sil(spec);
  FakeClock clock;
  clock.read_cost_ns = 700;
  clock.lateness_ns.assign(300, 40000);  // 40 us late every tick: no miss
  rt::PacedLoop<FakeClock> loop(spec, clock);
  const rt::PacedResult r = loop.run(300);
  CHECK(r.missed == 0 && r.ticks == 300);
  // Plant state after 300 periods equals the lockstep trace's row 300 exactly.
  for (int i = 0; i < 3; ++i) CHECK(loop.plant().state()(i, 0) == trace.rows[300].x[i]);
  CHECK(loop.backend().valve_code() == trace.rows[299].valve_code);
  const auto s = loop.loop().timing().read();
  CHECK(s.latency.min == 40000 && s.latency.max == 40000);
  CHECK(s.period.min() == 1000000 && s.period.max() == 1000000);
  CHECK(s.period.late.bins[0] == 299 && s.period.quantile(0.5) == 1000000);
}

}  // namespace

int main() {
  skip_policy_on_a_late_tick();
  overrunning_compute_is_a_miss();
  without_misses_equals_lockstep();
  return aquaservo::test::finish("test_paced_loop");
}
