// The images' own memset. The compiler emits calls to memset for large
// zero-initialisations (the supervisor's verdict on the tick path among
// them); this one is compiled with the project's flags, so its stack use
// is in the call-graph files the tick-stack budget test reads, which the
// C library's prebuilt one is not. A plain byte loop: the tick path zeroes
// under a hundred bytes with it.
#include <cstddef>

extern "C" {

// no-tree-loop-distribute-patterns: the loop below must not itself be
// turned back into a call to memset.
[[gnu::optimize("no-tree-loop-distribute-patterns")]] void* memset(void* dest, int value,
                                                                    std::size_t n) {
  auto* p = static_cast<unsigned char*>(dest);
  const auto byte = static_cast<unsigned char>(value);
  for (std::size_t i = 0; i < n; ++i) p[i] = byte;
  return dest;
}

}  // extern "C"
