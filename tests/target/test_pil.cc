// Processor in the loop under QEMU mps2-an386 against the host SIL run.
//
// The same ControlLoop<...>::tick() float code runs on the Cortex-M4F
// (FPv4-SP, -ffp-contract=off, FPSCR round-to-nearest without flush) and on
// the host (SSE, -ffp-contract=off). Fed the same ADC codes it must write
// the same DAC codes: the bound checked here is zero differing ticks, in
// the valve codes and in the bits of every estimate.
//
// usage: test_pil IMAGE.elf
#include <pty.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "check.h"

namespace {

using namespace aquaservo;
using plant_sim::PilLink;
using plant_sim::RunSpec;
using plant_sim::Scenario;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Runs spec both ways and checks the PIL trace equals the SIL trace bit for bit.
// final_error_bound_m: how close to the setpoint the run must end (the
// noisy run ends within a few noise standard deviations).
void compare(const char* what, const RunSpec& spec, const PilLink& link,
             double final_error_bound_m = 1e-6, bool saturates = true) {
  const plant_sim::Trace sil = plant_sim::run_sil(spec);
  const plant_sim::PilResult pil = plant_sim::run_pil(spec, link);
  if (!pil.ok) std::fprintf(stderr, "%s: %s\n", what, pil.error.c_str());
  CHECK(pil.ok);
  if (!pil.ok) return;
  CHECK(pil.trace.rows.size() == static_cast<std::size_t>(spec.ticks) + 1);
  CHECK(sil.rows.size() == pil.trace.rows.size());
  std::size_t code_diffs = 0, bit_diffs = 0, first = sil.rows.size();
  for (std::size_t k = 0; k < sil.rows.size() && k < pil.trace.rows.size(); ++k) {
    const auto& a = sil.rows[k];
    const auto& b = pil.trace.rows[k];
    const bool code_same = a.valve_code == b.valve_code && same_bits(a.u_v, b.u_v);
    bool bits_same = same_bits(a.y_m, b.y_m) && same_bits(a.r_m, b.r_m) &&
                     same_bits(a.r_v, b.r_v) && same_bits(a.r_a, b.r_a);
    for (int i = 0; i < 3; ++i)
      bits_same = bits_same && same_bits(a.xh[i], b.xh[i]) && same_bits(a.x[i], b.x[i]);
    if (!code_same) ++code_diffs;
    if (!bits_same) ++bit_diffs;
    if ((!code_same || !bits_same) && first == sil.rows.size()) first = k;
  }
  std::printf("%s: %zu ticks, %zu valve-code differences, %zu estimate/state bit differences",
              what, sil.rows.size(), code_diffs, bit_diffs);
  if (first < sil.rows.size())
    std::printf(" (first at tick %zu: SIL code %d, PIL code %d)", first, sil.rows[first].valve_code,
                pil.trace.rows[first].valve_code);
  std::printf(", command hash %016llx\n",
              static_cast<unsigned long long>(plant_sim::command_hash(pil.trace)));
  CHECK(code_diffs == 0);
  CHECK(bit_diffs == 0);
  // A real closed loop ran: the step settled onto the setpoint.
  const double start = plant_sim::run_targets(spec).start_m;
  const plant_sim::Summary s = plant_sim::summarize(pil.trace, start);
  CHECK(s.settled);
  std::printf("  settling %.4f s, final error %.3e m\n", s.settling_time_s, s.final_error_m);
  CHECK(std::fabs(s.final_error_m) < final_error_bound_m);
  // Both steps saturate the valve, as in the paper; the profiled moves do not.
  CHECK(saturates ? s.saturation_time_s > 0.0 : s.saturation_time_s == 0.0);
}

RunSpec spec_for(Scenario s, core::Estimator e) {
  RunSpec spec;
  spec.scenario = s;
  spec.controller.estimator = e;
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s IMAGE.elf\n", argv[0]);
    return 2;
  }
  const std::string elf = argv[1];
  PilLink qemu{PilLink::Kind::kQemu, elf};

