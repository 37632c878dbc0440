// A 1-second real-time run completes with sane numbers and the documented
// keys, and a second one beside cyclictest. Sanity bounds only (a tick
// count within 2 % of 1000, the median period within 0.5 ms of 1 ms, half
// of cyclictest's samples): no performance threshold, so a loaded or
// unprivileged machine passes as long as the loop paces.
#include <string>

#include "check.h"
#include "json_keys.h"
#include "run_tool.h"

namespace test = aquaservo::test;

namespace {

// Percentiles present, non-negative and in order.
void ordered_percentiles(const test::FlatJson& j, const std::string& base) {
  const char* keys[] = {"min", "p50", "p99", "p999", "max"};
  double prev = -1;
  for (const char* k : keys) {
    const auto it = j.numbers.find(base + "." + k);
    CHECK(it != j.numbers.end());
    if (it == j.numbers.end()) continue;
    CHECK(it->second >= 0 && it->second >= prev);
    prev = it->second;
  }
}

}  // namespace

int main() {
  const test::ScratchDir scratch("aquabench_jitter");
  const std::string& dir = scratch.path();
  // 1. The loop alone at the default SCHED_FIFO 80 (a warning and normal
  //    priority where that is not permitted): the sanity bounds.
  const auto a = test::run_tool(dir, AQUABENCH_PATH, "jitter --seconds 1 --json '" + dir + "/loop.json'");
  std::fputs(a.out.c_str(), stdout);
  CHECK(a.exit_code == 0);
  const test::FlatJson l = test::JsonFlattener(test::read_text(dir + "/loop.json")).parse();
  CHECK(l.ok);
  for (const char* q : {"latency_us", "period_us", "compute_us"})
    ordered_percentiles(l, std::string("loop.") + q);
  CHECK(l.kinds.count("cyclictest") == 0 && l.kinds.count("ratio") == 0);
  CHECK(l.numbers.count("loop.ticks") == 1 && l.numbers.count("loop.missed_deadlines") == 1);
  const double ticks = l.numbers.count("loop.ticks") ? l.numbers.at("loop.ticks") : 0;
  const double missed =
      l.numbers.count("loop.missed_deadlines") ? l.numbers.at("loop.missed_deadlines") : 0;
  // Skip policy: every elapsed period is a tick or a counted miss, so the
  // sum is the 1000 periods of 1 s whatever the load; a loaded VM may miss
  // bursts, but never most of the run.
  CHECK_NEAR(ticks + missed, 1000, 2);
  CHECK(ticks >= 900);
  const double period_p50 =
      l.numbers.count("loop.period_us.p50") ? l.numbers.at("loop.period_us.p50") : 0;
  CHECK_NEAR(period_p50, 1000, 500);

  // 2. Beside cyclictest at priority 0 (SCHED_OTHER: no privilege needed by
  //    either tool): both records, the ratio and the SVG.
  const auto r = test::run_tool(dir, AQUABENCH_PATH,
                                "jitter --seconds 1 --priority 0 --compare-cyclictest --json '" + dir +
                                    "/jitter.json' --svg '" + dir + "/jitter.svg'");
  std::fputs(r.out.c_str(), stdout);
  std::fputs(r.err.c_str(), stderr);
  if (r.exit_code == 2 && r.err.find("rt-tests") != std::string::npos)
    std::fprintf(stderr, "cyclictest is required for this test: apt-get install rt-tests\n");
  CHECK(r.exit_code == 0);
  const test::FlatJson j = test::JsonFlattener(test::read_text(dir + "/jitter.json")).parse();
  CHECK(j.ok);
  ordered_percentiles(j, "loop.latency_us");
  ordered_percentiles(j, "cyclictest.latency_us");
  for (const char* k : {"p50", "p99", "p999", "max"})
    CHECK(j.kinds.count(std::string("ratio.") + k) == 1);
  CHECK(j.numbers.count("cyclictest.samples") == 1 && j.numbers.at("cyclictest.samples") >= 500);
  const std::string svg = test::read_text(dir + "/jitter.svg");
  CHECK(svg.rfind("<svg", 0) == 0 && svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("cyclictest") != std::string::npos && svg.find("aquaservo loop") != std::string::npos);
  return aquaservo::test::finish("test_jitter_smoke");
}
