// Backend selection header of the qemu_mps2 backend (CMake BACKEND qemu_mps2).
#pragma once

#include "aquaservo/hal/qemu_mps2_backend.h"

namespace aquaservo::hal {

/// The backend this image was linked with.
using SelectedBackend = QemuMps2Backend;

}  // namespace aquaservo::hal
