#include "aquaservo/plant_sim/identify_fit.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/core/design.h"

namespace aquaservo::plant_sim {
namespace {

// Dense square matrix, row-major; host-only fit, sizes up to a few dozen.
struct Dense {
  std::size_t n = 0;
  std::vector<double> a;
  explicit Dense(std::size_t size) : n(size), a(size * size, 0.0) {}
  double& operator()(std::size_t i, std::size_t j) { return a[i * n + j]; }
  double operator()(std::size_t i, std::size_t j) const { return a[i * n + j]; }
};

// Inverse by Gauss-Jordan with partial pivoting; false if singular.
bool invert(Dense m, Dense& inv) {
  const std::size_t n = m.n;
  inv = Dense(n);
  for (std::size_t i = 0; i < n; ++i) inv(i, i) = 1.0;
  double scale = 0.0;
  for (double v : m.a) scale = std::fmax(scale, std::fabs(v));
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(m(r, c)) > std::fabs(m(p, c))) p = r;
    if (!(std::fabs(m(p, c)) > 1e-14 * scale)) return false;
    for (std::size_t j = 0; j < n; ++j) {
      std::swap(m(c, j), m(p, j));
      std::swap(inv(c, j), inv(p, j));
    }
    const double d = m(c, c);
    for (std::size_t j = 0; j < n; ++j) {
      m(c, j) /= d;
      inv(c, j) /= d;
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c || m(r, c) == 0.0) continue;
      const double f = m(r, c);
      for (std::size_t j = 0; j < n; ++j) {
        m(r, j) -= f * m(c, j);
        inv(r, j) -= f * inv(c, j);
      }
    }
  }
  return true;
}

// Where each linear parameter sits: the flow gains first (one, or
// extending then retracting), then per segment x0, v0, a0 and the
// constant input Kqa * offset.
struct Layout {
  std::vector<FitSegment> segs;
  std::size_t gains = 1;
  std::vector<double> opening_v;  // mean |u| of each segment, volts
  std::size_t size() const { return gains + 4 * segs.size(); }
  std::size_t gain_col(const FitSegment& s) const { return gains == 2 && s.direction < 0 ? 1 : 0; }
  std::size_t seg_col(std::size_t j) const { return gains + 4 * j; }
};

// Responses of the model with Kqa = 1, per segment: to the segment's u
// from rest, to a unit initial position, velocity and acceleration, and
// to a constant unit input.
struct SegBasis {
  std::vector<double> ru, free[3], one;
};
using Basis = std::vector<SegBasis>;

// Nonlinear parameters: ln wn, ln delta0 and kappa, the damping each volt
// of mean valve opening adds: segment j has delta0 + kappa * mean|u|_j.
constexpr std::size_t kMaxTheta = 3;
struct Theta {
  double v[kMaxTheta] = {0.0, 0.0, 0.0};
};

bool basis_of(const Theta& th, const std::vector<double>& u, const Layout& lay, double ts,
              Basis& out) {
  out.assign(lay.segs.size(), SegBasis{});
  for (std::size_t j = 0; j < lay.segs.size(); ++j) {
    const FitSegment& s = lay.segs[j];
    const double delta = std::exp(th.v[1]) + th.v[2] * lay.opening_v[j];
    if (!(delta > 1e-4 && delta < 10.0)) return false;
    const core::PlantParams p{1.0, std::exp(th.v[0]), delta};
    const core::Discrete<3> d = core::c2d_zoh(core::system_matrix(p), core::input_matrix(p), ts);
    const std::size_t len = s.end - s.begin;
    SegBasis& b = out[j];
    b.ru.resize(len);
    b.one.resize(len);
    core::Vec<double, 3> x{}, x1{};
    for (std::size_t k = 0; k < len; ++k) {
      b.ru[k] = x(0, 0);
      b.one[k] = x1(0, 0);
      x = d.phi * x + u[s.begin + k] * d.gamma;
      x1 = d.phi * x1 + d.gamma;
    }
    for (int i = 0; i < 3; ++i) {
      core::Vec<double, 3> z{};
      z(i, 0) = 1.0;
      b.free[i].resize(len);
      for (std::size_t k = 0; k < len; ++k) {
        b.free[i][k] = z(0, 0);
        z = d.phi * z;
      }
    }
  }
  return true;
}

// The five nonzero columns of the model row of sample t of segment j.
void row_of(const Basis& b, const Layout& lay, std::size_t j, std::size_t t, std::size_t col[5],
            double val[5]) {
  col[0] = lay.gain_col(lay.segs[j]);
  val[0] = b[j].ru[t];
  for (int i = 0; i < 3; ++i) {
    col[1 + i] = lay.seg_col(j) + static_cast<std::size_t>(i);
    val[1 + i] = b[j].free[i][t];
  }
  col[4] = lay.seg_col(j) + 3;
  val[4] = b[j].one[t];
}

