#include "target_flags.h"

#include <utility>

#include "aquaservo/plant_sim/pil_image.h"
#include "aquaservo/plant_sim/pil_link.h"

namespace aquaservo::aquasim {

cli::Flag pil_flag(std::string& elf, std::string help, std::string expected) {
  return cli::text("--pil", "QEMU_IMAGE.elf", elf, "the qemu-m4f ARM ELF image", std::move(help),
                   [expected = std::move(expected)](const cli::Flag& self, const std::string& v) {
                     std::string why;
                     if (!plant_sim::check_arm_elf(v, why)) throw cli::UsageError(self.name + ": " + why + expected);
                   });
}

cli::Flag serial_flag(std::string& device, std::string help) {
  return cli::text("--serial", "DEVICE", device, "a serial device", std::move(help),
                   [](const cli::Flag& self, const std::string& v) {
                     std::string why;
                     if (!plant_sim::check_serial_device(v, why))
                       throw cli::UsageError(self.name + ": " + why + " (expected a serial device, e.g. /dev/ttyUSB0)");
                   });
}

plant_sim::PilLink target_link(const std::string& pil_elf, const std::string& serial_device) {
  plant_sim::PilLink link;
  link.kind = pil_elf.empty() ? plant_sim::PilLink::Kind::kSerial : plant_sim::PilLink::Kind::kQemu;
  link.path = pil_elf.empty() ? serial_device : pil_elf;
  return link;
}

}  // namespace aquaservo::aquasim
