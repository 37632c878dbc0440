// Backend selection header of the stm32f4 backend (CMake BACKEND stm32f4).
#pragma once

#include "aquaservo/hal/stm32f4_backend.h"

namespace aquaservo::hal {

/// The backend this image was linked with.
using SelectedBackend = Stm32f4Backend;

}  // namespace aquaservo::hal
