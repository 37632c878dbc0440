// The target application (firmware/app's FirmwareApp) on the host board
// double in link mode, with a simulated plant behind its converters: each
// tick() samples the plant the way the board's sensors would (seeded
// noise), sends one supervised tick frame, and advances the plant with the
// valve voltage the reply wrote (0 V while the enable is off). Requests of
// any group go through request(). The rig is the lockstep a PIL run does
// over a link (plant_sim/pil/src/pil_supervised.cc), in-process: the
// technician functions are tested on it with a plant that moves.
#pragma once

#include <cstdint>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/plant.h"
#include "aquaservo/plant_sim/sensors.h"
#include "check.h"
#include "fake_board.h"

namespace aquaservo::test {

/// The application the tick entry point runs (the rig being built or used).
inline app::FirmwareApp<FakeBoard>*& rig_app() {
  static app::FirmwareApp<FakeBoard>* a = nullptr;
  return a;
}

/// A FirmwareApp in link mode with a linear plant (the paper's, scaled).
struct PlantRig {
  using App = app::FirmwareApp<FakeBoard>;

  /// noise_m: sensor noise, seeded; reversed: the valve moves the piston
  /// against its command (a valve wired the other way round).
  PlantRig(double start_m, double noise_m, std::uint64_t seed, bool reversed = false,
           core::PlantParams p = core::kNominalPlant)
      : plant(p, core::kControlPeriodS), sensors(options(noise_m, seed)), reversed_(reversed) {
    plant.reset_at_rest(start_m);
    rig_app() = &app;
    app.start();
    CHECK(status_of(exchange(board, app, protocol::encode_empty(protocol::device::kLinkMode))).status ==
          protocol::Status::kOk);
    core::ControllerConfig cfg{};
    cfg.setpoint_m = static_cast<float>(start_m);
    CHECK(status_of(exchange(board, app, protocol::encode(cfg))).status == protocol::Status::kOk);
    tick();  // INIT -> DISABLED, with a first measurement
  }

  /// One supervised tick with the master's control word `word` (and a
  /// heartbeat); optionally a new setpoint. Returns the board's reply.
  protocol::TickReply tick(bool setpoint_given = false, float setpoint_m = 0.0f) {
    const hal::SensorSample s = sensors.sample(plant);
    rig_app() = &app;
    protocol::TickReply t{};
    CHECK(protocol::decode(
        exchange(board, app, protocol::encode(protocol::Tick{seq++, s, word, heartbeat, setpoint_given, setpoint_m})),
        t));
    last_v = t.valve_enabled ? static_cast<double>(hal::counts_to_volts(t.valve_code, hal::kIdealDac)) : 0.0;
    // The valve's own null offset acts only while it is enabled (a
    // disabled valve card centres the spool).
    const double at_valve_v = last_v + (t.valve_enabled ? valve_offset_v : 0.0);
    plant.advance(reversed_ ? -at_valve_v : at_valve_v);
    return t;
  }

  /// Sends one request and returns its single reply.
  protocol::Frame request(const protocol::Wire& w) {
    rig_app() = &app;
    return exchange(board, app, w);
  }

  /// The device state after the last tick.
  supervisor::DeviceState state() const { return app.state(); }

  FakeBoard board{};
  App app{board};
  plant_sim::Plant plant;
  plant_sim::SensorModel sensors;
  std::uint16_t word = supervisor::ControlWord::kRequestDisabled;  ///< the master's control word
  bool heartbeat = true;   ///< false: the master is silent in the tick frames
  std::uint32_t seq = 0;
  double last_v = 0.0;     ///< valve volts the last tick wrote
  double valve_offset_v = 0.0;  ///< the valve's null offset: flow as if this were added to its command

 private:
  static plant_sim::ConverterOptions options(double noise_m, std::uint64_t seed) {
    plant_sim::ConverterOptions o{};
    o.noise_std_m = noise_m;
    o.seed = seed;
    return o;
  }
  bool reversed_;
};

}  // namespace aquaservo::test

// A test using the rig defines the board's tick entry point (on a target,
// firmware/app/src/main.cc's) as the rig's application, once per executable:
//   extern "C" void aquaservo_on_tick() { aquaservo::test::rig_app()->tick(); }
