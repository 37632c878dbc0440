// The link frame format (firmware/protocol): CRC-16/CCITT-FALSE against
// its published check value, frames against byte vectors computed
// independently (Python's binascii.crc_hqx with init 0xFFFF), every
// message round trip, and the parser's rejection of damaged frames.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "aquaservo/protocol/crc16.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/ident_codec.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/motion_codec.h"
#include "check.h"

namespace {

using namespace aquaservo;
using namespace aquaservo::protocol;

constexpr std::uint8_t kDigits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
// The catalogue check value of CRC-16/CCITT-FALSE (alias CRC-16/IBM-3740).
static_assert(crc16(kDigits, sizeof kDigits) == 0x29B1);

bool wire_equals(const Wire& w, const std::uint8_t* bytes, std::size_t n) {
  return w.size == n && std::memcmp(w.bytes, bytes, n) == 0;
}

// Feeds a whole wire; returns the number of complete frames seen.
int feed(FrameParser& p, const std::uint8_t* bytes, std::size_t n, ParseResult* last = nullptr) {
  int frames = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ParseResult r = p.push(bytes[i]);
    if (r == ParseResult::kFrame) ++frames;
    if (last != nullptr && r != ParseResult::kNeedMore) *last = r;
  }
  return frames;
}

void crc_vectors() {
  CHECK(crc16(kDigits, sizeof kDigits) == 0x29B1);
  const std::uint8_t a[] = {'A'};
  CHECK(crc16(a, 1) == 0xB915);
  CHECK(crc16(nullptr, 0) == 0xFFFF);
  // No reflection, no final XOR: appending the CRC high byte first leaves
  // a zero remainder.
  const std::uint16_t c = crc16(kDigits, sizeof kDigits);
  std::uint8_t with[11];
  std::memcpy(with, kDigits, 9);
  with[9] = static_cast<std::uint8_t>(c >> 8);
  with[10] = static_cast<std::uint8_t>(c & 0xFF);
  CHECK(crc16(with, sizeof with) == 0);
}

void golden_frames() {
  const std::uint8_t hello[] = {0xA5, 0x02, 0x01, 0x00, 0xCD, 0x91};
  CHECK(wire_equals(encode(Hello{}), hello, sizeof hello));
  // The version-1 hello an old host sends, and its reframing.
  const std::uint8_t hello_v1[] = {0xA5, 0x01, 0x01, 0x00, 0x9D, 0xC8};
  CHECK(wire_equals(reframed(encode(Hello{}), kLegacyVersion), hello_v1, sizeof hello_v1));
  // Control word ACTIVE (CiA 408 M H D = 0b0111), little-endian.
  const std::uint8_t active[] = {0xA5, 0x02, 0x11, 0x02, 0x07, 0x00, 0x6B, 0xCF};
  CHECK(wire_equals(encode(Control{supervisor::ControlWord::kRequestActive}), active, sizeof active));
  // seq 7, code 590558003 (0.275 m on the ideal ADC), 0 m/s, -1.5 m/s^2, rates valid.
  const std::uint8_t sample[] = {0xA5, 0x02, 0x03, 0x11, 0x07, 0x00, 0x00, 0x00, 0x33, 0x33,
                                 0x33, 0x23, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0, 0xBF,
                                 0x01, 0x32, 0x00};
  const Wire w = encode(Sample{7, {590558003, 0.0f, -1.5f, true}});
  CHECK(wire_equals(w, sample, sizeof sample));
}

