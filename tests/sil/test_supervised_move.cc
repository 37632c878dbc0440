// The following-error monitor during a supervised profiled move (issue 8):
// it compares y against the profile's reference r(t), not the move's
// target. On the host double with the nominal linear plant and 2 um
// sensor noise, a 0.25 -> 0.30 m move with the default limits
// (0.09 m/s, 9 m/s^2, 1620 m/s^3) takes no fault and ends on the target; a
// load jam during the cruise trips the following error within the tube's
// bound window / following speed + debounce = 1.5 mm / 0.05 m/s + 10 =
// 40 ticks (+1 for the sample that first shows it); and, supervisor alone,
// a position running 3 mm ahead of r(t) (still 46 mm short of the target)
// trips it as well, which a comparison with the target could not see.
#include <cstdio>

#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/fault_injector.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/innovation_bound.h"
#include "check.h"

using namespace aquaservo;

namespace {

constexpr std::int64_t kMoveTick = 50;  // the master sends the move here

struct Outcome {
  std::int64_t fault_tick = -1;
  std::uint8_t fault_code = 0;
  bool window_seen = false;  // status bit 11 at any tick before a fault
  double y_end_m = 0.0;
  double max_lag_m = 0.0;    // largest |r(t) - y| during the move
};

Outcome run(const std::vector<plant_sim::FaultSpec>& faults, std::int64_t ticks) {
  plant_sim::RunSpec spec{};
  spec.setpoint.kind = plant_sim::SetpointKind::kStep;
  spec.setpoint.start_m = 0.25;
  spec.setpoint.target_m = 0.25;
  spec.converters.noise_std_m = 2e-6;
  spec.converters.seed = 7;
  const auto plant = plant_sim::make_plant(spec);
  hal::HostSimBackend backend(*plant, spec.converters);
  plant_sim::FaultInjector inject(faults, backend.position_scale(), 1);
  backend.set_faults(&inject);
  loop::ControlLoop<hal::HostSimBackend> loop(backend);
  core::ControllerConfig cfg{};
  cfg.setpoint_m = 0.25f;
  CHECK(loop.configure(cfg) == core::ConfigError::kOk);
  supervisor::SupervisorConfig sc = supervisor::default_config();
  sc.sensor_noise_m = 2e-6f;
  sc.innovation_sigma_m =
      static_cast<float>(supervisor::innovation_sigma_m(2e-6, supervisor::kInnovationModelFloorM));
  CHECK(loop.supervisor().configure(sc));
  Outcome o{};
  float r_m = 0.25f;
  for (std::int64_t k = 0; k <= ticks; ++k) {
    inject.begin_tick(k);
    bool sent = k < 3;  // the master's first setpoint: where the axis is
    if (k == kMoveTick) {
      // As the link's move-to does: plan, and send the target as setpoint.
      CHECK(loop.move_to(0.30f, motion::default_limits()));
      r_m = 0.30f;
      sent = true;
    }
    const supervisor::TickOutputs out =
        loop.tick(loop::MasterInputs{supervisor::ControlWord::kRequestActive, true, sent, r_m, 0});
    if (out.fault_taken != supervisor::FaultCode::kNone && o.fault_tick < 0) {
      o.fault_tick = k;
      o.fault_code = static_cast<std::uint8_t>(out.fault_taken);
    }
    if (o.fault_tick < 0 && (out.status_word & supervisor::StatusWord::kFollowingError) != 0)
      o.window_seen = true;
    if (k > kMoveTick && o.fault_tick < 0) {
      const double lag = static_cast<double>(loop.reference().position_m) - plant->state()(0, 0);
      if ((lag < 0 ? -lag : lag) > o.max_lag_m) o.max_lag_m = lag < 0 ? -lag : lag;
    }
    backend.advance();
  }
  o.y_end_m = plant->state()(0, 0);
  return o;
}

}  // namespace

int main() {
  // The move itself: no fault, no warning, on target (2 um noise).
  const Outcome clean = run({}, 1200);
  std::printf("0.25 -> 0.30 m move: fault tick %lld, end %.6f m, largest |r(t) - x1| %.3f mm\n",
              static_cast<long long>(clean.fault_tick), clean.y_end_m, clean.max_lag_m * 1e3);
  CHECK(clean.fault_tick < 0);
  CHECK(!clean.window_seen);
  CHECK(test::near(clean.y_end_m, 0.30, 1e-4));

  // A jam 0.3 s into the move (cruise at 0.09 m/s).
  const std::int64_t jam_tick = kMoveTick + 300;
  const Outcome jam = run({plant_sim::FaultSpec{plant_sim::FaultKind::kLoadJam,
                                                static_cast<double>(jam_tick) * 1e-3, 0.0}},
                          1200);
  std::printf("jam at tick %lld: fault %d at tick %lld (%lld ticks)\n", static_cast<long long>(jam_tick),
              jam.fault_code, static_cast<long long>(jam.fault_tick),
              static_cast<long long>(jam.fault_tick - jam_tick));
  CHECK(jam.fault_code == static_cast<std::uint8_t>(supervisor::FaultCode::kFollowingError));
  CHECK(jam.fault_tick >= jam_tick && jam.fault_tick - jam_tick <= 41);

  // Supervisor alone: y 3 mm ahead of r(t) during a move towards 0.30 m.
  {
    supervisor::Supervisor s(supervisor::default_config(), supervisor::Platform{1e-6f, 1000});
    supervisor::TickInputs in{};
    in.configured = true;
    in.control_word = supervisor::ControlWord::kRequestActive;
    in.command_received = true;
    in.position_m = 0.25f;
    std::int64_t tripped = -1;
    for (std::uint32_t k = 0; k < 200 && tripped < 0; ++k) {
      in.tick = k;
      in.position_code = static_cast<std::int32_t>(k);
      in.setpoint_received = k == 5;
      in.setpoint_m = 0.30f;
      if (k > 5) {
        in.move_running = true;
        in.move_reference_m = 0.25f + 1e-4f * static_cast<float>(k - 5);  // 0.1 m/s
        in.position_m = in.move_reference_m + 0.003f;
      }
      if (s.step(in).fault_taken == supervisor::FaultCode::kFollowingError) tripped = k;
    }
    std::printf("3 mm ahead of r(t): following error at tick %lld\n", static_cast<long long>(tripped));
    CHECK(tripped > 5 && tripped <= 5 + 1 + 10);  // the debounce after the first tick ahead
  }
  return test::finish("test_supervised_move");
}
