// Codecs of the device messages (device_messages.h): pure, constexpr, one
// overload per message. Decoders check the layout and enum ranges; values
// are validated by whoever uses them.
#pragma once

#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/message_codec.h"

namespace aquaservo::protocol {

/// Frames a control word; pure.
constexpr Wire encode(const Control& c) {
  return pack(device::kControl, [&](Writer& w) { w.u16(c.word); });
}

/// Frames a DeviceStatus reply; pure.
constexpr Wire encode(const DeviceStatus& s) {
  return pack(device::kStatusReply, [&](Writer& w) {
    w.u16(s.status_word);
    w.u32(s.tick);
    w.f32(s.setpoint_m);
    w.f32(s.position_m);
    w.i32(s.valve_code);
    w.u8(s.history_size);
  });
}

/// Frames a monitor configuration as a set request or (reply) a read-back; pure.
constexpr Wire encode(const MonitorWire& m, bool reply = false) {
  return pack(reply ? device::kMonitorReply : device::kMonitorSet, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(m.monitor));
    w.u8(m.enabled ? 1 : 0);
    w.u8(static_cast<std::uint8_t>(m.reaction));
    w.f32(m.threshold);
    w.u16(m.debounce_ticks);
  });
}

/// Frames a MonitorGet; pure.
constexpr Wire encode(const MonitorGet& m) {
  return pack(device::kMonitorGet, [&](Writer& w) { w.u8(static_cast<std::uint8_t>(m.monitor)); });
}

/// Frames a FaultRead; pure.
constexpr Wire encode(const FaultRead& f) {
  return pack(device::kFaultRead, [&](Writer& w) { w.u8(f.index); });
}

/// Frames a FaultReply; pure.
constexpr Wire encode(const FaultReply& f) {
  return pack(device::kFaultReply, [&](Writer& w) {
    w.u8(f.index);
    w.u8(f.size);
    w.u32(f.total);
    w.u8(static_cast<std::uint8_t>(f.code));
    w.u32(f.tick);
    w.f32(f.value);
  });
}

/// Frames a supervised Tick; pure.
constexpr Wire encode(const Tick& t) {
  return pack(device::kTick, [&](Writer& w) {
    w.u32(t.seq);
    put_sensors(w, t.sensors);
    w.u16(t.control_word);
    w.u8(static_cast<std::uint8_t>((t.command_received ? 1 : 0) | (t.setpoint_received ? 2 : 0)));
    w.f32(t.setpoint_m);
  });
}

/// Frames a TickReply; pure.
constexpr Wire encode(const TickReply& t) {
  return pack(device::kTickReply, [&](Writer& w) {
    w.u32(t.seq);
    w.i32(t.valve_code);
    w.u8(t.valve_enabled ? 1 : 0);
    for (float e : t.estimate) w.f32(e);
    w.f32(t.setpoint_m);
    w.u16(t.status_word);
    w.u8(static_cast<std::uint8_t>(t.fault_taken));
    w.u32(t.compute);
  });
}

/// Decodes a control word; false for another type, a wrong length or a
/// reserved bit set.
constexpr bool decode(const Frame& f, Control& out) {
  if (f.type != static_cast<std::uint8_t>(device::kControl)) return false;
  Reader r(f.payload, f.length);
  out.word = r.u16();
  return r.done() && (out.word & ~supervisor::ControlWord::kDefinedMask) == 0;
}

/// Decodes a DeviceStatus reply; false for another type or a wrong length.
constexpr bool decode(const Frame& f, DeviceStatus& out) {
  if (f.type != static_cast<std::uint8_t>(device::kStatusReply)) return false;
  Reader r(f.payload, f.length);
  out.status_word = r.u16();
  out.tick = r.u32();
  out.setpoint_m = r.f32();
  out.position_m = r.f32();
  out.valve_code = r.i32();
  out.history_size = r.u8();
  return r.done();
}

