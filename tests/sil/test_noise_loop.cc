// Closed loop with a noisy position sensor: issue 7's "numbers to reach"
// that are properties of the code (the trade-off figures are in
// docs/results.md). Every run is seeded; three seeds each, so no number
// rests on one lucky noise sequence.
#include <cmath>
#include <cstdio>

#include "aquaservo/core/controller.h"
#include "aquaservo/core/noise_gain.h"
#include "aquaservo/plant_sim/valve_activity.h"
#include "check.h"
#include "sil_helpers.h"

using namespace aquaservo;
using plant_sim::RunSpec;
using plant_sim::Scenario;

namespace {

constexpr std::uint64_t kSeeds[3] = {1, 2, 3};

// Kalman gain designed for the run's own sensor, as `aquasim run --observer kalman` does.
void use_kalman(RunSpec& s) {
  s.controller.observer_gain = core::ObserverGain::kKalman;
  s.controller.design_noise_std_m = static_cast<float>(plant_sim::design_noise_std_m(s.converters));
  s.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(s.converters));
}

template <class Change>
plant_sim::Trace short_step(Change change) {
  return test::run_case(Scenario::kShort, [&](RunSpec& s) {
    s.ticks = 1000;  // 1 s
    change(s);
  });
}

double settling(const plant_sim::Trace& t) {
  const auto s = plant_sim::summarize(t, plant_sim::targets(Scenario::kShort).start_m);
  return s.settled ? s.settling_time_s : INFINITY;
}

// 5 um of noise: the Kalman loop's u std after 0.5 s is <= 0.05 V and at
// least 15x below the paper observer's on the same noise; the 2 % settling
// time stays within 5 % of the ideal-sensor run's.
void test_five_micron() {
  const double ideal = settling(short_step([](RunSpec&) {}));
  CHECK_NEAR(ideal, 0.087, 0.0005);
  for (std::uint64_t seed : kSeeds) {
    auto noisy = [&](RunSpec& s) {
      s.converters.noise_std_m = 5e-6;
      s.converters.seed = seed;
    };
    const auto paper = short_step(noisy);
    const auto kalman = short_step([&](RunSpec& s) { noisy(s); use_kalman(s); });
    const double u_paper = plant_sim::valve_activity(paper, 0.5).u_std_v;
    const double u_kalman = plant_sim::valve_activity(kalman, 0.5).u_std_v;
    std::printf("seed %llu: u std paper %.4f V, kalman %.4f V; settling %.4f s (ideal %.4f s)\n",
                static_cast<unsigned long long>(seed), u_paper, u_kalman, settling(kalman), ideal);
    CHECK(u_kalman <= 0.05);
    CHECK(u_paper >= 15.0 * u_kalman);
    CHECK_REL(u_paper, 0.72, 0.1);  // the issue's ~0.74 V: 1.4e5 V/m x 5 um
    CHECK(std::fabs(settling(kalman) - ideal) <= 0.05 * ideal);
  }
}

// The same with the plant off the model (Kqa or wn +20 %): settles within
// 0.25 s, and no sustained oscillation: over the last 0.4 s the position
// stays within 10 um peak to peak (2x the noise std; the 2 % band is
// 100 um) and the valve command within the 5 um noise's own spread.
void test_off_model() {
  for (int which = 0; which < 2; ++which)
    for (std::uint64_t seed : kSeeds) {
      const auto t = short_step([&](RunSpec& s) {
        s.converters.noise_std_m = 5e-6;
        s.converters.seed = seed;
        (which == 0 ? s.scales.kqa : s.scales.wn) = 1.2;
        use_kalman(s);
      });
      const auto a = plant_sim::valve_activity(t, 0.6);
      std::printf("%s +20%% seed %llu: settling %.4f s, x1 p-p %.3g m, u std %.4f V\n",
                  which == 0 ? "Kqa" : "wn", static_cast<unsigned long long>(seed), settling(t),
                  test::peak_to_peak(t, 0.6, 1.001), a.u_std_v);
      CHECK(settling(t) <= 0.25);
      CHECK(test::peak_to_peak(t, 0.6, 1.001) < 10e-6);
      CHECK(a.u_std_v <= 0.05);
    }
}

// The measured u std agrees with the linear noise gain of noise_gain.h
// (nominal plant, so the prediction is exact up to the sample's spread).
void test_noise_gain_predicts_run() {
  const auto& d = core::kDesign;
  const auto poles = core::noise_gain(d.phi, d.gamma, d.k, 2500.0, d.ld);
  double sum = 0.0;
  for (std::uint64_t seed : kSeeds) {
    const auto t = short_step([&](RunSpec& s) {
      s.ticks = 3000;
      s.converters.noise_std_m = 5e-6;
      s.converters.seed = seed;
    });
    sum += plant_sim::valve_activity(t, 0.5).u_std_v;
  }
  CHECK_REL(sum / 3.0, poles.rms_v_per_m * 5e-6, 0.03);
}

