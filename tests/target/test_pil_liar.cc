// The host does not trust the target: a "liar" on a pty answers the link
// protocol with impossible values (valve codes INT32_MIN and 2^31-1, DAC
// and ADC scales of 0 and NaN, a NaN estimate, an unknown fault code), and
// run_pil() must refuse each session with a one-line reason instead of
// driving the plant with 1e7 V or writing inf/NaN into the trace. The
// honest liar (true values) must pass, so the checks are not vacuous.
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

#include "aquaservo/hal/stm32f4_scaling.h"
#include "aquaservo/plant_sim/pil_checks.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/frame_sequence.h"
#include "check.h"
#include "raw_pty.h"

namespace {

using namespace aquaservo;

struct Lie {
  const char* name;
  protocol::HelloReply hello;
  std::int32_t valve_code;     // in every command reply
  float estimate0;             // first estimate in every command reply
  std::uint8_t fault;          // in every command reply
  const char* expect;          // substring of the error; nullptr = must pass
};

protocol::HelloReply honest_hello() {
  return {protocol::kVersion, protocol::BoardId::kQemuMps2An386, 25000000, hal::kIdealAdc,
          hal::kIdealDac};
}

// Serves one session on fd until stop: answers every request.
void serve(int fd, const Lie& lie, std::atomic<bool>& stop) {
  protocol::FrameParser p;
  auto send = [&](const protocol::Wire& w) {
    const std::uint8_t* d = w.bytes;
    std::size_t n = w.size;
    while (n > 0) {
      const ssize_t k = ::write(fd, d, n);
      if (k <= 0) return;
      d += k;
      n -= static_cast<std::size_t>(k);
    }
  };
  while (!stop) {
    pollfd pf{fd, POLLIN, 0};
    if (::poll(&pf, 1, 20) <= 0) continue;
    std::uint8_t buf[256];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    for (ssize_t i = 0; i < n; ++i) {
      if (p.push(buf[i]) != protocol::ParseResult::kFrame) continue;
      protocol::Frame f = p.frame();
      std::uint32_t number = 0;  // the host's sequence number (frame_sequence.h): off before decoding
      if (protocol::sequenced(f.type)) protocol::take_sequence(f, number);
      protocol::Sample s{};
      protocol::Tick tick{};
      if (f.type == std::uint8_t(protocol::Type::kHello)) {
        send(protocol::encode(lie.hello));
      } else if (protocol::decode(f, s)) {
        // The real loop's estimate of a position is the position: an honest
        // answer when estimate0 is NaN-free.
        send(protocol::encode(protocol::CommandReply{
            s.seq, lie.valve_code, {lie.estimate0, 0.0f, 0.0f}, lie.fault, 0}));
      } else if (protocol::decode(f, tick)) {
        // A supervised tick: ACTIVE in link mode, lie.fault as the fault taken.
        send(protocol::encode(protocol::TickReply{
            tick.seq, lie.valve_code, true, {lie.estimate0, 0.0f, 0.0f}, 0.28f,
            static_cast<std::uint16_t>(supervisor::state_bits(supervisor::DeviceState::kActive) |
                                       protocol::kStatusLinkMode),
            static_cast<supervisor::FaultCode>(lie.fault), 0}));
      } else if (f.type == std::uint8_t(protocol::device::kControl)) {
        send(protocol::encode(protocol::DeviceStatus{
            supervisor::state_bits(supervisor::DeviceState::kActive), 0, 0.28f, 0.275f, 0, 0}));
      } else {
        send(protocol::encode(
            protocol::StatusReply{static_cast<protocol::Type>(f.type), protocol::Status::kOk, 0}));
      }
    }
  }
}

std::string run_against(const Lie& lie, bool supervised = false) {
  test::RawPty pty;
  std::atomic<bool> stop{false};
  std::thread t([&] { serve(pty.master, lie, stop); });
  plant_sim::RunSpec spec;  // short step: 601 ticks
  if (supervised) {  // the supervised tick frames (aquasim run --supervise --pil)
    spec.supervised = true;
    spec.ticks = 50;
  }
  plant_sim::PilLink link{plant_sim::PilLink::Kind::kSerial, pty.name};
  link.connect_timeout_ms = 3000;
  const plant_sim::PilResult r = plant_sim::run_pil(spec, link);
  stop = true;
  t.join();
  if (r.ok) {
    // A passing session: every applied voltage stayed on the valve card's range.
    for (const auto& row : r.trace.rows) CHECK(std::isfinite(row.u_v) && std::fabs(row.u_v) <= 10.5);
    return "";
  }
  return r.error;
}

}  // namespace