  // Default design, observer: short through the QEMU launcher, long through
  // the --serial path on the pty of a QEMU started separately.
  compare("short/observer (qemu)", spec_for(Scenario::kShort, core::Estimator::kObserver), qemu);
  {
    plant_sim::QemuProcess q;
    std::string err;
    CHECK(q.start("qemu-system-arm", elf, {}, 5000, err));
    if (!err.empty()) std::fprintf(stderr, "%s\n", err.c_str());
    compare("long/observer (serial pty)", spec_for(Scenario::kLong, core::Estimator::kObserver),
            PilLink{PilLink::Kind::kSerial, q.pty()});
  }
  compare("short/measured", spec_for(Scenario::kShort, core::Estimator::kMeasured), qemu);
  {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kDifferentiator);
    spec.controller.pf_rad_s = 30.0f;
    // The 30 rad/s filter loop settles slowly (section 6: its slowest real
    // pole is -16 rad/s), so after 1.5 s it is within 0.1 mm, not 1 um.
    spec.ticks = 1500;
    compare("short/differentiator pf=30", spec, qemu, 1e-4);
  }
  {
    RunSpec spec = spec_for(Scenario::kLong, core::Estimator::kObserver);
    spec.controller.observer_x0_given = true;
    spec.controller.observer_x0_m = 0.26f;
    spec.converters.noise_std_m = 1e-6;
    spec.converters.seed = 7;
    std::printf("noise seed %llu\n", static_cast<unsigned long long>(spec.converters.seed));
    compare("long/observer x0=0.26, noise 1 um", spec, qemu, 5e-6);
  }

  // Profiled moves: the generator and the feedforward run on the target;
  // the trace, reference columns included, is the SIL run's bit for bit.
  for (const double start : {0.275, 0.250}) {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kObserver);
    spec.setpoint.kind = plant_sim::SetpointKind::kMove;
    spec.setpoint.start_m = start;
    spec.setpoint.target_m = 0.28;
    compare(start > 0.26 ? "short move, profile + feedforward" : "long move, profile + feedforward",
            spec, qemu, 1e-5, false);
  }
  {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kObserver);
    spec.setpoint.kind = plant_sim::SetpointKind::kMove;
    spec.setpoint.start_m = 0.25;
    spec.setpoint.target_m = 0.30;
    spec.setpoint.moves = {{200, 0.26f}, {450, 0.29f}};
    spec.ticks = 1000;
    compare("sequence 0.25 -> 0.30/0.26/0.29 (re-targeted on the target)", spec, qemu, 1e-5, false);
  }
  // A paced move (issue 10): on Kqa x 0.8 the axis lags and the generator
  // slows the cruise's time; the target's pacing, fed the positions it
  // reads, is the SIL run's bit for bit (reference columns included).
  {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kObserver);
    spec.setpoint.kind = plant_sim::SetpointKind::kMove;
    spec.setpoint.start_m = 0.25;
    spec.setpoint.target_m = 0.30;
    spec.scales.kqa = 0.8;
    spec.ticks = 1200;
    compare("0.25 -> 0.30 m on Kqa x 0.8, paced", spec, qemu, 1e-5, false);
  }
  // The target validates a move itself: a jerk limit of NaN is refused.
  {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kObserver);
    spec.setpoint.kind = plant_sim::SetpointKind::kMove;
    spec.setpoint.limits.jerk_mps3 = std::nanf("");
    const plant_sim::PilResult r = plant_sim::run_pil(spec, qemu);
    std::printf("NaN jerk limit: %s\n", r.error.c_str());
    CHECK(!r.ok);
    CHECK(r.error.find("rejected the move") != std::string::npos);
  }
  // The Kalman observer (issue 7): the target solves the Riccati equation
  // itself at configure time (soft double on the M4F) and must get the
  // same gain bits as the host, so the trace is bit-exact with SIL. 5 um
  // of noise, gain designed for it; and a design noise the target refuses.
  {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kObserver);
    spec.ticks = 1000;
    spec.converters.noise_std_m = 5e-6;
    spec.converters.seed = 3;
    spec.controller.observer_gain = core::ObserverGain::kKalman;
    spec.controller.design_noise_std_m = 5e-6f;
    spec.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(spec.converters));
    std::printf("noise seed %llu\n", static_cast<unsigned long long>(spec.converters.seed));
    compare("short/observer kalman, noise 5 um", spec, qemu, 5e-6);
    spec.controller.design_noise_std_m = 0.5f;  // 50 cm: outside [0, 0.01] m
    const plant_sim::PilResult r = plant_sim::run_pil(spec, qemu);
    std::printf("design noise 0.5 m: %s\n", r.error.c_str());
    CHECK(!r.ok);
    CHECK(r.error.find("detail " + std::to_string(static_cast<int>(core::ConfigError::kDesignNoise))) !=
          std::string::npos);
  }

  // The target validates the configuration itself: kp = NaN is refused
  // with ConfigError::kKp (3) and no trace.
  {
    RunSpec spec = spec_for(Scenario::kShort, core::Estimator::kObserver);
    spec.controller.kp_v_per_m = std::nanf("");
    const plant_sim::PilResult r = plant_sim::run_pil(spec, qemu);
    std::printf("NaN kp: %s\n", r.error.c_str());
    CHECK(!r.ok);
    CHECK(r.error.find("rejected the configuration") != std::string::npos);
    CHECK(r.error.find("detail 3") != std::string::npos);
    CHECK(r.trace.rows.empty());
  }
  // A target that never answers is an error after the bounded timeout.
  {
    int master = -1, slave = -1;
    char name[128] = {};
    CHECK(openpty(&master, &slave, name, nullptr, nullptr) == 0);
    PilLink silent{PilLink::Kind::kSerial, name};
    silent.connect_timeout_ms = 600;
    silent.reply_timeout_ms = 300;
    const auto t0 = std::chrono::steady_clock::now();
    const plant_sim::PilResult r = plant_sim::run_pil(spec_for(Scenario::kShort, core::Estimator::kObserver), silent);
    const double waited_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("silent target: %s (after %.2f s)\n", r.error.c_str(), waited_s);
    CHECK(!r.ok);
    CHECK(r.error.find("did not answer hello within 600 ms") != std::string::npos);
    // At least the stated 600 ms (steady clock, cannot flake); at most that
    // plus a 9.4 s margin, which only a wait that never ends can use up,
    // not scheduling delays on a loaded 2-core machine.
    CHECK(waited_s >= 0.6);
    CHECK(waited_s < 10.0);
    close(master);
    close(slave);
  }
  // A missing image is refused before QEMU starts.
  {
    const plant_sim::PilResult r =
        plant_sim::run_pil(RunSpec{}, PilLink{PilLink::Kind::kQemu, "/nonexistent/image.elf"});
    CHECK(!r.ok);
    CHECK(r.error.find("cannot read the image") != std::string::npos);
  }
  return aquaservo::test::finish("test_pil");
}
