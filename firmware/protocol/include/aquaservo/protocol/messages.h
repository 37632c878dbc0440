// The messages of link protocol version 1 (frame.h); their codecs are in
// message_codec.h. Host -> target requests have types below 0x80; each gets
// exactly one reply, of type request | 0x80 or kStatus.
#pragma once

#include <cstdint>

#include "aquaservo/core/config.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/protocol/frame.h"

namespace aquaservo::protocol {

/// Message types.
enum class Type : std::uint8_t {
  kHello = 0x01,     ///< host asks who is there; reply kHelloReply
  kConfig = 0x02,    ///< controller configuration; reply kStatus
  kSample = 0x03,    ///< one tick's sensor sample; reply kCommand (or kStatus)
  kSetpoint = 0x04,  ///< new setpoint; reply kStatus
  kBench = 0x05,     ///< time a batch of control steps; reply kBenchReply
  kObserve = 0x06,   ///< read back the valve outputs; reply kObserveReply
  kStatus = 0x80,
  kHelloReply = 0x81,
  kCommand = 0x83,
  kBenchReply = 0x85,
  kObserveReply = 0x86,
};

/// Outcome carried by kStatus.
enum class Status : std::uint8_t {
  kOk = 0,
  kBadConfig = 1,      ///< detail = core::ConfigError
  kBadFrame = 2,       ///< payload length wrong for its type
  kUnknownType = 3,
  // 4 is unused: a sample before configuration is answered by a command
  // reply whose fault is loop::Fault::kNotConfigured.
  kBusy = 5,           ///< board is running its own tick; reset to reconfigure
  kBadValue = 6,       ///< setpoint outside the stroke, bench count out of range
};

/// Board identities reported in kHelloReply.
enum class BoardId : std::uint8_t {
  kQemuMps2An386 = 1,
  kStm32f407 = 2,
  kQemuMicrobit = 3,  ///< the Cortex-M0 image on QEMU's -M microbit (nRF51822)
  kVirtualAxis = 4,   ///< `aquasim virtual-axis`: the application on the host against the plant simulator
};

/// Host -> target: who is there? Empty payload.
struct Hello {};

/// The board's identity and converter scalings.
struct HelloReply {
  std::uint8_t protocol_version;
  BoardId board;
  std::uint32_t timestamp_hz;  ///< unit of compute times and bench counts
  hal::AdcScale adc;           ///< how the board reads position codes
  hal::DacScale dac;           ///< how the board writes valve codes
  std::uint32_t last_sequence = 0;  ///< last executed commanding frame's number (frame_sequence.h)
  std::uint32_t stale_frames = 0;   ///< commanding frames refused as stale or unnumbered since boot
};

/// Outcome of a request that has no data reply, or a refusal.
struct StatusReply {
  Type request;
  Status status;
  std::uint8_t detail;  ///< ConfigError for kBadConfig, loop Fault for samples
};

/// One tick's raw sensor sample (processor in the loop).
struct Sample {
  std::uint32_t seq;  ///< tick number, echoed in the reply
  hal::SensorSample sensors;
};

/// What the tick computed from a Sample.
struct CommandReply {
  std::uint32_t seq;
  std::int32_t valve_code;
  float estimate[3];        ///< the estimate that produced the command
  std::uint8_t fault;       ///< loop::Fault, 0 while running
  std::uint32_t compute;    ///< tick compute time, timestamp units
};

/// New position setpoint, metres (checked against the stroke).
struct Setpoint {
  float setpoint_m;
};

/// Time `iterations` control steps of one estimator on the target.
struct Bench {
  core::Estimator estimator;
  std::uint32_t iterations;
};

/// Largest accepted kBench batch: keeps one request far below any link timeout.
inline constexpr std::uint32_t kMaxBenchIterations = 100000;

/// Result of a Bench request.
struct BenchReply {
  core::Estimator estimator;
  std::uint32_t iterations;
  std::uint32_t elapsed;   ///< timestamp units for `iterations` steps
  std::uint32_t baseline;  ///< the same loop around an empty step
  std::uint32_t timestamp_hz;
};

/// Host -> target: read back the valve outputs. Empty payload.
struct Observe {};

/// The valve outputs as the board itself holds them (on a real board, read
/// back from the DAC and GPIO registers): what the backend contract checks.
struct ObserveReply {
  std::int32_t valve_code;          ///< DAC code being output
  bool valve_enabled;               ///< state of the valve-enable line
  std::uint32_t watchdog_refreshes; ///< refresh_watchdog() calls since reset
};

}  // namespace aquaservo::protocol
