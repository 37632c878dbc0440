// Host-side analysis: eigenvalues, closed-loop matrices, the section-6
// augmented system and root loci. Uses std::complex and libm; never part
// of the firmware.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

#include "aquaservo/core/gains.h"
#include "aquaservo/core/linalg.h"
#include "aquaservo/core/roots.h"

namespace aquaservo::plant_sim {

/// Characteristic polynomial det(lambda I - M), monic, highest power first:
/// the firmware's constexpr core::char_poly (Faddeev-LeVerrier) as a vector.
template <std::size_t N>
std::vector<double> char_poly(const core::Mat<double, N, N>& m) {
  const auto c = core::char_poly(m);
  return std::vector<double>(&c.a[0][0], &c.a[0][0] + N + 1);
}

/// Roots of a polynomial (highest power first) by Aberth-Ehrlich iteration
/// followed by Newton polishing; sorted by descending real part.
std::vector<std::complex<double>> poly_roots(const std::vector<double>& coeffs);

/// Eigenvalues of a square matrix, sorted by descending real part.
template <std::size_t N>
std::vector<std::complex<double>> eigenvalues(const core::Mat<double, N, N>& m) {
  return poly_roots(plant_sim::char_poly(m));
}

/// Section 6's 5-state system: plant plus filtered-derivative velocity x4
/// and acceleration x5 (bandwidth pf_rad_s), closed by u = -K [x1 x4 x5]
/// with v = 0, as the paper analyses it.
core::Mat<double, 5, 5> filter_loop_matrix(const core::DesignTables& d, double pf_rad_s);

/// Full-state continuous closed loop A - B K - B Kp C (v = Kp e, r = 0).
core::Mat<double, 3, 3> state_loop_matrix(const core::DesignTables& d, double kp_v_per_m);

/// Discrete full-state closed loop Phi - Gamma (K + Kp C) with the given K.
core::Mat<double, 3, 3> discrete_state_loop_matrix(const core::DesignTables& d,
                                                   const core::RowVec<double, 3>& k,
                                                   double kp_v_per_m);

/// One branch point of a root locus: the gain and the closed-loop poles.
struct LocusPoint {
  double gain;
  std::vector<std::complex<double>> poles;
};

/// Root locus of 1 + g G(s) for the open-loop plant (Fig. 1).
std::vector<LocusPoint> plant_root_locus(const core::DesignTables& d,
                                         const std::vector<double>& gains);

/// Root locus of the state-feedback loop over the outer gain Kp (Fig. 2).
std::vector<LocusPoint> state_root_locus(const core::DesignTables& d,
                                         const std::vector<double>& gains);

/// Root locus of the section-6 loop over Kp with filter pf_rad_s (Fig. 22).
std::vector<LocusPoint> filter_root_locus(const core::DesignTables& d, double pf_rad_s,
                                          const std::vector<double>& gains);

/// n gains spaced logarithmically from lo to hi (both > 0), plus 0 first.
std::vector<double> log_gains(double lo, double hi, int n);

}  // namespace aquaservo::plant_sim
