#include "aquaservo/plant_sim/linearise.h"

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <utility>

namespace aquaservo::plant_sim {
namespace {

constexpr int kN = kCylinderStates;
using Cx = std::complex<double>;

// Solves the n x n system m a = b in place (Gaussian elimination with
// partial pivoting). Returns false on a singular matrix.
template <class T, std::size_t M>
bool solve(std::array<std::array<T, M>, M>& m, std::array<T, M>& b, int n) {
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(m[r][c]) > std::abs(m[piv][c])) piv = r;
    if (std::abs(m[piv][c]) == 0.0) return false;
    std::swap(m[c], m[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < n; ++r) {
      const T f = m[r][c] / m[c][c];
      for (int k = c; k < n; ++k) m[r][k] -= f * m[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; --c) {
    for (int k = c + 1; k < n; ++k) b[c] -= m[c][k] * b[k];
    b[c] /= m[c][c];
  }
  return true;
}

// Dynamic states of the linearisation: v, p1, p2 and the spool states the
// order uses. Position is left out: at rest nothing depends on it to first
// order, it only integrates v.
int dynamic_states(const CylinderParams& p) { return 3 + (p.spool_order > 2 ? 2 : p.spool_order); }

}  // namespace

Equilibrium operating_point(const CylinderParams& p, double position_m) {
  // Slow steady motion: v = q_A / A1 = -q_B / A2 with the piston balanced,
  // p2 = p1 A1 / A2. The spool opening cancels from the ratio of the two
  // edge flows, leaving one equation in p1 per direction (bisection).
  const double a1 = p.piston_area_m2, a2 = p.annulus_area_m2, ratio = a1 / a2;
  const double kva = p.kv_m3_per_s_sqrt_pa, kvb = kv_b(p), dl = p.dp_laminar_pa;
  Equilibrium eq{};
  eq.ok = true;
  double p1_sum = 0.0;
  for (int dir = 0; dir < 2; ++dir) {
    auto mismatch = [&](double p1) {
      const double p2 = p1 * ratio;
      return dir == 0 ? kva * edge_flow(1.0, 1.0, p.supply_pa - p1, dl) / a1 -
                            kvb * edge_flow(1.0, 1.0, p2 - p.tank_pa, dl) / a2
                      : kva * edge_flow(1.0, 1.0, p1 - p.tank_pa, dl) / a1 -
                            kvb * edge_flow(1.0, 1.0, p.supply_pa - p2, dl) / a2;
    };
    // Both chambers inside [pt, ps].
    double lo = std::fmax(p.tank_pa, p.tank_pa / ratio);
    double hi = std::fmin(p.supply_pa, p.supply_pa / ratio);
    const double flo = mismatch(lo);
    if (flo * mismatch(hi) > 0.0) eq.ok = false;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((mismatch(mid) < 0.0) == (flo < 0.0)) lo = mid; else hi = mid;
    }
    p1_sum += 0.5 * (lo + hi);
  }
  eq.state = CylinderState{};
  eq.state.z[0] = position_m;
  eq.state.z[2] = 0.5 * p1_sum;
  eq.state.z[3] = eq.state.z[2] * ratio;
  eq.valve_v = 0.0;
  return eq;
}

LinearFit linearise_mid_stroke(const CylinderParams& params) {
  return linearise_at(params, 0.5 * params.stroke_m);
}

LinearFit linearise_at(const CylinderParams& params, double position_m) {
  CylinderParams p = params;
  p.coulomb_n = 0.0;
  LinearFit fit{};
  fit.eq = operating_point(p, position_m);
  const int n = dynamic_states(p);
  const int idx[5] = {1, 2, 3, 4, 5};  // ODE indices of the dynamic states
  const double step[kN] = {1e-6, 1e-6, 10.0, 10.0, 1e-7, 1e-4};

  // A critical-centre valve has a kink at x_v = 0 (other edges, other
  // pressure drops): take the Jacobian just on either side (x_v = +-eps,
  // central differences well inside each side) and average the two, the
  // gain a zero-mean excitation sees.
  constexpr double kSide = 1e-5;
  double a[5][5]{}, b[5]{};
  for (int side = -1; side <= 1; side += 2) {
    CylinderState at = fit.eq.state;
    const double u0 = side * kSide * p.input_limit_v;
    if (p.spool_order >= 1) at.z[4] = side * kSide;
    for (int c = 0; c < n; ++c) {
      CylinderState hi = at, lo = at;
      const int j = idx[c];
      hi.z[j] += step[j];
      lo.z[j] -= step[j];
      const CylinderState dh = cylinder_derivative(p, hi, u0);
      const CylinderState dl = cylinder_derivative(p, lo, u0);
      for (int r = 0; r < n; ++r) a[r][c] += 0.5 * (dh.z[idx[r]] - dl.z[idx[r]]) / (2 * step[j]);
    }
    const double du = 1e-6;
    const CylinderState dh = cylinder_derivative(p, at, u0 + du);
    const CylinderState dl = cylinder_derivative(p, at, u0 - du);
    for (int r = 0; r < n; ++r) b[r] += 0.5 * (dh.z[idx[r]] - dl.z[idx[r]]) / (2 * du);
  }

  // H(jw) = e_v (jw I - A)^-1 B on a log grid; fit 1/H = c0 - c2 w^2 + j c1 w.
  constexpr int kPoints = 40;
  Cx h[kPoints];
  double wgrid[kPoints];
  double sre[3][3]{}, rre[3]{}, sim = 0.0, rim = 0.0;  // normal equations
  for (int i = 0; i < kPoints; ++i) {
    const double w = 5.0 * std::pow(60.0, static_cast<double>(i) / (kPoints - 1));
    wgrid[i] = w;
    std::array<std::array<Cx, 5>, 5> m5{};
    std::array<Cx, 5> r5{};
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) m5[r][c] = Cx(0.0, r == c ? w : 0.0) - a[r][c];
      r5[r] = b[r];
    }
    solve(m5, r5, n);  // (jw I - A) h = B
    h[i] = r5[0];  // velocity is dynamic state 0
    const Cx inv = 1.0 / h[i];
    const double wt = std::abs(h[i]) * std::abs(h[i]);
    const double phi[2] = {1.0, -w * w};
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) sre[r][c] += wt * phi[r] * phi[c];
      rre[r] += wt * phi[r] * inv.real();
    }
    sim += wt * w * w;
    rim += wt * w * inv.imag();
  }
  const double det = sre[0][0] * sre[1][1] - sre[0][1] * sre[1][0];
  const double c0 = (rre[0] * sre[1][1] - sre[0][1] * rre[1]) / det;
  const double c2 = (sre[0][0] * rre[1] - sre[1][0] * rre[0]) / det;
  const double c1 = rim / sim;
  fit.plant.kqa_mps_per_v = 1.0 / c0;
  fit.plant.wn_rad_s = std::sqrt(c0 / c2);
  fit.plant.delta = c1 * fit.plant.wn_rad_s / (2.0 * c0);
  double worst = 0.0;
  for (int i = 0; i < kPoints; ++i) {
    const Cx hf = 1.0 / Cx(c0 - c2 * wgrid[i] * wgrid[i], c1 * wgrid[i]);
    worst = std::fmax(worst, std::abs(hf / h[i] - 1.0));
  }
  fit.max_rel_error = worst;
  fit.ok = fit.eq.ok && std::isfinite(c0) && c0 > 0 && c2 > 0 && c1 > 0;
  return fit;
}