// The board's 4-20 mA path, 16x oversampled, Kalman designed for it: the
// short step settles within 0.12 s, and at standstill the valve moves no
// more than quantisation can force. Bound: the loop is linear away from
// the limits, the reading's error e = y_read - y is bounded by q/2
// (q = 0.168 mm: without converter noise the 16 codes agree, so the sum is
// no finer than one code), so |u - u_exact| <= ||h||_1 q/2 with h the
// impulse response from position noise to u (noise_gain.h's peak gain),
// and u's peak-to-peak <= ||h||_1 q. With converter noise (1 LSB rms) the
// same bound holds for the rounding part; the noise adds its rms gain.
void test_analog_sensor() {
  const auto& d = core::kDesign;
  for (double lsb : {0.0, 1.0}) {
    const auto t = short_step([&](RunSpec& s) {
      s.converters.sensor = plant_sim::PositionSensor::kAnalog;
      s.converters.adc_noise_lsb = lsb;
      use_kalman(s);
    });
    const auto cfg = plant_sim::controller_config(RunSpec{});
    const double q = plant_sim::design_resolution_m(plant_sim::ConverterOptions{
        .sensor = plant_sim::PositionSensor::kAnalog});
    CHECK_REL(q, 1.6789e-4, 1e-4);
    plant_sim::RunSpec spec;
    spec.converters.sensor = plant_sim::PositionSensor::kAnalog;
    spec.converters.adc_noise_lsb = lsb;
    use_kalman(spec);
    const auto kg = core::design_kalman(d.a, d.b, d.phi, core::kalman_noise(spec.controller),
                                        core::kControlPeriodS);
    const auto g = core::noise_gain(d.phi, d.gamma, d.k, cfg.kp_v_per_m, kg.l);
    const double bound_pp = g.peak_v_per_m * q;
    const auto a = plant_sim::valve_activity(t, 0.3);
    std::printf("analog 16x, %g LSB: settling %.4f s, u p-p %.3f V (bound %.3f V), u std %.3f V\n",
                lsb, settling(t), a.u_peak_to_peak_v, bound_pp, a.u_std_v);
    CHECK(settling(t) <= 0.12);
    if (lsb == 0.0) {
      CHECK(a.u_peak_to_peak_v <= bound_pp);
    } else {
      // Noise: 4 sigma of the averaged converter noise through the rms gain on top.
      const double sigma = 1.0 * q / 4.0;
      CHECK(a.u_peak_to_peak_v <= bound_pp + 8.0 * g.rms_v_per_m * sigma);
    }
  }
  // The paper's observer on the same sensor: the full-swing chatter.
  const auto paper = short_step([](RunSpec& s) { s.converters.sensor = plant_sim::PositionSensor::kAnalog; });
  CHECK(plant_sim::valve_activity(paper, 0.3).u_peak_to_peak_v > 19.0);
}

// A magnetostrictive SSI transducer at 1 um: u std after settling <= 0.02 V,
// for Gray and binary frames of 24..26 bits and 0 or 500 us latency.
void test_ssi_sensor() {
  for (int bits = 24; bits <= 26; ++bits)
    for (bool gray : {false, true})
      for (double latency : {0.0, 500.0}) {
        const auto t = short_step([&](RunSpec& s) {
          s.converters.sensor = plant_sim::PositionSensor::kSsi;
          s.converters.ssi_frame_bits = bits;
          s.converters.ssi_gray = gray;
          s.converters.ssi_latency_us = latency;
          use_kalman(s);
        });
        const auto sum = plant_sim::summarize(t, plant_sim::targets(Scenario::kShort).start_m);
        if (bits == 25 && gray)
          std::printf("ssi 1 um, 25-bit Gray, latency %g us: settling %.4f s, u std %.2e V\n",
                      latency, settling(t), sum.u_std_v);
        CHECK(sum.settled);
        CHECK(sum.u_std_v <= 0.02);
        CHECK(plant_sim::valve_activity(t, 0.5).u_std_v <= 0.02);
        CHECK(settling(t) <= 0.1);
      }
}

}  // namespace

int main() {
  test_five_micron();
  test_off_model();
  test_noise_gain_predicts_run();
  test_analog_sensor();
  test_ssi_sensor();
  return test::finish("test_noise_loop");
}