void round_trips() {
  core::ControllerConfig cfg{};
  cfg.estimator = core::Estimator::kDifferentiator;
  cfg.design = core::Design::kDiscrete;
  cfg.kp_v_per_m = 1234.5f;
  cfg.pf_rad_s = 30.0f;
  cfg.setpoint_m = 0.28f;
  cfg.observer_x0_given = true;
  cfg.observer_x0_m = 0.26f;
  cfg.observer_gain = core::ObserverGain::kKalman;
  cfg.design_noise_std_m = 5e-6f;
  cfg.design_resolution_m = 1.5e-6f;
  cfg.disturbance_v_rt_hz = 2e-3f;
  FrameParser p;
  Wire w = encode(cfg);
  CHECK(feed(p, w.bytes, w.size) == 1);
  core::ControllerConfig back{};
  CHECK(decode(p.frame(), back));
  CHECK(back.estimator == cfg.estimator && back.design == cfg.design);
  CHECK(back.kp_v_per_m == cfg.kp_v_per_m && back.pf_rad_s == cfg.pf_rad_s);
  CHECK(back.setpoint_m == cfg.setpoint_m && back.observer_x0_given);
  CHECK(back.observer_x0_m == cfg.observer_x0_m);
  CHECK(back.observer_gain == cfg.observer_gain && back.design_noise_std_m == cfg.design_noise_std_m);
  CHECK(back.design_resolution_m == cfg.design_resolution_m &&
        back.disturbance_v_rt_hz == cfg.disturbance_v_rt_hz);
  protocol::Sample wrong{};
  CHECK(!decode(p.frame(), wrong));  // a config is not a sample

  // A NaN crosses the link with its bits intact, so the target can reject it.
  const float nan = std::nanf("0x123");
  w = encode(CommandReply{42, -1073741824, {nan, -0.0f, 3.5e-39f}, 2, 99});
  CHECK(feed(p, w.bytes, w.size) == 1);
  CommandReply c{};
  CHECK(decode(p.frame(), c));
  CHECK(c.seq == 42 && c.valve_code == -1073741824 && c.fault == 2 && c.compute == 99);
  CHECK(std::memcmp(&c.estimate[0], &nan, 4) == 0);
  CHECK(std::signbit(c.estimate[1]) && c.estimate[2] == 3.5e-39f);  // -0 and a subnormal

  const HelloReply h{kVersion, BoardId::kStm32f407, 16000000, hal::kIdealAdc, hal::kIdealDac};
  w = encode(h);
  CHECK(feed(p, w.bytes, w.size) == 1);
  HelloReply hb{};
  CHECK(decode(p.frame(), hb));
  CHECK(hb.board == BoardId::kStm32f407 && hb.timestamp_hz == 16000000);
  CHECK(hb.adc.metres_per_count == hal::kIdealAdc.metres_per_count);
  CHECK(hb.dac.max_code == hal::kIdealDac.max_code);

  w = encode(BenchReply{core::Estimator::kMeasured, 10000, 13797, 7251, 25000000});
  CHECK(feed(p, w.bytes, w.size) == 1);
  BenchReply bb{};
  CHECK(decode(p.frame(), bb));
  CHECK(bb.elapsed == 13797 && bb.baseline == 7251 && bb.timestamp_hz == 25000000);

  // Move-to: target and three limits, bits intact (a NaN limit reaches the
  // target's validation); 16 payload bytes, type 0x30.
  w = encode(MoveTo{0.28f, {0.09f, nan, 1620.0f}});
  CHECK(w.size > 16);
  CHECK(feed(p, w.bytes, w.size) == 1);
  CHECK(p.frame().type == 0x30 && p.frame().length == 16);
  MoveTo mb{};
  CHECK(decode(p.frame(), mb));
  CHECK(mb.target_m == 0.28f && mb.limits.velocity_mps == 0.09f && mb.limits.jerk_mps3 == 1620.0f);
  CHECK(std::memcmp(&mb.limits.accel_mps2, &nan, 4) == 0);
  BenchMotion bm{};
  CHECK(!decode(p.frame(), bm));  // a move is not a bench
  w = encode(BenchMotion{{core::Estimator::kObserver, 777}});
  CHECK(feed(p, w.bytes, w.size) == 1);
  CHECK(decode(p.frame(), bm) && bm.bench.iterations == 777 && p.frame().type == 0x31);
  CHECK(!decode(p.frame(), mb));
}