/// Decodes a monitor configuration (set request, or reply when reply);
/// false for another type, a wrong length, an unknown monitor or reaction.
constexpr bool decode(const Frame& f, MonitorWire& out, bool reply = false) {
  if (f.type != static_cast<std::uint8_t>(reply ? device::kMonitorReply : device::kMonitorSet))
    return false;
  Reader r(f.payload, f.length);
  const std::uint8_t id = r.u8();
  const std::uint8_t enabled = r.u8();
  const std::uint8_t re = r.u8();
  out.monitor = static_cast<supervisor::Monitor>(id);
  out.enabled = enabled != 0;
  out.reaction = static_cast<supervisor::Reaction>(re);
  out.threshold = r.f32();
  out.debounce_ticks = r.u16();
  return r.done() && id < supervisor::kMonitorCount && enabled <= 1 &&
         re <= static_cast<std::uint8_t>(supervisor::Reaction::kDisable);
}

/// Decodes a MonitorGet; false for another type, a wrong length or an unknown monitor.
constexpr bool decode(const Frame& f, MonitorGet& out) {
  if (f.type != static_cast<std::uint8_t>(device::kMonitorGet)) return false;
  Reader r(f.payload, f.length);
  const std::uint8_t id = r.u8();
  out.monitor = static_cast<supervisor::Monitor>(id);
  return r.done() && id < supervisor::kMonitorCount;
}

/// Decodes a FaultRead; false for another type or a wrong length.
constexpr bool decode(const Frame& f, FaultRead& out) {
  if (f.type != static_cast<std::uint8_t>(device::kFaultRead)) return false;
  Reader r(f.payload, f.length);
  out.index = r.u8();
  return r.done();
}

/// Decodes a FaultReply; false for another type, a wrong length or an
/// unknown code (a monitor fault or a reset cause).
constexpr bool decode(const Frame& f, FaultReply& out) {
  if (f.type != static_cast<std::uint8_t>(device::kFaultReply)) return false;
  Reader r(f.payload, f.length);
  out.index = r.u8();
  out.size = r.u8();
  out.total = r.u32();
  const std::uint8_t code = r.u8();
  out.code = static_cast<supervisor::FaultCode>(code);
  out.tick = r.u32();
  out.value = r.f32();
  return r.done() && (code <= supervisor::kMaxFaultCode || supervisor::is_reset_code(code));
}

/// Decodes a supervised Tick; false for another type, a wrong length, a
/// flag byte outside 0..3, a rates flag other than 0/1 or a reserved
/// control-word bit.
constexpr bool decode(const Frame& f, Tick& out) {
  if (f.type != static_cast<std::uint8_t>(device::kTick)) return false;
  Reader r(f.payload, f.length);
  out.seq = r.u32();
  const bool sensors_ok = get_sensors(r, out.sensors);
  out.control_word = r.u16();
  const std::uint8_t flags = r.u8();
  out.command_received = (flags & 1u) != 0;
  out.setpoint_received = (flags & 2u) != 0;
  out.setpoint_m = r.f32();
  return r.done() && sensors_ok && flags <= 3 &&
         (out.control_word & ~supervisor::ControlWord::kDefinedMask) == 0;
}

/// Decodes a TickReply; false for another type, a wrong length, an enable
/// flag other than 0/1 or an unknown fault code.
constexpr bool decode(const Frame& f, TickReply& out) {
  if (f.type != static_cast<std::uint8_t>(device::kTickReply)) return false;
  Reader r(f.payload, f.length);
  out.seq = r.u32();
  out.valve_code = r.i32();
  const std::uint8_t en = r.u8();
  out.valve_enabled = en != 0;
  for (float& e : out.estimate) e = r.f32();
  out.setpoint_m = r.f32();
  out.status_word = r.u16();
  const std::uint8_t code = r.u8();
  out.fault_taken = static_cast<supervisor::FaultCode>(code);
  out.compute = r.u32();
  return r.done() && en <= 1 && code <= supervisor::kMaxFaultCode;
}

}  // namespace aquaservo::protocol
