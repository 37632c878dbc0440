// A 1-second real-time run completes with sane numbers and the documented
// keys, beside cyclictest. Sanity bounds only (a tick count within 2 % of
// 1000, the median period within 0.5 ms of 1 ms): no performance threshold,
// so a loaded or unprivileged machine passes as long as the loop paces.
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
  const std::string dir = test::scratch_dir("aquabench_jitter");
  // Priority 0: SCHED_OTHER, so the run needs no privilege, for both tools.
  const auto r = test::run_tool(dir, AQUABENCH_PATH, "jitter --seconds 1 --priority 0 --compare-cyclictest --json '" +
                                         dir + "/jitter.json' --svg '" + dir + "/jitter.svg'");
  std::fputs(r.out.c_str(), stdout);
  std::fputs(r.err.c_str(), stderr);
  if (r.exit_code == 2 && r.err.find("rt-tests") != std::string::npos)
    std::fprintf(stderr, "cyclictest is required for this test: apt-get install rt-tests\n");
  CHECK(r.exit_code == 0);
  const test::FlatJson j = test::JsonFlattener(test::read_text(dir + "/jitter.json")).parse();
  CHECK(j.ok);
  for (const char* q : {"latency_us", "period_us", "compute_us"})
    ordered_percentiles(j, std::string("loop.") + q);
  ordered_percentiles(j, "cyclictest.latency_us");
  for (const char* k : {"p50", "p99", "p999", "max"})
    CHECK(j.kinds.count(std::string("ratio.") + k) == 1);
  CHECK(j.numbers.count("loop.ticks") == 1 && j.numbers.count("loop.missed_deadlines") == 1);
  const double ticks = j.numbers.count("loop.ticks") ? j.numbers.at("loop.ticks") : 0;
  const double missed = j.numbers.count("loop.missed_deadlines") ? j.numbers.at("loop.missed_deadlines") : 0;
  CHECK_NEAR(ticks, 1000, 20);
  CHECK(ticks + missed >= 1000);
  const double period_p50 = j.numbers.count("loop.period_us.p50") ? j.numbers.at("loop.period_us.p50") : 0;
  CHECK_NEAR(period_p50, 1000, 500);
  const std::string svg = test::read_text(dir + "/jitter.svg");
  CHECK(svg.rfind("<svg", 0) == 0 && svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("cyclictest") != std::string::npos && svg.find("aquaservo loop") != std::string::npos);
  return aquaservo::test::finish("test_jitter_smoke");
}
