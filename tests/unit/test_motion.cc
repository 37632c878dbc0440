// Properties of the S-curve generator over many seeded random moves:
// limits never exceeded, the final position exact, the duration the
// time-optimal one (checked against the classical closed form, computed
// here independently in double), and re-targeting continuous.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>
#include <random>

#include "aquaservo/core/feedforward.h"
#include "aquaservo/motion/generator.h"
#include "check.h"

using namespace aquaservo;
using motion::Generator;
using motion::Limits;

namespace {

constexpr double kTs = 1e-3;

// Time-optimal rest-to-rest duration for distance d under v, a, j: the
// closed form of the seven-segment profile (velocity and acceleration
// limits reached, only acceleration reached, or neither).
double optimal_duration(double d, double v, double a, double j) {
  const double ta = v * j >= a * a ? a / j + v / a : 2.0 * std::sqrt(v / j);
  if (d >= v * ta) return ta + d / v;  // cruise at v
  const double tj = a / j;
  const double vp = 0.5 * a * (-tj + std::sqrt(tj * tj + 4.0 * d / a));
  if (vp >= a * a / j) return 2.0 * (tj + vp / a);  // accel limit reached
  return 4.0 * std::cbrt(d / (2.0 * j));            // pure jerk phases
}

double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

Limits random_limits(std::mt19937_64& rng) {
  const Limits d = motion::default_limits();
  return {static_cast<float>(d.velocity_mps * log_uniform(rng, 0.1, 3.0)),
          static_cast<float>(d.accel_mps2 * log_uniform(rng, 0.05, 5.0)),
          static_cast<float>(d.jerk_mps3 * log_uniform(rng, 0.02, 10.0))};
}

// Per-tick bounds every emitted sequence must respect: the limits, and
// steps no larger than a continuous profile within the limits can make in
// one tick (a jump in p, v or a breaks one of these).
struct Watch {
  Limits l;
  core::Reference<float> prev;
  int violations = 0;
  void see(const core::Reference<float>& r) {
    const double tol = 1.0 + 2e-5;
    const int before = violations;
    if (std::fabs(r.velocity_mps) > l.velocity_mps * tol) ++violations;
    if (std::fabs(r.accel_mps2) > l.accel_mps2 * tol) ++violations;
    if (std::fabs(r.jerk_mps3) > l.jerk_mps3 * tol) ++violations;
    if (std::fabs(r.position_m - prev.position_m) > l.velocity_mps * kTs * tol + 1e-7) ++violations;
    if (std::fabs(r.velocity_mps - prev.velocity_mps) > l.accel_mps2 * kTs * tol + 1e-6) ++violations;
    if (std::fabs(r.accel_mps2 - prev.accel_mps2) > l.jerk_mps3 * kTs * tol + 1e-4) ++violations;
    if (violations != before && violations < 20)
      std::printf("  p %.9g->%.9g v %.9g->%.9g a %.9g->%.9g j %.9g | lim %g %g %g\n", prev.position_m,
                  r.position_m, prev.velocity_mps, r.velocity_mps, prev.accel_mps2, r.accel_mps2,
                  r.jerk_mps3, l.velocity_mps, l.accel_mps2, l.jerk_mps3);
    prev = r;
  }
};

void rest_to_rest(std::uint64_t seed, int moves) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 0.5);
  int limit_violations = 0, not_exact = 0, wrong_duration = 0, wrong_ticks = 0, reversals = 0;
  double worst_rel = 0.0;
  for (int m = 0; m < moves; ++m) {
    const Limits l = random_limits(rng);
    const float start = static_cast<float>(pos(rng));
    const double sign = pos(rng) < 0.25 ? -1.0 : 1.0;
    double d = log_uniform(rng, 1e-6, 0.4);
    float target = static_cast<float>(start + sign * d);
    if (target < 0.0f || target > 0.5f) target = static_cast<float>(start - sign * d);
    d = std::fabs(static_cast<double>(target) - static_cast<double>(start));
    Generator g(start, l);
    g.move_to(target, l);
    Watch w{l, g.reference()};
    int ticks = 0;
    while (g.moving() && ticks < 100000) {
      const core::Reference<float> r = g.step();
      ++ticks;
      // Rest to rest never moves backwards (no overshoot of the profile).
      if ((r.position_m - w.prev.position_m) * static_cast<float>(target - start) < 0.0f &&
          std::fabs(r.position_m - w.prev.position_m) > 2e-7f)  // a few float ulps at 0.5 m
        ++reversals;
      w.see(r);
    }
    limit_violations += w.violations;
    if (g.reference().position_m != target || g.reference().velocity_mps != 0.0f) ++not_exact;
    const double t_opt = optimal_duration(d, l.velocity_mps, l.accel_mps2, l.jerk_mps3);
    const double rel = std::fabs(g.plan().duration_s - t_opt) / t_opt;
    if (rel > worst_rel) worst_rel = rel;
    if (rel > 2e-4 && std::fabs(g.plan().duration_s - t_opt) > 1e-6) ++wrong_duration;
    // Steps to arrival: tick 0 is the start itself, the target arrives on
    // the first tick at or after the optimal end.
    const double n = t_opt / kTs;
    const double frac = n - std::floor(n);
    if (frac > 1e-3 && frac < 1.0 - 1e-3 && ticks != static_cast<int>(std::ceil(n)) + 1) ++wrong_ticks;
  }
  std::printf("rest-to-rest: seed %llu, %d moves, worst relative duration error %.3g\n",
              static_cast<unsigned long long>(seed), moves, worst_rel);
  CHECK(limit_violations == 0);
  CHECK(not_exact == 0);
  CHECK(wrong_duration == 0);
  CHECK(wrong_ticks == 0);
  CHECK(reversals == 0);
}

