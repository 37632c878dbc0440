// Controller design routines: controllability/observability, Ackermann's
// formula, the matrix exponential and exact ZOH discretisation.
//
// All constexpr and written with + - * / only (no libm) so the firmware's
// gain tables are computed by this code at compile time, and the host gets
// bit-identical numbers when it runs the same code for parameter sweeps.
#pragma once

#include <cstddef>

#include "aquaservo/core/linalg.h"

namespace aquaservo::core {

/// e^x for double, without libm: x = n ln2 + r with |r| <= ln2/2, a
/// 24-term Taylor series for e^r, then exact scaling by 2^n. Relative
/// error below 1e-15 for |x| < 700. Design time only.
constexpr double exp_scalar(double x) {
  constexpr double kLn2 = 0.693147180559945309417232121458;
  if (x > 700.0) x = 700.0;
  if (x < -700.0) return 0.0;
  long n = static_cast<long>(x / kLn2 + (x >= 0 ? 0.5 : -0.5));
  const double r = x - static_cast<double>(n) * kLn2;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 24; ++k) {
    term = term * r / k;
    sum = sum + term;
  }
  for (; n > 0; --n) sum = sum * 2.0;
  for (; n < 0; ++n) sum = sum * 0.5;
  return sum;
}

/// e^M by scaling and squaring with an 18-term Taylor series on M/2^s,
/// where s makes the infinity norm at most 1/2. Design time only.
template <std::size_t N>
constexpr Mat<double, N, N> mat_exp(const Mat<double, N, N>& m) {
  int s = 0;
  double scale = 1.0;
  const double norm = norm_inf(m);
  while (norm * scale > 0.5) {
    scale = scale * 0.5;
    ++s;
  }
  const Mat<double, N, N> x = scale * m;
  Mat<double, N, N> term = identity<double, N>();
  Mat<double, N, N> sum = identity<double, N>();
  for (int k = 1; k <= 18; ++k) {
    term = (1.0 / k) * (term * x);
    sum = sum + term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

/// Monic polynomial coefficients [1, a1, ..., aN] of prod (lambda - root_i)
/// for real roots, highest power first.
template <std::size_t N>
constexpr Mat<double, 1, N + 1> poly_from_roots(const double (&roots)[N]) {
  Mat<double, 1, N + 1> c{};
  c(0, 0) = 1.0;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t k = i + 1; k > 0; --k) c(0, k) = c(0, k) - roots[i] * c(0, k - 1);
  }
  return c;
}

/// phi(A) = A^N + a1 A^(N-1) + ... + aN I by Horner's rule (eq. 8).
template <std::size_t N>
constexpr Mat<double, N, N> poly_of_matrix(const Mat<double, 1, N + 1>& c,
                                           const Mat<double, N, N>& a) {
  Mat<double, N, N> p = c(0, 0) * identity<double, N>();
  for (std::size_t i = 1; i <= N; ++i) p = p * a + c(0, i) * identity<double, N>();
  return p;
}

/// Controllability matrix [B, AB, ..., A^(N-1) B] (eq. 4).
template <std::size_t N>
constexpr Mat<double, N, N> ctrb(const Mat<double, N, N>& a, const Vec<double, N>& b) {
  Mat<double, N, N> m{};
  Vec<double, N> col = b;
  for (std::size_t j = 0; j < N; ++j) {
    for (std::size_t i = 0; i < N; ++i) m(i, j) = col(i, 0);
    col = a * col;
  }
  return m;
}

/// Observability matrix [C; CA; ...; C A^(N-1)] (eq. 13): by duality the
/// transpose of the controllability matrix of (A^T, C^T).
template <std::size_t N>
constexpr Mat<double, N, N> obsv(const Mat<double, N, N>& a, const RowVec<double, N>& c) {
  return transpose(ctrb(transpose(a), transpose(c)));
}

/// A gain with a flag telling whether the design matrix was invertible.
template <std::size_t R, std::size_t C>
struct Gain {
  Mat<double, R, C> value;
  bool ok;
};

/// State feedback K = [0 ... 0 1] ctrb(A,B)^-1 phi(A) placing the
/// eigenvalues of A - BK at the given real roots (Ackermann, eq. 9).
template <std::size_t N>
constexpr Gain<1, N> ackermann(const Mat<double, N, N>& a, const Vec<double, N>& b,
                               const double (&roots)[N]) {
  const auto inv = inverse(ctrb(a, b));
  RowVec<double, N> last{};
  last(0, N - 1) = 1.0;
  return {last * inv.value * poly_of_matrix(poly_from_roots(roots), a), inv.ok};
}

/// Observer gain L = phi(A) W^-1 [0 ... 0 1]^T (eq. 14). With W = obsv(A, C)
/// this places eig(A - L C); with W = obsv(A, C A) it places eig(A - L C A),
/// the error dynamics of the current-form discrete observer.
template <std::size_t N>
constexpr Gain<N, 1> observer_ackermann(const Mat<double, N, N>& a,
                                        const Mat<double, N, N>& w,
                                        const double (&roots)[N]) {
  const auto inv = inverse(w);
  Vec<double, N> last{};
  last(N - 1, 0) = 1.0;
  return {poly_of_matrix(poly_from_roots(roots), a) * (inv.value * last), inv.ok};
}

/// Discrete model x[k+1] = Phi x[k] + Gamma u[k] under a zero-order hold.
template <std::size_t N>
struct Discrete {
  Mat<double, N, N> phi;
  Vec<double, N> gamma;
};

/// Exact ZOH discretisation over ts_s seconds: exp of the augmented matrix
/// [[A, B], [0, 0]] ts_s holds Phi in its top-left block and
/// Gamma = int_0^ts e^(As) ds B in its last column.
template <std::size_t N>
constexpr Discrete<N> c2d_zoh(const Mat<double, N, N>& a, const Vec<double, N>& b,
                              double ts_s) {
  Mat<double, N + 1, N + 1> aug{};
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) aug(i, j) = a(i, j) * ts_s;
    aug(i, N) = b(i, 0) * ts_s;
  }
  const auto e = mat_exp(aug);
  Discrete<N> d{};
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) d.phi(i, j) = e(i, j);
    d.gamma(i, 0) = e(i, N);
  }
  return d;
}

}  // namespace aquaservo::core
