// `aquasim design --arithmetic fixed`: each step signal's bound, the
// integer bits it needs, and its headroom in the compiled fixed-point
// format (loop::StepFixed, docs/design.md "Fixed point").
#pragma once

#include <string>

#include "aquaservo/core/fixed_format.h"

namespace aquaservo::aquasim {

/// One design whose bounds are reported: a name and its bounds.
struct FixedDesign {
  const char* name;          ///< "compiled-in envelope", "this design, pole placement", ...
  core::FixedBounds bounds;  ///< core::fixed_bounds of its gains
};

/// Prints the format and, per design, every signal's bound, bits and
/// headroom as text; the last line says whether every design fits.
void print_fixed_report(const FixedDesign* designs, int n);

/// The same as one JSON object (no trailing comma or newline).
std::string json_fixed_report(const FixedDesign* designs, int n);

}  // namespace aquaservo::aquasim
