// aquabench jitter: the firmware loop paced at 1 kHz in real time.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <system_error>
#include <thread>

#include <unistd.h>

#include "aquaservo/cli/cli.h"
#include "aquaservo/realtime/clock.h"
#include "aquaservo/realtime/paced_loop.h"
#include "aquaservo/realtime/rt_setup.h"
#include "commands.h"
#include "cyclictest.h"
#include "latency_svg.h"
#include "report.h"

namespace aquaservo::aquabench {
namespace {

using cli::UsageError;

using Loop = realtime::PacedLoop<realtime::MonotonicClock>;

// The paced thread: real-time setup, then the loop. Warnings go out before
// the first tick, one line each.
void paced_thread(Loop& loop, const JitterOptions& o, realtime::RtStatus& status,
                  realtime::PacedResult& result) {
  status = realtime::enter_realtime(o.rt);
  for (const std::string& w : status.warnings)
    std::fprintf(stderr, "aquabench jitter: warning: %s\n", w.c_str());
  result = loop.run(static_cast<std::int64_t>(o.seconds) * hal::kTicksPerSecond);
  realtime::leave_realtime(status);
}

void print_row(const char* name, const Percentiles& p) {
  std::printf("  %-22s %9.2f %9.2f %9.2f %9.2f %9.2f\n", name, p.min, p.p50, p.p99, p.p999, p.max);
}

double ratio(double a, double b) { return b > 0 ? a / b : NAN; }

std::vector<std::pair<double, std::uint64_t>> loop_bins(const timing::HistogramData<>& h) {
  std::vector<std::pair<double, std::uint64_t>> out;
  for (std::size_t i = 0; i < h.bins.size(); ++i)
    if (h.bins[i] != 0) out.emplace_back(timing::HistogramData<>::Bins::lower(i) / 1000.0, h.bins[i]);
  return out;
}

}  // namespace

cli::Command jitter_command(JitterOptions& o) {
  return {"aquabench jitter", "runs the firmware loop at 1 kHz in real time and prints wake-up latency, "
          "period and compute-time percentiles and missed deadlines", {
      cli::integer("--seconds", "N", "s", o.seconds, 1, 3600, "how long the paced loop runs"),
      cli::integer("--priority", "P", "(0 = SCHED_OTHER)", o.rt.priority, 0, 99, "SCHED_FIFO priority of the loop thread"),
      cli::integer("--cpu", "C", "(CPU index; -1 = any)", o.rt.cpu, -1, realtime::online_cpus() - 1,
                   "pin the loop thread to this CPU"),
      cli::output("--json", o.json_path, "results as JSON", cli::kStdoutAllowed),
      cli::output("--svg", o.svg_path, "latency histogram"),
      cli::option("--compare-cyclictest", o.compare, "also run cyclictest (rt-tests) at the same settings"),
  }, ""};
}

int cmd_jitter(int argc, char** argv) {
  JitterOptions o;
  if (!cli::parse(jitter_command(o), argc, argv)) return 0;
  std::string cyclictest_exe;
  if (o.compare) {
    cyclictest_exe = find_cyclictest();
    if (cyclictest_exe.empty())
      throw UsageError("--compare-cyclictest: cyclictest not found on PATH "
                       "(install Debian package rt-tests)");
  }
  const Machine machine = this_machine();
  std::printf("aquabench jitter: %d s at 1 kHz, priority %d, cpu %s; %s\n", o.seconds,
              o.rt.priority, o.rt.cpu < 0 ? "any" : std::to_string(o.rt.cpu).c_str(),
              describe(machine).c_str());

  realtime::MonotonicClock clock;
  auto loop = std::make_unique<Loop>(plant_sim::RunSpec{}, clock);
  realtime::RtStatus status;
  realtime::PacedResult result;
  std::fflush(stdout);  // the header before any progress on stderr
  std::thread worker;
  try {
    worker = std::thread(paced_thread, std::ref(*loop), std::cref(o), std::ref(status), std::ref(result));
  } catch (const std::system_error& e) {
    throw cli::RunError(std::string("cannot start the paced loop thread: ") + e.what());
  }
  // Live progress from snapshots, read while the loop keeps running: one
  // line on a terminal's stderr, rewritten in place and erased before the
  // results, so it never mixes with them; nothing when stderr is not a tty.
  const bool progress = ::isatty(2) == 1;
  for (int s = 1; s < o.seconds; ++s) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    if (!progress) continue;
    const timing::TimingSnapshot snap = loop->loop().timing().read();
    std::fprintf(stderr, "\r  %3d/%d s: %u ticks run, %u periods missed, latency max %.1f \u00b5s ", s,
                 o.seconds, snap.latency.count, snap.missed,
                 snap.latency.count ? snap.latency.max / 1000.0 : 0.0);
  }
  worker.join();
  if (progress && o.seconds > 1) std::fputs("\r\033[K", stderr);

