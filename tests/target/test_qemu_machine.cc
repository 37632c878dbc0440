// The PIL layer picks QEMU's machine from the image (issue 20): the
// Tag_CPU_arch build attribute of the linked image, ARMv6-M -> microbit,
// ARMv7E-M -> mps2-an386. An image whose attribute section is missing
// (here: the M0 image with that section's type overwritten) and a file
// that is not an ARM executable are refused with one line.
//
// usage: test_qemu_machine M0_IMAGE.elf M4F_IMAGE.elf TMPDIR
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/pil_image.h"
#include "check.h"

namespace {

std::uint32_t le32(const std::vector<char>& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

// A copy of elf whose SHT_ARM_ATTRIBUTES section is re-typed PROGBITS;
// false if the image has none.
bool without_attributes(const std::string& elf, const std::string& out) {
  std::ifstream in(elf, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 52) return false;
  const std::uint32_t shoff = le32(b, 32);
  const unsigned shentsize = static_cast<unsigned char>(b[46]) | static_cast<unsigned char>(b[47]) << 8;
  const unsigned shnum = static_cast<unsigned char>(b[48]) | static_cast<unsigned char>(b[49]) << 8;
  bool found = false;
  for (unsigned i = 0; i < shnum; ++i) {
    const std::size_t type_at = shoff + i * shentsize + 4;
    if (type_at + 4 <= b.size() && le32(b, type_at) == 0x70000003u) {
      b[type_at] = 1;
      b[type_at + 1] = b[type_at + 2] = b[type_at + 3] = 0;
      found = true;
    }
  }
  std::ofstream(out, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
  return found;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s M0_IMAGE.elf M4F_IMAGE.elf TMPDIR\n", argv[0]);
    return 2;
  }
  using aquaservo::plant_sim::qemu_machine_of;
  std::string machine, why;
  CHECK(qemu_machine_of(argv[1], machine, why));
  CHECK(machine == "microbit");
  std::printf("%s: %s\n", argv[1], machine.c_str());
  machine.clear();
  CHECK(qemu_machine_of(argv[2], machine, why));
  CHECK(machine == "mps2-an386");
  std::printf("%s: %s\n", argv[2], machine.c_str());

  const std::string stripped = std::string(argv[3]) + "/no_attributes.elf";
  CHECK(without_attributes(argv[1], stripped));
  machine.clear();
  CHECK(!qemu_machine_of(stripped, machine, why));
  CHECK(machine.empty() && why.find("no stated architecture") != std::string::npos &&
        why.find('\n') == std::string::npos);
  std::printf("refused: %s\n", why.c_str());
  std::remove(stripped.c_str());
  // The test binary itself: a host executable, not ARM.
  CHECK(!qemu_machine_of(argv[0], machine, why));
  CHECK(why.find("not an ELF32 little-endian ARM executable") != std::string::npos);
  std::printf("refused: %s\n", why.c_str());
  return aquaservo::test::finish("test_qemu_machine");
}
