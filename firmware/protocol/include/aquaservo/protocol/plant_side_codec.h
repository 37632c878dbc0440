// The plant side of the next supervised tick, for processor-in-the-loop
// fault injection (group 0x60..0x6F; 0x10.. is the device group, 0x20..
// the parameter group, 0x30.. motion). In a PIL run the converters' outputs
// and the tick's timing are simulated on the host, like the position
// sensor: the host says what the DAC output (and the enable acknowledge)
// read back as (a valve-stuck fault freezes the DAC) and how long the
// tick's compute is stalled (an overrun fault), so the target's supervisor sees what the host-sim backend's
// read-back and timestamp show in a SIL run. Only a board without a plant
// of its own (the QEMU image) accepts it, only in link mode with
// supervised ticks; it applies to the next tick frame only. Pure,
// constexpr; decoders check the layout, the application the values.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/message_codec.h"

namespace aquaservo::protocol {

/// Host -> target: PlantSide for the next tick frame; reply kStatus (kOk;
/// kBadValue for a stall above kMaxPlantStallNs; kBadState outside
/// supervised link mode; kUnknownType on a board with a plant of its own).
inline constexpr Type kPlantSideType = static_cast<Type>(0x60);

/// Longest compute stall a PlantSide may ask for, ns (100 periods).
inline constexpr std::uint32_t kMaxPlantStallNs = 100000000u;

/// The next tick's plant side.
struct PlantSide {
  bool readback_given;            ///< true: the DAC output reads back as readback_code
  std::int32_t readback_code;     ///< DAC output code the converter shows (valve-stuck)
  std::uint32_t stall_ns;         ///< extra compute time of the tick, ns (overrun), 0: none
  bool enable_given = false;      ///< true: the enable acknowledge reads back as enable_readback
  bool enable_readback = false;   ///< enable acknowledge the valve card shows
  bool end_switch_low = false;    ///< the end-of-stroke switch at stroke_min_m is tripped
  bool end_switch_high = false;   ///< the end-of-stroke switch at stroke_max_m is tripped
};

/// Flag byte: bit 0 readback_given, bit 1 enable_given, bit 2 enable_readback,
/// bit 3 end_switch_low, bit 4 end_switch_high (the plant's switches, at the
/// true piston position; a tick without a plant-side message has both open).
inline constexpr std::uint8_t kPlantSideFlags = 0x1F;

/// Frames a PlantSide message; pure, interrupt-safe.
constexpr Wire encode(const PlantSide& p) {
  return pack(kPlantSideType, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>((p.readback_given ? 1 : 0) | (p.enable_given ? 2 : 0) |
                                   (p.enable_readback ? 4 : 0) | (p.end_switch_low ? 8 : 0) |
                                   (p.end_switch_high ? 16 : 0)));
    w.i32(p.readback_code);
    w.u32(p.stall_ns);
  });
}

/// Decodes a PlantSide payload; false for another type, a wrong length or
/// a flag bit outside kPlantSideFlags.
constexpr bool decode(const Frame& f, PlantSide& out) {
  if (f.type != std::uint8_t(kPlantSideType)) return false;
  Reader r(f.payload, f.length);
  const std::uint8_t flags = r.u8();
  out.readback_given = (flags & 1) != 0;
  out.enable_given = (flags & 2) != 0;
  out.enable_readback = (flags & 4) != 0;
  out.end_switch_low = (flags & 8) != 0;
  out.end_switch_high = (flags & 16) != 0;
  out.readback_code = r.i32();
  out.stall_ns = r.u32();
  return r.done() && (flags & ~kPlantSideFlags) == 0;
}

}  // namespace aquaservo::protocol
