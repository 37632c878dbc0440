#include "aquaservo/plant_sim/identify_fit.h"

#include <cmath>

#include "aquaservo/core/design.h"
#include "aquaservo/core/linalg.h"

namespace aquaservo::plant_sim {
namespace {

// Parameters of the output-error fit: ln Kqa, ln wn, ln delta, the
// initial state (position m, velocity m/s, acceleration m/s^2) and the
// valve's null offset (volts added to every u).
constexpr std::size_t kP = 7;
using Theta = core::Vec<double, kP>;

core::PlantParams plant_of(const Theta& t) {
  return {std::exp(t(0, 0)), std::exp(t(1, 0)), std::exp(t(2, 0))};
}

// Model output y_k for the recorded inputs: exact ZOH of G from x_0.
void simulate(const Theta& t, const std::vector<double>& u, double ts, std::vector<double>& y) {
  const core::PlantParams p = plant_of(t);
  const core::Discrete<3> d =
      core::c2d_zoh(core::system_matrix(p), core::input_matrix(p), ts);
  core::Vec<double, 3> x{};
  for (int i = 0; i < 3; ++i) x(i, 0) = t(3 + i, 0);
  y.resize(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = x(0, 0);
    x = d.phi * x + (u[k] + t(6, 0)) * d.gamma;
  }
}

double sse(const std::vector<double>& y, const std::vector<double>& m) {
  double s = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) s += (y[k] - m[k]) * (y[k] - m[k]);
  return s;
}

// Start: for each (wn, delta) of a log grid over the accepted ranges the
// output is linear in (x0, v0, a0, Kqa, Kqa u_off): solve that least-squares
// problem and keep the grid point with the smallest residual.
bool grid_start(const std::vector<double>& y, const std::vector<double>& u, double ts,
                Theta& best) {
  const std::size_t n = y.size();
  std::vector<double> basis[5];
  std::vector<double> ones(n, 1.0), zeros(n, 0.0);
  double best_sse = INFINITY;
  for (int iw = 0; iw < 36; ++iw) {
    const double wn = 10.0 * std::pow(200.0, iw / 35.0);  // 10..2000 rad/s
    for (double delta : {0.01, 0.03, 0.06, 0.1, 0.2, 0.4, 0.8, 1.5}) {
      Theta t{};
      t(1, 0) = std::log(wn);
      t(2, 0) = std::log(delta);  // Kqa = 1 (ln 0), from rest, no offset
      simulate(t, u, ts, basis[3]);
      simulate(t, ones, ts, basis[4]);
      for (int i = 0; i < 3; ++i) {
        Theta ti = t;
        ti(3 + i, 0) = 1.0;
        simulate(ti, zeros, ts, basis[i]);
      }
      core::Mat<double, 5, 5> ata{};
      core::Vec<double, 5> atb{};
      for (std::size_t k = 0; k < n; ++k)
        for (int i = 0; i < 5; ++i) {
          atb(i, 0) += basis[i][k] * y[k];
          for (int j = 0; j < 5; ++j) ata(i, j) += basis[i][k] * basis[j][k];
        }
      const auto inv = core::inverse(ata);
      if (!inv.ok) continue;
      const core::Vec<double, 5> c = inv.value * atb;
      if (!(c(3, 0) > 0.0)) continue;  // Kqa must be positive
      double e = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        double m = 0.0;
        for (int i = 0; i < 5; ++i) m += c(i, 0) * basis[i][k];
        e += (y[k] - m) * (y[k] - m);
      }
      if (e < best_sse) {
        best_sse = e;
        best = t;
        best(0, 0) = std::log(c(3, 0));
        for (int i = 0; i < 3; ++i) best(3 + i, 0) = c(i, 0);
        best(6, 0) = c(4, 0) / c(3, 0);
      }
    }
  }
  return std::isfinite(best_sse);
}

}  // namespace

IdentFit identify(const std::vector<double>& y, const std::vector<double>& u, double ts) {
  IdentFit f;
  if (y.size() != u.size() || y.size() < 100) {
    f.error = "need at least 100 samples of y and u";
    return f;
  }
  Theta t{};
  if (!grid_start(y, u, ts, t)) {
    f.error = "the input does not excite the plant (no start value fits)";
    return f;
  }
  f.start = plant_of(t);
  std::vector<double> m, mh;
  simulate(t, u, ts, m);
  double cost = sse(y, m);
  const std::size_t n = y.size();
  std::vector<double> jac(n * kP);
  double lambda = 1e-3;
  core::Mat<double, kP, kP> jtj{};
  // Steps of the finite-difference Jacobian: relative in the logs, and
  // scaled to the plant's own units for the initial state.
  const double h[kP] = {1e-6, 1e-6, 1e-6, 1e-7, 1e-5, 1e-3, 1e-5};
  for (int it = 0; it < 100; ++it) {
    f.iterations = it + 1;
    for (std::size_t c = 0; c < kP; ++c) {
      Theta th = t;
      th(c, 0) += h[c];
      simulate(th, u, ts, mh);
      for (std::size_t k = 0; k < n; ++k) jac[k * kP + c] = (mh[k] - m[k]) / h[c];
    }
    jtj = core::Mat<double, kP, kP>{};
    core::Vec<double, kP> jtr{};
    for (std::size_t k = 0; k < n; ++k) {
      const double r = y[k] - m[k];
      for (std::size_t i = 0; i < kP; ++i) {
        jtr(i, 0) += jac[k * kP + i] * r;
        for (std::size_t j = 0; j < kP; ++j) jtj(i, j) += jac[k * kP + i] * jac[k * kP + j];
      }
    }
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      core::Mat<double, kP, kP> damped = jtj;
      for (std::size_t i = 0; i < kP; ++i) damped(i, i) *= 1.0 + lambda;
      const auto inv = core::inverse(damped);
      if (!inv.ok) {
        lambda *= 10.0;
        continue;
      }
      const Theta step = inv.value * jtr;
      Theta tn = t + step;
      simulate(tn, u, ts, mh);
      const double cn = sse(y, mh);
      if (std::isfinite(cn) && cn < cost) {
        const double rel = (cost - cn) / cost;
        t = tn;
        m.swap(mh);
        cost = cn;
        lambda = std::fmax(lambda / 10.0, 1e-12);
        improved = true;
        if (rel < 1e-12) it = 1000;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;  // no step lowers the cost: a minimum
  }
  const auto cov = core::inverse(jtj);
  const double sigma2 = cost / static_cast<double>(n - kP);
  f.plant = plant_of(t);
  if (cov.ok) {
    f.std_dev.kqa_mps_per_v = f.plant.kqa_mps_per_v * std::sqrt(sigma2 * cov.value(0, 0));
    f.std_dev.wn_rad_s = f.plant.wn_rad_s * std::sqrt(sigma2 * cov.value(1, 1));
    f.std_dev.delta = f.plant.delta * std::sqrt(sigma2 * cov.value(2, 2));
  }
  f.x0_m = t(3, 0);
  f.offset_v = t(6, 0);
  f.rms_residual_m = std::sqrt(cost / static_cast<double>(n));
  f.ok = cov.ok && std::isfinite(cost);
  if (!f.ok) f.error = "the fit did not converge (information matrix singular)";
  return f;
}

}  // namespace aquaservo::plant_sim