CylinderParams calibrate(const CylinderParams& start, const core::PlantParams& target, bool* ok) {
  CylinderParams p = start;
  auto get = [](const CylinderParams& q, int i) {
    return i == 0 ? q.dead_volume_m3 : (i == 1 ? q.kv_m3_per_s_sqrt_pa : q.viscous_n_s_per_m);
  };
  auto set = [](CylinderParams& q, int i, double v) {
    (i == 0 ? q.dead_volume_m3 : (i == 1 ? q.kv_m3_per_s_sqrt_pa : q.viscous_n_s_per_m)) = v;
  };
  auto err = [&](const CylinderParams& q) {
    const LinearFit f = linearise_mid_stroke(q);
    return std::array<double, 3>{std::log(f.plant.wn_rad_s / target.wn_rad_s),
                                 std::log(f.plant.kqa_mps_per_v / target.kqa_mps_per_v),
                                 std::log(f.plant.delta / target.delta)};
  };
  bool converged = false;
  for (int it = 0; it < 30; ++it) {
    const std::array<double, 3> e = err(p);
    if (std::fabs(e[0]) + std::fabs(e[1]) + std::fabs(e[2]) < 1e-10) {
      converged = true;
      break;
    }
    // Jacobian of the log errors against the log parameters.
    std::array<std::array<double, 4>, 4> j{};
    for (int c = 0; c < 3; ++c) {
      CylinderParams q = p;
      const double h = 1e-5;
      set(q, c, get(p, c) * std::exp(h));
      const std::array<double, 3> eh = err(q);
      for (int r = 0; r < 3; ++r) j[r][c] = (eh[r] - e[r]) / h;
    }
    std::array<double, 4> d = {-e[0], -e[1], -e[2], 0.0};
    if (!solve(j, d, 3)) break;
    for (int c = 0; c < 3; ++c) set(p, c, get(p, c) * std::exp(std::fmax(-1.0, std::fmin(1.0, d[c]))));
  }
  if (ok != nullptr) *ok = converged;
  return p;
}

CylinderParams nonlinear_defaults() { return calibrate(CylinderParams{}, core::kNominalPlant); }

}  // namespace aquaservo::plant_sim
