#include "aquaservo/plant_sim/freq_response.h"

#include <cmath>

#include "aquaservo/core/feedforward.h"

namespace aquaservo::plant_sim {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// (zI - F)^-1 g by Cramer's rule (3 x 3, never singular off the poles).
void resolve3(const core::Mat<double, 3, 3>& f, const core::Vec<double, 3>& g, cd z, cd (&x)[3]) {
  cd m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = (i == j ? z : cd(0.0)) - f(i, j);
  const auto det = [](const cd (&a)[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const cd dm = det(m);
  for (int c = 0; c < 3; ++c) {
    cd mc[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) mc[i][j] = j == c ? cd(g(i, 0)) : m[i][j];
    x[c] = det(mc) / dm;
  }
}

}  // namespace

std::vector<ExcitationPoint> excitation_plan(double f_min_hz, double f_max_hz, int n, int min_cycles,
                                             double min_window_s, double ts_s) {
  std::vector<ExcitationPoint> plan;
  for (int i = 0; i < n; ++i) {
    const double f = n == 1 ? f_min_hz : f_min_hz * std::pow(f_max_hz / f_min_hz, double(i) / (n - 1));
    const int cycles = std::max(min_cycles, static_cast<int>(std::ceil(f * min_window_s - 1e-9)));
    const std::int64_t ticks = std::llround(cycles / (f * ts_s));
    ExcitationPoint p{cycles / (static_cast<double>(ticks) * ts_s), cycles, ticks};
    if (!plan.empty() && p.f_hz <= plan.back().f_hz) continue;  // rounding merged two
    plan.push_back(p);
  }
  return plan;
}

cd correlate(const std::vector<double>& x, double f_hz, double ts_s) {
  cd s = 0.0;
  const double w = 2.0 * kPi * f_hz * ts_s;
  for (std::size_t i = 0; i < x.size(); ++i) s += x[i] * std::polar(1.0, -w * static_cast<double>(i));
  return x.empty() ? cd(0.0) : s * (2.0 / static_cast<double>(x.size()));
}

ResponsePoint reduce_window(const std::vector<double>& r, const std::vector<double>& y,
                            const std::vector<double>& u, double f_hz, double ts_s) {
  const cd cr = correlate(r, f_hz, ts_s), cy = correlate(y, f_hz, ts_s), cu = correlate(u, f_hz, ts_s);
  return {f_hz, cy / cr, cy / cu, cu / cr};
}

ResponsePoint model_response(const params::DesignCheck& d, const LoopPlant& lp, double f_hz, double ts_s) {
  const double w = 2.0 * kPi * f_hz;
  const cd z = std::polar(1.0, w * ts_s);
  // The loop check's L and the noise path N = C/(1 + L) give the judged
  // plant without re-deriving it: L = -C P, so P = -L / (N (1 + L)).
  const cd l = loop_return_ratio(d, w, ts_s, lp);
  const cd n = noise_to_valve(d, w, ts_s, lp);
  const cd p = -l / (n * (1.0 + l));
  // The law on a streamed sine r = e^(jwt): u = Kp (r - y) - K (xh - xr) + ff
  // with xr = [1, jw, -w^2] r and the jerk (jw)^3 r: the reference enters u
  // as v r.
  const cd jw(0.0, w);
  const core::FeedforwardGains<double> ff = core::make_feedforward<double>(d.plant, ts_s, lp.valve);
  const auto& k = d.k_used;
  const cd v = static_cast<double>(d.config.kp_v_per_m) + k(0, 0) + k(0, 1) * jw + k(0, 2) * jw * jw +
               ff.per_velocity * jw + ff.per_accel * jw * jw + ff.per_jerk * jw * jw * jw;
  cd cr = v;
  if (d.config.estimator == core::Estimator::kObserver) {
    // The observer is fed u itself: with y = 0, z xbar = F xbar + Gamma v r,
    // F = (Phi - Gamma K)(I - L C), and u = v r - K (I - L C) xbar.
    const core::DesignTables& t = d.tables;
    const core::Mat<double, 3, 3> ilc = core::identity<double, 3>() - t.ld * t.c;
    const core::Mat<double, 3, 3> f = (t.phi - t.gamma * k) * ilc;
    cd xbar[3];
    resolve3(f, t.gamma, z, xbar);
    cd kx = 0.0;
    for (int i = 0; i < 3; ++i) {
      cd xh = 0.0;
      for (int j = 0; j < 3; ++j) xh += ilc(i, j) * xbar[j];
      kx += k(0, i) * xh;
    }
    cr = v * (1.0 - kx);
  }
  return {f_hz, p * cr / (1.0 + l), p, cr / (1.0 + l)};
}

double gain_db(cd h) { return 20.0 * std::log10(std::abs(h)); }

double phase_deg_near(cd h, double near_deg) {
  double ph = std::arg(h) * 180.0 / kPi;
  while (ph - near_deg > 180.0) ph -= 360.0;
  while (ph - near_deg < -180.0) ph += 360.0;
  return ph;
}

}  // namespace aquaservo::plant_sim