void retargeting(std::uint64_t seed, int moves) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 0.5);
  int violations = 0, not_exact = 0, unfinished = 0;
  for (int m = 0; m < moves; ++m) {
    const Limits l = random_limits(rng);
    Generator g(static_cast<float>(pos(rng)), l);
    g.move_to(static_cast<float>(pos(rng)), l);
    Watch w{l, g.reference()};
    std::uniform_int_distribution<int> when(1, 400);
    float target = 0.0f;
    // Up to three new targets at random ticks, each while moving.
    for (int r = 0; r < 3; ++r) {
      const int at = when(rng);
      for (int k = 0; k < at && g.moving(); ++k) w.see(g.step());
      target = static_cast<float>(pos(rng));
      g.move_to(target, l);
    }
    int ticks = 0;
    while (g.moving() && ticks < 200000) {
      w.see(g.step());
      ++ticks;
    }
    if (g.moving()) ++unfinished;
    violations += w.violations;
    if (g.reference().position_m != target) ++not_exact;
  }
  std::printf("re-targeting: seed %llu, %d moves\n", static_cast<unsigned long long>(seed), moves);
  CHECK(violations == 0);
  CHECK(not_exact == 0);
  CHECK(unfinished == 0);
}

// Known case by hand: the default limits over the paper's long move.
void default_long_move() {
  const Limits l = motion::default_limits();
  CHECK_NEAR(l.velocity_mps, 0.09, 1e-7);
  CHECK_NEAR(l.accel_mps2, 9.0, 1e-5);
  CHECK_NEAR(l.jerk_mps3, 1620.0, 1e-3);
  Generator g(0.25f, l);
  g.move_to(0.28f, l);
  // Ta = a/j + v/a = 5.556 ms + 10 ms; T = Ta + D/v = 15.556 + 333.333 ms.
  CHECK_NEAR(g.plan().duration_s, 0.0155556 + 0.3333333, 2e-6);
  CHECK(g.plan().count == 7);
  // Peak feedforward over the move: the cruise's 0.9 of the card's 10 V (limits.h).
  const auto ff = core::make_feedforward<float>();
  double peak = 0.0;
  while (g.moving()) {
    const double u = core::feedforward_v(ff, g.step());
    if (std::fabs(u) > peak) peak = std::fabs(u);
  }
  CHECK(peak <= 9.0 + 1e-3);  // cruise: 0.09 m/s / Kqa
  CHECK(peak >= 8.999);
}

