// The firmware's identification experiment: the PRBS is maximum length
// and balanced, the hold gain is stable for every plant the parameter
// ranges accept (Routh, and the sampled loop's eigenvalues), and the
// experiment stops at its duration and at the soft limits.
#include <cmath>
#include <complex>
#include <cstdint>

#include "aquaservo/core/design.h"
#include "aquaservo/core/model.h"
#include "aquaservo/ident/experiment.h"
#include "aquaservo/plant_sim/analysis.h"
#include "check.h"

using namespace aquaservo;

namespace {

void test_prbs_period_and_balance() {
  ident::Prbs p(1.5f, 1);
  const std::uint32_t first = p.state();
  int highs = 0;
  std::uint32_t period = 0;
  for (std::uint32_t k = 1; k <= 5000; ++k) {
    if (p.step() > 0.0f) ++highs;
    if (p.state() == first) {
      period = k;
      break;
    }
  }
  CHECK(period == ident::kPrbsPeriodBits);  // 2^11 - 1: maximum length
  CHECK(highs == 1024);                     // an m-sequence has 2^(n-1) ones
  // Bits are held for bit_ticks ticks and are exactly +-amplitude.
  ident::Prbs q(2.0f, 3, 77);
  for (int bit = 0; bit < 50; ++bit) {
    const float v = q.step();
    CHECK(v == 2.0f || v == -2.0f);
    CHECK(q.step() == v);
    CHECK(q.step() == v);
  }
}

// Closed loop of u = -Kp y on G: s^3 + 2 d wn s^2 + wn^2 s + Kqa wn^2 Kp.
bool hold_stable(const core::PlantParams& p, double kp) {
  const core::DesignTables d = core::make_design(p, core::kControlPeriodS);
  core::Mat<double, 3, 3> m = d.phi;
  for (int j = 0; j < 3; ++j) m(j, 0) -= d.gamma(j, 0) * kp;  // sampled, u_k = -Kp y_k
  for (const auto& z : plant_sim::eigenvalues(m))
    if (std::abs(z) >= 1.0) return false;
  return true;
}

void test_hold_gain_stable_over_ranges() {
  const params::Field& kqa = ident::field("plant.kqa_m_per_s_per_v");
  const params::Field& wn = ident::field("plant.wn_rad_s");
  const params::Field& dm = ident::field("plant.damping");
  const double kp = ident::kHoldKpVPerM;
  // Half the smallest Routh bound 2 delta wn / Kqa over the ranges.
  CHECK_REL(kp, 0.5 * 2.0 * dm.min * wn.min / kqa.max, 1e-6);
  // Every corner of the accepted box, and the nominal plant, sampled at 1 kHz.
  int stable = 0;
  for (double a : {kqa.min, kqa.max})
    for (double w : {wn.min, wn.max})
      for (double z : {dm.min, dm.max}) stable += hold_stable({a, w, z}, kp) ? 1 : 0;
  CHECK(stable == 8);
  CHECK(hold_stable(core::kNominalPlant, kp));
  // And the bound is real: 2.2x the gain destabilises the worst corner.
  CHECK(!hold_stable({kqa.max, wn.min, dm.min}, 2.2 * kp));
}

void test_stops() {
  ident::IdentConfig c;
  c.duration_ticks = 10;  // inside the first bias half-period: one level
  CHECK(ident::valid(c));
  ident::IdentExperiment e(c);
  for (int k = 0; k < 10; ++k) {
    const ident::IdentOutput o = e.step(c.hold_m);
    CHECK(o.state == ident::IdentState::kRunning);
    CHECK(std::fabs(o.valve_v) == c.amplitude_v + c.bias_v || std::fabs(o.valve_v) == c.bias_v - c.amplitude_v ||
          std::fabs(o.valve_v) == c.amplitude_v - c.bias_v);
  }
  const ident::IdentOutput done = e.step(c.hold_m);
  CHECK(done.state == ident::IdentState::kDone && done.valve_v == 0.0f);

  // The bias: +b, -b, +r b, -r b, then again, each half-period long.
  ident::IdentConfig lv;
  lv.amplitude_v = 0.01f;
  lv.bias_half_ticks = 3;
  lv.duration_ticks = 24;
  ident::IdentExperiment le(lv);
  const float want[8] = {lv.bias_v, -lv.bias_v, lv.bias_v * lv.bias_level_ratio,
                         -lv.bias_v * lv.bias_level_ratio, lv.bias_v, -lv.bias_v,
                         lv.bias_v * lv.bias_level_ratio, -lv.bias_v * lv.bias_level_ratio};
  for (int k = 0; k < 24; ++k) {
    const float v = le.step(lv.hold_m).valve_v;
    CHECK(std::fabs(v - want[k / 3]) <= lv.amplitude_v * 1.0001f);
  }
  CHECK(lv.bias_level_ratio > 1.0f);  // the default has two levels
  ident::IdentConfig two = ident::IdentConfig{};
  two.bias_level_ratio = 0.5f;
  CHECK(!ident::valid(two));
  two.bias_level_ratio = 20.0f;
  CHECK(!ident::valid(two));

  ident::IdentExperiment s(ident::IdentConfig{});
  CHECK(s.step(0.25f).state == ident::IdentState::kRunning);
  const ident::IdentOutput out = s.step(0.46f);  // above soft_max_m = 0.45
  CHECK(out.state == ident::IdentState::kSoftLimit && out.valve_v == 0.0f);
  CHECK(s.step(0.25f).state == ident::IdentState::kSoftLimit);  // latched
  ident::IdentExperiment n(ident::IdentConfig{});
  CHECK(n.step(NAN).state == ident::IdentState::kSoftLimit);

  ident::IdentConfig bad;
  bad.amplitude_v = 6.0f;
  bad.bias_v = 5.0f;  // 11 V > the card's 10 V
  CHECK(!ident::valid(bad));
  bad = ident::IdentConfig{};
  bad.hold_m = 0.47f;
  CHECK(!ident::valid(bad));
  bad = ident::IdentConfig{};
  bad.bit_ticks = 0;
  CHECK(!ident::valid(bad));
}

}  // namespace

int main() {
  test_prbs_period_and_balance();
  test_hold_gain_stable_over_ranges();
  test_stops();
  return aquaservo::test::finish("test_ident_experiment");
}
