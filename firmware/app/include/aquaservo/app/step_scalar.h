// Which scalar a board's control step runs in: float on a core with an
// FPU (the default), the fixed-point loop::StepFixed on a board that says
// it has none (`static constexpr bool kHasFpu = false;` in its backend,
// e.g. hal/qemu_microbit). Chosen by the backend CMake links, so the
// application has no #if; and the values the link carries stay float.
#pragma once

#include <concepts>
#include <type_traits>

#include "aquaservo/core/scalar.h"
#include "aquaservo/loop/fixed_step.h"

namespace aquaservo::app {

/// True unless board B declares kHasFpu false.
template <class B>
inline constexpr bool kBoardHasFpu = true;
template <class B>
  requires requires {
    { B::kHasFpu } -> std::convertible_to<bool>;
  }
inline constexpr bool kBoardHasFpu<B> = B::kHasFpu;

/// The step scalar of board B's image.
template <class B>
using StepScalar = std::conditional_t<kBoardHasFpu<B>, float, loop::StepFixed>;

/// x as the float the link and the trace carry: the loop's own conversion
/// (core::scalar_to_float; for fixed point integer operations only, round
/// to nearest even from the raw value), so a PIL reply says what the loop
/// reports through its float interface, and the tick path stays integer.
template <class T>
constexpr float as_float(T x) {
  return core::scalar_to_float(x);
}

}  // namespace aquaservo::app