// Variable projection: the linear parameters for one (wn, delta0, kappa)
// by least squares. Returns the sum of squared residuals (INFINITY if
// singular or a flow gain is not positive); coef receives the solution.
// The normal equations are block-structured (each segment's four
// parameters meet only themselves and their direction's gain), so the
// segments are eliminated first (Schur complement): O(segments), not
// O(segments^3).
double project(const Basis& b, const Layout& lay, const std::vector<double>& y,
               std::vector<double>& coef) {
  const std::size_t ns = lay.segs.size(), ng = lay.gains;
  std::vector<Dense> ainv(ns, Dense(4));
  std::vector<double> bj(4 * ns, 0.0), aj(4 * ns, 0.0);  // gain coupling, right-hand side
  Dense schur(ng);
  std::vector<double> rhs(ng, 0.0);
  std::size_t col[5];
  double val[5];
  for (std::size_t j = 0; j < ns; ++j) {
    Dense a(4);
    const std::size_t g = lay.gain_col(lay.segs[j]);
    for (std::size_t k = lay.segs[j].begin; k < lay.segs[j].end; ++k) {
      row_of(b, lay, j, k - lay.segs[j].begin, col, val);
      schur(g, g) += val[0] * val[0];
      rhs[g] += val[0] * y[k];
      for (int p = 0; p < 4; ++p) {
        bj[4 * j + p] += val[1 + p] * val[0];
        aj[4 * j + p] += val[1 + p] * y[k];
        for (int q = 0; q < 4; ++q) a(p, q) += val[1 + p] * val[1 + q];
      }
    }
    if (!invert(a, ainv[j])) return INFINITY;
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) {
        schur(g, g) -= bj[4 * j + p] * ainv[j](p, q) * bj[4 * j + q];
        rhs[g] -= bj[4 * j + p] * ainv[j](p, q) * aj[4 * j + q];
      }
  }
  Dense sinv(ng);
  if (!invert(schur, sinv)) return INFINITY;
  coef.assign(lay.size(), 0.0);
  for (std::size_t i = 0; i < ng; ++i)
    for (std::size_t k = 0; k < ng; ++k) coef[i] += sinv(i, k) * rhs[k];
  for (std::size_t g = 0; g < ng; ++g)
    if (!(coef[g] > 0.0)) return INFINITY;
  for (std::size_t j = 0; j < ns; ++j) {
    const double gain = coef[lay.gain_col(lay.segs[j])];
    for (int p = 0; p < 4; ++p) {
      double v = 0.0;
      for (int q = 0; q < 4; ++q) v += ainv[j](p, q) * (aj[4 * j + q] - bj[4 * j + q] * gain);
      coef[lay.seg_col(j) + static_cast<std::size_t>(p)] = v;
    }
  }
  double e = 0.0;
  for (std::size_t j = 0; j < ns; ++j)
    for (std::size_t k = lay.segs[j].begin; k < lay.segs[j].end; ++k) {
      row_of(b, lay, j, k - lay.segs[j].begin, col, val);
      double m = 0.0;
      for (int p = 0; p < 5; ++p) m += val[p] * coef[col[p]];
      e += (y[k] - m) * (y[k] - m);
    }
  return e;
}

// Model output over the fitted samples, in segment order.
std::vector<double> model_of(const Basis& b, const Layout& lay, const std::vector<double>& coef) {
  std::vector<double> m;
  std::size_t col[5];
  double val[5];
  for (std::size_t j = 0; j < lay.segs.size(); ++j)
    for (std::size_t t = 0; t < lay.segs[j].end - lay.segs[j].begin; ++t) {
      row_of(b, lay, j, t, col, val);
      double s = 0.0;
      for (int p = 0; p < 5; ++p) s += val[p] * coef[col[p]];
      m.push_back(s);
    }
  return m;
}

struct Point {
  Theta th;
  double cost = INFINITY;
  std::vector<double> coef;
};

Point evaluate(const Theta& th, const std::vector<double>& y, const std::vector<double>& u,
               const Layout& lay, double ts) {
  Point p;
  p.th = th;
  Basis b;
  if (basis_of(th, u, lay, ts, b)) p.cost = project(b, lay, y, p.coef);
  return p;
}

std::vector<double> model_at(const Theta& th, const std::vector<double>& u, const Layout& lay,
                             double ts, const std::vector<double>& coef) {
  Basis b;
  if (!basis_of(th, u, lay, ts, b)) return {};
  return model_of(b, lay, coef);
}

}  // namespace

