// Codecs of the device messages (device_messages.h): pure, constexpr, one
// overload per message. Decoders check the layout and enum ranges; values
// are validated by whoever uses them.
#pragma once

#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/message_codec.h"

namespace aquaservo::protocol {

/// Frames a ControlWord; pure.
constexpr Wire encode(const ControlWord& c) {
  return pack(device::kControl, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(c.request));
    w.u8(c.fault_reset ? 1 : 0);
  });
}

/// Frames a DeviceStatus reply; pure.
constexpr Wire encode(const DeviceStatus& s) {
  return pack(device::kStatusReply, [&](Writer& w) {
    w.u16(s.status_word);
    w.u8(s.loop_fault);
    w.u32(s.tick);
    w.f32(s.setpoint_m);
    w.f32(s.position_m);
    w.i32(s.valve_code);
  });
}

/// Frames a MonitorConfig as a set request (reply = false) or a reply; pure.
constexpr Wire encode(const MonitorConfig& m, bool reply = false) {
  return pack(reply ? device::kMonitorReply : device::kMonitorSet, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(m.monitor));
    w.u8(static_cast<std::uint8_t>(m.reaction));
    w.f32(m.threshold);
    w.u32(m.debounce_ticks);
  });
}

/// Frames a MonitorGet; pure.
constexpr Wire encode(const MonitorGet& m) {
  return pack(device::kMonitorGet, [&](Writer& w) { w.u8(static_cast<std::uint8_t>(m.monitor)); });
}

/// Frames an empty request of the device group (kLinkMode, kHeartbeat); pure.
constexpr Wire encode_empty(Type t) { return encode_frame(static_cast<std::uint8_t>(t), nullptr, 0); }

/// Decodes a ControlWord; false for another type, a wrong length, an
/// unknown request or a reset flag other than 0/1.
constexpr bool decode(const Frame& f, ControlWord& out) {
  if (f.type != static_cast<std::uint8_t>(device::kControl)) return false;
  Reader r(f.payload, f.length);
  const std::uint8_t req = r.u8();
  const std::uint8_t reset = r.u8();
  out.request = static_cast<Request>(req);
  out.fault_reset = reset != 0;
  return r.done() && req <= static_cast<std::uint8_t>(Request::kActive) && reset <= 1;
}

/// Decodes a DeviceStatus reply; false for another type or a wrong length.
constexpr bool decode(const Frame& f, DeviceStatus& out) {
  if (f.type != static_cast<std::uint8_t>(device::kStatusReply)) return false;
  Reader r(f.payload, f.length);
  out.status_word = r.u16();
  out.loop_fault = r.u8();
  out.tick = r.u32();
  out.setpoint_m = r.f32();
  out.position_m = r.f32();
  out.valve_code = r.i32();
  return r.done();
}

/// Decodes a MonitorConfig (set request or reply, by reply); false for
/// another type, a wrong length, an unknown monitor or reaction.
constexpr bool decode(const Frame& f, MonitorConfig& out, bool reply = false) {
  if (f.type != static_cast<std::uint8_t>(reply ? device::kMonitorReply : device::kMonitorSet))
    return false;
  Reader r(f.payload, f.length);
  const std::uint8_t id = r.u8();
  const std::uint8_t re = r.u8();
  out.monitor = static_cast<MonitorId>(id);
  out.reaction = static_cast<Reaction>(re);
  out.threshold = r.f32();
  out.debounce_ticks = r.u32();
  return r.done() && id >= 1 && id <= static_cast<std::uint8_t>(MonitorId::kTiming) &&
         (re == static_cast<std::uint8_t>(Reaction::kHold) ||
          re == static_cast<std::uint8_t>(Reaction::kDisable));
}

/// Decodes a MonitorGet; false for another type, a wrong length or an unknown monitor.
constexpr bool decode(const Frame& f, MonitorGet& out) {
  if (f.type != static_cast<std::uint8_t>(device::kMonitorGet)) return false;
  Reader r(f.payload, f.length);
  const std::uint8_t id = r.u8();
  out.monitor = static_cast<MonitorId>(id);
  return r.done() && id >= 1 && id <= static_cast<std::uint8_t>(MonitorId::kTiming);
}

}  // namespace aquaservo::protocol
