// A board double for the target application (firmware/app) on the host:
// a byte queue for a UART, the valve outputs as plain fields, counters for
// the watchdog, and the exchange of frames with the application over it.
// Shared by the link tests of the application (test_firmware_app,
// test_fuzz_frames, test_ident_service, test_trace_capture,
// test_telemetry_liar).
#pragma once

#include <cstdint>
#include <vector>

#include "aquaservo/app/board.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/frame_sequence.h"
#include "aquaservo/protocol/messages.h"
#include "aquaservo/protocol/message_codec.h"
#include "check.h"

namespace aquaservo::test {

// A board with a byte queue for a UART. has_sensors: like the STM32 (own
// tick interrupt), otherwise like the QEMU board (ticks from the link).
struct FakeBoard {
  bool has_sensors = false;
  std::vector<std::uint8_t> rx, tx;
  std::size_t rx_pos = 0;
  std::uint32_t host_sequence = 0;  ///< the last sequence number exchange_all() sent
  hal::SensorSample sample{};
  std::int32_t valve_code = -1;
  bool valve_enabled = true;  // must be driven off by the loop before anything else
  bool hw_ticks = false, watchdog = false, masked = false, link_mode = false;
  int refreshes = 0, services = 0;
  int enabled_without_watchdog = 0;  // valve raised on a sensor board before its watchdog ran
  std::uint32_t clock = 0;
  std::uint32_t due_lag = 0;  // how long ago the running tick was due

  void init() {}
  hal::SensorSample read_sensors() { return sample; }
  void write_valve(std::int32_t c) { valve_code = c; }
  void set_valve_enabled(bool on) {
    if (on && has_sensors && !watchdog) ++enabled_without_watchdog;
    valve_enabled = on;
  }
  void refresh_watchdog() { ++refreshes; }
  hal::Tick now_ticks() const { return 0; }
  std::uint32_t timestamp() const { return clock; }
  std::uint32_t timestamp_hz() const { return 16000000; }
  hal::AdcScale position_scale() const { return hal::kIdealAdc; }
  hal::DacScale valve_scale() const { return hal::kIdealDac; }
  bool serial_read(std::uint8_t& b) {
    if (rx_pos == rx.size()) return false;
    b = rx[rx_pos++];
    return true;
  }
  void serial_write(const std::uint8_t* d, std::size_t n) { tx.insert(tx.end(), d, d + n); }
  bool enter_link_mode() {
    hw_ticks = false;
    link_mode = true;
    return true;
  }
  void inject_sample(const hal::SensorSample& s) {
    CHECK(link_mode);
    sample = s;
  }
  void service_watchdog() { ++services; }
  bool start_hardware_ticks() { return hw_ticks = has_sensors; }
  void mask_ticks(bool m) { masked = m; }
  void start_watchdog() { watchdog = true; }
  std::uint32_t tick_due_timestamp() const { return clock - due_lag; }
  protocol::ObserveReply valve_readback() const {
    return {valve_code, valve_enabled, static_cast<std::uint32_t>(refreshes)};
  }
  protocol::BoardId board_id() const { return protocol::BoardId::kStm32f407; }
};
static_assert(app::Board<FakeBoard>);

/// Sends one wire to application a over board b (one poll) and returns
/// every reply frame it sent, in order.
template <class App>
std::vector<protocol::Frame> exchange_all(FakeBoard& b, App& a, const protocol::Wire& raw) {
  // A commanding frame carries the host's next sequence number (frame_sequence.h).
  const protocol::Wire w = protocol::with_sequence(raw, ++b.host_sequence);
  b.rx.assign(w.bytes, w.bytes + w.size);
  b.rx_pos = 0;
  b.tx.clear();
  a.poll();
  protocol::FrameParser p;
  std::vector<protocol::Frame> out;
  for (std::uint8_t byte : b.tx)
    if (p.push(byte) == protocol::ParseResult::kFrame) out.push_back(p.frame());
  return out;
}

/// Sends one wire to application a over board b (one poll) and returns
/// the single reply frame it sent; checks there was exactly one.
template <class App>
protocol::Frame exchange(FakeBoard& b, App& a, const protocol::Wire& w) {
  const std::vector<protocol::Frame> f = exchange_all(b, a, w);
  CHECK(f.size() == 1);
  return f.empty() ? protocol::Frame{} : f.back();
}

/// The status reply in f (checked to be one).
inline protocol::StatusReply status_of(const protocol::Frame& f) {
  protocol::StatusReply s{};
  CHECK(protocol::decode(f, s));
  return s;
}

}  // namespace aquaservo::test
