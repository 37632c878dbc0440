// The unsupervised tick of ControlLoop<B, SCALAR> compiled for an FPU-less
// core (test_fixed_tick_no_float.sh): with SCALAR = loop::StepFixed it must
// call no soft-float routine; with SCALAR = float (the control) it must.
// A stub backend: only the loop's own code is compiled.
#include "aquaservo/loop/control_loop.h"

using namespace aquaservo;

struct StubBackend {
  hal::SensorSample read_sensors();
  void write_valve(std::int32_t code);
  void set_valve_enabled(bool on);
  void refresh_watchdog();
  hal::Tick now_ticks() const;
  std::uint32_t timestamp() const;
  std::uint32_t timestamp_hz() const { return 1000000; }
  hal::AdcScale position_scale() const;
  hal::DacScale valve_scale() const;
};
static_assert(hal::Backend<StubBackend>);

using Loop = loop::ControlLoop<StubBackend, SCALAR>;

/// The tick entries an image's timer interrupt would call.
[[gnu::noinline]] void tick_entry(Loop& l) { l.tick(); }
[[gnu::noinline]] void timed_tick_entry(Loop& l, std::uint32_t planned) { l.tick(planned); }
