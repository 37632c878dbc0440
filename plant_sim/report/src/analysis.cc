#include "aquaservo/plant_sim/analysis.h"

#include <algorithm>
#include <cmath>

namespace aquaservo::plant_sim {
namespace {

using cd = std::complex<double>;

cd eval(const std::vector<double>& c, cd z) {
  cd p = c[0];
  for (std::size_t i = 1; i < c.size(); ++i) p = p * z + c[i];
  return p;
}

cd eval_derivative(const std::vector<double>& c, cd z) {
  const std::size_t n = c.size() - 1;
  cd p = 0.0;
  for (std::size_t i = 0; i < n; ++i) p = p * z + c[i] * static_cast<double>(n - i);
  return p;
}

}  // namespace

std::vector<cd> poly_roots(const std::vector<double>& coeffs) {
  std::vector<double> c = coeffs;
  while (c.size() > 1 && c.front() == 0.0) c.erase(c.begin());
  const std::size_t n = c.size() - 1;
  std::vector<cd> z(n);
  if (n == 0) return z;
  const double lead = c[0];
  for (double& v : c) v /= lead;
  // Fujiwara-style bound for the initial circle; an irrational angle
  // offset keeps the starting points off any symmetry of the roots.
  double radius = 0.0;
  for (std::size_t i = 1; i <= n; ++i)
    radius = std::max(radius, std::pow(std::fabs(c[i]), 1.0 / static_cast<double>(i)));
  radius = radius > 0.0 ? radius : 1.0;
  for (std::size_t i = 0; i < n; ++i)
    z[i] = std::polar(radius, 0.4 + 6.283185307179586 * static_cast<double>(i) / n);
  for (int iter = 0; iter < 500; ++iter) {
    double largest_step = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const cd ratio = eval(c, z[i]) / eval_derivative(c, z[i]);
      cd repulsion = 0.0;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) repulsion += 1.0 / (z[i] - z[j]);
      const cd step = ratio / (1.0 - ratio * repulsion);
      if (std::isfinite(step.real()) && std::isfinite(step.imag())) z[i] -= step;
      largest_step = std::max(largest_step, std::abs(step) / std::max(1.0, std::abs(z[i])));
    }
    if (largest_step < 1e-15) break;
  }
  for (cd& r : z)
    for (int k = 0; k < 3; ++k) {
      const cd d = eval_derivative(c, r);
      if (std::abs(d) > 0.0) r -= eval(c, r) / d;
    }
  for (cd& r : z)
    if (std::fabs(r.imag()) <= 1e-12 * std::max(1.0, std::abs(r))) r = cd(r.real(), 0.0);
  std::sort(z.begin(), z.end(), [](cd a, cd b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return z;
}

core::Mat<double, 5, 5> filter_loop_matrix(const core::DesignTables& d, double pf) {
  core::Mat<double, 5, 5> m{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) m(i, j) = d.a(i, j);
  m(3, 1) = pf;
  m(3, 3) = -pf;
  m(4, 1) = pf * pf;
  m(4, 3) = -pf * pf;
  m(4, 4) = -pf;
  // u = -K [x1, x4, x5] enters the acceleration row through B.
  const double b = d.b(2, 0);
  m(2, 0) -= b * d.k(0, 0);
  m(2, 3) -= b * d.k(0, 1);
  m(2, 4) -= b * d.k(0, 2);
  return m;
}

core::Mat<double, 3, 3> state_loop_matrix(const core::DesignTables& d, double kp) {
  core::RowVec<double, 3> k = d.k;
  k(0, 0) += kp;
  return d.a - d.b * k;
}

core::Mat<double, 3, 3> discrete_state_loop_matrix(const core::DesignTables& d,
                                                   const core::RowVec<double, 3>& k,
                                                   double kp) {
  core::RowVec<double, 3> kk = k;
  kk(0, 0) += kp;
  return d.phi - d.gamma * kk;
}

std::vector<LocusPoint> plant_root_locus(const core::DesignTables& d,
                                         const std::vector<double>& gains) {
  std::vector<LocusPoint> out;
  for (double g : gains) {
    core::Mat<double, 3, 3> m = d.a;
    m(2, 0) -= d.b(2, 0) * g;
    out.push_back({g, eigenvalues(m)});
  }
  return out;
}

std::vector<LocusPoint> state_root_locus(const core::DesignTables& d,
                                         const std::vector<double>& gains) {
  std::vector<LocusPoint> out;
  for (double g : gains) out.push_back({g, eigenvalues(state_loop_matrix(d, g))});
  return out;
}

std::vector<LocusPoint> filter_root_locus(const core::DesignTables& d, double pf,
                                          const std::vector<double>& gains) {
  std::vector<LocusPoint> out;
  for (double g : gains) {
    auto m = filter_loop_matrix(d, pf);
    m(2, 0) -= d.b(2, 0) * g;
    out.push_back({g, eigenvalues(m)});
  }
  return out;
}

std::vector<double> log_gains(double lo, double hi, int n) {
  std::vector<double> g{0.0};
  for (int i = 0; i < n; ++i)
    g.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return g;
}

}  // namespace aquaservo::plant_sim
