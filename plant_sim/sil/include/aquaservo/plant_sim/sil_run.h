// Software-in-the-loop run: the firmware loop against the host_sim backend.
#pragma once

#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// Runs spec in lockstep: at tick k the firmware reads y(t_k), computes
/// u_k, and the plant holds u_k over [t_k, t_k + Ts). spec.controller must
/// validate (the CLI checks it first); std::invalid_argument otherwise.
Trace run_sil(const RunSpec& spec);

/// The converters spec's sensors run with: spec.converters spanning the
/// parameter set's stroke (stroke.min_m..stroke.max_m) when spec.axis is
/// given, spec.converters as they are otherwise. Idempotent.
ConverterOptions converters_of(const RunSpec& spec);

/// The supervisor configuration of a supervised run: spec.supervisor with
/// the parameter set's stroke and soft limits (loop::apply_stroke, as the
/// loop's configure() gives them) when spec.axis is given. Idempotent.
supervisor::SupervisorConfig supervisor_of(const RunSpec& spec);

}  // namespace aquaservo::plant_sim