// Re-targeting behind the stopping point reverses in one continuous plan.
void reverse_mid_move() {
  const Limits l = motion::default_limits();
  Generator g(0.25f, l);
  g.move_to(0.30f, l);
  for (int k = 0; k < 100; ++k) g.step();  // at cruise speed, 0.2566 m
  const float here = g.reference().position_m;
  g.move_to(here, l);  // back to where it is now: must stop, then return
  Watch w{l, g.reference()};
  float furthest = here;
  while (g.moving()) {
    const auto& r = g.step();
    w.see(r);
    if (r.position_m > furthest) furthest = r.position_m;
  }
  CHECK(w.violations == 0);
  CHECK(g.reference().position_m == here);
  // The plan starts one tick (0.09 mm) ahead, then stops from 0.09 m/s
  // over v Ta / 2 = 0.09 * 0.015556 / 2 = 0.70 mm.
  CHECK_NEAR(furthest - here, 0.09e-3 + 0.5 * 0.09 * 0.0155556, 2e-5);
}

// Pacing (pacing.h): with the measured position lagging by a random,
// changing amount, the reference still respects every limit and the
// per-tick bounds, its time scale stays in [kMinScale, 1], the move ends
// exactly on the target, and the reported rates are the derivatives of
// the reported position (the time-scaled reference is a real trajectory).
// Re-targets while paced continue it. Moves long enough to cruise.
void paced(std::uint64_t seed, int moves) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int violations = 0, not_exact = 0, unfinished = 0, scale_out = 0, inconsistent = 0, paced_moves = 0;
  int slower = 0;
  double lowest_scale = 1.0;
  for (int m = 0; m < moves; ++m) {
    const Limits l = random_limits(rng);
    float start = static_cast<float>(0.05 + 0.1 * u01(rng));
    float target = static_cast<float>(0.3 + 0.2 * u01(rng));
    if (u01(rng) < 0.5) std::swap(target, start);
    Generator g(start, l), unpaced(start, l);
    g.move_to(target, l);
    unpaced.move_to(target, l);
    int unpaced_ticks = 0;
    while (unpaced.moving()) {
      unpaced.step();
      ++unpaced_ticks;
    }
    Watch w{l, g.reference()};
    const int retarget_at = u01(rng) < 0.3 ? static_cast<int>(u01(rng) * unpaced_ticks) : -1;
    float lag = 0.0f;
    int ticks = 0, inconsistent_here = 0;
    bool was_scaled = false;
    while (g.moving() && ticks < 400000) {
      if (ticks % 50 == 0) {  // a new lag: behind by up to 3 mm, or ahead
        const double x = u01(rng);
        lag = static_cast<float>(x < 0.4 ? 3e-3 * u01(rng) : x < 0.8 ? 1.2e-3 + 0.3e-3 * u01(rng) : -1e-3 * u01(rng));
      }
      if (ticks == retarget_at) {
        float t2 = static_cast<float>(0.5 * u01(rng));
        g.move_to(t2, l);
        target = t2;
      }
      const core::Reference<float> prev = g.reference();
      const float dir = g.plan().direction;
      const core::Reference<float> r = g.step(prev.position_m - dir * lag);
      ++ticks;
      w.see(r);
      const float sc = g.time_scale();
      if (sc < motion::Pacing::kMinScale * (1 - 1e-6) || sc > 1.0f + 1e-6f) ++scale_out;
      if (sc < lowest_scale) lowest_scale = sc;
      if (g.scaled()) {
        // Derivatives over the tick just emitted by the previous step: the
        // previous tick's state advanced by its jerk is this tick's state.
        if (was_scaled) {
          const double ts = kTs;
          const double dv = r.velocity_mps - (prev.velocity_mps + (prev.accel_mps2 + prev.jerk_mps3 * ts / 2) * ts);
          const double da = r.accel_mps2 - (prev.accel_mps2 + prev.jerk_mps3 * ts);
          const double dr = r.position_m - (prev.position_m +
                                            (prev.velocity_mps + (prev.accel_mps2 / 2 + prev.jerk_mps3 * ts / 6) * ts) * ts);
          if (std::fabs(dr) > 2e-7 || std::fabs(dv) > 1e-6 || std::fabs(da) > 1e-3) ++inconsistent_here;
        }
        was_scaled = true;
      }
    }
    if (g.moving()) ++unfinished;
    if (g.reference().position_m != target || g.reference().velocity_mps != 0.0f) ++not_exact;
    if (was_scaled) {
      ++paced_moves;
      if (retarget_at < 0 && ticks > unpaced_ticks) ++slower;
    }
    // The scaled path's boundary ticks after the cruise report the
    // segment's jerk, not the tick's mean (pacing.h): at most 4 of them
    // per plan (cruise -> jerk -> hold -> jerk -> end).
    if (inconsistent_here > (retarget_at < 0 ? 4 : 8)) {
      ++inconsistent;
      if (inconsistent < 4) std::printf("  %d inconsistent ticks\n", inconsistent_here);
    }
    violations += w.violations;
  }
  std::printf("paced: seed %llu, %d moves, %d paced, lowest time scale %.3f\n",
              static_cast<unsigned long long>(seed), moves, paced_moves, lowest_scale);
  CHECK(violations == 0);
  CHECK(not_exact == 0);
  CHECK(unfinished == 0);
  CHECK(scale_out == 0);
  CHECK(inconsistent == 0);
  CHECK(paced_moves > moves / 2);  // the test exercises the scaled path
  CHECK(slower > 0);
  CHECK(lowest_scale <= motion::Pacing::kMinScale + 1e-6);  // ... down to its floor
}

