// Bare-metal count, tick by tick, of what the generator and feedforward
// add to a control step on the Cortex-M4F: every tick of several moves
// runs the paper's step (bench_step) and the profiled step
// (bench_motion_step, the functions aquabench target times in batches),
// each between two marker calls; tests/target/motion_cost.sh runs this
// under QEMU one instruction per block and counts the instructions between
// the markers. A marker after each tick names its kind (integer path in a
// segment, a tick a segment boundary cuts or that enters a segment, a tick
// on the scaled path, at rest) so the worst of each kind is reported.
//
// Moves: the default long 0.25 -> 0.30 m move followed exactly (never
// paced), the paper's short move, the long move with a lagging position
// that slows, holds and recovers the time scale (scaled cruise, the
// scaled deceleration's boundaries, the end), a 1 um move whose segments
// are all shorter than a tick, a re-target mid-move, the long move lagging
// from its start (the pace engages on the cruise's first tick), and a paced move
// whose deceleration holds its acceleration for 33 us (two segments
// stepped over in one scaled tick).
#include "aquaservo/app/bench.h"
#include "semihosting.h"

using namespace aquaservo;

extern "C" {
[[gnu::noinline, gnu::used]] void mark_plain() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void mark_motion() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void mark_end() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_mid() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_boundary() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_scaled() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_rest() { asm volatile(""); }
[[gnu::noinline, gnu::used]] void kind_baseline() { asm volatile(""); }
}

namespace {

volatile float g_sink;

// What the tick about to run is, from the generator's public state: k is
// the tick since the plan's origin the integer path will evaluate.
enum class Kind { kMid, kBoundary, kScaled, kRest };
Kind kind_of(const motion::Generator& g, int k) {
  if (!g.moving()) return Kind::kRest;
  if (g.scaled()) return Kind::kScaled;
  const motion::Plan& p = g.plan();
  for (int i = 0; i <= p.ticked_count; ++i) {
    const motion::Segment& s = p.ticked[i];
    if (k >= s.start_tick && k < s.end_tick)
      return (k == s.start_tick || k + 1 >= s.end_tick) ? Kind::kBoundary : Kind::kMid;
  }
  return Kind::kBoundary;  // the tick that reaches the rest segment
}

void tick(motion::Generator& g, core::Controller<float>& plain, core::Controller<float>& follow,
          const core::Measurement<float>& m, int k) {
  const Kind kind = kind_of(g, k);
  mark_plain();
  g_sink = app::bench_step(plain, m).valve_v;
  mark_motion();
  g_sink = app::bench_motion_step(g, follow, m).valve_v;
  mark_end();
  switch (kind) {
    case Kind::kMid: kind_mid(); break;
    case Kind::kBoundary: kind_boundary(); break;
    case Kind::kScaled: kind_scaled(); break;
    case Kind::kRest: kind_rest(); break;
  }
}

// One move from start to target; the measured position is the previous
// reference minus lag_m(k) along the motion (0: followed exactly).
template <class Lag>
void run(float start, float target, int ticks, Lag lag_m, int retarget_at = -1, float retarget = 0.0f,
         motion::Limits l = motion::default_limits()) {
  core::Controller<float> plain{core::ControllerConfig{}}, follow{core::ControllerConfig{}};
  static motion::Generator g;
  g.hold(start);
  g.move_to(target, l);
  const float dir = target >= start ? 1.0f : -1.0f;
  int k = 0;
  for (int n = 0; n < ticks; ++n, ++k) {
    if (n == retarget_at) {
      g.move_to(retarget, l);
      k = 0;
    }
    const core::Measurement<float> m{g.reference().position_m - dir * lag_m(n), 0.0f, 0.0f};
    tick(g, plain, follow, m, k);
  }
}

}  // namespace

int main() {
  {  // baseline: the empty calls of the same shapes
    core::Controller<float> c{core::ControllerConfig{}};
    static motion::Generator g;
    const core::Measurement<float> m{0.25f, 0.0f, 0.0f};
    mark_plain();
    g_sink = app::bench_empty(c, m).valve_v;
    mark_motion();
    g_sink = app::bench_motion_empty(g, c, m).valve_v;
    mark_end();
    kind_baseline();
  }
  run(0.25f, 0.30f, 600, [](int) { return 0.0f; });
  run(0.275f, 0.28f, 80, [](int) { return 0.0f; });
  run(0.25f, 0.30f, 1100, [](int n) {
    if (n < 40) return 0.0f;
    if (n < 120) return 2.0e-3f;  // slow
    if (n < 200) return 1.3e-3f;  // hold
    if (n < 320) return 0.5e-3f;  // recover
    return 2.0e-3f;               // slow again, into the deceleration
  });
  run(0.25f, 0.250001f, 12, [](int) { return 0.0f; });
  run(0.25f, 0.30f, 700, [](int) { return 0.0f; }, 200, 0.27f);
  // Lagging from the start: the pace engages on the tick that enters the
  // cruise (a boundary tick of the integer path).
  run(0.25f, 0.30f, 1500, [](int) { return 2.0e-3f; });
  // Paced into a deceleration whose acceleration hold lasts 33 us: the
  // scaled path steps over two segments in one tick.
  run(0.25f, 0.30f, 1500, [](int n) { return n < 40 ? 0.0f : 2.0e-3f; }, -1, 0.0f,
      motion::Limits{0.0503f, 9.0f, 1620.0f});
  semi::exit();
  for (;;) {}
}
