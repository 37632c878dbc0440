// The Cortex-M0 image's cut-down records over the link (docs/target.md,
// "What 16 KiB of RAM cut"): its trace ring holds AQUASERVO_M0_TRACE_DEPTH
// ticks, and its timing histograms have fewer sub-bucket bits, which the
// host re-bins into its 5-bit layout at each target bin's lower edge. 300
// supervised ticks of the short step; the downloaded compute histogram
// must equal the replies' compute times binned the target's way, then
// moved to the host layout (count, min and max exact), and a trace capture
// must hold exactly the ring's depth.
//
// usage: test_timing_microbit M0_IMAGE.elf TRACE_DEPTH SUB_BITS
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/telemetry_client.h"
#include "check.h"
#include "qemu_target.h"

using namespace aquaservo;

namespace {

// What the host should read for values vs, binned with kBits sub-bucket
// bits on the target.
template <unsigned kBits>
timing::HistogramData<> rebinned(const std::vector<std::uint32_t>& vs) {
  timing::HistogramData<kBits> target{};
  for (std::uint32_t v : vs) target.add(v);
  timing::HistogramData<> host{};
  for (std::size_t i = 0; i < target.bins.size(); ++i)
    host.bins[timing::LogBins<5>::index(timing::LogBins<kBits>::lower(i))] += target.bins[i];
  host.count = target.count;
  host.min = target.min;
  host.max = target.max;
  return host;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s M0_IMAGE.elf TRACE_DEPTH SUB_BITS\n", argv[0]);
    return 2;
  }
  const std::size_t depth = std::strtoul(argv[2], nullptr, 10);
  const unsigned bits = static_cast<unsigned>(std::strtoul(argv[3], nullptr, 10));
  CHECK(bits == 1);  // the expectation below is instantiated for the preset's value
  plant_sim::PilTarget target;
  char* open_argv[] = {argv[0], argv[1]};
  if (const int rc = test::open_qemu_target(2, open_argv, "test_timing_microbit", true, target)) return rc;
  plant_sim::PilSession& s = target.session();
  const protocol::HelloReply hello = target.hello();
  CHECK(hello.board == protocol::BoardId::kQemuMicrobit);
  plant_sim::TelemetryClient tc(s, hello);

  plant_sim::RunSpec spec;  // the short step
  const float r_m = static_cast<float>(plant_sim::run_targets(spec).setpoint_m);
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true, supervisor::Reaction::kHold, 0.0f,
                                    10000};
  CHECK(s.link_mode() && s.configure(plant_sim::controller_config(spec)) && s.monitor_set(watch));
  // A post-trigger count at the ring's capacity is refused, one below it is taken.
  CHECK(!tc.arm(static_cast<std::uint16_t>(depth), false));
  CHECK(tc.arm(static_cast<std::uint16_t>(depth - 1), false));

  const auto plant = plant_sim::make_plant(spec);
  plant_sim::SensorModel sensors(spec.converters);
  std::vector<std::uint32_t> computes;
  for (std::uint32_t k = 0; k < 300; ++k) {
    if (k == 100) CHECK(tc.trigger());
    protocol::TickReply t{};
    CHECK(s.tick({k, sensors.sample(*plant), supervisor::ControlWord::kRequestActive, true, true, r_m}, t));
    computes.push_back(t.compute);
    plant->advance(t.valve_enabled ? hal::counts_to_volts(t.valve_code, hello.dac) : 0.0);
  }
  plant_sim::TraceCapture cap;
  CHECK(tc.download(cap, 1000));
  std::printf("trace: capacity %u, %zu records, trigger index %u\n", cap.info.capacity, cap.records.size(),
              cap.info.trigger_index);
  CHECK(cap.info.capacity == depth && cap.records.size() == depth && cap.info.trigger_index == 0);

  plant_sim::TimingDownload td;
  const bool ok = tc.timing(td);
  if (!ok) std::fprintf(stderr, "timing: %s\n", tc.error().c_str());
  CHECK(ok);
  std::printf("timing: %u sub-bucket bits, %u bins; compute %u ticks, %u..%u counts, %d frames\n",
              td.summary.sub_bits, td.summary.bins, td.records.compute.count, td.records.compute.min,
              td.records.compute.max, td.frames);
  CHECK(td.summary.sub_bits == bits && td.summary.bins == timing::LogBins<1>::kCount);
  const timing::HistogramData<> want = rebinned<1>(computes);
  CHECK(std::memcmp(&td.records.compute, &want, sizeof want) == 0);
  CHECK(td.records.latency.count == computes.size() && td.records.period.count() == computes.size() - 1);
  return test::finish("test_timing_microbit");
}
