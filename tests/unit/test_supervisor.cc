// Device state machine (issue 8): transitions, the status word's R M H D
// patterns from the CiA 408 profile, fault reset rules, no jump on entering
// ACTIVE, the fault history and configuration validation.
#include <cstdio>
#include <cstring>

#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/innovation_bound.h"
#include "aquaservo/supervisor/supervisor.h"
#include "check.h"

using namespace aquaservo::supervisor;

namespace {

// A healthy tick at position y with control word cw.
TickInputs healthy(std::uint32_t tick, std::uint16_t cw, float y) {
  TickInputs in{};
  in.tick = tick;
  in.configured = true;
  in.control_word = cw;
  in.command_received = true;
  in.position_m = y;
  in.position_code = static_cast<std::int32_t>(tick);  // a live sensor: the code moves
  in.innovation_valid = true;
  return in;
}

}  // namespace

int main() {
  // Status patterns straight from the profile (reference notes, 0x6041).
  CHECK(state_bits(DeviceState::kInit) == 0b1000);
  CHECK(state_bits(DeviceState::kDisabled) == 0b1001);
  CHECK(state_bits(DeviceState::kHold) == 0b1011);
  CHECK(state_bits(DeviceState::kActive) == 0b1111);
  CHECK(state_bits(DeviceState::kFaultDisabled) == 0b0001);
  CHECK(state_bits(DeviceState::kFaultHold) == 0b0011);
  CHECK(state_bits(DeviceState::kFaultReaction) == 0b0111);
  CHECK(requested_state(0b001) == DeviceState::kDisabled);
  CHECK(requested_state(0b011) == DeviceState::kHold);
  CHECK(requested_state(0b111) == DeviceState::kActive);
  CHECK(requested_state(0b101) == DeviceState::kDisabled);  // M without H is not HOLD

  Supervisor s(default_config(), Platform{1e-6f, 1000000});
  std::uint32_t k = 0;
  // INIT until configured, then one transition per tick up to ACTIVE.
  TickInputs in = healthy(k++, ControlWord::kRequestActive, 0.25f);
  in.configured = false;
  CHECK(s.step(in).state == DeviceState::kInit);
  auto out = s.step(healthy(k++, ControlWord::kRequestActive, 0.25f));
  CHECK(out.state == DeviceState::kDisabled && !out.drive);
  out = s.step(healthy(k++, ControlWord::kRequestActive, 0.25f));
  CHECK(out.state == DeviceState::kHold && out.drive && out.restart_estimator);
  CHECK(out.setpoint_m == 0.25f);  // hold setpoint captured at entry
  // Entering ACTIVE starts from the present position, not a stale setpoint.
  TickInputs a = healthy(k++, ControlWord::kRequestActive, 0.2501f);
  out = s.step(a);
  CHECK(out.state == DeviceState::kActive);
  CHECK(out.setpoint_m == 0.2501f);
  CHECK((out.status_word & StatusWord::kSetpointAck) == 0);
  // A setpoint outside the soft limits is refused; inside is acknowledged.
  a = healthy(k++, ControlWord::kRequestActive, 0.2501f);
  a.setpoint_received = true;
  a.setpoint_m = 0.4999f;
  out = s.step(a);
  CHECK(out.setpoint_m == 0.2501f && (out.status_word & StatusWord::kLimitTouched) != 0);
  a.tick = k++;
  a.setpoint_m = 0.26f;
  out = s.step(a);
  CHECK(out.setpoint_m == 0.26f && (out.status_word & StatusWord::kSetpointAck) != 0);

  // Open wire: FAULT_REACTION on the first bad sample, then FAULT_DISABLED.
  TickInputs bad = healthy(k++, ControlWord::kRequestActive, 0.0f);
  bad.position_input = PositionInput::kRange;
  bad.position_code = -5;
  out = s.step(bad);
  CHECK(out.state == DeviceState::kFaultReaction && !out.drive);
  CHECK(out.fault_taken == FaultCode::kPositionRange);
  bad.tick = k++;
  out = s.step(bad);
  CHECK(out.state == DeviceState::kFaultDisabled);
  CHECK(s.history().size() == 1 && s.history().at(0).code == FaultCode::kPositionRange);
  CHECK(s.history().at(0).value == -5.0f && s.history().at(0).tick == 6);
  // Reset refused while the cause is present...
  bad.tick = k++;
  bad.control_word = ControlWord::kRequestDisabled | ControlWord::kFaultReset;
  CHECK(s.step(bad).state == DeviceState::kFaultDisabled);
  // ...and refused with the request still ACTIVE (the master must lower it)...
  TickInputs r = healthy(k++, ControlWord::kRequestActive, 0.26f);
  s.step(r);
  r = healthy(k++, ControlWord::kRequestActive | ControlWord::kFaultReset, 0.26f);
  CHECK(s.step(r).state == DeviceState::kFaultDisabled);
  // ...accepted on a rising reset edge with the request lowered: DISABLED,
  // never straight back to ACTIVE.
  r = healthy(k++, ControlWord::kRequestDisabled, 0.26f);
  s.step(r);
  r = healthy(k++, ControlWord::kRequestDisabled | ControlWord::kFaultReset, 0.26f);
  CHECK(s.step(r).state == DeviceState::kDisabled);
  r = healthy(k++, ControlWord::kRequestDisabled | ControlWord::kFaultReset, 0.26f);
  CHECK(s.step(r).state == DeviceState::kDisabled);

  // Link timeout: 50 silent ticks in ACTIVE -> FAULT_HOLD on the position.
  for (int i = 0; i < 3; ++i) s.step(healthy(k++, ControlWord::kRequestActive, 0.27f));
  CHECK(s.state() == DeviceState::kActive);
  int silent = 0;
  for (; silent < 100; ++silent) {
    TickInputs q = healthy(k++, ControlWord::kRequestActive, 0.27f);
    q.command_received = false;
    out = s.step(q);
    if (out.fault_taken != FaultCode::kNone) break;
  }
  CHECK(silent + 1 == 50);  // the 50th silent tick trips
  CHECK(out.state == DeviceState::kFaultReaction && out.drive && out.setpoint_m == 0.27f);
  out = s.step(healthy(k++, ControlWord::kRequestActive, 0.27f));
  CHECK(out.state == DeviceState::kFaultHold);
  // FAULT_HOLD -> FAULT_DISABLED when the master asks for DISABLED.
  out = s.step(healthy(k++, ControlWord::kRequestDisabled, 0.27f));
  CHECK(out.state == DeviceState::kFaultDisabled && !out.drive);
  CHECK(s.history().size() == 2);
  s.clear_history();
  CHECK(s.history().size() == 0);

  // Fault history keeps the last 8, newest first.
  FaultHistory h;
  for (std::uint32_t i = 0; i < 11; ++i) h.push({FaultCode::kOverrun, i, 0.0f});
  CHECK(h.size() == 8 && h.total() == 11 && h.at(0).tick == 10 && h.at(7).tick == 3);

  // Validation.
  SupervisorConfig c = default_config();
  CHECK(validate(c).error == SupervisorConfigError::kOk);
  c.monitors[static_cast<std::size_t>(Monitor::kValveOutput)].reaction = Reaction::kHold;
  CHECK(validate(c).error == SupervisorConfigError::kReaction);
  c = default_config();
  c.monitors[static_cast<std::size_t>(Monitor::kFollowingError)].debounce_ticks = 0;
  CHECK(validate(c).error == SupervisorConfigError::kDebounce);
  c = default_config();
  c.soft_min_m = 0.3f;
  c.soft_max_m = 0.2f;
  CHECK(validate(c).error == SupervisorConfigError::kSoftLimits);
  c = default_config();
  c.innovation_sigma_m = 0.0f / 0.0f;
  CHECK(validate(c).error == SupervisorConfigError::kInnovationScale);
  c = default_config();
  c.monitors[static_cast<std::size_t>(Monitor::kPositionInput)].enabled = false;
  CHECK(validate(c).error == SupervisorConfigError::kDisabledMonitor);
  // Configuration is refused while the valve is driven.
  Supervisor busy(default_config(), Platform{});
  for (std::uint32_t i = 0; i < 4; ++i) busy.step(healthy(i, ControlWord::kRequestActive, 0.25f));
  CHECK(busy.state() == DeviceState::kActive);
  CHECK(!busy.configure(default_config()));

  // Innovation variance ratio against an independent Monte Carlo of the
  // observer error recursion with unit white noise (seeded LCG + CLT).
  {
    using namespace aquaservo::core;
    const auto& d = kDesign;
    double e[3] = {0, 0, 0}, sum2 = 0.0;
    std::uint64_t st = 12345;
    auto gauss = [&st]() {
      double acc = 0.0;
      for (int i = 0; i < 12; ++i) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        acc += static_cast<double>(st >> 11) * 0x1.0p-53;
      }
      return acc - 6.0;
    };
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double v = gauss();
      const double nu = e[0] + v;  // innovation = C ebar + v
      if (i > 100) sum2 += nu * nu;
      // e+ = ebar - Ld nu ; ebar' = Phi e+   (x - xh = ebar - Ld (C ebar + v))
      double ep[3];
      for (int j = 0; j < 3; ++j) ep[j] = e[j] - d.ld(j, 0) * nu;
      for (int j = 0; j < 3; ++j)
        e[j] = d.phi(j, 0) * ep[0] + d.phi(j, 1) * ep[1] + d.phi(j, 2) * ep[2];
    }
    const double mc = sum2 / (n - 101);
    std::printf("innovation variance ratio: design %.4f, Monte Carlo %.4f\n",
                innovation_variance_ratio(), mc);
    CHECK(aquaservo::test::near(mc, innovation_variance_ratio(), 0.03 * innovation_variance_ratio()));
  }
  // The quiet path (step()) against the full evaluation (step_full()) on
  // a seeded random walk of inputs that keeps most ticks quiet and now and
  // then perturbs one input: every output and the history must agree.
  {
    SupervisorConfig qc = default_config();
    qc.innovation_sigma_m = 1.5e-5f;
    Supervisor quick(qc, Platform{1e-6f, 1000}), full(qc, Platform{1e-6f, 1000});
    std::uint64_t st = 99;
    auto rnd = [&st](std::uint32_t n) {
      st = st * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<std::uint32_t>((st >> 33) % n);
    };
    TickInputs q = healthy(0, ControlWord::kRequestActive, 0.25f);
    int quiet_ticks = 0, mismatches = 0;  // quiet_ticks: ticks in ACTIVE
    int runaway = 0;                      // ticks left of a run against the command
    int direction_faults = 0;
    for (std::uint32_t t = 0; t < 200000; ++t) {
      q.tick = t;
      q.position_code = static_cast<std::int32_t>(t % 7);
      q.position_m = 0.25f + 1e-6f * static_cast<float>(rnd(5));
      q.innovation_m = 1e-6f * static_cast<float>(static_cast<int>(rnd(9)) - 4);
      q.setpoint_received = rnd(2) == 0;
      q.setpoint_m = 0.25f;
      q.position_input = PositionInput::kValid;
      q.dac_readback_code = q.dac_written_code;
      q.enable_readback = q.enable_written;
      q.command_received = true;
      q.compute_stamps = 10;
      q.missed_in_row = 0;
      q.move_running = false;
      // The master: ACTIVE; after a fault it lowers its request, resets and
      // asks for ACTIVE again (a few ticks each).
      if (is_fault(quick.state())) {
        const std::uint32_t phase = t % 8;
        q.control_word = phase < 3 ? ControlWord::kRequestDisabled
                                   : (phase < 5 ? ControlWord::kRequestDisabled | ControlWord::kFaultReset
                                                : ControlWord::kRequestDisabled);
      } else if (t % 16 == 0) {
        q.control_word = ControlWord::kRequestActive;
      }
      // The command: mostly small, now and then a run of one sign above
      // 1 V long enough (or not) for the valve-direction CUSUM.
      if (rnd(40) == 0) {
        static constexpr float kU[] = {0.0f, 0.5f, -0.5f, 1.5f, -1.5f, 3.0f, -3.0f, 1.0f};
        q.valve_v = kU[rnd(8)];
      }
      if (rnd(3000) == 0) q.valve_v = 0.0f / 0.0f;
      // Now and then the axis runs against a 3 V command (a reversed valve).
      if (runaway == 0 && rnd(2000) == 0) runaway = 40;
      if (runaway > 0) {
        q.valve_v = 3.0f;
        q.position_m = 0.25f - 2e-5f * static_cast<float>(40 - runaway);
        --runaway;
      }
      switch (rnd(1500)) {  // rare perturbations, each a different monitor or transition
        case 0: q.position_input = PositionInput::kRange; break;
        case 1: q.dac_readback_code += 1; break;
        case 2: q.enable_readback = !q.enable_written; break;
        case 3: q.compute_stamps = 5000; break;
        case 4: q.missed_in_row = 5; break;
        case 5: q.command_received = false; break;
        case 6: q.innovation_m = 1e-3f; break;
        case 7: q.position_m = 0.26f; break;
        case 8: q.setpoint_m = 0.2502f; break;
        case 9: q.setpoint_m = 0.6f; break;
        case 10: q.control_word = ControlWord::kRequestHold; break;
        case 11: q.control_word = ControlWord::kRequestActive; break;
        case 12: q.control_word = ControlWord::kRequestDisabled | ControlWord::kFaultReset; break;
        case 13: q.control_word = ControlWord::kRequestDisabled; break;
        case 14: q.position_code = 3; q.velocity_est_mps = 1.0f; break;
        case 15: q.innovation_m = 0.0f / 0.0f; break;
        default: break;
      }
      const TickOutputs a = quick.step(q);
      const TickOutputs b = full.step_full(q);
      const bool same = a.state == b.state && a.status_word == b.status_word && a.drive == b.drive &&
                        a.restart_estimator == b.restart_estimator && a.setpoint_m == b.setpoint_m &&
                        a.fault_taken == b.fault_taken && a.cause_mask == b.cause_mask;
      if (!same) ++mismatches;
      if (b.fault_taken == FaultCode::kValveDirection) ++direction_faults;
      if (a.state == DeviceState::kActive) ++quiet_ticks;
      q.dac_written_code = static_cast<std::int32_t>(rnd(3));
      q.enable_written = a.drive;
    }
    CHECK(quick.history().total() == full.history().total());
    CHECK(quick.history().size() == full.history().size());
    for (std::size_t i = 0; i < full.history().size(); ++i) {
      const FaultRecord x = quick.history().at(i), y = full.history().at(i);
      CHECK(x.code == y.code && x.tick == y.tick && std::memcmp(&x.value, &y.value, sizeof x.value) == 0);
    }
    std::printf("quiet path vs full evaluation: %d mismatches in 200000 ticks (%d ACTIVE), %u faults\n",
                mismatches, quiet_ticks, full.history().total());
    CHECK(mismatches == 0);
    CHECK(full.history().total() > 10);  // the perturbations did trip faults
    std::printf("  of them valve-direction: %d\n", direction_faults);
    CHECK(direction_faults > 0);
    CHECK(quiet_ticks > 100000);  // mostly ACTIVE: the quiet path carries most ticks
  }
  return aquaservo::test::finish("test_supervisor");
}
