#include "aquaservo/plant_sim/pil_checks.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/core/config.h"
#include "aquaservo/loop/control_loop.h"

namespace aquaservo::plant_sim {

namespace {

bool fail(std::string& why, const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char line[200];
  std::snprintf(line, sizeof line, fmt, a, b, c);
  why = line;
  return false;
}

bool check_adc(const hal::AdcScale& a, std::string& why) {
  using L = TargetLimits;
  if (!std::isfinite(a.metres_per_count) || !(a.metres_per_count > 0.0f))
    return fail(why, "target reports an ADC step of %g m per count (must be finite and > 0)",
                static_cast<double>(a.metres_per_count));
  if (!std::isfinite(a.offset_m))
    return fail(why, "target reports an ADC offset of %g m (must be finite)",
                static_cast<double>(a.offset_m));
  if (a.min_code >= a.max_code)
    return fail(why, "target reports ADC codes %.0f..%.0f (min must be below max)", a.min_code,
                a.max_code);
  // In double: the board's own float arithmetic is what counts_to_metres
  // runs, but the check must not overflow on a lying scale.
  const double lo = static_cast<double>(a.offset_m) +
                    static_cast<double>(a.min_code) * static_cast<double>(a.metres_per_count);
  const double hi = static_cast<double>(a.offset_m) +
                    static_cast<double>(a.max_code) * static_cast<double>(a.metres_per_count);
  const double stroke_lo = core::ConfigLimits::kMinPositionM;
  const double stroke_hi = core::ConfigLimits::kMaxPositionM;
  if (lo > stroke_lo + L::kStrokeSlackM || hi < stroke_hi - L::kStrokeSlackM)
    return fail(why, "target's ADC spans %.4g..%.4g m, not the stroke 0..0.5 m", lo, hi);
  if (hi - lo > L::kMaxSpanM)
    return fail(why, "target's ADC spans %.4g..%.4g m (more than 10 m: not a stroke transducer)",
                lo, hi);
  return true;
}

bool check_dac(const hal::DacScale& d, std::string& why) {
  using L = TargetLimits;
  if (!std::isfinite(d.counts_per_volt) || !(d.counts_per_volt > 0.0f))
    return fail(why, "target reports a DAC scale of %g counts per volt (must be finite and > 0)",
                static_cast<double>(d.counts_per_volt));
  if (!(d.min_code <= d.zero_code && d.zero_code <= d.max_code))
    return fail(why, "target reports DAC zero code %.0f outside its codes %.0f..%.0f",
                d.zero_code, d.min_code, d.max_code);
  const double lo_v = hal::counts_to_volts(d.min_code, d);
  const double hi_v = hal::counts_to_volts(d.max_code, d);
  if (lo_v < -L::kMaxValveV || hi_v > L::kMaxValveV)
    return fail(why, "target's DAC codes span %.4g..%.4g V, beyond the valve card's +/-10 V",
                lo_v, hi_v);
  if (lo_v > -L::kMinValveReachV || hi_v < L::kMinValveReachV)
    return fail(why, "target's DAC codes span only %.4g..%.4g V, short of +/-10 V", lo_v, hi_v);
  return true;
}

}  // namespace

bool check_hello(const protocol::HelloReply& h, std::string& why) {
  using L = TargetLimits;
  if (h.board != protocol::BoardId::kQemuMps2An386 && h.board != protocol::BoardId::kStm32f407 &&
      h.board != protocol::BoardId::kQemuMicrobit && h.board != protocol::BoardId::kVirtualAxis)
    return fail(why, "target reports an unknown board id %.0f", static_cast<double>(h.board));
  if (h.timestamp_hz < L::kMinTimestampHz || h.timestamp_hz > L::kMaxTimestampHz)
    return fail(why, "target reports a timestamp clock of %.0f Hz (accepted 1e3..1e9 Hz)",
                static_cast<double>(h.timestamp_hz));
  return check_adc(h.adc, why) && check_dac(h.dac, why);
}

bool check_command(const protocol::CommandReply& c, const hal::DacScale& dac, std::string& why) {
  if (c.valve_code < dac.min_code || c.valve_code > dac.max_code)
    return fail(why, "target sent valve code %.0f outside its DAC codes %.0f..%.0f",
                c.valve_code, dac.min_code, dac.max_code);
  for (float e : c.estimate)
    if (!std::isfinite(e) || std::fabs(e) > TargetLimits::kMaxEstimate)
      return fail(why, "target sent an estimate of %g (must be finite, |x| <= 1e4)",
                  static_cast<double>(e));
  if (c.fault >= static_cast<std::uint8_t>(loop::Fault::kFaultCodes))
    return fail(why, "target sent unknown fault code %.0f", c.fault);
  return true;
}

bool check_observe(const protocol::ObserveReply& o, const hal::DacScale& dac, std::string& why) {
  if (o.valve_code < dac.min_code || o.valve_code > dac.max_code)
    return fail(why, "target reads back valve code %.0f outside its DAC codes %.0f..%.0f",
                o.valve_code, dac.min_code, dac.max_code);
  return true;
}

}  // namespace aquaservo::plant_sim
