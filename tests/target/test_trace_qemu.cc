// Trace capture and timing download on the QEMU image (protocol telemetry
// group): the host closes the loop around the image with the simulated
// plant over supervised tick frames, arms the capture, triggers it by
// command, then (second capture) by a fault (an open-wire code), downloads
// both through the telemetry client and the CSV writer, and checks every
// CSV value against what the host sent and received in the same session:
// t = tick / 1000, r, y, xh1..3 and state, status, fault bit for bit (read back as the run CSV reads
// them), u = the valve code's voltage, 0 V with the enable off. The timing
// records' compute histogram must equal, bin for bin, the histogram of the
// compute times the tick replies carried; latency and compute counts equal
// the ticks run.
//
// usage: test_trace_qemu IMAGE.elf
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/telemetry_client.h"
#include "aquaservo/plant_sim/trace.h"
#include "check.h"
#include "qemu_target.h"

using namespace aquaservo;

namespace {

// What the host sent and got back for one supervised tick.
struct Sent {
  std::int32_t code;
  protocol::TickReply reply;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The CSV of a capture, read back as `aquasim plot` / `identify` read it.
plant_sim::Trace csv_roundtrip(const plant_sim::TraceCapture& cap, const hal::DacScale& dac) {
  std::ostringstream out;
  plant_sim::write_csv(out, plant_sim::capture_trace(cap, dac));
  std::istringstream in(out.str());
  plant_sim::Trace back;
  std::string why;
  CHECK(plant_sim::read_csv(in, back, why));
  if (!why.empty()) std::fprintf(stderr, "read_csv: %s\n", why.c_str());
  return back;
}

// Every CSV row against the host's own record of that tick.
int compare(const plant_sim::Trace& csv, const plant_sim::TraceCapture& cap, const std::vector<Sent>& sent,
            const hal::AdcScale& adc, const hal::DacScale& dac) {
  int bad = 0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const plant_sim::TraceRow& row = csv.rows[k];
    const std::uint32_t tick = cap.info.first_tick + static_cast<std::uint32_t>(k);
    const Sent& s = sent[tick];
    const protocol::TickReply& r = s.reply;
    const double y = static_cast<double>(hal::counts_to_metres(s.code, adc));
    const double u = r.valve_enabled ? hal::counts_to_volts(r.valve_code, dac) : 0.0;
    bool ok = same_bits(row.t_s, static_cast<double>(tick) / 1000.0) &&
              same_bits(row.r_m, static_cast<double>(r.setpoint_m)) && same_bits(row.u_v, u) &&
              same_bits(row.x[0], row.y_m) && same_bits(row.x[1], row.xh[1]) && same_bits(row.x[2], row.xh[2]);
    // y: the converted code of the tick; on the open-wire tick the loop
    // keeps the last valid position, as SIL's y does.
    ok = ok && (same_bits(row.y_m, y) || (r.fault_taken == supervisor::FaultCode::kPositionRange &&
                                          same_bits(row.y_m, csv.rows[k - 1].y_m)));
    for (int i = 0; i < 3; ++i) ok = ok && same_bits(row.xh[i], static_cast<double>(r.estimate[i]));
    const trace::TraceSample& rec = cap.records[k];
    ok = ok && rec.status_word == r.status_word && rec.fault_taken == static_cast<std::uint8_t>(r.fault_taken) &&
         rec.valve_code == r.valve_code;
    // The CSV's supervisor columns (state, status, fault) say the same.
    ok = ok && csv.supervised && row.status_word == r.status_word &&
         row.state == (r.status_word & supervisor::StatusWord::kStateMask) &&
         row.fault_taken == static_cast<std::uint8_t>(r.fault_taken);
    if (!ok && ++bad <= 3)
      std::fprintf(stderr,
                   "trace row %zu (tick %u) differs from the session: t %.9g r %.9g/%.9g y %.9g/%.9g u %.9g/%.9g "
                   "xh %.9g/%.9g status %04x/%04x code %d/%d\n",
                   k, tick, row.t_s, row.r_m, static_cast<double>(r.setpoint_m), row.y_m, y, row.u_v, u, row.xh[0],
                   static_cast<double>(r.estimate[0]), rec.status_word, r.status_word, rec.valve_code, r.valve_code);
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  plant_sim::PilTarget target;
  if (const int rc = test::open_qemu_target(argc, argv, "test_trace_qemu", true, target)) return rc;
  plant_sim::PilSession& s = target.session();
  const protocol::HelloReply hello = target.hello();
  plant_sim::TelemetryClient tc(s, hello);
  using supervisor::ControlWord;
  using supervisor::DeviceState;

  plant_sim::RunSpec spec;  // the short step: 0.25 -> 0.28 m
  const float r_m = static_cast<float>(plant_sim::run_targets(spec).setpoint_m);
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true, supervisor::Reaction::kHold, 0.0f,
                                    10000};
  CHECK(s.link_mode() && s.configure(plant_sim::controller_config(spec)) && s.monitor_set(watch));

