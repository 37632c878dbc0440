// The innovation monitor with the Kalman observer (issue 8): the monitor
// normalises by the Kalman design's own innovation variance S
// (core::KalmanGain::s_m2), checked here four ways.
//  1. S against an independent Monte Carlo of the filter's error recursion
//     driven by the noise model the design assumed (white sensor noise of
//     variance R, process noise Qd): within 3 %.
//  2. The loop shell hands S to the supervisor when configured with the
//     Kalman gain: sigma = sqrt(S + floor^2) with the Kalman observer's
//     model-error floor (350 um: its low gain leaves up to 678 um of
//     innovation on a fault-free plant inside the accepted uncertainty),
//     not the pole-placement value.
//  3. No false alarm: 300 seeded fault-free supervised runs of the sweep
//     (plant scales, noise 1..10 um) with a Kalman observer designed for
//     each run's noise take no fault.
//  4. A 3 mm offset of the sensor is caught by the innovation monitor on
//     its first tick (z = (3 mm / 0.35 mm)^2 = 73 > h + k = 54). A 1 mm
//     offset is not (z = 8 once, then the filter absorbs it): the price of
//     the Kalman observer's model-error floor (docs/supervisor.md).
#include <cstdio>
#include <cstdlib>

#include "aquaservo/core/kalman.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/supervisor/innovation_bound.h"
#include "check.h"

using namespace aquaservo;

