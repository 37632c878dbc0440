// The paper's design, computed by the project's own design code.
//
// make_design() is constexpr: the firmware's gain tables are the constant
// kDesign below, evaluated by the compiler, and the host calls the same
// function at run time with other parameters or poles.
#pragma once

#include "aquaservo/core/design.h"
#include "aquaservo/core/model.h"

namespace aquaservo::core {

/// Closed-loop state-feedback poles of section 4 (rad/s): the pole at the
/// origin is kept, the outer proportional loop Kp moves it.
inline constexpr double kFeedbackPoles[3] = {-100.0, -300.0, 0.0};

/// Luenberger observer poles of section 5 (rad/s), 2-8x the dominant pole.
inline constexpr double kObserverPoles[3] = {-600.0, -700.0, -800.0};

/// Every matrix the design produces, continuous and discrete.
struct DesignTables {
  Mat<double, 3, 3> a;      ///< continuous A (eq. 3)
  Vec<double, 3> b;         ///< continuous B (eq. 3)
  RowVec<double, 3> c;      ///< output C (eq. 3)
  Mat<double, 3, 3> ctrb;   ///< controllability matrix (eq. 4)
  Mat<double, 3, 3> phi_a;  ///< phi(A) for the feedback poles (eq. 8)
  RowVec<double, 3> k;      ///< continuous state feedback K (eq. 9), V per state unit
  Mat<double, 3, 3> obsv;   ///< observability matrix (eq. 13)
  Vec<double, 3> ke;        ///< continuous observer gain Ke (eq. 14)
  Mat<double, 3, 3> phi;    ///< ZOH state transition e^(A Ts)
  Vec<double, 3> gamma;     ///< ZOH input vector
  RowVec<double, 3> kd;     ///< K placing eig(Phi - Gamma Kd) at e^(mu Ts)
  Vec<double, 3> ld;        ///< current-form observer gain: eig(Phi - Ld C Phi) at e^(mu Ts)
  PlantParams plant;        ///< the plant designed for (the feedforward inverts it)
  bool ok;                  ///< every inversion succeeded
};

/// Maps continuous poles to z = e^(s ts).
constexpr void map_poles(const double (&s)[3], double ts_s, double (&z)[3]) {
  for (int i = 0; i < 3; ++i) z[i] = exp_scalar(s[i] * ts_s);
}

/// Runs the whole design of sections 4-5 for plant p sampled every ts_s.
constexpr DesignTables make_design(const PlantParams& p, double ts_s,
                                   const double (&feedback_poles)[3] = kFeedbackPoles,
                                   const double (&observer_poles)[3] = kObserverPoles) {
  DesignTables d{};
  d.plant = p;
  d.a = system_matrix(p);
  d.b = input_matrix(p);
  d.c = output_matrix();
  d.ctrb = ctrb(d.a, d.b);
  d.phi_a = poly_of_matrix(poly_from_roots(feedback_poles), d.a);
  const auto k = ackermann(d.a, d.b, feedback_poles);
  d.k = k.value;
  d.obsv = obsv(d.a, d.c);
  const auto ke = observer_ackermann(d.a, d.obsv, observer_poles);
  d.ke = ke.value;

  const Discrete<3> zoh = c2d_zoh(d.a, d.b, ts_s);
  d.phi = zoh.phi;
  d.gamma = zoh.gamma;
  double zf[3]{}, zo[3]{};
  map_poles(feedback_poles, ts_s, zf);
  map_poles(observer_poles, ts_s, zo);
  const auto kd = ackermann(d.phi, d.gamma, zf);
  d.kd = kd.value;
  const auto ld = observer_ackermann(d.phi, obsv(d.phi, d.c * d.phi), zo);
  d.ld = ld.value;
  d.ok = k.ok && ke.ok && kd.ok && ld.ok;
  return d;
}

/// The nominal design at 1 kHz; the firmware's gains come from here.
inline constexpr DesignTables kDesign = make_design(kNominalPlant, kControlPeriodS);
static_assert(kDesign.ok, "nominal design matrices must be invertible");
static_assert(kDesign.phi(0, 0) == 1.0 && kDesign.phi(1, 0) == 0.0 && kDesign.phi(2, 0) == 0.0,
              "CurrentObserver::predict relies on Phi's first column being [1, 0, 0]");

/// Pole of the discretised first-order filter pf/(s + pf): e^(-pf ts).
constexpr double filter_pole(double pf_rad_s, double ts_s) {
  return exp_scalar(-pf_rad_s * ts_s);
}

}  // namespace aquaservo::core
