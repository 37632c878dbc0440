// Keeps a benchmarked value observable: the compiler must materialise it,
// so the work that produced it cannot be dropped or hoisted out of the
// timed loop. Costs no instruction of its own (GCC/Clang inline asm).
#pragma once

namespace aquaservo::aquabench {

/// Marks v as read by an opaque instruction.
template <class T>
inline void keep(const T& v) {
  asm volatile("" : : "r,m"(v) : "memory");
}

}  // namespace aquaservo::aquabench