// A move that never lags is never paced, and its reference is the
// unpaced generator's bit for bit (the existing numbers and hashes).
void unlagged_is_unpaced(std::uint64_t seed, int moves) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 0.5);
  int differ = 0, paced = 0;
  for (int m = 0; m < moves; ++m) {
    const Limits l = random_limits(rng);
    const float start = static_cast<float>(pos(rng));
    const float target = static_cast<float>(pos(rng));
    Generator a(start, l), b(start, l);
    a.move_to(target, l);
    b.move_to(target, l);
    while (a.moving()) {
      const core::Reference<float> ra = a.step();
      // b reads the position the axis would have if it followed exactly,
      // one tick late: at most V Ts (0.27 mm) behind.
      const core::Reference<float> rb = b.step(b.reference().position_m);
      if (std::memcmp(&ra, &rb, sizeof ra) != 0) ++differ;
      if (b.scaled()) ++paced;
    }
    if (b.moving()) ++differ;
  }
  std::printf("unlagged: seed %llu, %d moves identical to the unpaced generator\n",
              static_cast<unsigned long long>(seed), moves);
  CHECK(differ == 0);
  CHECK(paced == 0);
}

// The pace rate keeps the scaled cruise inside the limits: V D / Ts <= A
// and 2 V D / Ts^2 <= J (pacing.h), and D = kMaxRatePerTick when neither
// binds (the default limits).
void pace_rate() {
  const Limits d = motion::default_limits();
  CHECK(motion::scale_rate_per_tick(d) == motion::Pacing::kMaxRatePerTick);
  for (const Limits& l : {Limits{0.5f, 0.01f, 1e6f}, Limits{0.5f, 1000.0f, 1.0f}, d}) {
    const double r = motion::scale_rate_per_tick(l);
    CHECK(l.velocity_mps * r / kTs <= l.accel_mps2 * (1 + 1e-6));
    CHECK(2.0 * l.velocity_mps * r / (kTs * kTs) <= l.jerk_mps3 * (1 + 1e-6));
    CHECK(r > 0.0);
  }
}

void sqrt_matches() {
  for (float x : {1e-12f, 3e-7f, 0.5f, 2.0f, 1620.0f * 9.0f, 7.7e8f}) {
    CHECK_NEAR(motion::sqrt_newton(x), std::sqrt(static_cast<double>(x)),
               std::sqrt(static_cast<double>(x)) * 3e-7);
  }
  CHECK(motion::sqrt_newton(0.0f) == 0.0f);
  CHECK(motion::sqrt_newton(-1.0f) == 0.0f);
  CHECK(motion::sqrt_newton(NAN) == 0.0f);
}

void limits_validation() {
  CHECK(motion::valid(motion::default_limits()));
  CHECK(!motion::valid({0.0f, 9.0f, 1620.0f}));
  CHECK(!motion::valid({0.09f, NAN, 1620.0f}));
  CHECK(!motion::valid({0.09f, 9.0f, 2e6f}));
}

}  // namespace

int main() {
  sqrt_matches();
  limits_validation();
  default_long_move();
  reverse_mid_move();
  rest_to_rest(20261213, 3000);
  retargeting(77, 1000);
  pace_rate();
  unlagged_is_unpaced(314, 400);
  paced(2718, 300);
  return test::finish("test_motion");
}