// Identification group: a start with every field distinct (a NaN amplitude
// reaches the board's check intact), 44 payload bytes, type 0x40; the reply.
void ident_round_trips() {
  FrameParser p;
  const float nan = std::nanf("");
  ident::IdentConfig c{0.27f, nan, 0.75f, 333, 1.5f, 9, 4321, 0.06f, 0.44f, 8.5f, 77};
  Wire w = encode(IdentStart{c});
  CHECK(feed(p, w.bytes, w.size) == 1);
  CHECK(p.frame().type == 0x40 && p.frame().length == 44 && w.size == 50);
  IdentStart s{};
  CHECK(decode(p.frame(), s));
  const ident::IdentConfig& d = s.config;
  CHECK(d.hold_m == 0.27f && std::memcmp(&d.amplitude_v, &nan, 4) == 0 && d.bias_v == 0.75f);
  CHECK(d.bias_half_ticks == 333 && d.bias_level_ratio == 1.5f && d.bit_ticks == 9 && d.duration_ticks == 4321);
  CHECK(d.soft_min_m == 0.06f && d.soft_max_m == 0.44f && d.limit_v == 8.5f && d.seed == 77);
  IdentReply r{};
  CHECK(!decode(p.frame(), r));
  w = encode(IdentReply{IdentPhase::kFault, 1999, 2000, 8});
  CHECK(feed(p, w.bytes, w.size) == 1);
  CHECK(p.frame().type == 0xC2 && decode(p.frame(), r) && !decode(p.frame(), s));
  CHECK(r.phase == IdentPhase::kFault && r.ticks == 1999 && r.duration_ticks == 2000 && r.fault == 8);
  // One byte short or long: refused by the decoder.
  const Frame f = p.frame();
  Frame g = f;
  g.length = static_cast<std::uint8_t>(f.length - 1);
  CHECK(!decode(g, r));
  g.length = static_cast<std::uint8_t>(f.length + 1);
  CHECK(!decode(g, r));
}

void device_round_trips() {
  FrameParser p;
  Wire w = encode(DeviceStatus{0x200F, 123456, 0.28f, -0.0f, -7, 3});
  CHECK(feed(p, w.bytes, w.size) == 1);
  DeviceStatus d{};
  CHECK(decode(p.frame(), d));
  CHECK(d.status_word == 0x200F && d.tick == 123456 && d.history_size == 3);
  CHECK(d.setpoint_m == 0.28f && std::signbit(d.position_m) && d.valve_code == -7);
  using supervisor::Monitor;
  using supervisor::Reaction;
  w = encode(MonitorWire{Monitor::kLinkTimeout, true, Reaction::kHold, 1.5f, 50});
  CHECK(feed(p, w.bytes, w.size) == 1);
  MonitorWire m{};
  CHECK(decode(p.frame(), m) && m.monitor == Monitor::kLinkTimeout && m.reaction == Reaction::kHold);
  CHECK(m.enabled && m.threshold == 1.5f && m.debounce_ticks == 50);
  CHECK(!decode(p.frame(), m, true));  // a set request is not a reply
  w = encode(Tick{9, {123, 0.5f, -0.5f, true}, 0x000F, true, false, 0.3f});
  CHECK(feed(p, w.bytes, w.size) == 1);
  Tick t{};
  CHECK(decode(p.frame(), t) && t.seq == 9 && t.sensors.position_code == 123);
  CHECK(t.control_word == 0x000F && t.command_received && !t.setpoint_received && t.setpoint_m == 0.3f);
  w = encode(TickReply{9, -3, true, {1.0f, 2.0f, 3.0f}, 0.3f, 0x100F,
                       supervisor::FaultCode::kLinkTimeout, 77});
  CHECK(feed(p, w.bytes, w.size) == 1);
  TickReply tr{};
  CHECK(decode(p.frame(), tr) && tr.valve_code == -3 && tr.valve_enabled && tr.estimate[2] == 3.0f);
  CHECK(tr.fault_taken == supervisor::FaultCode::kLinkTimeout && tr.compute == 77);
  w = encode(FaultReply{2, 5, 11, supervisor::FaultCode::kStrokeLimit, 4242, 0.51f});
  CHECK(feed(p, w.bytes, w.size) == 1);
  FaultReply fr{};
  CHECK(decode(p.frame(), fr) && fr.index == 2 && fr.size == 5 && fr.total == 11);
  CHECK(fr.code == supervisor::FaultCode::kStrokeLimit && fr.tick == 4242 && fr.value == 0.51f);
  // Values outside their enums, reserved bits and flags never decode.
  Control c{};
  const std::uint8_t reserved_bit[] = {0x10, 0};
  w = encode_frame(std::uint8_t(device::kControl), reserved_bit, 2);
  CHECK(feed(p, w.bytes, w.size) == 1 && !decode(p.frame(), c));
  const std::uint8_t bad_reaction[] = {8, 1, 2, 0, 0, 0, 0, 50, 0};
  w = encode_frame(std::uint8_t(device::kMonitorSet), bad_reaction, sizeof bad_reaction);
  CHECK(feed(p, w.bytes, w.size) == 1 && !decode(p.frame(), m));
  const std::uint8_t bad_monitor[] = {static_cast<std::uint8_t>(supervisor::kMonitorCount)};  // one past the last
  w = encode_frame(std::uint8_t(device::kMonitorGet), bad_monitor, 1);
  MonitorGet g{};
  CHECK(feed(p, w.bytes, w.size) == 1 && !decode(p.frame(), g));
  const Wire tw = encode(Tick{1, {0, 0, 0, false}, 0, false, false, 0});
  std::uint8_t payload[kMaxPayload];
  for (std::size_t i = 0; i < tw.bytes[3]; ++i) payload[i] = tw.bytes[kHeaderBytes + i];
  payload[19] = 4;  // flags beyond bits 0..1
  w = encode_frame(std::uint8_t(device::kTick), payload, tw.bytes[3]);
  CHECK(feed(p, w.bytes, w.size) == 1 && !decode(p.frame(), t));
}

