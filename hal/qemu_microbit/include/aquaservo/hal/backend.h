// Backend selection header of the qemu_microbit backend (CMake BACKEND qemu_microbit).
#pragma once

#include "aquaservo/hal/qemu_microbit_backend.h"

namespace aquaservo::hal {

/// The backend this image was linked with.
using SelectedBackend = QemuMicrobitBackend;

}  // namespace aquaservo::hal