  // Before arming: no download.
  plant_sim::TraceCapture cap;
  CHECK(!tc.download(cap, 0));
  std::printf("unarmed download: %s\n", tc.error().c_str());
  CHECK(tc.arm(100, true));

  const auto plant = plant_sim::make_plant(spec);
  plant_sim::SensorModel sensors(spec.converters);
  std::vector<Sent> sent;
  std::vector<std::uint32_t> computes;
  bool open_wire = false;
  const auto run = [&](int n) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t k = static_cast<std::uint32_t>(sent.size());
      hal::SensorSample smp = sensors.sample(*plant);
      if (open_wire) smp.position_code = hello.adc.min_code - 1;  // below the converter's range
      protocol::TickReply t{};
      CHECK(s.tick({k, smp, ControlWord::kRequestActive, true, true, r_m}, t));
      sent.push_back({smp.position_code, t});
      computes.push_back(t.compute);
      plant->advance(t.valve_enabled ? hal::counts_to_volts(t.valve_code, hello.dac) : 0.0);
      open_wire = false;
    }
  };

  // 1. Command trigger: 600 ticks (the step), trigger, 150 more; the ring
  // freezes 100 ticks after the trigger tick with 411 before it.
  run(600);
  CHECK(static_cast<DeviceState>(sent.back().reply.status_word & 0xF) == DeviceState::kActive);
  CHECK(tc.trigger());
  run(150);
  if (!tc.download(cap, 1000)) {
    std::fprintf(stderr, "download: %s\n", tc.error().c_str());
    CHECK(false);
  }
  std::printf("capture %u: %zu records from tick %u, trigger at %u (%s), %d frames, %d asked again\n",
              cap.info.capture, cap.records.size(), cap.info.first_tick, cap.info.trigger_index,
              cap.info.cause == trace::TriggerCause::kCommand ? "command" : "?", cap.frames, cap.rerequested);
  CHECK(cap.info.cause == trace::TriggerCause::kCommand && cap.records.size() == trace::kTargetDepth);
  CHECK(cap.info.trigger_index == trace::kTargetDepth - 101);
  CHECK(cap.records[cap.info.trigger_index].tick == 600);  // the tick after the command
  CHECK(cap.info.first_tick == 600u - cap.info.trigger_index);
  plant_sim::Trace csv = csv_roundtrip(cap, hello.dac);
  CHECK(csv.rows.size() == trace::kTargetDepth);
  CHECK(compare(csv, cap, sent, hello.adc, hello.dac) == 0);
  // The end of the step is in it: the position settles on the setpoint.
  CHECK(std::fabs(csv.rows.back().y_m - r_m) < 1e-4);

  // 2. Fault trigger, 20 post-trigger ticks: an open-wire code at tick 800.
  CHECK(tc.arm(20, true));
  run(50);
  open_wire = true;
  run(1);
  CHECK(sent.back().reply.fault_taken == supervisor::FaultCode::kPositionRange);
  run(40);
  CHECK(tc.download(cap, 1000));
  std::printf("capture %u: %zu records from tick %u, trigger at %u (fault %u)\n", cap.info.capture,
              cap.records.size(), cap.info.first_tick, cap.info.trigger_index,
              static_cast<unsigned>(cap.records[cap.info.trigger_index].fault_taken));
  CHECK(cap.info.cause == trace::TriggerCause::kFault && cap.records.size() == 71);
  CHECK(cap.info.trigger_index == 50 && cap.records[50].tick == 800 && cap.info.first_tick == 750);
  CHECK((cap.records[50].cause_mask & supervisor::fault_bit(supervisor::FaultCode::kPositionRange)) != 0);
  csv = csv_roundtrip(cap, hello.dac);
  CHECK(compare(csv, cap, sent, hello.adc, hello.dac) == 0);
  // The enable dropped on the fault tick: u is 0 V from there on.
  CHECK((cap.records[49].flags & trace::kFlagEnabled) && !(cap.records[50].flags & trace::kFlagEnabled));
  CHECK(csv.rows[50].u_v == 0.0 && csv.rows[70].u_v == 0.0);

  // 3. Timing records: every supervised tick, compute exactly as replied.
  plant_sim::TimingDownload td;
  CHECK(tc.timing(td));
  timing::HistogramData<> want{};
  for (std::uint32_t c : computes) want.add(c);
  std::printf("timing: %u ticks, compute %u..%u counts of %u Hz, latency max %u, %d frames\n",
              td.records.compute.count, td.records.compute.min, td.records.compute.max, hello.timestamp_hz,
              td.records.latency.max, td.frames);
  CHECK(td.records.latency.count == sent.size() && td.records.period.count() == sent.size() - 1);
  CHECK(std::memcmp(&td.records.compute, &want, sizeof want) == 0);
  return test::finish("test_trace_qemu");
}
