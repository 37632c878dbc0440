// The supervisor-wide settings over the link (soft stroke limits, tube
// speed, innovation scale and drift, sensor noise): what the monitor
// messages (0x13/0x14) do not carry, so that a PIL host can give the
// target the configuration of the host run it reproduces (the fault
// campaign's monitors are set for its 2 um sensor noise). Type 0x61 of the
// PIL group 0x60..0x6F (plant_side_codec.h). Pure, constexpr; the decoder
// checks the layout, supervisor::validate() the values.
#pragma once

#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/supervisor/monitor_config.h"

namespace aquaservo::protocol {

/// Host -> target: SupervisorSettings; reply kStatus (kOk; kBadValue,
/// detail = supervisor::SupervisorConfigError; kBadState while the valve
/// is driven).
inline constexpr Type kSupervisorSettingsType = static_cast<Type>(0x61);

/// The supervisor-wide fields of supervisor::SupervisorConfig (SI units).
struct SupervisorSettings {
  float soft_min_m;
  float soft_max_m;
  float following_speed_mps;
  float innovation_sigma_m;
  float innovation_drift;
  float sensor_noise_m;
};

/// The wide fields of c.
constexpr SupervisorSettings settings_of(const supervisor::SupervisorConfig& c) {
  return {c.soft_min_m,         c.soft_max_m,       c.following_speed_mps,
          c.innovation_sigma_m, c.innovation_drift, c.sensor_noise_m};
}

/// c with its wide fields replaced by s (the monitors kept).
constexpr supervisor::SupervisorConfig with_settings(supervisor::SupervisorConfig c,
                                                     const SupervisorSettings& s) {
  c.soft_min_m = s.soft_min_m;
  c.soft_max_m = s.soft_max_m;
  c.following_speed_mps = s.following_speed_mps;
  c.innovation_sigma_m = s.innovation_sigma_m;
  c.innovation_drift = s.innovation_drift;
  c.sensor_noise_m = s.sensor_noise_m;
  return c;
}

/// Frames a SupervisorSettings message; pure, interrupt-safe.
constexpr Wire encode(const SupervisorSettings& s) {
  return pack(kSupervisorSettingsType, [&](Writer& w) {
    w.f32(s.soft_min_m);
    w.f32(s.soft_max_m);
    w.f32(s.following_speed_mps);
    w.f32(s.innovation_sigma_m);
    w.f32(s.innovation_drift);
    w.f32(s.sensor_noise_m);
  });
}

/// Decodes a SupervisorSettings payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, SupervisorSettings& out) {
  if (f.type != std::uint8_t(kSupervisorSettingsType)) return false;
  Reader r(f.payload, f.length);
  out.soft_min_m = r.f32();
  out.soft_max_m = r.f32();
  out.following_speed_mps = r.f32();
  out.innovation_sigma_m = r.f32();
  out.innovation_drift = r.f32();
  out.sensor_noise_m = r.f32();
  return r.done();
}

}  // namespace aquaservo::protocol
