// aquabench step and sim write JSON with the documented keys, and bad
// input gets one line naming the flag, exit code 2 and no output file.
#include <string>

#include "check.h"
#include "json_keys.h"
#include "run_tool.h"

using aquaservo::test::exists;
using aquaservo::test::FlatJson;
using aquaservo::test::JsonFlattener;
using aquaservo::test::read_text;
using aquaservo::test::run_tool;

namespace {

const std::string kExe = AQUABENCH_PATH;

bool positive(const FlatJson& j, const std::string& key) {
  const auto it = j.numbers.find(key);
  const bool ok = it != j.numbers.end() && it->second > 0 && it->second < 1e12;
  if (!ok) std::fprintf(stderr, "key %s missing or not a positive number\n", key.c_str());
  return ok;
}

void step_json(const std::string& dir) {
  const auto r = run_tool(dir, kExe, "step --iterations 1000 --json '" + dir + "/step.json'");
  CHECK(r.exit_code == 0);
  const FlatJson j = JsonFlattener(read_text(dir + "/step.json")).parse();
  CHECK(j.ok);
  for (const char* e : {"observer", "measured", "differentiator"})
    for (const char* s : {"median", "p10", "p90"}) CHECK(positive(j, std::string("step_ns.") + e + "." + s));
  for (const char* s : {"median", "p10", "p90"}) CHECK(positive(j, std::string("plant_period_ns.") + s));
  CHECK(j.numbers.at("step_ns.observer.p10") <= j.numbers.at("step_ns.observer.median"));
  CHECK(j.numbers.at("step_ns.observer.median") <= j.numbers.at("step_ns.observer.p90"));
}

void sim_json(const std::string& dir) {
  const auto r = run_tool(dir, kExe, "sim --seed 7 --json '" + dir + "/sim.json'");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("seed 7") != std::string::npos);
  const FlatJson j = JsonFlattener(read_text(dir + "/sim.json")).parse();
  CHECK(j.ok);
  CHECK(positive(j, "scenario_wall_ms.short"));
  CHECK(positive(j, "scenario_wall_ms.long"));
  CHECK(positive(j, "sim_seconds_per_wall_second"));
  CHECK(positive(j, "batch_runs_per_second"));
  CHECK(j.numbers.count("batch_seed") == 1 && j.numbers.at("batch_seed") == 7);
}

// Rejected: exit 2, exactly one stderr line naming `needle`, nothing on
// stdout, no output file.
void rejected(const std::string& dir, const std::string& args, const std::string& needle) {
  const std::string out = dir + "/rejected.json";
  const auto r = run_tool(dir, kExe, args + " --json '" + out + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find(needle) != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);
  CHECK(r.out.empty());
  CHECK(!exists(out));
  if (r.err.find(needle) == std::string::npos) std::fprintf(stderr, "stderr: %s", r.err.c_str());
}

}  // namespace

int main() {
  const aquaservo::test::ScratchDir scratch("aquabench_cli");
  const std::string& dir = scratch.path();
  step_json(dir);
  sim_json(dir);
  rejected(dir, "jitter --seconds 0", "--seconds");
  rejected(dir, "jitter --seconds 2.5", "--seconds");
  rejected(dir, "jitter --priority 100", "--priority");
  rejected(dir, "jitter --cpu 4096", "--cpu");
  rejected(dir, "jitter --loud", "--loud");
  rejected(dir, "step --iterations ten", "--iterations");
  rejected(dir, "step --iterations 5", "--iterations");
  rejected(dir, "sim --seed -1", "--seed");
  rejected(dir, "frobnicate", "unknown command");
  // Unwritable path: named flag, no file.
  const auto r = run_tool(dir, kExe, "sim --json /nonexistent-dir/sim.json");
  CHECK(r.exit_code == 2 && r.err.find("--json") != std::string::npos);
  // Not a regular file: a directory is refused before the benchmark runs.
  const auto d = run_tool(dir, kExe, "sim --json '" + dir + "'");
  CHECK(d.exit_code == 2 && d.err.find("--json") != std::string::npos && d.out.empty());
  const auto e = run_tool(dir, kExe, "step --json ''");
  CHECK(e.exit_code == 2 && e.out.empty());
  // cyclictest missing: a clear error naming the package, before any run.
  const auto m = run_tool(dir, kExe, "jitter --seconds 1 --compare-cyclictest --json '" + dir +
                                         "/ct.json'", "PATH=/nonexistent");
  CHECK(m.exit_code == 2 && m.err.find("rt-tests") != std::string::npos && m.out.empty());
  CHECK(!exists(dir + "/ct.json"));
  // Without the memory to start its thread (ulimit -v), jitter ends with
  // one line and exit 1 (it used to abort with 134 on std::system_error).
  const auto u = run_tool(dir, kExe, "jitter --seconds 1", "ulimit -v 12000;");
  CHECK(u.exit_code == 1);
  CHECK(!u.err.empty() && u.err.find('\n') == u.err.size() - 1);
  // Every command's --help exits 0 with its flags on stdout.
  for (const char* cmd : {"jitter", "step", "sim", "target"}) {
    const auto h = run_tool(dir, kExe, std::string(cmd) + " --help");
    CHECK(h.exit_code == 0 && h.out.find("--json") != std::string::npos && h.err.empty());
  }
  return aquaservo::test::finish("test_aquabench_cli");
}
