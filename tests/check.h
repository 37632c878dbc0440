// Minimal test helper: each test is a plain executable; CHECK macros count
// failures and print file:line with both values; main returns non-zero if
// any check failed. No framework beyond the standard library.
#pragma once

#include <cmath>
#include <cstdio>

namespace aquaservo::test {

/// Failure count of the running test executable.
inline int& failures() {
  static int count = 0;
  return count;
}

/// Records a failure with its location.
inline void fail(const char* file, int line, const char* what) {
  ++failures();
  std::fprintf(stderr, "%s:%d: FAILED: %s\n", file, line, what);
}

/// |actual - expected| <= tol.
inline bool near(double actual, double expected, double tol) {
  return std::fabs(actual - expected) <= tol;
}

/// Prints the summary line and returns the process exit code.
inline int finish(const char* name) {
  std::printf("%s: %s\n", name, failures() == 0 ? "all checks passed" : "FAILED");
  return failures() == 0 ? 0 : 1;
}

}  // namespace aquaservo::test

#define CHECK(cond)                                                        \
  do {                                                                     \
    if (!(cond)) ::aquaservo::test::fail(__FILE__, __LINE__, #cond);       \
  } while (0)

#define CHECK_NEAR(actual, expected, tol)                                        \
  do {                                                                           \
    const double a_ = (actual), e_ = (expected), t_ = (tol);                     \
    if (!::aquaservo::test::near(a_, e_, t_)) {                                  \
      char buf_[256];                                                            \
      std::snprintf(buf_, sizeof buf_, "%s = %.12g, expected %.12g +/- %.3g",    \
                    #actual, a_, e_, t_);                                        \
      ::aquaservo::test::fail(__FILE__, __LINE__, buf_);                         \
    }                                                                            \
  } while (0)

#define CHECK_REL(actual, expected, rel)                                         \
  CHECK_NEAR(actual, expected, std::fabs(static_cast<double>(expected)) * (rel))
