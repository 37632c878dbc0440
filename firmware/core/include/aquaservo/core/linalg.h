// Fixed-size dense matrices for the design code and the 1 kHz step.
//
// Everything is constexpr so the same routines compute the firmware's gain
// tables at compile time and the host's sweep gains at run time. Sizes are
// template parameters: no heap, no dynamic dimensions.
#pragma once

#include <cstddef>

namespace aquaservo::core {

/// Dense R x C matrix of scalar T stored row-major. Plain aggregate: safe to
/// copy from an interrupt, no constructors that allocate.
template <class T, std::size_t R, std::size_t C>
struct Mat {
  T a[R][C]{};

  /// Element (r, c); unchecked, indices are compile-time loop bounds.
  constexpr T& operator()(std::size_t r, std::size_t c) { return a[r][c]; }
  /// Element (r, c), read-only.
  constexpr const T& operator()(std::size_t r, std::size_t c) const {
    return a[r][c];
  }
};

/// Column vector of N entries.
template <class T, std::size_t N>
using Vec = Mat<T, N, 1>;

/// Row vector of N entries (a gain such as K).
template <class T, std::size_t N>
using RowVec = Mat<T, 1, N>;

/// N x N identity.
template <class T, std::size_t N>
constexpr Mat<T, N, N> identity() {
  Mat<T, N, N> m{};
  for (std::size_t i = 0; i < N; ++i) m(i, i) = T(1);
  return m;
}

/// Matrix product; the summation order (k ascending) is fixed so results
/// are reproducible bit for bit under -ffp-contract=off.
template <class T, std::size_t R, std::size_t K, std::size_t C>
constexpr Mat<T, R, C> operator*(const Mat<T, R, K>& x, const Mat<T, K, C>& y) {
  Mat<T, R, C> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) {
      T acc = x(r, 0) * y(0, c);
      for (std::size_t k = 1; k < K; ++k) acc = acc + x(r, k) * y(k, c);
      out(r, c) = acc;
    }
  return out;
}

/// Element-wise sum.
template <class T, std::size_t R, std::size_t C>
constexpr Mat<T, R, C> operator+(const Mat<T, R, C>& x, const Mat<T, R, C>& y) {
  Mat<T, R, C> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) out(r, c) = x(r, c) + y(r, c);
  return out;
}

/// Element-wise difference.
template <class T, std::size_t R, std::size_t C>
constexpr Mat<T, R, C> operator-(const Mat<T, R, C>& x, const Mat<T, R, C>& y) {
  Mat<T, R, C> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) out(r, c) = x(r, c) - y(r, c);
  return out;
}

/// Scalar times matrix.
template <class T, std::size_t R, std::size_t C>
constexpr Mat<T, R, C> operator*(T s, const Mat<T, R, C>& x) {
  Mat<T, R, C> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) out(r, c) = s * x(r, c);
  return out;
}

/// Transpose.
template <class T, std::size_t R, std::size_t C>
constexpr Mat<T, C, R> transpose(const Mat<T, R, C>& x) {
  Mat<T, C, R> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) out(c, r) = x(r, c);
  return out;
}

/// Converts every entry (e.g. double design tables to the firmware scalar).
template <class To, class From, std::size_t R, std::size_t C>
constexpr Mat<To, R, C> cast(const Mat<From, R, C>& x) {
  Mat<To, R, C> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) out(r, c) = static_cast<To>(x(r, c));
  return out;
}

/// |x| without <cmath>, usable in constant expressions.
template <class T>
constexpr T abs_value(T x) {
  return x < T(0) ? -x : x;
}

/// Largest absolute row sum (the infinity norm).
template <class T, std::size_t R, std::size_t C>
constexpr T norm_inf(const Mat<T, R, C>& x) {
  T best = T(0);
  for (std::size_t r = 0; r < R; ++r) {
    T row = T(0);
    for (std::size_t c = 0; c < C; ++c) row = row + abs_value(x(r, c));
    if (row > best) best = row;
  }
  return best;
}

/// Result of an inversion: ok is false when a pivot fell below the
/// tolerance (matrix singular to working precision).
template <class T, std::size_t N>
struct Inverse {
  Mat<T, N, N> value;
  bool ok;
};

/// Gauss-Jordan inverse with partial pivoting. Design-time only (divides).
template <class T, std::size_t N>
constexpr Inverse<T, N> inverse(Mat<T, N, N> m) {
  Mat<T, N, N> inv = identity<T, N>();
  const T tol = norm_inf(m) * T(1e-14);
  for (std::size_t col = 0; col < N; ++col) {
    std::size_t piv = col;
    for (std::size_t r = col + 1; r < N; ++r)
      if (abs_value(m(r, col)) > abs_value(m(piv, col))) piv = r;
    if (!(abs_value(m(piv, col)) > tol)) return {inv, false};
    for (std::size_t c = 0; c < N; ++c) {
      T t = m(col, c); m(col, c) = m(piv, c); m(piv, c) = t;
      t = inv(col, c); inv(col, c) = inv(piv, c); inv(piv, c) = t;
    }
    const T d = m(col, col);
    for (std::size_t c = 0; c < N; ++c) {
      m(col, c) = m(col, c) / d;
      inv(col, c) = inv(col, c) / d;
    }
    for (std::size_t r = 0; r < N; ++r) {
      if (r == col) continue;
      const T f = m(r, col);
      for (std::size_t c = 0; c < N; ++c) {
        m(r, c) = m(r, c) - f * m(col, c);
        inv(r, c) = inv(r, c) - f * inv(col, c);
      }
    }
  }
  return {inv, true};
}

/// Numerical rank by Gaussian elimination; entries below rel_tol times the
/// largest entry count as zero.
template <class T, std::size_t R, std::size_t C>
constexpr std::size_t rank(Mat<T, R, C> m, T rel_tol = T(1e-12)) {
  T scale = T(0);
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c)
      if (abs_value(m(r, c)) > scale) scale = abs_value(m(r, c));
  const T tol = scale * rel_tol;
  std::size_t rk = 0;
  for (std::size_t col = 0; col < C && rk < R; ++col) {
    std::size_t piv = rk;
    for (std::size_t r = rk + 1; r < R; ++r)
      if (abs_value(m(r, col)) > abs_value(m(piv, col))) piv = r;
    if (!(abs_value(m(piv, col)) > tol)) continue;
    for (std::size_t c = 0; c < C; ++c) {
      const T t = m(rk, c); m(rk, c) = m(piv, c); m(piv, c) = t;
    }
    for (std::size_t r = rk + 1; r < R; ++r) {
      const T f = m(r, col) / m(rk, col);
      for (std::size_t c = 0; c < C; ++c) m(r, c) = m(r, c) - f * m(rk, c);
    }
    ++rk;
  }
  return rk;
}

}  // namespace aquaservo::core