int main() {
  static constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  static constexpr float inf = std::numeric_limits<float>::infinity();
  auto hello_with = [](auto edit) {
    protocol::HelloReply h = honest_hello();
    edit(h);
    return h;
  };
  const Lie lies[] = {
      {"honest", honest_hello(), 0, 0.275f, 0, nullptr},
      {"honest STM32 scales",
       hello_with([](auto& h) {
         h.board = protocol::BoardId::kStm32f407;
         h.adc = hal::stm32f4::kPositionAdc;
         h.dac = hal::stm32f4::kValveDac;
       }),
       2048, 0.275f, 0, nullptr},
      {"valve code INT32_MIN", honest_hello(), std::numeric_limits<std::int32_t>::min(), 0.275f, 0,
       "valve code -2147483648 outside"},
      {"valve code 2^31-1", honest_hello(), std::numeric_limits<std::int32_t>::max(), 0.275f, 0,
       "valve code 2147483647 outside"},
      {"NaN estimate", honest_hello(), 0, nan, 0, "estimate of nan"},
      {"unknown fault", honest_hello(), 0, 0.275f, 200, "unknown fault code 200"},
      {"DAC scale 0", hello_with([](auto& h) { h.dac.counts_per_volt = 0.0f; }), 0, 0.275f, 0,
       "DAC scale of 0"},
      {"DAC scale NaN", hello_with([](auto& h) { h.dac.counts_per_volt = nan; }), 0, 0.275f, 0,
       "DAC scale of nan"},
      {"DAC scale 1 count/V", hello_with([](auto& h) { h.dac.counts_per_volt = 1.0f; }), 0, 0.275f,
       0, "beyond the valve card"},
      {"DAC zero outside", hello_with([](auto& h) { h.dac.zero_code = h.dac.max_code + 1; }), 0,
       0.275f, 0, "zero code"},
      {"ADC step 0", hello_with([](auto& h) { h.adc.metres_per_count = 0.0f; }), 0, 0.275f, 0,
       "ADC step of 0"},
      {"ADC step NaN", hello_with([](auto& h) { h.adc.metres_per_count = nan; }), 0, 0.275f, 0,
       "ADC step of nan"},
      {"ADC offset inf", hello_with([](auto& h) { h.adc.offset_m = inf; }), 0, 0.275f, 0,
       "ADC offset of inf"},
      {"ADC codes reversed", hello_with([](auto& h) { h.adc.min_code = h.adc.max_code; }), 0,
       0.275f, 0, "min must be below max"},
      {"ADC short of the stroke", hello_with([](auto& h) { h.adc.max_code /= 2; }), 0, 0.275f, 0,
       "not the stroke"},
      {"timestamp 0 Hz", hello_with([](auto& h) { h.timestamp_hz = 0; }), 0, 0.275f, 0,
       "timestamp clock of 0 Hz"},
      {"unknown board", hello_with([](auto& h) { h.board = static_cast<protocol::BoardId>(9); }), 0,
       0.275f, 0, "unknown board id 9"},
  };
  const auto judge = [](const Lie& lie, bool supervised) {
    const std::string err = run_against(lie, supervised);
    std::printf("%-24s -> %s\n", lie.name, err.empty() ? "accepted" : err.c_str());
    if (lie.expect == nullptr) {
      CHECK(err.empty());
    } else {
      CHECK(err.find(lie.expect) != std::string::npos);
      CHECK(err.find("session refused") != std::string::npos);
    }
  };
  for (const Lie& lie : lies) judge(lie, false);
  // The supervised session's tick replies are checked the same way.
  const Lie supervised_lies[] = {
      {"supervised honest", honest_hello(), 0, 0.275f, 0, nullptr},
      {"supervised INT32_MIN", honest_hello(), std::numeric_limits<std::int32_t>::min(), 0.275f, 0,
       "valve code -2147483648 outside"},
      {"supervised NaN estimate", honest_hello(), 0, nan, 0, "estimate of nan"},
      {"supervised fault 200", honest_hello(), 0, 0.275f, 200, "malformed tick reply"},
  };
  for (const Lie& lie : supervised_lies) judge(lie, true);
  return aquaservo::test::finish("test_pil_liar");
}