namespace {

core::ControllerConfig kalman_for(double noise_m) {
  core::ControllerConfig c{};
  c.observer_gain = core::ObserverGain::kKalman;
  c.design_noise_std_m = static_cast<float>(noise_m);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t kRuns = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 300;
  const auto& d = core::kDesign;
  const double sigma = 5e-6;
  const core::ControllerConfig kc = kalman_for(sigma);
  const core::KalmanGain kg = core::design_kalman(d.a, d.b, d.phi, core::kalman_noise(kc), core::kControlPeriodS);
  CHECK(kg.ok);

  // 1. Monte Carlo of e' = Phi (I - L C) e - Phi L v + w, nu = C e + v,
  //    v ~ N(0, R), w ~ N(0, Qd) through the Cholesky factor of Qd.
  {
    double g[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) {
        double acc = kg.qd(i, j);
        for (int k = 0; k < j; ++k) acc -= g[i][k] * g[j][k];
        if (i == j) g[i][i] = acc > 0.0 ? supervisor::sqrt_newton(acc) : 0.0;
        else g[i][j] = g[j][j] > 0.0 ? acc / g[j][j] : 0.0;
      }
    plant_sim::GaussianNoise n(4242);
    const double sr = supervisor::sqrt_newton(kg.r_m2);
    double e[3] = {0, 0, 0}, sum2 = 0.0;
    const int runs = 400000, skip = 2000;
    for (int k = 0; k < runs; ++k) {
      const double v = sr * n.normal();
      const double nu = e[0] + v;
      if (k >= skip) sum2 += nu * nu;
      double ep[3];
      for (int i = 0; i < 3; ++i) ep[i] = e[i] - kg.l(i, 0) * nu;
      const double z[3] = {n.normal(), n.normal(), n.normal()};
      for (int i = 0; i < 3; ++i) {
        double w = 0.0;
        for (int j = 0; j <= i; ++j) w += g[i][j] * z[j];
        e[i] = d.phi(i, 0) * ep[0] + d.phi(i, 1) * ep[1] + d.phi(i, 2) * ep[2] + w;
      }
    }
    const double mc = sum2 / (runs - skip);
    std::printf("Kalman innovation variance: design S %.4e m^2, Monte Carlo %.4e m^2 (R %.4e)\n", kg.s_m2, mc,
                kg.r_m2);
    CHECK(test::near(mc, kg.s_m2, 0.03 * kg.s_m2));
    CHECK(kg.s_m2 > kg.r_m2);  // the prediction error adds to the sensor noise
  }

  // 2. The loop shell configures the monitor from S.
  {
    plant_sim::RunSpec spec{};
    const auto plant = plant_sim::make_plant(spec);
    hal::HostSimBackend backend(*plant, spec.converters);
    loop::ControlLoop<hal::HostSimBackend> loop(backend);
    const float poles_sigma = loop.supervisor().config().innovation_sigma_m;
    core::ControllerConfig cfg = kc;
    cfg.setpoint_m = 0.275f;
    CHECK(loop.configure(cfg) == core::ConfigError::kOk);
    const float want = static_cast<float>(
        supervisor::kalman_innovation_sigma_m(kg.s_m2, supervisor::kKalmanInnovationModelFloorM));
    std::printf("innovation sigma: pole placement default %.3e m, Kalman %.3e m\n", poles_sigma,
                loop.supervisor().config().innovation_sigma_m);
    CHECK(loop.supervisor().config().innovation_sigma_m == want);
    CHECK(want != poles_sigma);
    // Back to the pole-placement observer: the scale it had returns (a
    // Kalman design once left it about 17x too wide for good).
    core::ControllerConfig poles = cfg;
    poles.observer_gain = core::ObserverGain::kPoles;
    CHECK(loop.configure(poles) == core::ConfigError::kOk);
    CHECK(loop.supervisor().config().innovation_sigma_m == poles_sigma);
    // A scale the master sets after the Kalman design is its choice: kept.
    CHECK(loop.configure(cfg) == core::ConfigError::kOk);
    supervisor::SupervisorConfig mine = loop.supervisor().config();
    mine.innovation_sigma_m = 3.0e-5f;
    CHECK(loop.supervisor().configure(mine));
    CHECK(loop.configure(poles) == core::ConfigError::kOk);
    CHECK(loop.supervisor().config().innovation_sigma_m == 3.0e-5f);
    CHECK(supervisor::innovation_sigma_for(cfg, sigma, supervisor::kInnovationModelFloorM,
                                           supervisor::kKalmanInnovationModelFloorM) ==
          supervisor::kalman_innovation_sigma_m(kg.s_m2, supervisor::kKalmanInnovationModelFloorM));
  }

  // 3. No false alarm with the Kalman observer.
  int alarms = 0;
  for (std::uint64_t seed = 1; seed <= kRuns; ++seed) {
    plant_sim::RunSpec spec = plant_sim::false_alarm_spec(seed);
    const double noise = spec.converters.noise_std_m < 1e-6 ? 1e-6 : spec.converters.noise_std_m;
    spec.converters.noise_std_m = noise;
    spec.controller = kalman_for(noise);
    spec.supervisor = plant_sim::supervisor_config_for(spec.controller, noise);
    const plant_sim::Trace t = plant_sim::run_sil(spec);
    for (const auto& r : t.rows)
      if (r.fault_taken != 0) {
        if (alarms++ < 5) std::printf("seed %llu: fault %d\n", static_cast<unsigned long long>(seed), r.fault_taken);
        break;
      }
  }
  std::printf("Kalman observer, %llu fault-free runs: %d with a fault\n", static_cast<unsigned long long>(kRuns), alarms);
  CHECK(alarms == 0);

  // 4. A 3 mm offset with the Kalman observer.
  for (plant_sim::Scenario sc : {plant_sim::Scenario::kShort, plant_sim::Scenario::kLong}) {
    plant_sim::RunSpec spec = plant_sim::campaign_spec(plant_sim::FaultKind::kOffset, sc, 0.1);
    spec.faults[0].param = 0.003;
    spec.controller = kalman_for(plant_sim::kCampaignNoiseM);
    spec.supervisor = plant_sim::supervisor_config_for(spec.controller, plant_sim::kCampaignNoiseM);
    const plant_sim::FaultOutcome o = plant_sim::evaluate_fault_run(spec, plant_sim::run_sil(spec));
    std::printf("offset 3 mm, Kalman: detected %d, latency %lld ticks, fault %d\n", o.detected,
                static_cast<long long>(o.latency_ticks), o.fault_code);
    CHECK(o.detected && !o.early_alarm && o.latency_ticks >= 0 && o.latency_ticks <= 1);
    CHECK(o.fault_code == static_cast<std::uint8_t>(supervisor::FaultCode::kInnovation));
  }
  return test::finish("test_innovation_kalman");
}
