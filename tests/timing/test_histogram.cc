// The histograms and the recorder count exactly what they are fed.
#include <cstdint>

#include "aquaservo/timing/log_histogram.h"
#include "aquaservo/timing/timing_recorder.h"
#include "check.h"

using aquaservo::timing::HistogramData;
using aquaservo::timing::LogBins;
using aquaservo::timing::TimingRecorder;
using Bins = LogBins<5>;

namespace {

void bin_layout() {
  // Exact below 64, then 32 bins per power of two.
  for (std::uint32_t v = 0; v < 64; ++v) CHECK(Bins::index(v) == v && Bins::lower(v) == v);
  CHECK(Bins::index(64) == 64 && Bins::index(65) == 64 && Bins::index(66) == 65);
  CHECK(Bins::lower(64) == 64 && Bins::upper(64) == 65);
  CHECK(Bins::index(1000000) == 14 * 32 + (1000000 >> 14));
  // Every bin's edges map back to it, edges are contiguous, the last bin ends at 2^32-1.
  for (std::size_t i = 0; i + 1 < Bins::kCount; ++i) {
    CHECK(Bins::index(Bins::lower(i)) == i && Bins::index(Bins::upper(i)) == i);
    CHECK(Bins::upper(i) + 1 == Bins::lower(i + 1));
  }
  CHECK(Bins::upper(Bins::kCount - 1) == 0xFFFFFFFFu);
  // Width never exceeds 1/32 of the lower edge above the exact region.
  for (std::size_t i = 64; i < Bins::kCount; ++i)
    CHECK(static_cast<double>(Bins::upper(i) - Bins::lower(i) + 1) <= Bins::lower(i) / 32.0);
}

void counts_and_quantiles() {
  HistogramData<> h;
  CHECK(h.count == 0 && h.quantile(0.5) == 0);
  // 90 x 10, 9 x 1000, 1 x 1'000'000: p50 = 10, p99 = 1000's bin, p99.9 = max.
  for (int i = 0; i < 90; ++i) h.add(10);
  for (int i = 0; i < 9; ++i) h.add(1000);
  h.add(1000000);
  CHECK(h.count == 100 && h.min == 10 && h.max == 1000000);
  CHECK(h.bins[10] == 90);
  CHECK(h.bins[Bins::index(1000)] == 9);
  CHECK(h.bins[Bins::index(1000000)] == 1);
  std::uint64_t total = 0;
  for (const std::uint32_t b : h.bins) total += b;
  CHECK(total == 100);
  CHECK(h.quantile(0.5) == 10);
  CHECK(h.quantile(0.90) == 10);
  CHECK(h.quantile(0.91) == Bins::lower(Bins::index(1000)));  // 992
  CHECK(Bins::lower(Bins::index(1000)) == 992);
  CHECK(h.quantile(0.99) == 992);
  CHECK(h.quantile(0.999) == Bins::lower(Bins::index(1000000)));
  CHECK(h.quantile(1.0) == 1000000 && h.quantile(0.0) == 10);
  // Saturation instead of wrap.
  HistogramData<> s;
  s.count = 0xFFFFFFFFu;
  s.bins[3] = 0xFFFFFFFFu;
  s.add(3);
  CHECK(s.count == 0xFFFFFFFFu && s.bins[3] == 0xFFFFFFFFu);
}

void deviation_around_a_reference() {
  aquaservo::timing::DeviationHistogramData<> d;
  d.reference = 1000000;
  CHECK(d.count() == 0 && d.quantile(0.5) == 0 && d.min() == 0 && d.max() == 0);
  for (const std::uint32_t v : {999000u, 1000000u, 1001000u, 1020000u}) d.add(v);
  CHECK(d.count() == 4 && d.early.count == 1 && d.late.count == 3);
  CHECK(d.early.bins[Bins::index(1000)] == 1 && d.late.bins[0] == 1);
  CHECK(d.late.bins[Bins::index(1000)] == 1 && d.late.bins[Bins::index(20000)] == 1);
  CHECK(d.min() == 999000 && d.max() == 1020000);
  // Read at the bin edge nearer the reference: 1000 lies in [992, 1023].
  CHECK(d.quantile(0.25) == 1000000 - 992);
  CHECK(d.quantile(0.5) == 1000000);
  CHECK(d.quantile(0.75) == 1000000 + 992);
  CHECK(d.quantile(1.0) == 1020000 && d.quantile(0.0) == 999000);
  // A recorder with a nominal period bins the period around it: a 1 ms +
  // 40 ns period lands in the exact region, not in a 16 us bin.
  TimingRecorder r(1000000);
  r.record(0, 0, 10);
  r.record(1000000, 1000040, 1000050);
  r.record(2000000, 1999990, 2000000);
  const auto s = r.read();
  CHECK(s.period.reference == 1000000 && s.period.count() == 2);
  CHECK(s.period.late.bins[40] == 1 && s.period.early.bins[50] == 1);
  CHECK(s.period.min() == 999950 && s.period.max() == 1000040);
  CHECK(s.period.quantile(0.5) == 999950 && s.period.quantile(0.99) == 1000040);
  r.reset();
  CHECK(r.read().period.reference == 1000000 && r.read().period.count() == 0);
}

void recorder_records_each_quantity() {
  TimingRecorder r;
  // Ticks planned every 1000 units; starts 5, 7, 2000 late; compute 30, 40, 50.
  r.record(1000, 1005, 1035);
  r.record(2000, 2007, 2047);
  r.record(3000, 5000, 5050);
  r.add_missed(2);
  const auto s = r.read();
  CHECK(s.latency.count == 3 && s.latency.min == 5 && s.latency.max == 2000);
  CHECK(s.latency.bins[5] == 1 && s.latency.bins[7] == 1 && s.latency.bins[Bins::index(2000)] == 1);
  CHECK(s.period.count() == 2 && s.period.min() == 1002 && s.period.max() == 2993);
  CHECK(s.compute.count == 3 && s.compute.min == 30 && s.compute.max == 50);
  CHECK(s.compute.bins[30] == 1 && s.compute.bins[40] == 1 && s.compute.bins[50] == 1);
  CHECK(s.missed == 2);

  // Timestamps wrap at 2^32: differences stay right across the wrap.
  r.reset();
  r.record(0xFFFFFF00u, 0xFFFFFF10u, 0x00000010u);
  r.record(0x000002E8u, 0x000002F0u, 0x00000300u);
  const auto w = r.read();
  CHECK(w.missed == 0 && w.latency.count == 2);
  CHECK(w.latency.min == 8 && w.latency.max == 16);
  CHECK(w.compute.min == 16 && w.compute.max == 256);
  CHECK(w.period.count() == 1 && w.period.min() == 0x3E0 && w.period.max() == 0x3E0);

  // A start before its plan records 0, not a wrapped 4e9.
  r.reset();
  r.record(1000, 990, 1000);
  const auto e = r.read();
  CHECK(e.latency.count == 1 && e.latency.max == 0 && e.compute.max == 10);
}

}  // namespace

int main() {
  bin_layout();
  counts_and_quantiles();
  deviation_around_a_reference();
  recorder_records_each_quantity();
  return aquaservo::test::finish("test_histogram");
}
