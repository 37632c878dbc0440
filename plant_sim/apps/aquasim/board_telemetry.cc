// The telemetry actions of `aquasim board` (docs/target.md, "Bench
// commands"): trace-arm, trace-trigger, trace-download (the capture as the
// CSV `aquasim run --csv` writes) and timing (the loop's latency, period
// and compute records, printed and optionally as JSON). Every value the
// board reports is checked by the telemetry client before it is used; a
// file is written only after the whole download passed.
#include <cstdio>
#include <sstream>
#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/telemetry_client.h"
#include "commands.h"

namespace aquaservo::aquasim {

namespace {

const char* cause_name(trace::TriggerCause c) {
  switch (c) {
    case trace::TriggerCause::kCommand: return "command";
    case trace::TriggerCause::kFault: return "fault";
    case trace::TriggerCause::kNone: break;
  }
  return "none";
}

// One histogram's figures in counts of the board's clock.
struct Figures {
  std::uint32_t count, min, p50, p99, p999, max;
};

template <class H>
Figures figures(const H& h, std::uint32_t count, std::uint32_t min, std::uint32_t max) {
  return {count, min, h.quantile(0.5), h.quantile(0.99), h.quantile(0.999), max};
}

void print_figures(const char* name, const Figures& f, double us) {
  std::printf("  %-8s %10u ticks  min %.3f  p50 %.3f  p99 %.3f  p99.9 %.3f  max %.3f us\n", name, f.count,
              f.min * us, f.p50 * us, f.p99 * us, f.p999 * us, f.max * us);
}

std::string json_figures(const Figures& f) {
  return "\"count\": " + std::to_string(f.count) + ", \"min\": " + std::to_string(f.min) +
         ", \"p50\": " + std::to_string(f.p50) + ", \"p99\": " + std::to_string(f.p99) +
         ", \"p999\": " + std::to_string(f.p999) + ", \"max\": " + std::to_string(f.max);
}

// Non-zero bins as [lower, upper, samples] in counts (deviations for the period's sides).
std::string json_bins(const timing::HistogramData<>& h) {
  using Bins = timing::HistogramData<>::Bins;
  std::string out = "[";
  for (std::size_t i = 0; i < h.bins.size(); ++i) {
    if (h.bins[i] == 0) continue;
    if (out.size() > 1) out += ", ";
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive)
    // on "[" + std::to_string(...), the const char* + string temporary.
    out += '[';
    out += std::to_string(Bins::lower(i));
    out += ", ";
    out += std::to_string(Bins::upper(i));
    out += ", ";
    out += std::to_string(h.bins[i]);
    out += ']';
  }
  return out + "]";
}

std::string timing_json(const plant_sim::TimingDownload& d, std::uint32_t hz, const Figures& lat,
                        const Figures& per, const Figures& cmp) {
  const timing::TimingSnapshot& r = d.records;
  return "{\n  \"timestamp_hz\": " + std::to_string(hz) + ", \"snapshot\": " + std::to_string(d.summary.snapshot) +
         ", \"missed\": " + std::to_string(r.missed) + ",\n  \"latency\": {" + json_figures(lat) +
         ", \"bins\": " + json_bins(r.latency) + "},\n  \"period\": {\"reference\": " +
         std::to_string(r.period.reference) + ", " + json_figures(per) +
         ", \"early_bins\": " + json_bins(r.period.early) + ", \"late_bins\": " + json_bins(r.period.late) +
         "},\n  \"compute\": {" + json_figures(cmp) + ", \"bins\": " + json_bins(r.compute) +
         "},\n  \"unit\": \"counts of the board's timestamp clock (timestamp_hz); bins [lower, upper, samples], "
         "the period's as deviations from its reference\"\n}\n";
}

int fail(const char* action, const plant_sim::TelemetryClient& c) { return board_failed(action, c.error()); }

}  // namespace

int board_telemetry_action(const std::string& action, plant_sim::PilSession& s,
                           const protocol::HelloReply& hello, const BoardOptions& o) {
  const char* name = action.c_str();
  plant_sim::TelemetryClient c(s, hello);
  if (action == "trace-arm") {
    if (!c.arm(static_cast<std::uint16_t>(o.post_ticks), o.trigger == 0)) return fail(name, c);
    std::printf("trace armed: %d ticks after the trigger, trigger %s\n", o.post_ticks,
                o.trigger == 0 ? "on a fault or trace-trigger" : "on trace-trigger only");
    return 0;
  }
  if (action == "trace-trigger") {
    if (!c.trigger()) return fail(name, c);
    std::printf("trace trigger sent (taken by the board's next tick)\n");
    return 0;
  }
  if (action == "trace-download") {
    plant_sim::TraceCapture cap;
    if (!c.download(cap, static_cast<int>(o.freeze_wait_s * 1000.0))) return fail(name, c);
    const protocol::TraceInfo& i = cap.info;
    const trace::TraceSample& t = cap.records[i.trigger_index];
    std::printf("trace: capture %u, %u records (ticks %u..%u), trigger at record %u (tick %u, %s",
                i.capture, i.size, i.first_tick, i.first_tick + i.size - 1u, i.trigger_index, t.tick,
                cause_name(i.cause));
    if (t.fault_taken != 0) std::printf(", fault code %u", static_cast<unsigned>(t.fault_taken));
    std::printf("), %d frames, %d records asked for again\n", cap.frames, cap.rerequested);
    std::ostringstream csv;
    plant_sim::write_csv(csv, plant_sim::capture_trace(cap, hello.dac));
    cli::write_output("--csv", o.csv_path, csv.str());
    return 0;
  }
  if (action == "timing") {
    plant_sim::TimingDownload d;
    if (!c.timing(d)) return fail(name, c);
    const timing::TimingSnapshot& r = d.records;
    const double us = 1e6 / static_cast<double>(hello.timestamp_hz);
    const Figures lat = figures(r.latency, r.latency.count, r.latency.min, r.latency.max);
    const Figures per = figures(r.period, r.period.count(), r.period.min(), r.period.max());
    const Figures cmp = figures(r.compute, r.compute.count, r.compute.min, r.compute.max);
    std::printf("timing records (snapshot %u, %u Hz clock, %d frames): %u missed deadlines\n", d.summary.snapshot,
                hello.timestamp_hz, d.frames, r.missed);
    print_figures("latency", lat, us);
    print_figures("period", per, us);
    print_figures("compute", cmp, us);
    if (!o.json_path.empty()) cli::write_output("--json", o.json_path, timing_json(d, hello.timestamp_hz, lat, per, cmp));
    return 0;
  }
  return -1;
}

}  // namespace aquaservo::aquasim