  const timing::TimingSnapshot snap = loop->loop().timing().read();
  const double ns_per_unit = 1e9 / static_cast<double>(loop->backend().timestamp_hz());
  const Percentiles lat = percentiles_us(snap.latency, ns_per_unit);
  const Percentiles per = percentiles_us(snap.period, ns_per_unit);
  const Percentiles cmp = percentiles_us(snap.compute, ns_per_unit);
  std::printf("  SCHED_FIFO %s, memory %s, pinned %s, cpu_dma_latency 0 %s\n",
              status.fifo ? "yes" : "no", status.memory_locked ? "locked" : "not locked",
              status.pinned ? "yes" : "no", status.no_idle ? "yes" : "no");
  std::printf("  %-23s %9s %9s %9s %9s %9s\n", "\u00b5s", "min", "p50", "p99", "p99.9", "max");
  print_row("loop latency", lat);
  print_row("loop period", per);
  print_row("loop compute", cmp);
  std::printf("  periods %lld = %lld ticks run + %llu missed deadlines (periods skipped); loop fault %d\n",
              static_cast<long long>(result.periods), static_cast<long long>(result.ticks),
              static_cast<unsigned long long>(result.missed),
              static_cast<int>(loop->loop().fault()));

  std::string json = "{\n  \"machine\": " + json_machine(machine) +
                     ",\n  \"settings\": {\"seconds\": " + std::to_string(o.seconds) +
                     ", \"priority\": " + std::to_string(o.rt.priority) +
                     ", \"cpu\": " + std::to_string(o.rt.cpu) +
                     ", \"sched_fifo\": " + (status.fifo ? "true" : "false") +
                     ", \"memory_locked\": " + (status.memory_locked ? "true" : "false") +
                     ", \"pinned\": " + (status.pinned ? "true" : "false") +
                     ", \"cpu_dma_latency_zero\": " + (status.no_idle ? "true" : "false") + "}" +
                     ",\n  \"loop\": {\"latency_us\": " + json_percentiles(lat) +
                     ", \"period_us\": " + json_percentiles(per) +
                     ", \"compute_us\": " + json_percentiles(cmp) +
                     ", \"missed_deadlines\": " + std::to_string(result.missed) +
                     ", \"ticks\": " + std::to_string(result.ticks) + "}";
  std::vector<LatencySeries> plot{{"aquaservo loop", "#1f77b4", loop_bins(snap.latency), lat}};

  if (o.compare) {
    CyclictestResult ct;
    std::string why;
    std::printf("  running %s\n", ("cyclictest at the same settings for " +
                                   std::to_string(o.seconds) + " s").c_str());
    std::fflush(stdout);
    if (!run_cyclictest(cyclictest_exe, o.rt.priority, o.rt.cpu, o.seconds, ct, why)) {
      std::fprintf(stderr, "aquabench jitter: %s\n", why.c_str());
      return 1;
    }
    const Percentiles cl = percentiles(ct);
    const Percentiles r{ratio(lat.min, cl.min), ratio(lat.p50, cl.p50), ratio(lat.p99, cl.p99),
                        ratio(lat.p999, cl.p999), ratio(lat.max, cl.max)};
    std::printf("  %s\n", ct.command.c_str());
    print_row("cyclictest latency", cl);
    print_row("ratio loop/cyclictest", r);
    json += ",\n  \"cyclictest\": {\"latency_us\": " + json_percentiles(cl) +
            ", \"samples\": " + std::to_string(ct.count) +
            ", \"command\": " + json_string(ct.command) + "}" +
            ",\n  \"ratio\": {\"p50\": " + json_number(r.p50) + ", \"p99\": " + json_number(r.p99) +
            ", \"p999\": " + json_number(r.p999) + ", \"max\": " + json_number(r.max) + "}";
    LatencySeries cs{"cyclictest", "#d62728", {}, cl};
    for (std::size_t i = 0; i < ct.bins.size(); ++i)
      if (ct.bins[i] != 0) cs.bins.emplace_back(static_cast<double>(i), ct.bins[i]);
    if (ct.overflow != 0) cs.bins.emplace_back(ct.max_us, ct.overflow);
    plot.push_back(std::move(cs));
  }
  json += "\n}\n";
  if (!o.json_path.empty()) cli::write_output("--json", o.json_path, json);
  if (!o.svg_path.empty())
    cli::write_output("--svg", o.svg_path,
                          latency_histogram_svg(plot, jitter_title({o.seconds, o.rt.priority, o.rt.cpu, status.fifo,
                                                                   status.pinned, describe(machine)})));
  return 0;
}

}  // namespace aquaservo::aquabench
