#include "aquaservo/plant_sim/identify_run.h"

#include <memory>
#include <stdexcept>

#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/plant_sim/plant_factory.h"

namespace aquaservo::plant_sim {

std::unique_ptr<PlantModel> make_ident_plant(const IdentRunSpec& spec) {
  RunSpec rs;
  rs.plant = spec.plant;
  rs.scales = spec.scales;
  rs.cylinder_given = spec.cylinder_given;
  rs.cylinder = spec.cylinder;
  std::unique_ptr<PlantModel> plant = make_plant(rs);
  plant->reset_at_rest(spec.ident.hold_m);
  return plant;
}

Trace run_identification(const IdentRunSpec& spec, ident::IdentState* final_state) {
  if (!ident::valid(spec.ident))
    throw std::invalid_argument("run_identification: the experiment settings do not validate");
  const std::unique_ptr<PlantModel> plant = make_ident_plant(spec);
  hal::HostSimBackend backend(*plant, spec.converters);
  const hal::AdcScale adc = backend.position_scale();
  const hal::DacScale dac = backend.valve_scale();
  ident::IdentExperiment experiment(spec.ident);
  ident::IdentState state = ident::IdentState::kRunning;
  bool sensor_fault = false;

  Trace trace;
  trace.rows.reserve(static_cast<std::size_t>(spec.ident.duration_ticks) + 1);
  for (std::uint32_t k = 0; k <= spec.ident.duration_ticks; ++k) {
    const auto x = plant->state();
    // The loop shell: read, validate, step, write.
    const hal::SensorSample s = backend.read_sensors();
    const float y = hal::counts_to_metres(s.position_code, adc);
    if (!hal::code_valid(s.position_code, adc)) sensor_fault = true;
    ident::IdentOutput out{0.0f, state};
    if (!sensor_fault) {
      out = experiment.step(y);
      state = out.state;
    }
    const bool drive = !sensor_fault && out.state == ident::IdentState::kRunning;
    backend.set_valve_enabled(drive);
    backend.write_valve(drive ? hal::volts_to_counts(out.valve_v, dac) : dac.zero_code);

    TraceRow row{};
    row.t_s = tick_time_s(k);
    row.r_m = static_cast<double>(spec.ident.hold_m);
    row.y_m = static_cast<double>(y);
    for (int i = 0; i < 3; ++i) row.x[i] = x(i, 0);
    row.u_v = backend.applied_volts();
    row.valve_code = backend.valve_code();
    trace.rows.push_back(row);
    backend.advance();
  }
  if (final_state != nullptr) *final_state = sensor_fault ? ident::IdentState::kSoftLimit : state;
  return trace;
}

}  // namespace aquaservo::plant_sim
