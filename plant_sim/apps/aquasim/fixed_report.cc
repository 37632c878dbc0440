#include "fixed_report.h"

#include <cstdio>

#include "aquaservo/loop/fixed_step.h"

namespace aquaservo::aquasim {

namespace {

struct Signal {
  const char* name;
  const char* unit;
  double bound;
};

// The signals of one design's bounds, in the order docs/design.md lists them.
int signals(const core::FixedBounds& b, Signal (&s)[10]) {
  const Signal all[10] = {
      {"position y, r", "m", b.position_m},
      {"innovation y - xbar1", "m", b.innovation_m},
      {"estimate x1", "m", b.state[0]},
      {"estimate x2", "m/s", b.state[1]},
      {"estimate x3", "m/s^2", b.state[2]},
      {"prediction xbar2", "m/s", b.prediction[1]},
      {"prediction xbar3", "m/s^2", b.prediction[2]},
      {"law sum before saturation", "V", b.law_v},
      {"largest gain", "", b.gain},
      {"largest product", "", b.product},
  };
  for (int i = 0; i < 10; ++i) s[i] = all[i];
  return 10;
}

// Headroom of bound in the format: integer bits to spare, and the factor.
int spare_bits(double bound) { return loop::kStepIntegerBits - core::integer_bits_for(bound); }
double factor(double bound) { return bound > 0 ? core::pow2(loop::kStepIntegerBits) / bound : 0.0; }

}  // namespace

void print_fixed_report(const FixedDesign* designs, int n) {
  std::printf("Fixed point: Q%d.%d in 64 bits (resolution %.3g), products exact in 128 bits, rounded to nearest "
              "(ties away from zero), saturating; %d headroom bit(s) required\n",
              loop::kStepIntegerBits, loop::kStepFractionBits, 1.0 / core::pow2(loop::kStepFractionBits),
              core::kFixedHeadroomBits);
  bool all_fit = true;
  for (int d = 0; d < n; ++d) {
    const core::FixedBounds& b = designs[d].bounds;
    const bool fits = core::fixed_fits(b, loop::kStepIntegerBits);
    all_fit = all_fit && fits;
    std::printf("  %s:%s\n", designs[d].name, b.converged ? "" : " observer bound did not converge");
    Signal s[10];
    for (int i = 0, m = signals(b, s); i < m; ++i)
      std::printf("    %-26s |x| <= %-11.4g %-6s needs %2d integer bits, headroom %2d (x%.3g)\n", s[i].name, s[i].bound,
                  s[i].unit, core::integer_bits_for(s[i].bound), spare_bits(s[i].bound), factor(s[i].bound));
    std::printf("    %s\n", fits ? "fits" : "DOES NOT FIT: configure() refuses it (ConfigError::kFixedRange)");
  }
  std::printf("fixed point: %s\n", all_fit ? "every design fits the format" : "a design exceeds the format");
}

std::string json_fixed_report(const FixedDesign* designs, int n) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "{\"integer_bits\": %d, \"fraction_bits\": %d, \"headroom_bits\": %d, \"designs\": [",
                loop::kStepIntegerBits, loop::kStepFractionBits, core::kFixedHeadroomBits);
  std::string out = buf;
  for (int d = 0; d < n; ++d) {
    const core::FixedBounds& b = designs[d].bounds;
    out += d == 0 ? "" : ", ";
    out += std::string("{\"name\": \"") + designs[d].name + "\", \"fits\": " +
           (core::fixed_fits(b, loop::kStepIntegerBits) ? "true" : "false") + ", \"signals\": [";
    Signal s[10];
    for (int i = 0, m = signals(b, s); i < m; ++i) {
      std::snprintf(buf, sizeof buf, "%s{\"name\": \"%s\", \"unit\": \"%s\", \"bound\": %.6g, \"headroom_bits\": %d}",
                    i == 0 ? "" : ", ", s[i].name, s[i].unit, s[i].bound, spare_bits(s[i].bound));
      out += buf;
    }
    out += "]}";
  }
  return out + "]}";
}

}  // namespace aquaservo::aquasim