IdentFit identify(const std::vector<double>& y, const std::vector<double>& u, double ts,
                  const SegmentRule& rule) {
  IdentFit f;
  if (y.size() != u.size() || y.size() < 100) {
    f.error = "need at least 100 samples of y and u";
    return f;
  }
  Layout lay;
  lay.segs = sliding_segments(y, ts, rule);
  bool out = false, in = false;
  double open_lo = INFINITY, open_hi = 0.0;
  for (const FitSegment& s : lay.segs) {
    out = out || s.direction > 0;
    in = in || s.direction < 0;
    double m = 0.0;
    for (std::size_t k = s.begin; k < s.end; ++k) m += std::fabs(u[k]);
    lay.opening_v.push_back(m / static_cast<double>(s.end - s.begin));
    open_lo = std::fmin(open_lo, lay.opening_v.back());
    open_hi = std::fmax(open_hi, lay.opening_v.back());
  }
  lay.gains = out && in ? 2 : 1;
  // kappa is fitted only when the segments slide at clearly different
  // openings (a two-level bias); else it stays 0.
  const std::size_t np = open_hi - open_lo > rule.min_opening_spread_v ? 3 : 2;
  std::vector<double> yk;  // the fitted samples, in segment order
  for (const FitSegment& s : lay.segs) yk.insert(yk.end(), y.begin() + s.begin, y.begin() + s.end);
  const std::size_t n = yk.size();
  const std::size_t nl = lay.size();

  // Start: a log grid over the accepted ranges of wn and delta (kappa 0).
  Point best;
  for (int iw = 0; iw < 36; ++iw) {
    const double wn = 10.0 * std::pow(200.0, iw / 35.0);  // 10..2000 rad/s
    for (double delta : {0.01, 0.03, 0.06, 0.1, 0.2, 0.4, 0.8, 1.5}) {
      Theta th;
      th.v[0] = std::log(wn);
      th.v[1] = std::log(delta);
      Point p = evaluate(th, y, u, lay, ts);
      if (p.cost < best.cost) best = std::move(p);
    }
  }
  if (!std::isfinite(best.cost)) {
    f.error = "the input does not excite the plant (no start value fits)";
    return f;
  }
  const auto kqa_of = [&](const std::vector<double>& c) {
    return lay.gains == 2 ? 0.5 * (c[0] + c[1]) : c[0];
  };
  f.start = {kqa_of(best.coef), std::exp(best.th.v[0]), std::exp(best.th.v[1])};

  // Levenberg-Marquardt on the nonlinear parameters with the linear ones
  // projected out; finite-difference Jacobian of the projected residual.
  const double h = 1e-6;
  const auto shifted = [&](const Theta& th, std::size_t c, double by) {
    Theta t = th;
    t.v[c] += by;
    return t;
  };
  const auto residual = [&](const Point& p) {
    std::vector<double> m = model_at(p.th, u, lay, ts, p.coef);
    if (m.size() != n) return std::vector<double>{};
    for (std::size_t k = 0; k < n; ++k) m[k] = yk[k] - m[k];
    return m;
  };
  double lambda = 1e-3;
  for (int it = 0; it < 100; ++it) {
    f.iterations = it + 1;
    const std::vector<double> r0 = residual(best);
    std::vector<double> jc[kMaxTheta];
    bool jac_ok = true;
    for (std::size_t c = 0; c < np && jac_ok; ++c) {
      const Point q = evaluate(shifted(best.th, c, h), y, u, lay, ts);
      jc[c] = std::isfinite(q.cost) ? residual(q) : std::vector<double>{};
      jac_ok = jc[c].size() == n;
      for (std::size_t k = 0; jac_ok && k < n; ++k) jc[c][k] = (jc[c][k] - r0[k]) / h;
    }
    if (!jac_ok) break;
    Dense jtj(np);
    std::vector<double> jtr(np, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t a = 0; a < np; ++a) {
        jtr[a] += jc[a][k] * r0[k];
        for (std::size_t b = 0; b < np; ++b) jtj(a, b) += jc[a][k] * jc[b][k];
      }
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Dense damped = jtj, inv(np);
      for (std::size_t i = 0; i < np; ++i) damped(i, i) *= 1.0 + lambda;
      if (!invert(damped, inv)) {
        lambda *= 10.0;
        continue;
      }
      Theta tn = best.th;
      for (std::size_t i = 0; i < np; ++i)
        for (std::size_t k = 0; k < np; ++k) tn.v[i] -= inv(i, k) * jtr[k];
      Point p = evaluate(tn, y, u, lay, ts);
      if (std::isfinite(p.cost) && p.cost < best.cost) {
        const double rel = (best.cost - p.cost) / best.cost;
        best = std::move(p);
        lambda = std::fmax(lambda / 10.0, 1e-12);
        improved = true;
        if (rel < 1e-12) it = 1000;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;  // no step lowers the cost: a minimum
  }

  // Uncertainty: the full Jacobian (the nonlinear parameters, then every
  // linear one) at the optimum; 1-sigma from sigma^2 (J'J)^-1.
  Basis b0;
  basis_of(best.th, u, lay, ts, b0);
  const std::vector<double> m0 = model_of(b0, lay, best.coef);
  std::vector<double> jn[kMaxTheta];
  for (std::size_t c = 0; c < np; ++c) {
    jn[c] = model_at(shifted(best.th, c, h), u, lay, ts, best.coef);
    if (jn[c].size() != n) jn[c].assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) jn[c][k] = (jn[c][k] - m0[k]) / h;
  }
  Dense info(nl + np);
  {
    std::size_t col[5 + kMaxTheta];
    double val[5 + kMaxTheta];
    std::size_t k = 0;
    for (std::size_t j = 0; j < lay.segs.size(); ++j)
      for (std::size_t t = 0; t < lay.segs[j].end - lay.segs[j].begin; ++t, ++k) {
        row_of(b0, lay, j, t, col, val);
        for (int p = 0; p < 5; ++p) col[p] += np;
        for (std::size_t c = 0; c < np; ++c) {
          col[5 + c] = c;
          val[5 + c] = jn[c][k];
        }
        for (std::size_t p = 0; p < 5 + np; ++p)
          for (std::size_t q = 0; q < 5 + np; ++q) info(col[p], col[q]) += val[p] * val[q];
      }
  }
  Dense cov(nl + np);
  const bool cov_ok = n > nl + np && invert(info, cov);
  const double sigma2 = cov_ok ? best.cost / static_cast<double>(n - nl - np) : 0.0;

  const std::vector<double>& c = best.coef;
  f.plant = {kqa_of(c), std::exp(best.th.v[0]), std::exp(best.th.v[1])};
  f.kappa_per_v = best.th.v[2];
  if (cov_ok) {
    const std::size_t g = np;  // first gain's row in cov
    const double vk =
        lay.gains == 2 ? 0.25 * (cov(g, g) + cov(g + 1, g + 1) + 2.0 * cov(g, g + 1)) : cov(g, g);
    f.std_dev.kqa_mps_per_v = std::sqrt(sigma2 * vk);
    f.std_dev.wn_rad_s = f.plant.wn_rad_s * std::sqrt(sigma2 * cov(0, 0));
    f.std_dev.delta = f.plant.delta * std::sqrt(sigma2 * cov(1, 1));
  }
  double off_sum = 0.0, off_out = 0.0, off_in = 0.0;
  int n_out = 0, n_in = 0;
  for (std::size_t j = 0; j < lay.segs.size(); ++j) {
    const double gain = c[lay.gain_col(lay.segs[j])];
    const double off = c[lay.seg_col(j) + 3] / gain;
    off_sum += off;
    if (lay.segs[j].direction > 0) off_out += off, ++n_out, f.kqa_extend = gain;
    if (lay.segs[j].direction < 0) off_in += off, ++n_in, f.kqa_retract = gain;
  }
  f.offset_v = off_sum / static_cast<double>(lay.segs.size());
  if (n_out > 0 && n_in > 0) f.friction_offset_v = 0.5 * (off_in / n_in - off_out / n_out);
  f.x0_m = c[lay.seg_col(0)];
  f.segments = lay.segs.size();
  f.samples_fitted = n;
  f.rms_residual_m = std::sqrt(best.cost / static_cast<double>(n));
  f.ok = cov_ok && std::isfinite(best.cost);
  if (!f.ok) {
    f.error = "the fit did not converge (information matrix singular)";
    return f;
  }
  // A record without a plant in it (noise, a valve that never opened) still
  // has a least-squares optimum; its parameters are then undetermined, which
  // their standard errors show. Refuse rather than write a plant.
  const double rel[3] = {f.std_dev.kqa_mps_per_v / std::fabs(f.plant.kqa_mps_per_v),
                         f.std_dev.wn_rad_s / f.plant.wn_rad_s, f.std_dev.delta / f.plant.delta};
  const char* const names[3] = {"Kqa", "wn", "delta"};
  for (int i = 0; i < 3; ++i)
    if (!(rel[i] <= kMaxRelativeStdDev)) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "no plant in the data: %s is undetermined (1-sigma %.3g %% of its value, "
                    "limit %.3g %%); the record does not excite the plant",
                    names[i], 100.0 * rel[i], 100.0 * kMaxRelativeStdDev);
      f.ok = false;
      f.error = buf;
      return f;
    }
  return f;
}

}  // namespace aquaservo::plant_sim