void damaged_frames() {
  const Wire good = encode(Sample{1, {123, 0.5f, -0.5f, false}});
  // Every single-bit error anywhere in the frame is caught: no frame comes out.
  int accepted = 0;
  for (std::size_t i = 0; i < good.size; ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Wire bad = good;
      bad.bytes[i] = static_cast<std::uint8_t>(bad.bytes[i] ^ (1u << bit));
      FrameParser p;
      accepted += feed(p, bad.bytes, bad.size);
    }
  }
  CHECK(accepted == 0);

  // Garbage before a frame is skipped; the frame still parses.
  FrameParser p;
  const std::uint8_t junk[] = {0x00, 0xFF, 0x13, 0x37};
  CHECK(feed(p, junk, sizeof junk) == 0);
  CHECK(feed(p, good.bytes, good.size) == 1);

  // A version-1 frame parses, tagged with its version; a version-3 one is
  // reported, not accepted.
  const Wire v1 = reframed(encode(Hello{}), kLegacyVersion);
  CHECK(feed(p, v1.bytes, v1.size) == 1 && p.frame().version == kLegacyVersion);
  CHECK(feed(p, good.bytes, good.size) == 1 && p.frame().version == kVersion);
  std::uint8_t v2[] = {kSync, 3, 0x01, 0};
  const std::uint16_t crc = crc16(v2 + 1, 3);
  const std::uint8_t tail[] = {static_cast<std::uint8_t>(crc & 0xFF), static_cast<std::uint8_t>(crc >> 8)};
  ParseResult last = ParseResult::kNeedMore;
  CHECK(feed(p, v2, sizeof v2, &last) == 0);
  CHECK(feed(p, tail, 2, &last) == 0);
  CHECK(last == ParseResult::kBadVersion);

  // A declared length beyond kMaxPayload is dropped at once.
  const std::uint8_t too_long[] = {kSync, kVersion, 0x03, static_cast<std::uint8_t>(kMaxPayload + 1)};
  last = ParseResult::kNeedMore;
  CHECK(feed(p, too_long, sizeof too_long, &last) == 0);
  CHECK(last == ParseResult::kBadLength);

  // A payload of the wrong length for its type does not decode.
  std::uint8_t short_cfg[18] = {};
  const Wire w = encode_frame(static_cast<std::uint8_t>(Type::kConfig), short_cfg, sizeof short_cfg);
  CHECK(feed(p, w.bytes, w.size) == 1);
  core::ControllerConfig cfg{};
  CHECK(!decode(p.frame(), cfg));
  // A flag byte other than 0/1 does not decode either.
  Wire flag = encode(core::ControllerConfig{});
  FrameParser q;
  CHECK(feed(q, flag.bytes, flag.size) == 1);
  protocol::Frame f = q.frame();
  f.payload[2] = 2;
  CHECK(!decode(f, cfg));
  // Oversized payloads are refused by the encoder.
  std::uint8_t big[kMaxPayload + 1] = {};
  CHECK(encode_frame(0x01, big, sizeof big).size == 0);
}

}  // namespace

int main() {
  crc_vectors();
  golden_frames();
  round_trips();
  device_round_trips();
  ident_round_trips();
  damaged_frames();
  return aquaservo::test::finish("test_protocol");
}
