// Issue 20, no overflow: the fixed-point step driven to the edge of every
// derived range. For each observer state the worst-case input history
// (y at +-P with the sign of that state's impulse response, u on the valve
// rail with the sign of its response, the start at +-P) reaches the state's
// l1 bound (fixed_format.h) within the tail the history leaves out; the
// fixed-point estimate must stay inside the bound and match the double
// step. The law is driven to both valve rails from the stroke ends with
// the largest Kp, and inputs far beyond the format saturate (to the exact
// rail values) instead of wrapping.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>

#include "aquaservo/core/controller.h"
#include "aquaservo/loop/fixed_step.h"
#include "check.h"

using namespace aquaservo;
using Fx = loop::StepFixed;

namespace {

constexpr int kHorizon = 200;  // ticks of history: eig <= 0.55, the tail is < 1e-50 of the sum

// Impulse responses of xh_i to y, to u and to the start (fixed_format.h's
// recursion), tick by tick, in double.
struct Responses {
  double y[kHorizon], u[kHorizon], x0[kHorizon];
};

Responses responses(const core::CurrentObserver<double>& o, int i) {
  Responses r{};
  core::Mat<double, 3, 3> ilc = core::identity<double, 3>();
  for (int j = 0; j < 3; ++j) ilc(j, 0) = ilc(j, 0) - o.l(j, 0);
  const auto a = o.phi * ilc;
  core::Vec<double, 3> wy = o.phi * o.l, wu = o.gamma, w0{};
  w0(0, 0) = 1.0;
  r.y[0] = o.l(i, 0);  // the direct term L y
  r.u[0] = 0.0;
  r.x0[0] = ilc(i, 0);
  for (int k = 1; k < kHorizon; ++k) {
    r.y[k] = (ilc * wy)(i, 0);
    r.u[k] = (ilc * wu)(i, 0);
    r.x0[k] = (ilc * a * w0)(i, 0);
    wy = a * wy;
    wu = a * wu;
    w0 = a * w0;
  }
  return r;
}

double sgn(double x) { return x < 0 ? -1.0 : 1.0; }

// Runs the observer over the worst-case history for state i (its sign s);
// returns the last estimate of state i in fixed point and in double, and
// the part of the l1 bound that history attains exactly (y and u terms).
void drive_state(const core::StepGains<double>& gd, int i, double s, double p, double u_lim,
                 double& fixed_out, double& double_out, double& attained) {
  // The double reference runs the fixed-point gains themselves (each
  // exactly representable in double): what differs is then only the
  // rounding of each operation, the arithmetic under test.
  core::CurrentObserver<Fx> of = core::cast_gains<Fx>(gd).observer;
  core::CurrentObserver<double> od = core::cast_gains<double>(core::cast_gains<Fx>(gd)).observer;
  const Responses r = responses(od, i);
  // At tick n the estimate is sum_k h_y[k] y[n-k] + h_u[k] u[n-k] plus
  // h_x0[n] x0: inputs with the signs of their responses attain the y and
  // u sums; one start value aligns with h_x0[n] only (the bound sums all
  // |h_x0[k]|, an upper bound on that one).
  const int n = kHorizon - 1;
  const double x0 = s * p * sgn(r.x0[n]);
  od.reset(x0);
  of.reset(Fx(x0));
  attained = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double y = s * p * sgn(r.y[n - k]);
    attained += std::fabs(r.y[n - k]) * p;
    const auto xd = od.correct(y);
    const auto xf = of.correct(Fx(y));
    if (k == n) {
      double_out = xd(i, 0);
      fixed_out = xf(i, 0).to_double();
      return;
    }
    // u[k] reaches xh[n] through h_u[n - k], n - k >= 1.
    const double u = s * u_lim * sgn(r.u[n - k]);
    attained += std::fabs(r.u[n - k]) * u_lim;
    od.predict(xd, u);
    of.predict(xf, Fx(u));
  }
}

void test_observer_edges() {
  core::ControllerConfig c{};
  const core::StepGains<double> gd = core::make_step_gains<double>(c);
  const core::FixedBounds b = core::fixed_bounds(gd, loop::fixed_inputs(c.kp_v_per_m));
  const double p = core::ConfigLimits::kMaxPositionM;
  for (int i = 0; i < 3; ++i)
    for (double s : {1.0, -1.0}) {
      double fx = 0, db = 0, attained = 0;
      drive_state(gd, i, s, p, gd.limit_v, fx, db, attained);
      // Inside the bound, and at least the y and u part of it: the input
      // history is the worst case, so the test stands at the edge of the
      // derived range (attained / bound: x1 0.78, x2 0.47, x3 0.43 here; the rest is the
      // start's free response, which the bound sums over every tick).
      CHECK(std::fabs(db) <= b.state[i] * (1 + 1e-12));
      CHECK(std::fabs(db) >= attained * (1 - 1e-12));
      CHECK(attained >= 0.3 * b.state[i]);
      CHECK(std::fabs(fx) <= b.state[i] * (1 + 1e-9));
      // Fixed point vs double on the same gains at the edge: each operation
      // rounds by <= 2^-42 (4.5e-13) absolute; 200 ticks of it, amplified
      // by the observer's gains, stay below 1e-12 of the bound.
      std::printf("state %d sign %+g: bound %.6g, attained %.6g, fixed %.12g, double %.12g\n", i, s, b.state[i],
                  attained, fx, db);
      CHECK_NEAR(fx, db, 1e-12 * b.state[i]);
      CHECK(sgn(fx) == s);
    }
}

