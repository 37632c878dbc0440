// Backend selection header of the host_sim backend: linking this backend
// (CMake BACKEND host_sim) puts this file on the include path.
#pragma once

#include "aquaservo/hal/host_sim_backend.h"

namespace aquaservo::hal {

/// The backend this binary was linked with.
using SelectedBackend = HostSimBackend;

}  // namespace aquaservo::hal
