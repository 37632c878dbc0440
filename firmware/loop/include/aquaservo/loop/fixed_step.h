// The fixed-point scalar of the step (issue 20), its format derived at
// compile time from the nominal design and the accepted input ranges.
//
// The compile-time bounds take every input at the end of its accepted
// range: the stroke's far end, the largest Kp and p_f a configuration may
// ask for, the motion limits' and rate sensors' largest values, both state
// feedback gains (paper and discrete), the pole-placement observer. A
// design the compiler does not see (a Kalman gain, an identified plant's
// gains) is checked against the same format at configure time
// (step_fits()), and refused if any of its bounds would leave less than the
// headroom: the configure-time refusal, never a wrap in a tick.
#pragma once

#include "aquaservo/core/fixed.h"
#include "aquaservo/core/fixed_format.h"
#include "aquaservo/loop/supervisor_io.h"
#include "aquaservo/motion/limits.h"

namespace aquaservo::loop {

namespace fixed_detail {
constexpr double larger(double a, double b) { return a > b ? a : b; }
}  // namespace fixed_detail

/// Input ranges of the bounds for Kp kp_v_per_m (the loop's limits).
constexpr core::FixedInputs fixed_inputs(double kp_v_per_m) {
  using fixed_detail::larger;
  return {static_cast<double>(core::ConfigLimits::kMaxPositionM), kp_v_per_m,
          larger(motion::LimitRanges::kMaxVelocityMps, kMaxSensedVelocityMps),
          larger(motion::LimitRanges::kMaxAccelMps2, kMaxSensedAccelMps2),
          static_cast<double>(motion::LimitRanges::kMaxJerkMps3)};
}

/// Element-wise largest of two bounds.
constexpr core::FixedBounds envelope(const core::FixedBounds& a, const core::FixedBounds& b) {
  using fixed_detail::larger;
  core::FixedBounds r = a;
  r.position_m = larger(a.position_m, b.position_m);
  r.innovation_m = larger(a.innovation_m, b.innovation_m);
  for (int i = 0; i < 3; ++i) {
    r.state[i] = larger(a.state[i], b.state[i]);
    r.prediction[i] = larger(a.prediction[i], b.prediction[i]);
  }
  r.law_v = larger(a.law_v, b.law_v);
  r.gain = larger(a.gain, b.gain);
  r.product = larger(a.product, b.product);
  r.converged = a.converged && b.converged;
  return r;
}

/// Bounds of the compiled-in design over every configuration validate()
/// accepts with pole-placement gains: largest Kp and p_f, both feedbacks.
constexpr core::FixedBounds nominal_fixed_bounds() {
  core::ControllerConfig c{};
  c.kp_v_per_m = core::ConfigLimits::kMaxKpVPerM;
  c.pf_rad_s = core::ConfigLimits::kMaxPfRadS;
  c.design = core::Design::kPaper;
  const core::FixedBounds paper = core::fixed_bounds(core::make_step_gains<double>(c), fixed_inputs(c.kp_v_per_m));
  c.design = core::Design::kDiscrete;
  const core::FixedBounds discrete = core::fixed_bounds(core::make_step_gains<double>(c), fixed_inputs(c.kp_v_per_m));
  return envelope(paper, discrete);
}

/// The compile-time bounds (docs/design.md, "Fixed point").
inline constexpr core::FixedBounds kNominalFixedBounds = nominal_fixed_bounds();
/// Integer bits of the step's format: the largest bound plus the headroom.
inline constexpr int kStepIntegerBits =
    core::integer_bits_for(kNominalFixedBounds.largest()) + core::kFixedHeadroomBits;
/// Fraction bits: the rest of the 63.
inline constexpr int kStepFractionBits = 63 - kStepIntegerBits;

static_assert(kNominalFixedBounds.converged, "the observer's l1 bound must converge");
static_assert(core::fixed_fits(kNominalFixedBounds, kStepIntegerBits),
              "the derived format must hold every bound with the headroom");
static_assert(kStepFractionBits >= 31, "Q31-class resolution: 1 um needs far fewer bits, the observer more");

/// The step's fixed-point scalar.
using StepFixed = core::Fixed<kStepFractionBits>;

/// True when gains g with Kp kp_v_per_m stay inside StepFixed's range with
/// the headroom (configure time, double). Pole-placement gains of the
/// compiled-in design always do (static_assert above).
constexpr bool step_fits(const core::StepGains<double>& g, double kp_v_per_m) {
  return core::fixed_fits(core::fixed_bounds(g, fixed_inputs(kp_v_per_m)), kStepIntegerBits);
}

}  // namespace aquaservo::loop