// The law at the valve rails: the largest Kp, y at one stroke end, r at
// the other, the estimate at rest; the command is the rail exactly.
void test_law_rails() {
  core::ControllerConfig c{};
  c.kp_v_per_m = core::ConfigLimits::kMaxKpVPerM;
  c.estimator = core::Estimator::kMeasured;
  struct Edge {
    double y, r, rail;
  };
  for (const Edge& e : {Edge{0.0, 0.5, 10.0}, Edge{0.5, 0.0, -10.0}}) {
    const double y = e.y, r = e.r, rail = e.rail;
    c.setpoint_m = static_cast<float>(r);
    core::Controller<Fx> ctl(c, core::make_step_gains<Fx>(c));
    const auto cmd = ctl.step(core::Measurement<Fx>{Fx(y), Fx(0), Fx(0)});
    CHECK(cmd.valve_v.raw() == Fx(rail).raw());
    // Following a reference at the motion limits' largest rates: the
    // feedforward alone is 3 kV, the command still the exact rail.
    const double v = rail > 0 ? 0.5 : -0.5, a = rail > 0 ? 1000.0 : -1000.0, j = rail > 0 ? 1e6 : -1e6;
    const auto f = ctl.step(core::Measurement<Fx>{Fx(y), Fx(0), Fx(0)}, core::Reference<Fx>{Fx(r), Fx(v), Fx(a), Fx(j)});
    CHECK(f.valve_v.raw() == Fx(rail).raw());
  }
}

// Beyond the format: a position of 2^30 m (no sensor delivers it) must
// saturate every sum to the exact rail value and keep the sign: the
// command goes to the correct valve rail, never a wrapped opposite one.
void test_beyond_range_saturates() {
  core::ControllerConfig c{};
  c.setpoint_m = 0.25f;
  core::Controller<Fx> ctl(c, core::make_step_gains<Fx>(c));
  (void)ctl.step(core::Measurement<Fx>{Fx(0.25), Fx(0), Fx(0)});
  const Fx huge = Fx::from_raw(core::kFixedMaxRaw);  // 2^22 m
  const auto cmd = ctl.step(core::Measurement<Fx>{huge, Fx(0), Fx(0)});
  CHECK(cmd.valve_v.raw() == Fx(-10.0).raw());
  CHECK(cmd.innovation_m.raw() > 0);
  // The innovation is huge - 0.25 exactly (no rounding in a difference).
  CHECK(cmd.innovation_m.raw() == huge.raw() - Fx(0.25).raw());
  // L1 nu = 0.873 x 2^22 fits; L2 nu and L3 nu do not: exactly the rail.
  CHECK(cmd.estimate(2, 0).raw() == core::kFixedMaxRaw);
  CHECK(cmd.estimate(1, 0).raw() == core::kFixedMaxRaw);
  const auto neg = ctl.step(core::Measurement<Fx>{-huge, Fx(0), Fx(0)});
  CHECK(neg.valve_v.raw() == Fx(10.0).raw());
}

// The compile-time derivation itself: the format's integer bits exceed
// the largest bound by the headroom, and the next smaller format would not.
void test_derivation() {
  const double largest = loop::kNominalFixedBounds.largest();
  CHECK(largest * core::pow2(core::kFixedHeadroomBits) < core::pow2(loop::kStepIntegerBits));
  CHECK(largest * core::pow2(core::kFixedHeadroomBits) >= core::pow2(loop::kStepIntegerBits - 1));
  CHECK(loop::kStepIntegerBits + loop::kStepFractionBits == 63);
  // The differentiator at p_f = 3000 rad/s: (b/Ts) 2 (b/Ts) 2P with
  // b = 1 - e^-3, the largest state; law = Kp 2P + ... above it.
  const double g = (1.0 - std::exp(-3.0)) / 1e-3;
  CHECK_NEAR(loop::kNominalFixedBounds.state[2], g * 2.0 * g * 2.0 * 0.5, 1e-6 * g * g);
}

}  // namespace

int main() {
  test_observer_edges();
  test_law_rails();
  test_beyond_range_saturates();
  test_derivation();
  return test::finish("test_fixed_range");
}
