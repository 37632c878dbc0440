#include "aquaservo/plant_sim/fault_injector.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace aquaservo::plant_sim {

namespace {

std::int32_t clamp_code(std::int64_t c) {
  constexpr std::int64_t lo = std::numeric_limits<std::int32_t>::min();
  constexpr std::int64_t hi = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(c < lo ? lo : (c > hi ? hi : c));
}

}  // namespace

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, const hal::AdcScale& adc,
                             std::uint64_t seed)
    : faults_(std::move(faults)), adc_(adc), noise_(seed) {}

std::int64_t FaultInjector::first_tick() const {
  std::int64_t first = std::numeric_limits<std::int64_t>::max();
  for (const FaultSpec& f : faults_)
    if (f.tick() < first) first = f.tick();
  return first;
}

void FaultInjector::begin_tick(std::int64_t tick) {
  tick_ = tick;
  stall_s_ = 0.0;
  for (const FaultSpec& f : faults_) {
    if (f.tick() != tick) continue;
    switch (f.kind) {
      case FaultKind::kOpenWire: open_wire_ = true; break;
      case FaultKind::kStuck:
        stuck_ = true;
        stuck_code_ = last_code_;
        break;
      case FaultKind::kOffset:
        offset_codes_ += static_cast<std::int32_t>(
            std::nearbyint(f.param / static_cast<double>(adc_.metres_per_count)));
        break;
      case FaultKind::kNoiseBurst:
        burst_std_m_ = f.param;
        burst_end_ = tick + kNoiseBurstTicks;
        break;
      case FaultKind::kValveStuck:
        dac_stuck_ = true;
        stuck_dac_ = last_dac_;
        break;
      case FaultKind::kValveSign: sign_reversed_ = true; break;
      case FaultKind::kLoadJam: jammed_ = true; break;
      case FaultKind::kOverrun: stall_s_ = f.param; break;
      case FaultKind::kLinkLoss: link_silent_ = true; break;
    }
  }
}

hal::SensorSample FaultInjector::sensor(const hal::SensorSample& clean) {
  hal::SensorSample s = clean;
  if (!have_last_code_) {
    have_last_code_ = true;
    last_code_ = clean.position_code;
    if (stuck_) stuck_code_ = clean.position_code;
  }
  std::int64_t code = s.position_code;
  code += offset_codes_;
  if (tick_ < burst_end_)
    code += static_cast<std::int64_t>(
        std::nearbyint(burst_std_m_ * noise_.normal() / static_cast<double>(adc_.metres_per_count)));
  if (stuck_) code = stuck_code_;
  if (open_wire_) {
    // 0 mA on a 4-20 mA input spanning [min_code, max_code]: a quarter of
    // the span below the live zero.
    code = static_cast<std::int64_t>(adc_.min_code) -
           (static_cast<std::int64_t>(adc_.max_code) - adc_.min_code) / 4;
  }
  s.position_code = clamp_code(code);
  last_code_ = s.position_code;
  return s;
}

std::int32_t FaultInjector::dac_output(std::int32_t written) {
  if (!have_last_dac_) {
    have_last_dac_ = true;
    if (dac_stuck_) stuck_dac_ = written;
  }
  const std::int32_t out = dac_stuck_ ? stuck_dac_ : written;
  last_dac_ = out;
  return out;
}

}  // namespace aquaservo::plant_sim
