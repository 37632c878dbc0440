// Eigenvalues of small matrices without libm: the characteristic
// polynomial by Faddeev-LeVerrier and its roots by Durand-Kerner
// (Weierstrass) iteration with Newton polishing, in a minimal constexpr
// complex type. Design time only (divides, iterates): the design check
// runs it on the host and, in DISABLED, on the target.
#pragma once

#include <cstddef>

#include "aquaservo/core/linalg.h"

namespace aquaservo::core {

/// Complex number for the design-time root finder (std::complex is not
/// constexpr in C++20 and its division calls libm).
struct Complex {
  double re = 0.0;  ///< real part
  double im = 0.0;  ///< imaginary part
};

constexpr Complex operator+(Complex a, Complex b) { return {a.re + b.re, a.im + b.im}; }
constexpr Complex operator-(Complex a, Complex b) { return {a.re - b.re, a.im - b.im}; }
constexpr Complex operator*(Complex a, Complex b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
/// a / b; b must not be zero (the caller guards).
constexpr Complex operator/(Complex a, Complex b) {
  const double d = b.re * b.re + b.im * b.im;
  return {(a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d};
}
/// |a|^2 (no square root needed to compare moduli).
constexpr double norm2(Complex a) { return a.re * a.re + a.im * a.im; }

/// Characteristic polynomial det(lambda I - M): coefficients [1, c1, ..., cN],
/// highest power first (Faddeev-LeVerrier; + - * / only).
template <std::size_t N>
constexpr Mat<double, 1, N + 1> char_poly(const Mat<double, N, N>& m) {
  Mat<double, 1, N + 1> c{};
  c(0, 0) = 1.0;
  Mat<double, N, N> mk{};
  for (std::size_t k = 1; k <= N; ++k) {
    mk = m * mk + c(0, k - 1) * identity<double, N>();
    const auto amk = m * mk;
    double tr = 0.0;
    for (std::size_t i = 0; i < N; ++i) tr += amk(i, i);
    c(0, k) = -tr / static_cast<double>(k);
  }
  return c;
}

/// Roots of a monic polynomial (highest power first) of degree N.
template <std::size_t N>
struct Roots {
  Complex z[N]{};  ///< the roots, in no particular order
  bool converged;  ///< the iteration met its tolerance
};

/// Value of the monic polynomial c at x (Horner).
template <std::size_t N>
constexpr Complex poly_eval(const Mat<double, 1, N + 1>& c, Complex x) {
  Complex p{c(0, 0), 0.0};
  for (std::size_t i = 1; i <= N; ++i) p = p * x + Complex{c(0, i), 0.0};
  return p;
}

/// Roots of monic c by Durand-Kerner: every estimate moves by
/// p(z_i) / prod_{j != i}(z_i - z_j) at once; started on a circle of the
/// Cauchy bound 1 + max|c_i| at powers of 0.4 + 0.9i (the textbook start,
/// off every symmetry of real polynomials). Then two Newton steps per root.
/// Relative accuracy about 1e-12 for simple roots, 1e-5 for a triple one.
template <std::size_t N>
constexpr Roots<N> poly_roots(const Mat<double, 1, N + 1>& c) {
  Roots<N> r{};
  double bound = 0.0;
  for (std::size_t i = 1; i <= N; ++i) {
    const double a = abs_value(c(0, i));
    if (a > bound) bound = a;
  }
  bound = 1.0 + bound;
  // Start on a circle a little inside the bound, scaled so |z| is O(bound).
  Complex seed{0.4, 0.9};
  Complex w{1.0, 0.0};
  for (std::size_t i = 0; i < N; ++i) {
    w = w * seed;
    r.z[i] = Complex{w.re * bound, w.im * bound};
  }
  r.converged = false;
  for (int iter = 0; iter < 2000 && !r.converged; ++iter) {
    double worst = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      Complex den{1.0, 0.0};
      for (std::size_t j = 0; j < N; ++j)
        if (j != i) den = den * (r.z[i] - r.z[j]);
      if (norm2(den) == 0.0) den = Complex{1e-300, 0.0};
      const Complex step = poly_eval<N>(c, r.z[i]) / den;
      r.z[i] = r.z[i] - step;
      const double rel = norm2(step) / (1.0 + norm2(r.z[i]));
      if (rel > worst) worst = rel;
    }
    r.converged = worst < 1e-26;  // every step below 1e-13 relative
  }
  // Newton polishing with the derivative by Horner.
  for (std::size_t i = 0; i < N; ++i)
    for (int k = 0; k < 2; ++k) {
      Complex p{c(0, 0), 0.0}, dp{0.0, 0.0};
      for (std::size_t m = 1; m <= N; ++m) {
        dp = dp * r.z[i] + p;
        p = p * r.z[i] + Complex{c(0, m), 0.0};
      }
      if (norm2(dp) > 0.0) r.z[i] = r.z[i] - p / dp;
    }
  // Roots of a real polynomial with a negligible imaginary part are real.
  for (std::size_t i = 0; i < N; ++i)
    if (r.z[i].im * r.z[i].im <= 1e-24 * (1.0 + norm2(r.z[i]))) r.z[i].im = 0.0;
  return r;
}

/// Eigenvalues of a square matrix (roots of its characteristic polynomial).
template <std::size_t N>
constexpr Roots<N> eig(const Mat<double, N, N>& m) {
  return poly_roots<N>(char_poly(m));
}

/// Largest |z|^2 over the roots: below 1 means a stable discrete system.
template <std::size_t N>
constexpr double max_norm2(const Roots<N>& r) {
  double worst = 0.0;
  for (std::size_t i = 0; i < N; ++i)
    if (norm2(r.z[i]) > worst) worst = norm2(r.z[i]);
  return worst;
}

/// Largest real part over the roots: below 0 means a stable continuous system.
template <std::size_t N>
constexpr double max_real(const Roots<N>& r) {
  double worst = r.z[0].re;
  for (std::size_t i = 1; i < N; ++i)
    if (r.z[i].re > worst) worst = r.z[i].re;
  return worst;
}

}  // namespace aquaservo::core
