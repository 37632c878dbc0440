// The flags that name a target of `aquasim run`, `aquasim identify-run`
// and `aquasim board`: --pil QEMU_IMAGE.elf and --serial DEVICE, each
// checked when it is parsed (an ARM ELF image; a serial device that opens).
#pragma once

#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/pil_run.h"

namespace aquaservo::aquasim {

/// `--pil QEMU_IMAGE.elf` into elf; a file that is not an ARM ELF image is
/// a usage error "--pil: <why><expected>" (expected: e.g. " (expected the
/// qemu-m4f image, ...)", or empty).
cli::Flag pil_flag(std::string& elf, std::string help, std::string expected = "");

/// `--serial DEVICE` into device; a path that is not a serial device is a
/// usage error naming the flag, with an example device.
cli::Flag serial_flag(std::string& device, std::string help);

/// The target the two flags name: the QEMU image when pil_elf is given,
/// else the serial device (the command has checked that one is given);
/// the link's timeouts at their defaults.
plant_sim::PilLink target_link(const std::string& pil_elf, const std::string& serial_device);

}  // namespace aquaservo::aquasim
