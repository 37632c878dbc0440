// The plant and sensor of tests/target/supervisor_census.cc, written for
// the census alone (not the model the controller was designed on, and not
// plant_sim, which is host code in double): the nominal valve-cylinder
// transfer function G(s) = x1 / u = 324 / (s^3 + 36 s^2 + 32400 s)
// (Kqa = 0.01 m/s/V, wn = 180 rad/s, zeta = 0.1), states x1 position m,
// x2 velocity m/s, x3 acceleration m/s^2, input valve volts held over each
// period. Its exact zero-order-hold discretisation is computed at compile
// time in double (Taylor series of e^(A h) at h = T / 2^12, then 12
// squarings, so no term of the series is large) and stepped in float.
#pragma once

#include <cstdint>

#include "aquaservo/hal/converters.h"

namespace census {

/// x[k+1] = phi x[k] + gamma u[k] over one period.
struct Zoh {
  float phi[3][3];
  float gamma[3];
};

/// The ZOH of G(s) over period_s seconds; compile time.
consteval Zoh zoh(double period_s) {
  const double a[3][3] = {{0, 1, 0}, {0, 0, 1}, {0, -32400.0, -36.0}};
  const double b[3] = {0, 0, 324.0};
  constexpr int kSquarings = 12;
  double h = period_s;
  for (int i = 0; i < kSquarings; ++i) h /= 2.0;
  // e^(A h) = sum (A h)^n / n!; integral_0^h e^(A s) ds = sum A^n h^(n+1) / (n+1)!.
  double p[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double q[3][3] = {{h, 0, 0}, {0, h, 0}, {0, 0, h}};
  double term[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // (A h)^n / n!
  for (int n = 1; n < 16; ++n) {
    double next[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) next[i][j] += term[i][k] * a[k][j] * h / n;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        term[i][j] = next[i][j];
        p[i][j] += next[i][j];
        q[i][j] += next[i][j] * h / (n + 1);
      }
  }
  // Doubling: e^(2A h) = P^2, integral over 2h = Q + P Q.
  for (int s = 0; s < kSquarings; ++s) {
    double p2[3][3] = {}, q2[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        q2[i][j] = q[i][j];
        for (int k = 0; k < 3; ++k) {
          p2[i][j] += p[i][k] * p[k][j];
          q2[i][j] += p[i][k] * q[k][j];
        }
      }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        p[i][j] = p2[i][j];
        q[i][j] = q2[i][j];
      }
  }
  Zoh z{};
  for (int i = 0; i < 3; ++i) {
    double g = 0;
    for (int j = 0; j < 3; ++j) {
      z.phi[i][j] = static_cast<float>(p[i][j]);
      g += q[i][j] * b[j];
    }
    z.gamma[i] = static_cast<float>(g);
  }
  return z;
}

/// The cylinder: the ZOH step, and end stops at 0 and 0.5 m (the tube
/// stops dead there), which only a runaway (reversed valve) reaches.
struct Plant {
  float x[3] = {0.0f, 0.0f, 0.0f};
  void step(const Zoh& z, float u_v) {
    float n[3];
    for (int i = 0; i < 3; ++i) n[i] = z.phi[i][0] * x[0] + z.phi[i][1] * x[1] + z.phi[i][2] * x[2] + z.gamma[i] * u_v;
    for (int i = 0; i < 3; ++i) x[i] = n[i];
    if (x[0] < 0.0f || x[0] > 0.5f) {
      x[0] = x[0] < 0.0f ? 0.0f : 0.5f;
      x[1] = 0.0f;
      x[2] = 0.0f;
    }
  }
};

/// Seeded 32-bit LCG (Numerical Recipes constants) and an approximately
/// Gaussian sample: the sum of four uniforms on (-1/2, 1/2), variance 1/3,
/// scaled to the asked standard deviation (tails end at 2 sqrt(3) sigma).
struct Lcg {
  std::uint32_t s;
  std::uint32_t next() { return s = s * 1664525u + 1013904223u; }
  float gauss(float std_dev) {
    float sum = 0.0f;
    for (int i = 0; i < 4; ++i) sum += static_cast<float>(next() >> 8) * (1.0f / 16777216.0f) - 0.5f;
    return sum * (std_dev * 1.7320508f);
  }
};

/// The converter's code for position x_m (rounded; outside the range it
/// saturates at one past either end, which the loop refuses).
inline std::int32_t code_of(float x_m, const aquaservo::hal::AdcScale& s) {
  const float c = (x_m - s.offset_m) / s.metres_per_count;
  if (!(c >= static_cast<float>(s.min_code))) return s.min_code - 1;
  if (c > static_cast<float>(s.max_code)) return s.max_code + 1;
  return static_cast<std::int32_t>(c + 0.5f);
}

/// The valve card's voltage for DAC code c.
inline float volts_of(std::int32_t c, const aquaservo::hal::DacScale& s) {
  return static_cast<float>(c - s.zero_code) / s.counts_per_volt;
}

}  // namespace census
