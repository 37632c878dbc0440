// A reader copies the records while a writer thread keeps recording: every
// copy is consistent (no torn update), and the writer never waits.
//
// The writer ticks every 1.5 us (busy-waiting on steady_clock, 667x faster
// than the loop), so that copies, which take about a microsecond, overlap
// updates often; a recorder without its sequence counter fails here.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "aquaservo/timing/timing_recorder.h"
#include "check.h"

using aquaservo::timing::TimingRecorder;
using aquaservo::timing::TimingSnapshot;

namespace {

constexpr std::uint32_t kTicks = 50000;
constexpr auto kGap = std::chrono::nanoseconds(1500);

// Tick k: planned k*1000, start +k%97, compute 10 + k%13, one miss every
// 1000 ticks.
// Halfway through, the writer also waits (still ticking) until the reader
// has taken kMinOverlap copies, so overlap does not depend on how the two
// threads happen to be scheduled on a loaded machine.
constexpr std::uint64_t kMinOverlap = 200;

void writer(TimingRecorder& r, std::atomic<bool>& go, std::atomic<bool>& done,
            const std::atomic<std::uint64_t>& copies) {
  while (!go.load(std::memory_order_acquire)) {
  }
  auto next = std::chrono::steady_clock::now();
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    if (k == kTicks / 2)
      while (copies.load(std::memory_order_acquire) < kMinOverlap) {
      }
    next += kGap;
    while (std::chrono::steady_clock::now() < next) {
    }
    const std::uint32_t planned = k * 1000u;
    const std::uint32_t start = planned + k % 97u;
    r.record(planned, start, start + 10u + k % 13u);
    if (k % 1000u == 999u) r.add_missed(1);
  }
  done.store(true, std::memory_order_release);
}

// What any copy taken between two whole updates must satisfy.
bool consistent(const TimingSnapshot& s) {
  std::uint64_t lat = 0, cmp = 0;
  for (const std::uint32_t b : s.latency.bins) lat += b;
  for (const std::uint32_t b : s.compute.bins) cmp += b;
  const std::uint32_t n = s.latency.count;
  if (n == 0) return s.compute.count == 0 && s.period.count() == 0 && s.missed == 0;
  const bool missed_ok = s.missed == n / 1000u || (n % 1000u == 0 && s.missed + 1 == n / 1000u);
  return lat == n && cmp == n && s.compute.count == n && s.period.count() == n - 1 && missed_ok &&
         s.latency.max == (n > 96 ? 96u : n - 1) && s.compute.min == 10 &&
         s.compute.max == (n > 12 ? 22u : 9 + n);
}

}  // namespace

int main() {
  TimingRecorder r;
  std::atomic<bool> go{false}, done{false};
  std::atomic<std::uint64_t> copies{0};
  std::thread w(writer, std::ref(r), std::ref(go), std::ref(done), std::cref(copies));
  std::uint64_t during = 0, retries = 0, bad = 0;
  go.store(true, std::memory_order_release);
  while (!done.load(std::memory_order_acquire)) {
    TimingSnapshot s;
    if (!r.try_read(s)) {
      ++retries;
      continue;
    }
    if (s.latency.count == 0 || s.latency.count == kTicks) continue;
    ++during;
    copies.store(during, std::memory_order_release);
    if (!consistent(s)) ++bad;
  }
  w.join();
  const TimingSnapshot last = r.read();
  CHECK(bad == 0);
  CHECK(during >= kMinOverlap);  // copies really were taken while the writer ran
  CHECK(consistent(last));
  CHECK(last.latency.count == kTicks && last.missed == kTicks / 1000u);
  std::printf("test_snapshot_concurrent: %llu copies during writing, %llu retries, %llu torn\n",
              static_cast<unsigned long long>(during), static_cast<unsigned long long>(retries),
              static_cast<unsigned long long>(bad));
  return aquaservo::test::finish("test_snapshot_concurrent");
}
