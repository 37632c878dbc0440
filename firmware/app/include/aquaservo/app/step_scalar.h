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

/// x as the float the link and the trace carry (exact for float; a fixed
/// value rounds through double, which is main-context work on an FPU-less
/// core, or the trace's own recording).
template <class T>
constexpr float as_float(T x) {
  if constexpr (std::is_same_v<T, float>) return x;
  else return static_cast<float>(core::scalar_to_double(x));
}

}  // namespace aquaservo::app
