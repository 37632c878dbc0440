// Software-in-the-loop run: the firmware loop against the host_sim backend.
#pragma once

#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// Runs spec in lockstep: at tick k the firmware reads y(t_k), computes
/// u_k, and the plant holds u_k over [t_k, t_k + Ts). spec.controller must
/// validate (the CLI checks it first); std::invalid_argument otherwise.
Trace run_sil(const RunSpec& spec);

}  // namespace aquaservo::plant_sim
