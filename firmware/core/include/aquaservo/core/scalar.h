// The scalar type of the 1 kHz step.
//
// The step is written against T using only +, -, *, comparisons and
// scalar_from<T>(double) for constants computed at design time. float is
// the default (the Cortex-M4F FPU is single precision); a fixed-point type
// that provides those operators and specialises ScalarTraits drops in
// without touching the step.
#pragma once

namespace aquaservo::core {

/// Conversion of design-time doubles into the step's scalar type.
template <class T>
struct ScalarTraits {
  /// Rounds a design constant to T. For float: IEEE round-to-nearest.
  static constexpr T from_double(double x) { return static_cast<T>(x); }
  /// The value as a double, for host reports (exact for float).
  static constexpr double to_double(T x) { return static_cast<double>(x); }
  /// A float-interface value in T (a setpoint, a rate sample).
  static constexpr T from_float(float x) { return static_cast<T>(x); }
  /// The value for a float interface (the supervisor's inputs, reports).
  static constexpr float to_float(T x) { return static_cast<float>(x); }
};

/// Shorthand for ScalarTraits<T>::from_double.
template <class T>
constexpr T scalar_from(double x) {
  return ScalarTraits<T>::from_double(x);
}

/// Shorthand for ScalarTraits<T>::to_double (reports, never in a tick).
template <class T>
constexpr double scalar_to_double(T x) {
  return ScalarTraits<T>::to_double(x);
}

/// Shorthand for ScalarTraits<T>::from_float.
template <class T>
constexpr T scalar_from_float(float x) {
  return ScalarTraits<T>::from_float(x);
}

/// Shorthand for ScalarTraits<T>::to_float.
template <class T>
constexpr float scalar_to_float(T x) {
  return ScalarTraits<T>::to_float(x);
}

/// Clamps x into [-limit, limit]. A NaN (which only corrupted state could
/// produce, since inputs are validated) maps to 0, the valve's closed centre.
template <class T>
constexpr T saturate(T x, T limit) {
  if (x >= -limit && x <= limit) return x;  // the common case: two compares
  if (x > limit) return limit;
  if (x < -limit) return -limit;
  return T(0);
}

}  // namespace aquaservo::core
